// Reads the clinic's database, the PostgreSQL that vtherapist-hub fills with the units' FHIR
// resources (daemon/hub/resource_database.h: `resources`, `hub_schema`), into the report's plain
// model (report_model.h), so `vtherapist report --db postgresql://...` is the same report as a
// unit's, across units and patients: each resource is read back into the unit's records
// (daemon/fleet/fhir_records.h) and each session says its site and unit. Patients are their
// pseudonyms (the patient id never leaves a unit). Read-only, through libpq: one read-only
// transaction, so a hub storing meanwhile is seen at one moment.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "daemon/report/report_model.h"

struct pg_conn;

namespace vt::daemon::report {

// Whether `db` names a PostgreSQL database (a "postgresql://" or "postgres://" URI, libpq's)
// rather than a unit's session database file.
bool IsPostgresUri(std::string_view db);

// `uri` without its password (the user information's and a "password" parameter's), as messages
// and the report name the database.
std::string UriWithoutPassword(std::string_view uri);

// A report read from the hub, and what of the database it could not show.
struct HubReport {
  ReportData data;
  int64_t resources = 0;  // resources read
  // Observations whose ServiceRequest is not in the database (not yet: two hubs may commit a
  // unit's resources out of order), left out of the report.
  int64_t unplaced = 0;
  // Events the units left out of their Encounters (fleet::kMaxEncounterEventBytes).
  int64_t events_left_out = 0;
};

// An open connection to the hub's database.
class HubDatabase {
 public:
  // Checks that `uri` is a connection URI libpq can read (before any connection). Errors name the
  // URI without its password.
  static Status CheckUri(const std::string& uri);
  // Connects (within 10 s unless the URI says connect_timeout). Errors name the URI without its
  // password and give libpq's reason on one line: unreadable, unreachable, refused.
  static Result<HubDatabase> Connect(const std::string& uri);

  // The sessions of `patient` (a pseudonym; every patient when empty), oldest first (then by
  // site, unit and the unit's session id), each with its exercises and repetitions by position
  // and its events. Errors: a database that is not a hub's, one made by a newer hub, a query
  // that fails.
  Result<HubReport> Read(const std::string& patient);
  // Every patient's pseudonym, sorted, for the message when the one asked for has no session.
  Result<std::vector<std::string>> Patients();

 private:
  HubDatabase(pg_conn* connection, std::string name);
  // The error of the last call on the connection, naming the database: "`what`: <libpq's reason>".
  Error DatabaseError(const std::string& what) const;

  // Owned; libpq's handle never leaks out of this file (the header names only its type).
  std::unique_ptr<pg_conn, void (*)(pg_conn*)> connection_;
  std::string name_;  // the URI without its password
};

}  // namespace vt::daemon::report
