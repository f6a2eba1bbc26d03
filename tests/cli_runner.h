// Runs the real `vtherapist` binary for the command-line tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_paths.h"

namespace vt::test {

struct CliRun {
  int status = -1;  // exit status
  std::string out;  // standard output
  std::string err;  // standard error
};

// Runs `vtherapist <args>` through the shell (args are pasted as they are). Standard error goes
// through a file named after this process, so tests running in parallel keep theirs apart.
inline CliRun RunCli(const std::string& args) {
  const auto err_path = std::filesystem::temp_directory_path() /
                        ("vt_cli_stderr_" + std::to_string(getpid()) + ".txt");
  const std::string command = vt::test::CliBinary() + " " + args + " 2>" + err_path.string();
  CliRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) run.out.append(buffer, n);
  const int raw = pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream err(err_path);
  std::stringstream text;
  text << err.rdbuf();
  run.err = text.str();
  return run;
}

}  // namespace vt::test
