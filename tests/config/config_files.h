// Helpers for the config tests: a fresh directory per test, files written into it, and a small
// valid configuration (with its own exercise library) that tests break one key at a time.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "base/result.h"
#include "test_support.h"

namespace vt::test {

// A fresh directory named after the running test, so parallel tests never share files.
inline std::filesystem::path ConfigTestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return TempDir(std::string("config_") + info->test_suite_name() + "_" + info->name());
}

// Writes `text` to `dir`/`name` (creating folders) and returns the path.
inline std::string WriteFile(const std::filesystem::path& dir, const std::string& name,
                             const std::string& text) {
  const std::filesystem::path path = dir / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// A library entry `name` under `dir`/exercises with a demonstration file.
inline void WriteExercise(const std::filesystem::path& dir, const std::string& name) {
  WriteFile(dir, "exercises/" + name + "/exercise.toml",
            "title = \"Raise the arm\"\ndemonstration = \"demo.csv\"\n");
  WriteFile(dir, "exercises/" + name + "/demo.csv", "# format: skeleton-stream-csv 1\n");
}

// The smallest valid configuration: one program exercise "raise" (library written beside it).
// Its [program] header is on line 1, the exercise table on line 3, `exercise` on line 4.
inline constexpr char kMinimalConfig[] =
    "[program]\n"              // 1
    "\n"                       // 2
    "[[program.exercise]]\n"   // 3
    "exercise = \"raise\"\n";  // 4

// Writes `text` as `dir`/vtherapist.toml beside a library holding "raise"; returns its path.
inline std::string WriteConfig(const std::filesystem::path& dir, const std::string& text) {
  WriteExercise(dir, "raise");
  return WriteFile(dir, "vtherapist.toml", text);
}

// Whether `result` failed with exactly this file, line and reason.
template <typename T>
::testing::AssertionResult FailsWith(const Result<T>& result, const std::string& file, int line,
                                     const std::string& reason) {
  if (result.ok()) return ::testing::AssertionFailure() << "loaded without error";
  const Error& error = result.error();
  if (error.file == file && error.line == line && error.reason == reason) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "got \"" << error.Message() << "\", expected \""
                                       << Error{file, line, reason}.Message() << "\"";
}

}  // namespace vt::test
