#include "config/program_reader.h"

#include <filesystem>
#include <optional>
#include <system_error>
#include <utility>

#include "config/avatar_keys.h"
#include "config/language_code.h"
#include "config/prescription_reader.h"

namespace vt::config {
namespace {

namespace fs = std::filesystem;

// Loads the library entry the program exercise `t` names into `out`; `library` is empty when
// the library directory itself is bad (already reported).
void ReadExerciseEntry(TableReader& t, const std::string& library, ExerciseEntry* out) {
  std::string name;
  if (!t.Require("exercise") || !t.String("exercise", &name)) return;
  std::string reason;
  if (!IsValidExerciseName(name, &reason)) {
    t.Fail("exercise", reason);
    return;
  }
  if (library.empty()) return;
  const fs::path folder = fs::path(library) / name;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    t.Fail("exercise", "no exercise " + TableReader::Quote(name) + " in the library " +
                           TableReader::Quote(library) + " (no such folder)");
    return;
  }
  if (!fs::exists(folder / kExerciseFileName, ec)) {
    t.Fail("exercise", "the library folder " + TableReader::Quote(folder.string()) + " has no " +
                           kExerciseFileName);
    return;
  }
  std::vector<Error> errors;
  Result<ExerciseEntry> entry = LoadExerciseEntry(library, name, &errors);
  if (entry) {
    *out = std::move(entry).value();
  } else {
    t.log()->AddAll(errors, t.OrderLine("exercise"));
  }
}

void ReadProgramExercise(TableReader& t, const std::string& library, ProgramExercise* out) {
  ReadExerciseEntry(t, library, &out->entry);
  t.Integer("sets", 1, 20, &out->sets);
  // What the program leaves out, the library entry prescribes.
  out->prescription = out->entry.prescription;
  out->compliance = out->entry.compliance;
  ReadPrescription(t, &out->prescription);
  if (std::optional<TableReader> compliance = t.Table("compliance")) {
    ReadCompliance(*compliance, &out->compliance);
    compliance->Finish();
  }
  if (std::optional<TableReader> adaptation = t.Table("adaptation")) {
    ReadAdaptation(*adaptation, &out->adaptation);
    adaptation->Finish();
  }
}

}  // namespace

void ReadProgramTable(TableReader& t, ProgramConfig* out) {
  t.String("name", &out->name, false, 200);
  if (t.Has("language")) ReadLanguageCode(t, "language", &out->language);
  out->library = (t.document().dir / "exercises").lexically_normal().string();
  bool library_ok = !t.Has("library") || t.Path("library", PathKind::kAny, &out->library);
  std::error_code ec;
  if (library_ok && !fs::is_directory(out->library, ec)) {
    t.Fail("library", TableReader::Quote(out->library) + " is not a directory");
    library_ok = false;
  }

  if (std::optional<TableReader> patient = t.Table("patient")) {
    ReadBodyName(*patient, "body", &out->patient_body);
    ReadSkinTone(*patient, "skin_tone", &out->patient_skin_tone);
    patient->Finish();
  }

  bool present = false;
  std::vector<TableReader> exercises = t.TableArray("exercise", &present);
  const toml::node* node = t.Node("exercise");
  if (!present || (node->is_array() && node->as_array()->empty())) {
    t.Fail("exercise",
           "the program has no exercises (add a [[" + t.KeyPath("exercise") + "]] table)");
  }
  for (TableReader& exercise : exercises) {
    ProgramExercise entry;
    ReadProgramExercise(exercise, library_ok ? out->library : std::string(), &entry);
    exercise.Finish();
    out->exercises.push_back(std::move(entry));
  }
}

}  // namespace vt::config
