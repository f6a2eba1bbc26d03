// Runs the real vtherapistd for the end-to-end tests: fork + exec with standard output and error
// in files, extra environment, and the child's pid for signals.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "test_paths.h"

namespace vt::test {

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

class DaemonProcess {
 public:
  // Starts the built vtherapistd with `args` and `env` ("NAME=value") added; output goes to
  // dir/stdout and dir/stderr.
  DaemonProcess(const std::filesystem::path& dir, std::vector<std::string> args,
                std::vector<std::string> env = {})
      : out_(dir / "stdout"), err_(dir / "stderr") {
    pid_ = fork();
    if (pid_ == 0) {
      if (!freopen(out_.c_str(), "w", stdout) || !freopen(err_.c_str(), "w", stderr)) _exit(127);
      for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
      std::vector<char*> argv;
      std::string binary = vt::test::DaemonBinary();
      argv.push_back(binary.data());
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(binary.c_str(), argv.data());
      _exit(127);
    }
  }
  ~DaemonProcess() {
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      Wait();
    }
  }

  pid_t pid() const { return pid_; }
  void Signal(int signal) const { kill(pid_, signal); }
  // Waits for the exit; returns the exit status, or 128 + signal when killed.
  int Wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string out() const { return ReadText(out_); }
  std::string err() const { return ReadText(err_); }

 private:
  std::filesystem::path out_, err_;
  pid_t pid_ = -1;
  bool waited_ = false;
};

// Runs the daemon to its end and returns {status, stdout, stderr}.
struct DaemonRun {
  int status;
  std::string out;
  std::string err;
};
inline DaemonRun RunDaemon(const std::filesystem::path& dir, std::vector<std::string> args,
                           std::vector<std::string> env = {}) {
  DaemonProcess process(dir, std::move(args), std::move(env));
  const int status = process.Wait();
  return {status, process.out(), process.err()};
}

// Polls `done` every 20 ms for up to `timeout_s`; returns whether it became true.
template <typename Predicate>
bool WaitFor(Predicate done, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

}  // namespace vt::test
