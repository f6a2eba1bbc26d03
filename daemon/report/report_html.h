// The clinician's report as one self-contained HTML page (`vtherapist report --html OUT`): the
// summaries, inline SVG plots and tables of every session, printable (a page per session, high
// contrast, no colour needed to read it) and readable on any computer without the unit: no
// script, no external resource.
#pragma once

#include <string>

#include "daemon/report/report_model.h"

namespace vt::daemon::report {

// The page for `data`; `generated` is when it was made (ISO-8601, shown in the header; passed
// in, so the page is a pure function of its inputs).
std::string ReportHtml(const ReportData& data, const std::string& generated);

}  // namespace vt::daemon::report
