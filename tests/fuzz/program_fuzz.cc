// Program files (config/program_file.h): a patient's exercises with their prescriptions,
// compliance thresholds and adaptation settings, on arbitrary TOML written beside a link to the
// shipped library. Invariants: a refusal is the first of every error listed, each naming a file
// (the program or an exercise.toml it names) and why; an accepted program has at least one
// exercise, and every prescription, compliance and adaptation value is inside its range.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "config/program_file.h"
#include "config_fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = vt::fuzz::ConfigScratch() / "program.toml";
  vt::fuzz::WriteInput(path, data, size);
  std::vector<vt::Error> all;
  const auto file = vt::config::LoadProgramFile(path.string(), &all);
  if (!file.ok()) {
    vt::fuzz::CheckErrors(file.error(), all);
    return 0;
  }
  VT_FUZZ_CHECK(all.empty(), "accepted with errors: " + all.front().Message());
  VT_FUZZ_CHECK(file->patient_id.size() <= 64, file->patient_id);
  const auto& program = file->program;
  VT_FUZZ_CHECK(!program.name.empty() && program.name.size() <= 200, program.name);
  VT_FUZZ_CHECK(!program.exercises.empty(), "a program without exercises");
  for (const auto& exercise : program.exercises) vt::fuzz::CheckProgramExercise(exercise);
  return 0;
}
