#include "daemon/fleet/fhir_time.h"

#include <cmath>
#include <cstdio>
#include <ctime>

namespace vt::daemon::fleet {
namespace {

// The digits at text[at, at + count) as a number, or -1.
int Digits(std::string_view text, size_t at, size_t count) {
  if (at + count > text.size()) return -1;
  int value = 0;
  for (size_t i = at; i < at + count; ++i) {
    if (text[i] < '0' || text[i] > '9') return -1;
    value = value * 10 + (text[i] - '0');
  }
  return value;
}

int DaysInMonth(int year, int month) {
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  return month == 2 && leap ? 29 : kDays[month - 1];
}

}  // namespace

bool IsFhirDateTimeWithZone(std::string_view text) {
  if (text.size() < 20 || text[4] != '-' || text[7] != '-' || text[10] != 'T' || text[13] != ':' ||
      text[16] != ':') {
    return false;
  }
  const int year = Digits(text, 0, 4), month = Digits(text, 5, 2), day = Digits(text, 8, 2);
  const int hour = Digits(text, 11, 2), minute = Digits(text, 14, 2), second = Digits(text, 17, 2);
  if (year < 1 || month < 1 || month > 12 || day < 1 || day > DaysInMonth(year, month) ||
      hour < 0 || hour > 23 || minute < 0 || minute > 59 || second < 0 || second > 59) {
    return false;
  }
  size_t at = 19;
  if (text[at] == '.') {
    size_t digits = 0;
    while (at + 1 + digits < text.size() && Digits(text, at + 1 + digits, 1) >= 0) ++digits;
    if (digits < 1 || digits > 9) return false;
    at += 1 + digits;
  }
  const std::string_view zone = text.substr(at);
  if (zone == "Z") return true;
  const int zone_hour = Digits(zone, 1, 2), zone_minute = Digits(zone, 4, 2);
  return zone.size() == 6 && (zone[0] == '+' || zone[0] == '-') && zone[3] == ':' &&
         zone_hour >= 0 && zone_minute >= 0 && zone_minute <= 59 &&
         zone_hour * 60 + zone_minute <= 14 * 60;
}

std::optional<double> ParseIsoTimestamp(std::string_view text) {
  // YYYY-MM-DDTHH:MM:SS is 19 characters; the zone follows.
  if (text.size() < 20 || text[4] != '-' || text[7] != '-' || text[10] != 'T' || text[13] != ':' ||
      text[16] != ':') {
    return std::nullopt;
  }
  std::tm tm{};
  const int year = Digits(text, 0, 4), month = Digits(text, 5, 2), day = Digits(text, 8, 2);
  const int hour = Digits(text, 11, 2), minute = Digits(text, 14, 2), second = Digits(text, 17, 2);
  if (year < 1970 || month < 1 || month > 12 || day < 1 || day > 31 || hour < 0 || hour > 23 ||
      minute < 0 || minute > 59 || second < 0 || second > 60) {
    return std::nullopt;
  }
  int offset_s = 0;
  const std::string_view zone = text.substr(19);
  if (zone != "Z") {
    const int zone_hour = Digits(zone, 1, 2), zone_minute = Digits(zone, 4, 2);
    if (zone.size() != 6 || (zone[0] != '+' && zone[0] != '-') || zone[3] != ':' || zone_hour < 0 ||
        zone_hour > 23 || zone_minute < 0 || zone_minute > 59) {
      return std::nullopt;
    }
    offset_s = (zone[0] == '+' ? 1 : -1) * (zone_hour * 3600 + zone_minute * 60);
  }
  tm.tm_year = year - 1900;
  tm.tm_mon = month - 1;
  tm.tm_mday = day;
  tm.tm_hour = hour;
  tm.tm_min = minute;
  tm.tm_sec = second;
  return static_cast<double>(timegm(&tm)) - offset_s;
}

std::string FhirDateTime(double epoch_s) {
  // Rounded to the millisecond first, so 59.9996 s becomes the next minute, not "59.1000".
  const double ms_total = std::round(epoch_s * 1000.0);
  const auto seconds = static_cast<std::time_t>(std::floor(ms_total / 1000.0));
  const int ms = static_cast<int>(ms_total - static_cast<double>(seconds) * 1000.0);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[96];  // room for any int the compiler imagines in each field
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return text;
}

}  // namespace vt::daemon::fleet
