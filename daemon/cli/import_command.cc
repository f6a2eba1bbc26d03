// `vtherapist import FILE`: a demonstration from a file into the exercise library.
#include <filesystem>
#include <iostream>
#include <memory>

#include "daemon/cli/command.h"
#include "daemon/cli/demonstration_commands.h"

namespace vt::cli {
namespace {

struct ImportArgs {
  std::string input;
  daemon::DemonstrationOptions options;
  bool no_trim = false;
};

int RunImport(ImportArgs args) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(args.input, ec)) {
    return Fail(kExitNoInput, args.input + ": no such file");
  }
  if (auto format = motion::MotionFormatOf(args.input); !format) {
    return Fail(kExitUsage, format.error().Message());
  }
  auto motion = motion::ReadMotionFile(args.input);
  if (!motion) return Fail(kExitDataErr, motion.error().Message());
  args.options.trim = !args.no_trim;
  if (args.options.source.empty()) args.options.source = "imported from " + args.input;
  auto saved = daemon::SaveDemonstration(*motion, args.options);
  if (!saved) return Fail(kExitDataErr, args.input + ": " + saved.error().Message());
  std::cout << DemonstrationSummary(*saved).dump(2) << "\n";
  return kExitOk;
}

}  // namespace

nlohmann::json DemonstrationSummary(const daemon::SavedDemonstration& saved) {
  const config::ExerciseEntry& e = saved.entry;
  nlohmann::json constraints = nlohmann::json::array();
  for (const auto& c : e.constraints) {
    constraints.push_back({{"joint", c.joint},
                           {"type", c.type},
                           {"reference", c.reference},
                           {"deviation_m", c.deviation_m}});
  }
  return {{"name", e.name},
          {"folder", e.folder},
          {"title", e.title},
          {"demonstration", e.demonstration},
          {"arm", e.arm},
          {"input_frames", saved.input_frames},
          {"kept", {saved.kept.first, saved.kept.last}},
          {"prescription",
           {{"amplitude", e.prescription.amplitude},
            {"hold_s", e.prescription.hold_s},
            {"wait_s", e.prescription.wait_s},
            {"speed", e.prescription.speed},
            {"repetitions", e.prescription.repetitions}}},
          {"constraints", constraints},
          {"analysis", saved.analysis_json}};
}

void AddImportCommand(CLI::App& app, int* exit_status) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "import", "Make an exercise library entry from a demonstration file (.bvh or .csv)");
  cmd->add_option("FILE", args->input, "the demonstration (.bvh or .csv)")->required();
  cmd->add_option("--name", args->options.name, "the entry's folder name")->required();
  cmd->add_option("--library", args->options.library, "the exercise library folder")->required();
  cmd->add_option("--title", args->options.title, "what the patient is shown");
  cmd->add_option("--source", args->options.source, "provenance (default: the file's name)");
  cmd->add_flag("--no-trim", args->no_trim, "keep the rest before and after the movement");
  cmd->add_flag("--replace", args->options.replace, "replace an entry of the same name");
  cmd->callback([args, exit_status] { *exit_status = RunImport(*args); });
}

}  // namespace vt::cli
