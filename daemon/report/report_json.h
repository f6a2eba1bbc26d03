// The report as JSON (`vtherapist report --json`): the same content as the HTML, for scripts
// and other tools. A metric that was not measured (NaN in the store's records) is null.
#pragma once

#include <nlohmann/json.hpp>

#include "daemon/report/report_model.h"

namespace vt::daemon::report {

// {database, schema_version, patient, summary: {sessions, completed, repetitions_done,
// repetitions_prescribed, mean_score, warnings, sessions_per_week, score_trend_per_session,
// weeks: [{week, sessions, completed}]}, sessions: [{id, patient_id, site, unit (null in a
// unit's own report), program, started, ended,
// status, summary_text, ..., exercises: [{..., prescribed, rom_target_deg, rom_target_note,
// repetitions: [{index, parameters, metrics, rom_target_deg, warnings, checks, adaptation}]}],
// events: [{time_s, kind, detail}]}]}.
nlohmann::json ReportJson(const ReportData& data);

}  // namespace vt::daemon::report
