// The one mapping between the store's records and their table rows. Each table's columns are
// listed once, in a function that hands every column's name and field to a visitor (the pattern
// of serialization archives such as cereal's): the INSERT and SELECT texts, the binding of a
// record and the reading of a row all come from that list, so they cannot disagree. Adding a
// column is one line in its table's list here plus its migration in schema.cc (README.md).
//
// Private to the store (it includes SQLite's header); session_store.cc is its only user.
#pragma once

#include <sqlite3.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "daemon/store/records.h"

namespace vt::daemon::rows {

// A row's columns, in the order of its table's list. Ids are written by SQLite and read apart;
// the parent's id is a column like any other.

template <typename Visitor, typename Record>  // Record: ExerciseRecord, maybe const
void ExerciseColumns(Visitor& v, Record& r) {
  v("session_id", r.session_id);
  v("position", r.index);
  v("name", r.name);
  v("demonstration", r.demonstration);
  v("amplitude", r.prescription.amplitude);
  v("hold_s", r.prescription.hold_s);
  v("wait_s", r.prescription.wait_s);
  v("speed", r.prescription.speed);
  v("repetitions", r.prescription.repetitions);
  v("sets", r.sets);
  v("target_rom_deg", r.target_rom_deg);
}

template <typename Visitor, typename Record>  // RepetitionRecord
void RepetitionColumns(Visitor& v, Record& r) {
  v("exercise_id", r.exercise_id);
  v("position", r.index);
  v("start_s", r.start_s);
  v("end_s", r.end_s);
  v("amplitude", r.parameters.amplitude);
  v("hold_s", r.parameters.hold_s);
  v("wait_s", r.parameters.wait_s);
  v("speed", r.parameters.speed);
  v("tracked", r.metrics.tracked);
  v("trajectory_m", r.metrics.trajectory_m);
  v("apex_m", r.metrics.apex_m);
  v("hold_m", r.metrics.hold_m);
  v("hold_completion", r.metrics.hold_completion);
  v("rom_elevation_deg", r.metrics.rom_elevation_deg);
  v("rom_plane_deg", r.metrics.rom_plane_deg);
  v("rom_plane", r.metrics.rom_plane);
  v("target_rom_deg", r.metrics.target_rom_deg);
  v("score", r.metrics.score);
  v("score_text", r.metrics.score_text);
}

// A repetition's child rows carry its id and their position among its children.
template <typename Child>
struct ChildRow {
  int64_t repetition_id = 0;
  int position = 0;
  Child record;
};

template <typename Visitor, typename Row>  // ChildRow<ConstraintCheckRecord>
void ConstraintCheckColumns(Visitor& v, Row& row) {
  v("repetition_id", row.repetition_id);
  v("position", row.position);
  v("joint", row.record.joint);
  v("type", row.record.type);
  v("reference", row.record.reference);
  v("max_deviation_m", row.record.max_deviation_m);
  v("violated_s", row.record.violated_s);
  v("violated", row.record.violated);
  v("reminder", row.record.reminder);
}

template <typename Visitor, typename Row>  // ChildRow<AdaptationChangeRecord>
void AdaptationChangeColumns(Visitor& v, Row& row) {
  v("repetition_id", row.repetition_id);
  v("position", row.position);
  v("parameter", row.record.parameter);
  v("from_value", row.record.from);
  v("to_value", row.record.to);
  v("reason", row.record.reason);
}

template <typename Visitor, typename Record>  // EventRecord
void EventColumns(Visitor& v, Record& r) {
  v("session_id", r.session_id);
  v("time_s", r.time_s);
  v("kind", r.kind);
  v("detail", r.detail);
}

// The visitors.

// Collects "a, b, c" and "?1, ?2, ?3".
struct ColumnNames {
  std::string names;
  std::string placeholders;
  int count = 0;
  template <typename T>
  void operator()(std::string_view name, const T&) {
    if (count++ > 0) {
      names += ", ";
      placeholders += ", ";
    }
    names += name;
    placeholders += "?" + std::to_string(count);
  }
};

// Binds values as ?1, ?2, ... in order (a record's fields through its column list, or one by one)
// and keeps the first failure. Text is bound without a copy: it must outlive the statement's use.
class BindColumns {
 public:
  explicit BindColumns(sqlite3_stmt* statement) : statement_(statement) {}

  BindColumns& Int(int64_t value) { return Check(sqlite3_bind_int64(statement_, next_, value)); }
  BindColumns& Bool(bool value) { return Int(value ? 1 : 0); }
  // NaN (not measured) becomes NULL, which is what SQLite would store for it anyway.
  BindColumns& Real(double value) {
    return Check(std::isnan(value) ? sqlite3_bind_null(statement_, next_)
                                   : sqlite3_bind_double(statement_, next_, value));
  }
  BindColumns& Text(std::string_view value) {
    return Check(sqlite3_bind_text64(statement_, next_, value.data(), value.size(), SQLITE_STATIC,
                                     SQLITE_UTF8));
  }

  // The column list's visit.
  void operator()(std::string_view, int64_t value) { Int(value); }
  void operator()(std::string_view, int value) { Int(value); }
  void operator()(std::string_view, bool value) { Bool(value); }
  void operator()(std::string_view, double value) { Real(value); }
  void operator()(std::string_view, const std::string& value) { Text(value); }

  bool ok() const { return rc_ == SQLITE_OK; }

 private:
  BindColumns& Check(int rc) {
    if (rc_ == SQLITE_OK) rc_ = rc;
    ++next_;
    return *this;
  }
  sqlite3_stmt* statement_;
  int next_ = 1;
  int rc_ = SQLITE_OK;
};

// Reads the current row's columns, from `first` on, in order (into a record's fields through its
// column list, or one by one). SQL NULL reads as NaN for a number (a metric not measured) and as
// empty text.
class ReadColumns {
 public:
  ReadColumns(sqlite3_stmt* statement, int first) : statement_(statement), next_(first) {}

  int64_t Int() { return sqlite3_column_int64(statement_, next_++); }
  bool Bool() { return Int() != 0; }
  bool IsNull() const { return sqlite3_column_type(statement_, next_) == SQLITE_NULL; }
  double Real() {
    const double value = IsNull() ? std::numeric_limits<double>::quiet_NaN()
                                  : sqlite3_column_double(statement_, next_);
    ++next_;
    return value;
  }
  std::string Text() {
    const unsigned char* text = sqlite3_column_text(statement_, next_);
    const auto size = static_cast<size_t>(sqlite3_column_bytes(statement_, next_));
    ++next_;
    return text == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(text), size);
  }

  // The column list's visit.
  void operator()(std::string_view, int64_t& value) { value = Int(); }
  void operator()(std::string_view, int& value) { value = static_cast<int>(Int()); }
  void operator()(std::string_view, bool& value) { value = Bool(); }
  void operator()(std::string_view, double& value) { value = Real(); }
  void operator()(std::string_view, std::string& value) { value = Text(); }

 private:
  sqlite3_stmt* statement_;
  int next_;
};

// "INSERT INTO table (columns) VALUES (?1, ...)" for a list of columns.
template <typename Record, typename List>
std::string InsertSql(std::string_view table, List list) {
  ColumnNames names;
  Record sample{};
  list(names, sample);
  return "INSERT INTO " + std::string(table) + " (" + names.names + ") VALUES (" +
         names.placeholders + ")";
}

// "SELECT id, columns FROM table WHERE `where` ORDER BY `order`": column 0 is the row's id.
template <typename Record, typename List>
std::string SelectSql(std::string_view table, List list, std::string_view where,
                      std::string_view order) {
  ColumnNames names;
  Record sample{};
  list(names, sample);
  return "SELECT id, " + names.names + " FROM " + std::string(table) + " WHERE " +
         std::string(where) + " ORDER BY " + std::string(order);
}

}  // namespace vt::daemon::rows
