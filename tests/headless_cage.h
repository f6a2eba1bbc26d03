// A real Wayland kiosk compositor for the tests: Debian's cage, headless (wlroots' headless
// back end, one 1280x720 output, the pixman renderer, no input devices), with screenshots taken
// by grim, as the kiosk session runs it (systemd/vtherapist-kiosk.service) but with no screen.
//
// cage refuses to run as root: run as root (CI's containers), it runs as a system user of its
// own, made here when missing (kUser), through setpriv; run as anyone else, as that user. Its
// XDG_RUNTIME_DIR is a folder of the test's, owned by that user, mode 0700, and /tmp/.X11-unix
// exists with mode 1777 (wlroots makes Xwayland's socket folder there). The tests reach the
// compositor through the absolute path of its socket in WAYLAND_DISPLAY. A missing cage or grim,
// or a user that cannot be made, is a failure, never a skip: CI installs both
// (scripts/install-deps).
#pragma once

#include <gtest/gtest.h>
#include <pwd.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

namespace vt::test {

class HeadlessCage {
 public:
  // The user cage runs as when the tests run as root.
  static constexpr const char* kUser = "vtherapist-cage-test";
  // The output's size (wlroots' headless default).
  static constexpr int kWidth = 1280;
  static constexpr int kHeight = 720;

  // Starts cage with `dir`/runtime as its XDG_RUNTIME_DIR and `client` (a shell command, run as
  // cage's user with WAYLAND_DISPLAY set by cage; its output goes to Log()) as its application,
  // and waits (up to 10 s) for its socket; false, with a failure recorded, when a step fails.
  // cage ends when its application does; the default only keeps it up, for clients of the test's
  // own, and ends by itself (and cage with it) should the test die without stopping it.
  bool Start(const std::filesystem::path& dir, const std::string& client = "sleep 600") {
    namespace fs = std::filesystem;
    for (const char* program : {"cage", "grim", "Xwayland", "setpriv"}) {
      if (std::system(("command -v " + std::string(program) + " >/dev/null 2>&1").c_str()) != 0) {
        ADD_FAILURE() << program << " is not installed (scripts/install-deps installs cage, grim "
                      << "and xwayland; CI runs it)";
        return false;
      }
    }
    if (!X11SocketFolder()) return false;
    dir_ = dir;
    runtime_ = dir / "runtime";
    log_ = dir / "cage.log";
    fs::create_directories(runtime_);
    // Every folder up to the temporary directory must let cage's user through.
    const fs::path top = fs::temp_directory_path().lexically_normal();
    for (fs::path p = runtime_.parent_path().lexically_normal(); p.has_relative_path() && p != top;
         p = p.parent_path()) {
      fs::permissions(p, fs::perms::others_exec | fs::perms::group_exec, fs::perm_options::add);
    }
    if (!GiveToCageUser(runtime_)) return false;
    // setpriv, not runuser: it execs cage in its place (no PAM, no parent waiting 2 s on a
    // signal), so Stop ends cage itself.
    const std::string as_user = geteuid() == 0 ? std::string("setpriv --reuid ") + kUser +
                                                     " --regid " + kUser + " --init-groups -- "
                                               : std::string();
    fs::permissions(runtime_, fs::perms::owner_all, fs::perm_options::replace);
    // The output is turned by 180 degrees (-r -r; grim turns its screenshot back, so the picture
    // is upright): cage 0.1.4 scans a fullscreen window of the output's size out directly, which
    // on the headless back end shows nothing to screencopy, and a window whose transform differs
    // from the output's is composited instead, as on a kiosk without a GPU.
    const std::string command =
        "exec " + as_user + "env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin XDG_RUNTIME_DIR='" +
        runtime_.string() + "' " + SanitizerEnvironment() +
        "WLR_BACKENDS=headless WLR_RENDERER=pixman WLR_LIBINPUT_NO_DEVICES=1 cage -r -r -- " +
        client;
    pid_ = fork();
    if (pid_ == 0) {
      setsid();  // its own process group, for Stop to kill cage and its client together
      // One open file for both, so that neither overwrites the other.
      if (!freopen(log_.c_str(), "w", stdout) || dup2(STDOUT_FILENO, STDERR_FILENO) < 0) _exit(127);
      execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < end) {
      if (auto found = FindSocket()) {
        socket_ = *found;
        return true;
      }
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        ADD_FAILURE() << "cage exited at start:\n" << Log();
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ADD_FAILURE() << "cage made no Wayland socket in " << runtime_ << " within 10 s:\n" << Log();
    Stop();
    return false;
  }

  // Waits up to `timeout_s` for cage to end by itself (its application ended); its exit status,
  // or -1 on time-out (cage is then still running).
  int WaitForExit(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  // Sends `signal` to cage's application alone (its children), as vtherapist-kiosk.service's
  // ExecStop= does; false when it has none.
  bool SignalApplication(int signal) const {
    if (pid_ <= 0) return false;
    std::ifstream children("/proc/" + std::to_string(pid_) + "/task/" + std::to_string(pid_) +
                           "/children");
    bool any = false;
    for (pid_t child = 0; children >> child;) any = kill(child, signal) == 0 || any;
    return any;
  }

  // Gives `path` (and what is under it) to the user cage runs as (made when missing): a no-op
  // when that is the test's own user. False, with a failure recorded, when it cannot.
  static bool GiveToCageUser(const std::filesystem::path& path) {
    if (geteuid() != 0) return true;
    const passwd* user = CageUser();
    if (user == nullptr) return false;
    const uid_t uid = user->pw_uid;
    const gid_t gid = user->pw_gid;
    std::error_code ec;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(path, ec)) {
      if (lchown(entry.path().c_str(), uid, gid) != 0) {
        ADD_FAILURE() << "cannot give " << entry.path() << " to " << kUser;
        return false;
      }
    }
    if (chown(path.c_str(), uid, gid) != 0) {
      ADD_FAILURE() << "cannot give " << path << " to " << kUser;
      return false;
    }
    return true;
  }

  // Ends cage as vtherapist-kiosk.service does: SIGTERM to its application, after which cage
  // ends by itself (cage 0.1.4 aborts, leaving Xwayland's socket behind, when SIGTERM reaches it
  // while its application exits); SIGKILL to the whole group after 5 s. Waits for cage.
  void Stop() {
    if (pid_ <= 0) return;
    if (!SignalApplication(SIGTERM)) kill(pid_, SIGTERM);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        kill(-pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    pid_ = -1;
  }
  ~HeadlessCage() {
    Stop();
    RestoreDisplay();
  }

  // The compositor's socket, absolute ("<dir>/runtime/wayland-0").
  const std::string& socket() const { return socket_; }

  // Points this process's WAYLAND_DISPLAY at the compositor (the Wayland sink reads it), until
  // the cage is destroyed.
  void ExportDisplay() {
    if (!exported_) {
      const char* old = std::getenv("WAYLAND_DISPLAY");
      if (old != nullptr) saved_display_ = old;
      exported_ = true;
    }
    setenv("WAYLAND_DISPLAY", socket_.c_str(), 1);
  }

  // The output as grim sees it, written to `png`; false, with a failure recorded, when grim fails.
  bool Screenshot(const std::filesystem::path& png) const {
    const std::string grim_log = (dir_ / "grim.log").string();
    const std::string command = "env WAYLAND_DISPLAY='" + socket_ + "' grim '" + png.string() +
                                "' >'" + grim_log + "' 2>&1";
    if (std::system(command.c_str()) == 0) return true;
    ADD_FAILURE() << "grim failed:\n" << ReadAll(grim_log) << "\ncage:\n" << Log();
    return false;
  }

  // What cage and its application wrote.
  std::string Log() const { return ReadAll(log_); }

 private:
  // /tmp/.X11-unix with mode 1777, as a system's boot makes it: cage will not start without
  // Xwayland's socket folder, and one that wlroots made as the test's user (0755) would keep
  // every other user out.
  static bool X11SocketFolder() {
    const char* folder = "/tmp/.X11-unix";
    struct stat info {};
    if (stat(folder, &info) != 0) {
      if (mkdir(folder, 01777) != 0 && errno != EEXIST) {
        ADD_FAILURE() << "cannot make " << folder << ": " << std::strerror(errno);
        return false;
      }
      stat(folder, &info);
    }
    if ((info.st_mode & 07777) != 01777 && chmod(folder, 01777) != 0) {
      ADD_FAILURE() << folder << " has mode " << std::oct << (info.st_mode & 07777)
                    << " and cannot be given 1777 (make it as root)";
      return false;
    }
    return true;
  }

  // The sanitizer build's LSAN_OPTIONS for cage's application (tests/CMakeLists.txt: every
  // process a test starts reads the one list of leaks that are not ours), with the list copied
  // where cage's user can read it; empty in the other builds.
  std::string SanitizerEnvironment() const {
    const char* options = std::getenv("LSAN_OPTIONS");
    if (options == nullptr) return "";
    std::string value = options;
    const std::string key = "suppressions=";
    if (const size_t at = value.find(key); at != std::string::npos) {
      const size_t start = at + key.size();
      const size_t end = value.find(':', start);
      const std::string list = value.substr(start, end == std::string::npos ? end : end - start);
      const std::filesystem::path copy = dir_ / "lsan_suppressions.txt";
      std::error_code ec;
      std::filesystem::copy_file(list, copy, std::filesystem::copy_options::overwrite_existing, ec);
      std::filesystem::permissions(copy, std::filesystem::perms::others_read,
                                   std::filesystem::perm_options::add, ec);
      value.replace(start, list.size(), copy.string());
    }
    return "LSAN_OPTIONS='" + value + "' ";
  }

  // kUser, made (a system user with no home and no shell) when missing.
  static const passwd* CageUser() {
    if (const passwd* user = getpwnam(kUser)) return user;
    const std::string command = std::string("useradd --system --user-group --no-create-home ") +
                                "--home-dir /nonexistent --shell /usr/sbin/nologin " + kUser +
                                " >/dev/null 2>&1";
    if (std::system(command.c_str()) != 0 || getpwnam(kUser) == nullptr) {
      ADD_FAILURE() << "running as root and the user " << kUser
                    << " to run cage as cannot be made (useradd failed); cage refuses root";
      return nullptr;
    }
    return getpwnam(kUser);
  }

  std::optional<std::string> FindSocket() const {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(runtime_, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("wayland-", 0) == 0 && entry.path().extension() != ".lock" &&
          entry.is_socket(ec)) {
        return entry.path().string();
      }
    }
    return std::nullopt;
  }

  void RestoreDisplay() {
    if (!exported_) return;
    if (saved_display_) {
      setenv("WAYLAND_DISPLAY", saved_display_->c_str(), 1);
    } else {
      unsetenv("WAYLAND_DISPLAY");
    }
    exported_ = false;
  }

  static std::string ReadAll(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  std::filesystem::path dir_, runtime_, log_;
  std::string socket_;
  pid_t pid_ = -1;
  bool exported_ = false;
  std::optional<std::string> saved_display_;  // WAYLAND_DISPLAY before ExportDisplay, if set
};

}  // namespace vt::test
