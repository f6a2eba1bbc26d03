// Reads a session database into the report's plain model (report_model.h). The database is
// opened read-only and never created, so a report can run beside the service and cannot change
// the clinician's records.
#pragma once

#include <string>
#include <vector>

#include "base/result.h"
#include "daemon/core/session_records.h"
#include "daemon/report/report_model.h"

namespace vt::daemon::report {

// The sessions of `patient` (every patient when empty), oldest first, with their exercises,
// repetitions (violations parsed) and events. Errors name `path`: a missing file, a file that is
// not SQLite, an SQLite file without the vtherapist application id or schema, a schema newer
// than this program's, a violations value that is not the expected JSON. A patient without
// sessions is not an error here (the report says so).
Result<ReportData> ReadStore(const std::string& path, const std::string& patient);

// The checks in a repetition's violations JSON (as metrics_json.h writes it), or an error whose
// reason says what is wrong; `file` names the database in it.
Result<std::vector<ConstraintWarning>> ParseViolations(const std::string& json,
                                                       const std::string& file);

}  // namespace vt::daemon::report
