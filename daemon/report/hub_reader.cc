#include "daemon/report/hub_reader.h"

#include <libpq-fe.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>
#include <utility>

#include "base/c_handle.h"
#include "daemon/fleet/fhir_records.h"
#include "daemon/store/schema.h"

namespace vt::daemon::report {
namespace {

using nlohmann::json;
using ResultHandle = CHandle<PGresult, PQclear>;

// The hub schema this report reads (daemon/hub/resource_database.cc writes version 1).
constexpr int kReadableHubSchema = 1;

// libpq's message on one line: its lines joined with "; ", without the trailing newline.
std::string OneLine(const char* text) {
  std::string out;
  std::string line;
  for (const char* c = text != nullptr ? text : ""; *c != '\0'; ++c) {
    if (*c != '\n') {
      line += *c == '\t' ? ' ' : *c;
      continue;
    }
    while (!line.empty() && line.front() == ' ') line.erase(line.begin());
    if (!line.empty()) out += (out.empty() ? "" : "; ") + line;
    line.clear();
  }
  while (!line.empty() && line.front() == ' ') line.erase(line.begin());
  if (!line.empty()) out += (out.empty() ? "" : "; ") + line;
  return out;
}

// One resource's row: its type, where it came from, and the resource.
struct ResourceRow {
  std::string type, site, unit;
  json resource;
};

// Whether `a` comes before `b` in the report: by start (as the unit's report orders, its text),
// then site, unit and the unit's session id.
bool SessionBefore(const SessionReport& a, const SessionReport& b) {
  return std::tie(a.session.record.started, a.site, a.unit, a.session.id) <
         std::tie(b.session.record.started, b.site, b.unit, b.session.id);
}

// The report of `rows`: Encounters make sessions, ServiceRequests their exercises (and a session
// whose Encounter has not arrived), Observations the exercises' repetitions.
HubReport Assemble(std::vector<ResourceRow>& rows) {
  HubReport out;
  out.resources = static_cast<int64_t>(rows.size());
  std::map<std::string, SessionReport> sessions;  // by Encounter id
  for (ResourceRow& row : rows) {
    if (row.type != "Encounter") continue;
    fleet::EncounterSession decoded = fleet::SessionOfEncounter(row.resource);
    SessionReport& session = sessions[row.resource.value("id", "")];
    session.session = std::move(decoded.session);
    session.events = std::move(decoded.events);
    session.site = row.site;
    session.unit = row.unit;
    out.events_left_out += decoded.events_left_out;
  }
  // ServiceRequest id -> its Encounter's id and its position in that session's exercises.
  std::map<std::string, std::pair<std::string, size_t>> exercises;
  for (ResourceRow& row : rows) {
    if (row.type != "ServiceRequest") continue;
    const std::string encounter = fleet::ReferencedId(row.resource, "encounter");
    auto [found, is_new] = sessions.try_emplace(encounter);
    SessionReport& session = found->second;
    if (is_new) {  // still going on at the unit: its Encounter comes at its end
      session.session = fleet::SessionOfServiceRequest(row.resource);
      session.site = row.site;
      session.unit = row.unit;
    }
    Stored<ExerciseRecord> exercise = fleet::ExerciseOfServiceRequest(row.resource);
    exercises[row.resource.value("id", "")] = {encounter, session.exercises.size()};
    session.exercises.push_back({exercise.id, std::move(exercise.record), {}, {}});
  }
  for (ResourceRow& row : rows) {
    if (row.type != "Observation") continue;
    const auto exercise = exercises.find(fleet::ReferencedId(row.resource, "basedOn"));
    if (exercise == exercises.end()) {
      ++out.unplaced;
      continue;
    }
    ExerciseReport& placed = sessions[exercise->second.first].exercises[exercise->second.second];
    Stored<RepetitionRecord> repetition = fleet::RepetitionOfObservation(row.resource);
    repetition.record.exercise_id = placed.id;
    placed.repetitions.push_back({repetition.id, std::move(repetition.record)});
  }
  for (auto& [id, session] : sessions) {
    // The unit's report orders exercises and repetitions by position, then row id.
    std::sort(session.exercises.begin(), session.exercises.end(),
              [](const ExerciseReport& a, const ExerciseReport& b) {
                return std::tie(a.record.index, a.id) < std::tie(b.record.index, b.id);
              });
    for (ExerciseReport& exercise : session.exercises) {
      std::sort(exercise.repetitions.begin(), exercise.repetitions.end(),
                [](const RepetitionReport& a, const RepetitionReport& b) {
                  return std::tie(a.record.index, a.id) < std::tie(b.record.index, b.id);
                });
      // Every resource came through a unit's outbox (schema 5 or later), so a target that is
      // missing was never measured; it is not the schema's.
      exercise.rom_target_note = RomTargetNote(exercise, LatestSchemaVersion());
    }
    out.data.sessions.push_back(std::move(session));
  }
  std::sort(out.data.sessions.begin(), out.data.sessions.end(), SessionBefore);
  return out;
}

}  // namespace

bool IsPostgresUri(std::string_view db) {
  return db.starts_with("postgresql://") || db.starts_with("postgres://");
}

std::string UriWithoutPassword(std::string_view uri) {
  std::string out(uri);
  // postgresql://user:password@host/...: the user information ends at the first '@' before the
  // path or the parameters.
  const size_t scheme = out.find("://");
  if (scheme != std::string::npos) {
    const size_t authority = scheme + 3;
    const size_t end = out.find_first_of("/?", authority);
    const size_t at = out.rfind('@', end == std::string::npos ? std::string::npos : end);
    if (at != std::string::npos && at >= authority) {
      const size_t colon = out.find(':', authority);
      if (colon != std::string::npos && colon < at) out.erase(colon, at - colon);
    }
  }
  // ...?password=secret&...
  const size_t query = out.find('?');
  if (query != std::string::npos) {
    std::string kept;
    size_t at = query + 1;
    while (at <= out.size()) {
      size_t amp = out.find('&', at);
      if (amp == std::string::npos) amp = out.size();
      const std::string parameter = out.substr(at, amp - at);
      if (!parameter.empty() && !parameter.starts_with("password=")) {
        kept += (kept.empty() ? "" : "&") + parameter;
      }
      at = amp + 1;
    }
    out = out.substr(0, query) + (kept.empty() ? "" : "?" + kept);
  }
  return out;
}

HubDatabase::HubDatabase(pg_conn* connection, std::string name)
    : connection_(connection, PQfinish), name_(std::move(name)) {}

Error HubDatabase::DatabaseError(const std::string& what) const {
  return Error{name_, 0, what + ": " + OneLine(PQerrorMessage(connection_.get()))};
}

Status HubDatabase::CheckUri(const std::string& uri) {
  char* parse_error = nullptr;
  PQconninfoOption* options = PQconninfoParse(uri.c_str(), &parse_error);
  if (options == nullptr) {
    const std::string reason = parse_error != nullptr ? OneLine(parse_error) : "out of memory";
    PQfreemem(parse_error);
    return Error{UriWithoutPassword(uri), 0, "not a PostgreSQL connection URI: " + reason};
  }
  PQconninfoFree(options);
  return {};
}

Result<HubDatabase> HubDatabase::Connect(const std::string& uri) {
  if (auto checked = CheckUri(uri); !checked) return checked.error();
  // The URI comes last, so its own connect_timeout or application_name wins.
  const std::array<const char*, 4> keywords = {"connect_timeout", "application_name", "dbname",
                                               nullptr};
  const std::array<const char*, 4> values = {"10", "vtherapist-report", uri.c_str(), nullptr};
  pg_conn* raw = PQconnectdbParams(keywords.data(), values.data(), /*expand_dbname=*/1);
  if (raw == nullptr) return Error{UriWithoutPassword(uri), 0, "libpq cannot allocate"};
  HubDatabase database(raw, UriWithoutPassword(uri));
  if (PQstatus(raw) != CONNECTION_OK) return database.DatabaseError("cannot connect");
  PQsetNoticeProcessor(
      raw, [](void*, const char*) {}, nullptr);
  if (PQsetClientEncoding(raw, "UTF8") != 0) {
    return database.DatabaseError("cannot use UTF-8 (the resources' JSON)");
  }
  return database;
}

Result<HubReport> HubDatabase::Read(const std::string& patient) {
  pg_conn* connection = connection_.get();
  auto run = [&](const char* sql) -> Status {
    ResultHandle result(PQexec(connection, sql));
    const ExecStatusType status = PQresultStatus(result.get());
    if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) {
      return DatabaseError(std::string("\"") + sql + "\" failed");
    }
    return {};
  };
  // One snapshot for every read below; READ ONLY, so the report cannot change the records.
  if (auto begun = run("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY"); !begun) {
    return begun.error();
  }
  // Ends the transaction on every way out before its COMMIT, so the connection stays usable.
  struct RollbackUnlessCommitted {
    pg_conn* connection;
    bool committed = false;
    ~RollbackUnlessCommitted() {
      if (!committed) PQclear(PQexec(connection, "ROLLBACK"));
    }
  } transaction{connection};
  ResultHandle tables(PQexec(connection,
                             "SELECT to_regclass('hub_schema') IS NOT NULL AND "
                             "to_regclass('resources') IS NOT NULL"));
  if (PQresultStatus(tables.get()) != PGRES_TUPLES_OK || PQntuples(tables.get()) != 1) {
    return DatabaseError("cannot look for the hub's tables");
  }
  if (std::string(PQgetvalue(tables.get(), 0, 0)) != "t") {
    return Error{name_, 0,
                 "not a vtherapist hub's database (no hub_schema and resources tables; "
                 "vtherapist-hub makes them when it first connects)"};
  }
  ResultHandle version(PQexec(connection, "SELECT max(version) FROM hub_schema"));
  if (PQresultStatus(version.get()) != PGRES_TUPLES_OK || PQntuples(version.get()) != 1) {
    return DatabaseError("cannot read the hub's schema version");
  }
  const int schema = std::atoi(PQgetvalue(version.get(), 0, 0));
  if (schema > kReadableHubSchema) {
    return Error{name_, 0,
                 "made by a newer vtherapist-hub (schema " + std::to_string(schema) +
                     "; this report reads " + std::to_string(kReadableHubSchema) + ")"};
  }
  const std::array<const char*, 1> parameters = {patient.c_str()};
  ResultHandle rows(PQexecParams(connection,
                                 "SELECT resource_type, site, unit, resource::text FROM resources "
                                 "WHERE $1 = '' OR patient = $1",
                                 1, nullptr, parameters.data(), nullptr, nullptr, 0));
  if (PQresultStatus(rows.get()) != PGRES_TUPLES_OK) {
    return DatabaseError("cannot read the resources");
  }
  std::vector<ResourceRow> resources;
  resources.reserve(static_cast<size_t>(PQntuples(rows.get())));
  for (int i = 0; i < PQntuples(rows.get()); ++i) {
    json resource = json::parse(PQgetvalue(rows.get(), i, 3), nullptr, /*allow_exceptions=*/false);
    if (!resource.is_object()) continue;  // jsonb holds JSON; the hub stores objects only
    resources.push_back({PQgetvalue(rows.get(), i, 0), PQgetvalue(rows.get(), i, 1),
                         PQgetvalue(rows.get(), i, 2), std::move(resource)});
  }
  rows.reset();
  if (auto committed = run("COMMIT"); !committed) return committed.error();
  transaction.committed = true;
  HubReport report = Assemble(resources);
  report.data.db_path = name_;
  report.data.patient_filter = patient;
  report.data.schema_version = schema;
  return report;
}

Result<std::vector<std::string>> HubDatabase::Patients() {
  ResultHandle rows(
      PQexec(connection_.get(), "SELECT DISTINCT patient FROM resources ORDER BY patient"));
  if (PQresultStatus(rows.get()) != PGRES_TUPLES_OK) {
    return DatabaseError("cannot read the patients");
  }
  std::vector<std::string> out;
  for (int i = 0; i < PQntuples(rows.get()); ++i) out.emplace_back(PQgetvalue(rows.get(), i, 0));
  return out;
}

}  // namespace vt::daemon::report
