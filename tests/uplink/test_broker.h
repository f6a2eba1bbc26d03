// A real Mosquitto for the uplink's tests: certificates made with the openssl CLI (a CA, the
// broker's, one per client identity, and a client certificate from another CA), the shipped
// configuration (config/mosquitto/) with only its paths, port and user replaced, on a free
// loopback port in a temporary directory. Start and Stop may be called again (a broker down and
// back, on the same port, with its persistence).
#pragma once

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <pwd.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include "test_paths.h"

namespace vt::test {

class TestBroker {
 public:
  // Makes the certificates and the configuration under `dir`; false (with a failure recorded)
  // when a step fails.
  bool Prepare(const std::filesystem::path& dir) {
    dir_ = dir;
    port_ = FreePort();
    if (!Run("openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes "
             "-keyout ca.key -out ca.pem -days 2 -subj /CN=vtherapist-test-ca") ||
        !Run("openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes "
             "-keyout other-ca.key -out other-ca.pem -days 2 -subj /CN=another-ca")) {
      return false;
    }
    std::ofstream(dir_ / "broker.ext") << "subjectAltName=DNS:localhost,IP:127.0.0.1\n";
    return Certificate("broker", "localhost", "ca", "-extfile broker.ext") &&
           Certificate("unit-a", "unit-a", "ca") && Certificate("unit-b", "unit-b", "ca") &&
           Certificate("hub", "hub", "ca") && Certificate("rogue-unit-a", "unit-a", "other-ca") &&
           WriteConfig();
  }

  // Makes one more unit's certificate and key, CN `unit`, signed by the clinic's CA (Prepare
  // makes unit-a and unit-b).
  bool AddUnit(const std::string& unit) { return Certificate(unit, unit, "ca"); }

  // Starts mosquitto and waits until it accepts connections (5 s at most).
  bool Start() {
    pid_ = fork();
    if (pid_ == 0) {
      const std::string log = (dir_ / "mosquitto.log").string();
      freopen(log.c_str(), "a", stderr);
      freopen("/dev/null", "w", stdout);
      const std::string conf = (dir_ / "mosquitto.conf").string();
      execlp("mosquitto", "mosquitto", "-c", conf.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    for (int i = 0; i < 100; ++i) {
      if (Accepts()) return true;
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        ADD_FAILURE() << "mosquitto exited at start:\n" << Log();
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ADD_FAILURE() << "mosquitto does not accept connections on port " << port_ << ":\n" << Log();
    return false;
  }

  // SIGTERM (mosquitto saves its persistence) and wait.
  void Stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  // SIGKILL, as a crash would: what the broker held since its last save of its persistence is
  // gone.
  void Kill() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  ~TestBroker() { Stop(); }

  int port() const { return port_; }
  // The running broker's process id (-1 when stopped): the scale benchmark reads its memory.
  pid_t pid() const { return pid_; }
  const std::filesystem::path& dir() const { return dir_; }
  // `name`.pem and `name`.key, and the CA the broker's certificate chains to.
  std::string Cert(const std::string& name) const { return (dir_ / (name + ".pem")).string(); }
  std::string Key(const std::string& name) const { return (dir_ / (name + ".key")).string(); }
  std::string Ca() const { return (dir_ / "ca.pem").string(); }
  std::string Log() const {
    std::ifstream in(dir_ / "mosquitto.log");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

 private:
  bool Run(const std::string& command) {
    const std::string full = "cd '" + dir_.string() + "' && " + command + " >>openssl.log 2>&1";
    if (std::system(full.c_str()) == 0) return true;
    std::ifstream in(dir_ / "openssl.log");
    std::stringstream text;
    text << in.rdbuf();
    ADD_FAILURE() << command << " failed:\n" << text.str();
    return false;
  }

  bool Certificate(const std::string& name, const std::string& cn, const std::string& ca,
                   const std::string& extra = "") {
    return Run("openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout " +
               name + ".key -out " + name + ".csr -subj /CN=" + cn) &&
           Run("openssl x509 -req -in " + name + ".csr -CA " + ca + ".pem -CAkey " + ca +
               ".key -CAcreateserial -days 2 -out " + name + ".pem " + extra);
  }

  // The shipped configuration with each path, the listener's port and address, and the user
  // replaced; every directive replaced must be there, so a change to the shipped file that the
  // tests would not see fails here.
  bool WriteConfig() {
    const std::string shipped = vt::test::ConfigDir() + "/mosquitto/vtherapist.conf";
    std::ifstream in(shipped);
    if (!in) {
      ADD_FAILURE() << "cannot read " << shipped;
      return false;
    }
    const passwd* user = getpwuid(getuid());
    std::map<std::string, std::string> replaced = {
        {"listener", std::to_string(port_) + " 127.0.0.1"},
        {"cafile", Ca()},
        {"certfile", Cert("broker")},
        {"keyfile", Key("broker")},
        {"acl_file", vt::test::ConfigDir() + "/mosquitto/acl"},
        {"persistence_location", (dir_ / "persistence").string() + "/"},
        {"user", user != nullptr ? user->pw_name : "root"},
    };
    std::filesystem::create_directories(dir_ / "persistence");
    std::ofstream out(dir_ / "mosquitto.conf");
    std::string line;
    while (std::getline(in, line)) {
      const std::string directive = line.substr(0, line.find(' '));
      if (auto found = replaced.find(directive); found != replaced.end() && line[0] != '#') {
        line = directive + " " + found->second;
        replaced.erase(found);
      }
      out << line << "\n";
    }
    for (const auto& [directive, value] : replaced) {
      ADD_FAILURE() << shipped << " has no \"" << directive << "\" line";
    }
    return replaced.empty();
  }

  // A loopback port nothing listens on now.
  static int FreePort() {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
    socklen_t size = sizeof address;
    getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size);
    close(fd);
    return ntohs(address.sin_port);
  }

  bool Accepts() const {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port_));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    close(fd);
    return ok;
  }

  std::filesystem::path dir_;
  int port_ = 0;
  pid_t pid_ = -1;
};

}  // namespace vt::test
