// ReplaceFile: a file's new contents written beside it and renamed over it, so a crash or a power
// cut leaves the old file or the new, never half of one. Errors name the path and say why.
#pragma once

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "base/c_handle.h"
#include "base/errno_text.h"
#include "base/result.h"

namespace vt {

inline Status ReplaceFile(const std::string& path, std::string_view bytes) {
  const std::string temporary = path + ".tmp";
  {
    UniqueFile file(std::fopen(temporary.c_str(), "wb"));
    if (file == nullptr) return Error{path, 0, "cannot open for writing: " + ErrnoText(errno)};
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file.get()) == bytes.size() &&
                         std::fflush(file.get()) == 0;
    const std::string why = ErrnoText(errno);
    // fclose reports what the last buffered write could not do.
    if (!written || std::fclose(file.release()) != 0) {
      const std::string reason = written ? ErrnoText(errno) : why;
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      return Error{path, 0, "cannot write: " + reason};
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return Error{path, 0, "cannot write: " + ec.message()};
  }
  return {};
}

}  // namespace vt
