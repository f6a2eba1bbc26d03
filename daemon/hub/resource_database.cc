#include "daemon/hub/resource_database.h"

#include <libpq-fe.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace vt::daemon::hub {
namespace {

// The schema this hub writes (resource_database.h).
constexpr int kSchemaVersion = 1;
// The advisory lock the schema is made under: any constant the clinic's other users of the
// database do not take ("vthub" in ASCII).
constexpr const char* kSchemaLock = "SELECT pg_advisory_xact_lock(452724929122)";

using ResultHandle = std::unique_ptr<PGresult, void (*)(PGresult*)>;

ResultHandle Hold(PGresult* result) { return ResultHandle(result, PQclear); }

// PostgreSQL's message without its trailing newline.
std::string Trimmed(const char* text) {
  std::string out = text != nullptr ? text : "";
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

// Whether an error with SQLSTATE `state` is the data's fault, not the database's: class 22, data
// exception (a \u0000 that jsonb refuses, a time out of range), and class 23, an integrity
// constraint (the table's CHECK). Every other class (the connection, resources, the server
// shutting down) may pass, so the message is kept for a retry.
bool IsDataError(const char* state) {
  return state != nullptr &&
         (std::strncmp(state, "22", 2) == 0 || std::strncmp(state, "23", 2) == 0);
}

// `text` with every byte that is not printable ASCII as '?': what a peer sent, made safe for a
// text column whatever its encoding.
std::string Ascii(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  }
  return out;
}

}  // namespace

ResourceDatabase::ResourceDatabase(pg_conn* connection, std::string name)
    : connection_(connection, PQfinish), name_(std::move(name)) {}
ResourceDatabase::ResourceDatabase(ResourceDatabase&&) noexcept = default;
ResourceDatabase& ResourceDatabase::operator=(ResourceDatabase&&) noexcept = default;
ResourceDatabase::~ResourceDatabase() = default;

Error ResourceDatabase::DatabaseError(const std::string& what) const {
  return Error{"postgresql: " + name_, 0, what + ": " + Trimmed(PQerrorMessage(connection_.get()))};
}

Result<ResourceDatabase> ResourceDatabase::Open(const std::string& conninfo) {
  // A connection string libpq cannot parse is named without its text, which may hold a password.
  char* parse_error = nullptr;
  PQconninfoOption* options = PQconninfoParse(conninfo.c_str(), &parse_error);
  if (options == nullptr) {
    std::string reason = Trimmed(parse_error);
    PQfreemem(parse_error);
    return Error{"postgresql", 0, "the connection string cannot be read: " + reason};
  }
  PQconninfoFree(options);
  pg_conn* raw = PQconnectdb(conninfo.c_str());
  if (raw == nullptr) return Error{"postgresql", 0, "libpq cannot allocate a connection"};
  const char* host = PQhost(raw);
  const char* port = PQport(raw);
  const char* db = PQdb(raw);
  ResourceDatabase database(raw, "database \"" + std::string(db != nullptr ? db : "") + "\" on " +
                                     (host != nullptr ? host : "") + ":" +
                                     (port != nullptr ? port : ""));
  if (PQstatus(raw) != CONNECTION_OK) return database.DatabaseError("cannot connect");
  // CREATE ... IF NOT EXISTS says NOTICE each time; libpq would print it on stderr.
  PQsetNoticeProcessor(
      raw, [](void*, const char*) {}, nullptr);
  if (PQsetClientEncoding(raw, "UTF8") != 0) {
    return database.DatabaseError("cannot use UTF-8 (the resources' JSON)");
  }
  if (auto made = database.MakeSchema(); !made) return made.error();
  return database;
}

Status ResourceDatabase::Execute(const char* sql) {
  ResultHandle result = Hold(PQexec(connection_.get(), sql));
  const ExecStatusType status = PQresultStatus(result.get());
  if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) {
    return DatabaseError(std::string("\"") + std::string(sql).substr(0, 60) + "\" failed");
  }
  return {};
}

Status ResourceDatabase::MakeSchema() {
  if (auto begun = Execute("BEGIN"); !begun) return begun;
  auto fail = [this](Status status) {
    (void)Execute("ROLLBACK");
    return status;
  };
  if (auto locked = Execute(kSchemaLock); !locked) return fail(locked);
  if (auto made = Execute("CREATE TABLE IF NOT EXISTS hub_schema (version integer NOT NULL)");
      !made) {
    return fail(made);
  }
  if (auto set = Execute("INSERT INTO hub_schema (version) SELECT 1 "
                         "WHERE NOT EXISTS (SELECT 1 FROM hub_schema)");
      !set) {
    return fail(set);
  }
  ResultHandle version = Hold(PQexec(connection_.get(), "SELECT max(version) FROM hub_schema"));
  if (PQresultStatus(version.get()) != PGRES_TUPLES_OK || PQntuples(version.get()) != 1) {
    return fail(DatabaseError("cannot read the schema version"));
  }
  const int found = std::atoi(PQgetvalue(version.get(), 0, 0));
  if (found > kSchemaVersion) {
    return fail(Error{"postgresql: " + name_, 0,
                      "made by a newer vtherapist-hub (schema " + std::to_string(found) +
                          "; this one knows " + std::to_string(kSchemaVersion) + ")"});
  }
  // The columns beside the resource are what queries select by; the resource itself is kept
  // whole, as the unit sent it.
  if (auto made = Execute(R"sql(
      CREATE TABLE IF NOT EXISTS resources (
        id text PRIMARY KEY,
        resource_type text NOT NULL
          CHECK (resource_type IN ('Observation', 'Encounter', 'ServiceRequest')),
        site text NOT NULL,
        unit text NOT NULL,
        patient text NOT NULL,
        encounter text NOT NULL,
        effective timestamptz,
        resource jsonb NOT NULL,
        received_at timestamptz NOT NULL DEFAULT now(),
        received_by text NOT NULL
      ))sql");
      !made) {
    return fail(made);
  }
  if (auto made = Execute(R"sql(
      CREATE TABLE IF NOT EXISTS rejected_messages (
        digest text PRIMARY KEY,
        topic text NOT NULL,
        resource_id text,
        reason text NOT NULL,
        payload bytea NOT NULL,
        received_at timestamptz NOT NULL DEFAULT now(),
        received_by text NOT NULL
      ))sql");
      !made) {
    return fail(made);
  }
  for (const char* index :
       {"CREATE INDEX IF NOT EXISTS resources_by_unit ON resources (site, unit, resource_type)",
        "CREATE INDEX IF NOT EXISTS resources_by_patient ON resources (patient, effective)",
        "CREATE INDEX IF NOT EXISTS resources_by_encounter ON resources (encounter)"}) {
    if (auto made = Execute(index); !made) return fail(made);
  }
  return Execute("COMMIT");
}

Result<StoreOutcome> ResourceDatabase::Store(const ResultMessage& message,
                                             const std::string& received_by) {
  static constexpr const char* kInsert =
      "INSERT INTO resources (id, resource_type, site, unit, patient, encounter, effective, "
      "resource, received_by) VALUES ($1, $2, $3, $4, $5, $6, NULLIF($7, '')::timestamptz, "
      "$8::jsonb, $9) ON CONFLICT (id) DO NOTHING";
  // BEGIN and COMMIT around the INSERT, not the statement's own implicit transaction: a server
  // commits an implicit one even when the client died while the statement waited (for a lock,
  // say); this way a hub killed before its COMMIT leaves nothing behind.
  if (auto begun = Execute("BEGIN"); !begun) return begun.error();
  const std::string payload(message.payload);
  const std::array<const char*, 9> values = {
      message.id.c_str(),        message.resource_type.c_str(),
      message.site.c_str(),      message.unit.c_str(),
      message.patient.c_str(),   message.encounter.c_str(),
      message.effective.c_str(), payload.c_str(),
      received_by.c_str()};
  ResultHandle result =
      Hold(PQexecParams(connection_.get(), kInsert, static_cast<int>(values.size()), nullptr,
                        values.data(), nullptr, nullptr, /*resultFormat=*/0));
  if (PQresultStatus(result.get()) != PGRES_COMMAND_OK) {
    const bool data_error = PQstatus(connection_.get()) == CONNECTION_OK &&
                            IsDataError(PQresultErrorField(result.get(), PG_DIAG_SQLSTATE));
    Error error = DatabaseError("cannot store " + message.resource_type + " " + message.id);
    if (auto rolled_back = Execute("ROLLBACK"); !rolled_back) return rolled_back.error();
    if (data_error) return StoreOutcome::kRefused;
    return error;
  }
  const bool inserted = std::strcmp(PQcmdTuples(result.get()), "1") == 0;
  if (auto committed = Execute("COMMIT"); !committed) return committed.error();
  return inserted ? StoreOutcome::kStored : StoreOutcome::kDuplicate;
}

Result<bool> ResourceDatabase::Quarantine(std::string_view topic, std::string_view payload,
                                          const std::string& digest, const std::string& resource_id,
                                          const std::string& reason,
                                          const std::string& received_by) {
  static constexpr const char* kInsert =
      "INSERT INTO rejected_messages (digest, topic, resource_id, reason, payload, received_by) "
      "VALUES ($1, $2, NULLIF($3, ''), $4, $5, $6) ON CONFLICT (digest) DO NOTHING";
  if (auto begun = Execute("BEGIN"); !begun) return begun.error();
  const std::string topic_text = Ascii(topic);
  const std::string reason_text = Ascii(reason);
  const std::array<const char*, 6> values = {digest.c_str(),      topic_text.c_str(),
                                             resource_id.c_str(), reason_text.c_str(),
                                             payload.data(),      received_by.c_str()};
  // The payload goes as binary (any bytes, NUL included); the rest as text.
  const std::array<int, 6> lengths = {0, 0, 0, 0, static_cast<int>(payload.size()), 0};
  const std::array<int, 6> formats = {0, 0, 0, 0, 1, 0};
  ResultHandle result =
      Hold(PQexecParams(connection_.get(), kInsert, static_cast<int>(values.size()), nullptr,
                        values.data(), lengths.data(), formats.data(), /*resultFormat=*/0));
  if (PQresultStatus(result.get()) != PGRES_COMMAND_OK) {
    Error error = DatabaseError("cannot quarantine a message of " + topic_text);
    if (auto rolled_back = Execute("ROLLBACK"); !rolled_back) return rolled_back.error();
    return error;
  }
  const bool inserted = std::strcmp(PQcmdTuples(result.get()), "1") == 0;
  if (auto committed = Execute("COMMIT"); !committed) return committed.error();
  return inserted;
}

}  // namespace vt::daemon::hub
