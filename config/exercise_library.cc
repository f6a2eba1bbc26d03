#include "config/exercise_library.h"

#include <filesystem>
#include <optional>

#include "config/error_log.h"
#include "config/language_code.h"
#include "config/prescription_reader.h"
#include "config/toml_reader.h"
#include "motion/motion_file.h"

namespace vt::config {
namespace {

namespace fs = std::filesystem;

// Longest title: one line on the kiosk screen, with room to spare.
constexpr size_t kMaxTitleBytes = 200;

// `demonstration_unit`, into the metres per unit BvhReadOptions takes. A skeleton-stream CSV is
// in metres by its format, so another unit for one is a contradiction, not a conversion.
void ReadDemonstrationUnit(TableReader& root, std::optional<motion::MotionFormat> format,
                           ExerciseEntry* entry) {
  std::string unit;
  if (!root.Choice("demonstration_unit",
                   {{"m", std::string("m")},
                    {"cm", std::string("cm")},
                    {"mm", std::string("mm")},
                    {"in", std::string("in")}},
                   &unit)) {
    return;
  }
  if (format == motion::MotionFormat::kSkeletonStreamCsv && unit != "m") {
    root.Fail("demonstration_unit", "a skeleton-stream CSV demonstration is in metres (\"m\")");
    return;
  }
  entry->demonstration_metres_per_unit = motion::MetresPerLengthUnit(unit).value_or(0.0);
}

// [titles]: one string per language code.
void ReadTitles(TableReader& root, ExerciseEntry* entry) {
  std::optional<TableReader> titles = root.Table("titles");
  if (!titles) return;
  const toml::table* table = root.document().root["titles"].as_table();
  for (const auto& [key, value] : *table) {
    const std::string language(key.str());
    if (!IsLanguageCode(language)) {
      titles->Fail(language, "is not a language code like \"de\" or \"de-ch\"");
      continue;
    }
    std::string text;
    if (titles->String(language, &text, false, kMaxTitleBytes)) {
      entry->titles.emplace(language, std::move(text));
    }
  }
  titles->Finish();
}

}  // namespace

const std::string& ExerciseTitle(const ExerciseEntry& entry, std::string_view language) {
  if (auto it = entry.titles.find(language); it != entry.titles.end()) return it->second;
  if (auto it = entry.titles.find(PrimaryLanguage(language)); it != entry.titles.end()) {
    return it->second;
  }
  return entry.title;
}

bool IsValidExerciseName(const std::string& name, std::string* reason) {
  const auto fail = [&](const char* why) {
    if (reason != nullptr) *reason = why;
    return false;
  };
  if (name.empty()) return fail("an exercise name must not be empty");
  if (name == "." || name == "..") return fail("an exercise name must not be \".\" or \"..\"");
  for (const char c : name) {
    if (c == '/' || c == '\\') return fail("an exercise name is one folder name, without '/'");
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) return fail("an exercise name has no control characters");
  }
  return true;
}

Result<ExerciseEntry> LoadExerciseEntry(const std::string& library_dir, const std::string& name,
                                        std::vector<Error>* all_errors) {
  const fs::path folder = fs::path(library_dir) / name;
  const std::string file = (folder / kExerciseFileName).string();
  ErrorLog log;
  ExerciseEntry entry;
  std::string reason;
  if (!IsValidExerciseName(name, &reason)) {
    log.Add(Error{file, 0, reason}, 0);
    return log.Conclude(std::move(entry), all_errors);
  }
  Result<TomlDocument> document = ParseTomlFile(file);
  if (!document) {
    log.Add(document.error(), document.error().line);
    return log.Conclude(std::move(entry), all_errors);
  }
  entry.name = name;
  entry.folder = document->dir.string();

  TableReader root(document->root, "", *document, &log);
  root.Require("title");
  root.String("title", &entry.title, false, kMaxTitleBytes);
  ReadTitles(root, &entry);
  std::optional<motion::MotionFormat> format;
  if (root.Require("demonstration") &&
      root.Path("demonstration", PathKind::kExistingFile, &entry.demonstration)) {
    if (Result<motion::MotionFormat> f = motion::MotionFormatOf(entry.demonstration)) {
      format = *f;
    } else {
      root.Fail("demonstration", "expected a .bvh or .csv file");
    }
  }
  ReadDemonstrationUnit(root, format, &entry);
  root.Number("correction_percent", Range::Closed(0, 100), &entry.correction_percent);
  root.String("note", &entry.note, true);
  root.String("source", &entry.source, true);
  root.Choice("arm",
              {{"left", std::string("left")},
               {"right", std::string("right")},
               {"both", std::string("both")},
               {"none", std::string("none")}},
              &entry.arm);
  root.Path("analysis", PathKind::kExistingFile, &entry.analysis);
  if (std::optional<TableReader> prescription = root.Table("prescription")) {
    ReadPrescription(*prescription, &entry.prescription);
    prescription->Finish();
  }
  if (std::optional<TableReader> compliance = root.Table("compliance")) {
    ReadCompliance(*compliance, &entry.compliance);
    compliance->Finish();
  }
  for (TableReader& c : root.TableArray("constraint")) {
    ExerciseEntry::Constraint constraint;
    c.Require("joint");
    c.String("joint", &constraint.joint, false, 64);
    c.Require("type");
    c.Choice("type", {{"point", std::string("point")}, {"plane", std::string("plane")}},
             &constraint.type);
    c.String("reference", &constraint.reference, true, 64);
    c.Number("deviation_m", Range::AtLeast(0), &constraint.deviation_m);
    c.Finish();
    entry.constraints.push_back(std::move(constraint));
  }
  root.Finish();
  return log.Conclude(std::move(entry), all_errors);
}

}  // namespace vt::config
