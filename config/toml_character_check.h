// A pass over a TOML text before toml++ parses it, refusing the non-ASCII characters that
// Debian 12's toml++ 3.3.0 cannot classify. Its Unicode whitespace test reaches
// __builtin_unreachable() for most code points from U+00A1 on (marzer/tomlplusplus #190 and
// #295, fixed upstream in 2026 and not in Debian 12), which is undefined behaviour on input a
// clinician can type. The fuzzers found it (RELIABILITY.md). toml++ asks that test of:
//   - any character outside strings and comments: never valid TOML 1.0 when non-ASCII (bare keys
//     are A-Z a-z 0-9 _ -, whitespace is space and tab), so refusing it refuses nothing valid;
//   - in a multi-line basic string ("""..."""), the character after a backslash and the first
//     character after a line-ending backslash's run of whitespace. The first is an invalid escape
//     anyway; the second is valid TOML this check refuses, saying how to write it instead.
// Strings and comments may hold any UTF-8 otherwise (titles, notes in any language).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "base/result.h"

namespace vt::config {

// The first such character in `text`, as an error naming `file` and its line; nullopt when
// there is none. A UTF-8 byte-order mark at the start is allowed (toml++ skips it).
std::optional<Error> CheckTomlCharacters(std::string_view text, const std::string& file);

}  // namespace vt::config
