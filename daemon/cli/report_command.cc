// `vtherapist report --db PATH [--patient ID] --html OUT | --json`: the clinician's report of the
// stored sessions (DESIGN.md, issue #8).
#include <sys/stat.h>

#include <fstream>
#include <iostream>
#include <set>

#include "daemon/cli/command.h"
#include "daemon/core/clock.h"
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

// "a, b" of the patients in the database, for the message when the one asked for has none.
std::string PatientList(const std::string& db) {
  auto all = daemon::report::ReadStore(db, "");
  if (!all) return "";
  std::set<std::string> ids;
  for (const auto& session : all->sessions) ids.insert(session.session.record.patient_id);
  std::string out;
  for (const std::string& id : ids) out += (out.empty() ? "" : ", ") + id;
  return out;
}

int RunReport(const ReportArgs& args) {
  struct stat info {};
  if (stat(args.db.c_str(), &info) != 0) {
    return Fail(kExitNoInput, args.db + ": no such session database");
  }
  auto data = daemon::report::ReadStore(args.db, args.patient);
  if (!data) return Fail(kExitDataErr, data.error().Message());
  if (data->sessions.empty()) {
    if (args.patient.empty()) return Fail(kExitDataErr, args.db + ": no session is stored");
    const std::string known = PatientList(args.db);
    return Fail(kExitDataErr, args.db + ": no session of patient \"" + args.patient + "\"" +
                                  (known.empty() ? "" : " (patients: " + known + ")"));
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
  cmd->add_option("--db", args->db, "the session database (opened read-only)")->required();
  cmd->add_option("--patient", args->patient, "only this patient's sessions (default: all)");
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
