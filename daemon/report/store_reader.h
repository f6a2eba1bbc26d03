// Reads a session database into the report's plain model (report_model.h) through the store's
// read-only open (daemon/store/session_store.h), so a report can run beside the service and
// cannot change the clinician's records.
#pragma once

#include <string>

#include "base/result.h"
#include "daemon/report/report_model.h"

namespace vt::daemon::report {

// The sessions of `patient` (every patient when empty), oldest first, with their exercises,
// repetitions (checks and adaptation changes included) and events, read in one transaction.
// Errors name `path`: a missing file, a file that is not SQLite, an SQLite file without the
// vtherapist application id or schema, a schema newer than this program's. A patient without
// sessions is not an error here (the report says so).
Result<ReportData> ReadStore(const std::string& path, const std::string& patient);

}  // namespace vt::daemon::report
