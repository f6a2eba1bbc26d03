// The fleet's real programs as the hub's tests run them: vtherapist-hub on a configuration written
// for the test's broker and database, and vtherapist-uplink on a unit's configuration and
// database, each a child process with its standard error in a log, to be ended by a signal
// (SIGKILL included) and started again.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_paths.h"
#include "uplink/test_broker.h"

namespace vt::test {

// Whether the servers the fleet's tests start are installed: Mosquitto, openssl (for the
// certificates) and PostgreSQL's server. A test without them skips with kFleetServersNeeded.
inline bool FleetServersInstalled() {
  return std::system(
             "command -v mosquitto >/dev/null && command -v openssl >/dev/null && "
             "test -x \"$(pg_config --bindir 2>/dev/null || echo /usr/lib/postgresql/15/bin)"
             "/initdb\"") == 0;
}
inline constexpr const char* kFleetServersNeeded =
    "mosquitto, openssl and PostgreSQL's server are needed (scripts/install-deps)";

inline double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Polls `done` every 20 ms for up to `seconds`.
inline bool WaitFor(const std::function<bool()>& done, double seconds) {
  const double end = SteadySeconds() + seconds;
  while (!done()) {
    if (SteadySeconds() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

inline std::string ReadLog(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A child process running `binary` with `args`, its standard error appended to `log`.
class ChildProgram {
 public:
  ChildProgram() = default;
  ChildProgram(const ChildProgram&) = delete;
  ChildProgram& operator=(const ChildProgram&) = delete;
  ~ChildProgram() { End(SIGKILL); }

  void Start(const std::string& binary, std::vector<std::string> args,
             const std::filesystem::path& log) {
    End(SIGKILL);
    pid_ = fork();
    if (pid_ == 0) {
      if (freopen(log.c_str(), "a", stderr) == nullptr) _exit(127);
      if (freopen("/dev/null", "w", stdout) == nullptr) _exit(127);
      std::vector<char*> argv;
      std::string program = binary;
      argv.push_back(program.data());
      for (std::string& arg : args) argv.push_back(arg.data());
      argv.push_back(nullptr);
      execv(program.c_str(), argv.data());
      _exit(127);
    }
  }
  // Sends `signal` and waits; returns the wait status (-1 when nothing was running).
  int End(int signal) {
    if (pid_ <= 0) return -1;
    kill(pid_, signal);
    return Wait();
  }
  int Wait() {
    if (pid_ <= 0) return -1;
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  // Whether it has exited (then its status is in *status).
  bool Exited(int* status) {
    if (pid_ <= 0) return true;
    if (waitpid(pid_, status, WNOHANG) != pid_) return false;
    pid_ = -1;
    return true;
  }
  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
};

// vtherapist-hub as `client_id`, of the share group "test-hubs", on `broker` and `conninfo`.
class HubProgram {
 public:
  HubProgram(const TestBroker& broker, std::string conninfo, std::string client_id)
      : broker_(broker), conninfo_(std::move(conninfo)), client_id_(std::move(client_id)) {}

  // Starts it and waits until it has subscribed (15 s at most; a failure is recorded).
  bool Start() {
    const std::filesystem::path config = broker_.dir() / (client_id_ + ".toml");
    std::ofstream(config) << "[broker]\nhost = \"localhost\"\nport = " << broker_.port() << "\n"
                          << "ca_file = \"" << broker_.Ca() << "\"\ncert_file = \""
                          << broker_.Cert("hub") << "\"\nkey_file = \"" << broker_.Key("hub")
                          << "\"\nclient_id = \"" << client_id_
                          << "\"\nshare_group = \"test-hubs\"\nsession_expiry_s = 3600\n"
                          << "[database]\nconninfo = \"" << conninfo_ << "\"\n"
                          << "[fhir]\nschema = \"" << ConfigDir() << "/fhir/fhir.schema.json\"\n";
    const size_t logged = Log().size();
    process_.Start(HubBinary(), {"--config", config.string()}, LogPath());
    const bool subscribed =
        WaitFor([&] { return Log().find("subscribed to", logged) != std::string::npos; }, 15);
    EXPECT_TRUE(subscribed) << Log();
    return subscribed;
  }
  int End(int signal) { return process_.End(signal); }
  pid_t pid() const { return process_.pid(); }

  std::filesystem::path LogPath() const { return broker_.dir() / (client_id_ + ".log"); }
  std::string Log() const { return ReadLog(LogPath()); }

 private:
  const TestBroker& broker_;
  std::string conninfo_;
  std::string client_id_;
  ChildProgram process_;
};

// vtherapist-uplink on a unit's configuration (test_unit.h) and session database.
class UplinkProgram {
 public:
  UplinkProgram(std::filesystem::path config, std::string db, std::filesystem::path log)
      : config_(std::move(config)), db_(std::move(db)), log_(std::move(log)) {}

  // Runs until ended; with `exit_when_empty`, until the outbox is empty and acknowledged.
  void Start(bool exit_when_empty = false) {
    std::vector<std::string> args = {"--config", config_.string(), "--db", db_};
    if (exit_when_empty) args.push_back("--exit-when-empty");
    process_.Start(UplinkBinary(), args, log_);
  }
  int End(int signal) { return process_.End(signal); }
  int Wait() { return process_.Wait(); }
  bool Exited(int* status) { return process_.Exited(status); }
  pid_t pid() const { return process_.pid(); }
  std::string Log() const { return ReadLog(log_); }

 private:
  std::filesystem::path config_;
  std::string db_;
  std::filesystem::path log_;
  ChildProgram process_;
};

}  // namespace vt::test
