// Helpers shared by the libFuzzer harnesses: invariant checks that abort (so the fuzzer and the
// replay tests both report them) and a per-process scratch folder for readers that take a path.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "base/result.h"

// Aborts with the condition and `what` when an invariant fails: an abort is what libFuzzer and
// the replay ctests count as a finding.
#define VT_FUZZ_CHECK(condition, what)                                                          \
  do {                                                                                          \
    if (!(condition)) {                                                                         \
      std::fprintf(stderr, "%s:%d: invariant failed: %s: %s\n", __FILE__, __LINE__, #condition, \
                   std::string(what).c_str());                                                  \
      std::abort();                                                                             \
    }                                                                                           \
  } while (false)

namespace vt::fuzz {

// The fuzz input as text (readers take bytes; embedded NULs stay).
inline std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A folder of this process's own under the temporary directory, made on first use (so that
// parallel fuzzing jobs and ctest runs do not share files) and removed at a normal exit.
inline const std::filesystem::path& ScratchDir() {
  // Plain storage for the exit handler: it may run after static objects are destroyed.
  static char cleanup_path[4096];
  static const std::filesystem::path dir = [] {
    auto path = std::filesystem::temp_directory_path() /
                ("vt_fuzz_" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    if (path.native().size() < sizeof cleanup_path) {
      path.native().copy(cleanup_path, path.native().size());
      std::atexit([] {
        std::error_code ec;
        std::filesystem::remove_all(cleanup_path, ec);
      });
    }
    return path;
  }();
  return dir;
}

// Writes the input to `path` (replacing it); aborts when it cannot, since a harness that did not
// write its input tests nothing.
inline void WriteInput(const std::filesystem::path& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  VT_FUZZ_CHECK(out.good(), "cannot write the fuzz input to " + path.string());
}

// The contract every reader's error keeps: it names the file it was given and says why.
inline void CheckError(const Error& error, std::string_view file) {
  VT_FUZZ_CHECK(!error.reason.empty(), "empty reason in error of " + std::string(file));
  VT_FUZZ_CHECK(error.file == file, "error names '" + error.file + "', not '" + std::string(file) +
                                        "': " + error.Message());
  VT_FUZZ_CHECK(error.line >= 0, error.Message());
}

}  // namespace vt::fuzz
