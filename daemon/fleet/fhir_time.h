// The store's wall-clock texts and FHIR's dateTime: a repetition is stored on the session's
// clock (seconds), the session's start as an ISO-8601 text; FHIR wants the wall-clock time of
// each repetition.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace vt::daemon::fleet {

// Seconds since the Unix epoch of an ISO-8601 text as the store writes it,
// "YYYY-MM-DDTHH:MM:SS" then "Z" or "+HH:MM" / "-HH:MM" (daemon/core/clock.h, Timestamp);
// nullopt for any other text.
std::optional<double> ParseIsoTimestamp(std::string_view text);

// A FHIR dateTime (with seconds and milliseconds, in UTC): "2024-05-01T07:30:00.250Z".
std::string FhirDateTime(double epoch_s);

// Whether `text` is a FHIR dateTime down to the second with a zone, the form FhirDateTime writes
// and PostgreSQL's timestamptz reads: "YYYY-MM-DDThh:mm:ss", optionally "." and 1..9 digits, then
// "Z" or "+hh:mm" / "-hh:mm"; a real calendar day (leap years counted), hour 0..23, minute 0..59,
// second 0..59 (FHIR allows a leap second 60, which PostgreSQL refuses), a zone within 14:00.
bool IsFhirDateTimeWithZone(std::string_view text);

}  // namespace vt::daemon::fleet
