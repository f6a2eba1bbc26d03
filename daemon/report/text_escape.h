// Escaping text for the report's HTML and SVG: every string from the store (patient ids, names,
// reminders, adaptation logs) goes through it, so no stored text becomes markup.
#pragma once

#include <string>
#include <string_view>

namespace vt::daemon::report {

// `text` with &, <, >, " and ' replaced by entities, usable in element content and in quoted
// attribute values of HTML and XML (SVG). Control characters other than tab and newline, which
// XML forbids, become U+FFFD.
std::string EscapeXml(std::string_view text);

}  // namespace vt::daemon::report
