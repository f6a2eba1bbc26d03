// Language codes as the unit's texts and voices name them: "en", "de", "es", "fr", or with a
// region, "en-us" (lower case, ASCII letters and '-'; what espeak-ng's voice list uses and what a
// message catalogue's file is named, config/message_catalogue.h).
#pragma once

#include <string>
#include <string_view>

namespace vt::config {

class TableReader;

// Whether `code` is 2..16 bytes of 'a'-'z' and '-', starting with two letters.
bool IsLanguageCode(std::string_view code);

// The language before any region: "en" of "en-us".
std::string_view PrimaryLanguage(std::string_view code);

// Reads `key` of `t` as a language code into `out` (internal to config/; errors go to t's log:
// "kiosk.language: \"EN\" is not a language code like \"en\" or \"en-us\"").
bool ReadLanguageCode(TableReader& t, std::string_view key, std::string* out);

}  // namespace vt::config
