// `vtherapist report --db PATH [--patient ID] --html OUT | --json`: the clinician's report of the
// stored sessions (DESIGN.md, issue #8). PATH is a unit's session database, or the clinic hub's
// PostgreSQL as a postgresql:// URI (issue #23): the same report across units, its patients
// named by their pseudonyms.
#include <sys/stat.h>

#include <fstream>
#include <iostream>
#include <set>

#include "daemon/cli/command.h"
#include "daemon/core/clock.h"
#include "daemon/report/hub_reader.h"
#include "daemon/report/report_html.h"
#include "daemon/report/report_json.h"
#include "daemon/report/store_reader.h"

namespace vt::cli {
namespace {

struct ReportArgs {
  std::string db;
  std::string patient;
  std::string html;
  bool json = false;
};

// "a, b" of `ids`.
std::string Listed(const std::set<std::string>& ids) {
  std::string out;
  for (const std::string& id : ids) out += (out.empty() ? "" : ", ") + id;
  return out;
}

// The patients of the session database, for the message when the one asked for has none.
std::string PatientList(const std::string& db) {
  auto all = daemon::report::ReadStore(db, "");
  if (!all) return "";
  std::set<std::string> ids;
  for (const auto& session : all->sessions) ids.insert(session.session.record.patient_id);
  return Listed(ids);
}

// What a report read, or the exit status and message of why it could not.
struct ReadReport {
  int status = kExitOk;
  daemon::report::ReportData data;
  std::string known_patients;  // when the patient asked for has no session
};

ReadReport ReadSessionDatabase(const ReportArgs& args) {
  struct stat info {};
  if (stat(args.db.c_str(), &info) != 0) {
    return {Fail(kExitNoInput, args.db + ": no such session database"), {}, {}};
  }
  auto data = daemon::report::ReadStore(args.db, args.patient);
  if (!data) return {Fail(kExitDataErr, data.error().Message()), {}, {}};
  ReadReport out{kExitOk, std::move(*data), {}};
  if (out.data.sessions.empty() && !args.patient.empty()) out.known_patients = PatientList(args.db);
  return out;
}

ReadReport ReadHubDatabase(const ReportArgs& args) {
  using daemon::report::HubDatabase;
  if (auto uri = HubDatabase::CheckUri(args.db); !uri) {
    return {Fail(kExitUsage, uri.error().Message()), {}, {}};
  }
  auto database = HubDatabase::Connect(args.db);
  if (!database) return {Fail(kExitNoInput, database.error().Message()), {}, {}};
  auto report = database->Read(args.patient);
  if (!report) return {Fail(kExitDataErr, report.error().Message()), {}, {}};
  // What the database holds that the report cannot show is said, not hidden.
  if (report->unplaced > 0) {
    std::cerr << "vtherapist: " << report->data.db_path << ": " << report->unplaced
              << " repetition(s) whose prescription has not arrived are not in the report\n";
  }
  if (report->events_left_out > 0) {
    std::cerr << "vtherapist: " << report->data.db_path << ": " << report->events_left_out
              << " event(s) the units left out of their sessions (too many to send)\n";
  }
  ReadReport out{kExitOk, std::move(report->data), {}};
  if (out.data.sessions.empty() && !args.patient.empty()) {
    if (auto patients = database->Patients()) {
      out.known_patients = Listed({patients->begin(), patients->end()});
    }
  }
  return out;
}

int RunReport(const ReportArgs& args) {
  ReadReport read =
      daemon::report::IsPostgresUri(args.db) ? ReadHubDatabase(args) : ReadSessionDatabase(args);
  if (read.status != kExitOk) return read.status;
  const daemon::report::ReportData* data = &read.data;
  const std::string& db = data->db_path;
  if (data->sessions.empty()) {
    if (args.patient.empty()) return Fail(kExitDataErr, db + ": no session is stored");
    return Fail(
        kExitDataErr,
        db + ": no session of patient \"" + args.patient + "\"" +
            (read.known_patients.empty() ? "" : " (patients: " + read.known_patients + ")"));
  }
  if (args.json) {
    std::cout << daemon::report::ReportJson(*data).dump(2) << "\n";
    return kExitOk;
  }
  const std::string page =
      daemon::report::ReportHtml(*data, daemon::Timestamp(daemon::ClockKind::kMonotonic, 0));
  std::ofstream out(args.html, std::ios::binary | std::ios::trunc);
  if (out) out << page;
  if (out) out.close();
  if (!out) return Fail(kExitCantCreat, args.html + ": cannot write the report");
  std::cerr << "vtherapist: wrote " << args.html << " (" << data->sessions.size() << " session(s), "
            << page.size() << " bytes)\n";
  return kExitOk;
}

}  // namespace

void AddReportCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report", "The clinician's report of the stored sessions, as HTML or JSON");
  cmd->add_option("--db", args->db,
                  "the session database, or the clinic hub's as a postgresql:// URI (both read "
                  "only)")
      ->required();
  cmd->add_option("--patient", args->patient,
                  "only this patient's sessions (at the hub: the pseudonym; default: all)");
  CLI::Option* html = cmd->add_option("--html", args->html, "write the report as HTML to OUT");
  CLI::Option* json = cmd->add_flag("--json", args->json, "print the report as JSON");
  html->excludes(json);
  cmd->callback([args, exit_status, html, json] {
    if (html->count() == 0 && json->count() == 0) {
      *exit_status = Fail(kExitUsage, "report: give --html OUT or --json");
      return;
    }
    *exit_status = RunReport(*args);
  });
}

}  // namespace vt::cli
