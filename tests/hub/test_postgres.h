// A real PostgreSQL for the hub's tests (Debian's postgresql, /usr/lib/postgresql/<v>/bin): a
// cluster made with initdb in a temporary directory, listening only on a Unix socket in that
// directory (no TCP port, so parallel tests never collide), stopped at the end. PostgreSQL refuses
// to run as root: run as root (CI's containers), the cluster belongs to the `postgres` user
// (made by the Debian package) and runs as it through runuser; run as anyone else, as that user.
// The superuser is "vtherapist" either way. Queries go through libpq.
#pragma once

#include <gtest/gtest.h>
#include <libpq-fe.h>
#include <pwd.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

namespace vt::test {

class TestPostgres {
 public:
  // initdb under `dir`/pg and start the server (a few seconds at most); false, with a failure
  // recorded, when a step fails.
  bool Start(const std::filesystem::path& dir) {
    namespace fs = std::filesystem;
    dir_ = dir / "pg";
    fs::create_directories(dir_);
    // Every folder up to the temporary directory must let the server's user through.
    const fs::path top = fs::temp_directory_path().lexically_normal();
    for (fs::path p = dir_.lexically_normal(); p.has_relative_path() && p != top;
         p = p.parent_path()) {
      fs::permissions(p, fs::perms::others_exec | fs::perms::group_exec, fs::perm_options::add);
    }
    std::string bin = Output("pg_config --bindir 2>/dev/null");
    if (bin.empty()) bin = "/usr/lib/postgresql/15/bin";
    bin_ = bin;
    if (geteuid() == 0) {
      const passwd* user = getpwnam("postgres");
      if (user == nullptr) {
        ADD_FAILURE() << "running as root and there is no user \"postgres\" to run PostgreSQL as "
                         "(scripts/install-deps installs the postgresql package, which makes it)";
        return false;
      }
      if (chown(dir_.c_str(), user->pw_uid, user->pw_gid) != 0) {
        ADD_FAILURE() << "cannot give " << dir_ << " to postgres";
        return false;
      }
      as_user_ = "runuser -u postgres -- ";
    }
    if (!Run(bin_ + "/initdb -D '" + Data() + "' -A trust -U vtherapist -E UTF8 --locale=C -N " +
             "--no-instructions")) {
      return false;
    }
    return Restart();
  }

  void Stop() {
    if (!started_) return;
    started_ = false;
    Run(bin_ + "/pg_ctl -D '" + Data() + "' -m fast -w -t 30 stop");
  }
  // Starts the server (again, after Stop: the database back after an outage). fsync off: the
  // tests kill hubs, never the server, and a test's cluster is thrown away.
  bool Restart() {
    started_ = Run(bin_ + "/pg_ctl -D '" + Data() + "' -l '" + (dir_ / "server.log").string() +
                   "' -w -t 30 -o \"-p 5432 -k '" + dir_.string() +
                   "' -c listen_addresses='' -c fsync=off -c full_page_writes=off\" start");
    return started_;
  }
  ~TestPostgres() { Stop(); }

  // libpq's connection string of `database` (over the socket in the test's directory).
  std::string Conninfo(const std::string& database) const {
    return "host=" + dir_.string() + " port=5432 user=vtherapist dbname=" + database;
  }
  // The same as a postgresql:// URI, as the hub's configuration and the fleet demo write it.
  std::string Uri(const std::string& database) const {
    return "postgresql:///" + database + "?host=" + dir_.string() + "&port=5432&user=vtherapist";
  }

  // Runs `sql` in `database`; the first column of the first row ("" when none); a failure is
  // recorded when it fails.
  std::string Query(const std::string& database, const std::string& sql) const {
    std::unique_ptr<PGconn, void (*)(PGconn*)> connection(PQconnectdb(Conninfo(database).c_str()),
                                                          PQfinish);
    if (PQstatus(connection.get()) != CONNECTION_OK) {
      ADD_FAILURE() << "cannot connect to " << database << ": " << PQerrorMessage(connection.get());
      return "";
    }
    PQsetNoticeProcessor(
        connection.get(), [](void*, const char*) {}, nullptr);
    std::unique_ptr<PGresult, void (*)(PGresult*)> result(PQexec(connection.get(), sql.c_str()),
                                                          PQclear);
    const ExecStatusType status = PQresultStatus(result.get());
    if (status != PGRES_TUPLES_OK && status != PGRES_COMMAND_OK) {
      ADD_FAILURE() << sql << ": " << PQerrorMessage(connection.get());
      return "";
    }
    if (status != PGRES_TUPLES_OK || PQntuples(result.get()) == 0) return "";
    return PQgetvalue(result.get(), 0, 0);
  }
  long long Count(const std::string& database, const std::string& sql) const {
    return std::atoll(Query(database, sql).c_str());
  }
  // A fresh, empty database.
  bool CreateDatabase(const std::string& name) const {
    Query("postgres", "DROP DATABASE IF EXISTS " + name);
    Query("postgres", "CREATE DATABASE " + name);
    return !::testing::Test::HasFailure();
  }

  const std::filesystem::path& dir() const { return dir_; }

  // A connection of the test's own, held open (a transaction holding a lock).
  class Connection {
   public:
    explicit Connection(const std::string& conninfo)
        : connection_(PQconnectdb(conninfo.c_str()), PQfinish) {
      if (PQstatus(connection_.get()) != CONNECTION_OK) {
        ADD_FAILURE() << "cannot connect: " << PQerrorMessage(connection_.get());
      }
    }
    bool Exec(const std::string& sql) {
      std::unique_ptr<PGresult, void (*)(PGresult*)> result(PQexec(connection_.get(), sql.c_str()),
                                                            PQclear);
      const ExecStatusType status = PQresultStatus(result.get());
      if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return true;
      ADD_FAILURE() << sql << ": " << PQerrorMessage(connection_.get());
      return false;
    }
    // The first column of the first row of `sql` ("" when none, or on a failure, recorded).
    std::string Value(const std::string& sql) {
      std::unique_ptr<PGresult, void (*)(PGresult*)> result(PQexec(connection_.get(), sql.c_str()),
                                                            PQclear);
      if (PQresultStatus(result.get()) != PGRES_TUPLES_OK) {
        ADD_FAILURE() << sql << ": " << PQerrorMessage(connection_.get());
        return "";
      }
      return PQntuples(result.get()) > 0 ? PQgetvalue(result.get(), 0, 0) : "";
    }

   private:
    std::unique_ptr<PGconn, void (*)(PGconn*)> connection_;
  };

 private:
  std::string Data() const { return (dir_ / "data").string(); }

  bool Run(const std::string& command) {
    const std::string log = (dir_ / "commands.log").string();
    if (std::system((as_user_ + command + " >>'" + log + "' 2>&1").c_str()) == 0) return true;
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    std::ifstream server(dir_ / "server.log");
    text << server.rdbuf();
    ADD_FAILURE() << command << " failed:\n" << text.str();
    return false;
  }

  static std::string Output(const std::string& command) {
    std::string out;
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) return out;
    char buffer[512];
    while (fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
    pclose(pipe);
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  }

  std::filesystem::path dir_;
  std::string bin_;
  std::string as_user_;
  bool started_ = false;
};

}  // namespace vt::test
