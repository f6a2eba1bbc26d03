// vtherapist: the offline command-line tool (DESIGN.md, "Command-line contracts").
#include <iostream>

#include "daemon/cli/command.h"
#include "daemon/cli/demonstration_commands.h"
#include "daemon/cli/depth_commands.h"
#include "daemon/cli/render_command.h"
#include "daemon/cli/say_command.h"

namespace vt::cli {

int Fail(int status, const std::string& message) {
  std::cerr << "vtherapist: " << message << "\n";
  return status;
}

}  // namespace vt::cli

int main(int argc, char** argv) {
  CLI::App app{
      "vtherapist: analyse, correct, parameterize, score, simulate, render and convert therapy "
      "exercises; import and record demonstrations; synthesise, track and evaluate depth; speak "
      "guidance; report stored sessions"};
  app.set_version_flag("--version", std::string("vtherapist ") + VT_VERSION);
  app.require_subcommand(1);
  int exit_status = vt::cli::kExitOk;
  vt::cli::AddAnalyzeCommand(app, &exit_status);
  vt::cli::AddParameterizeCommand(app, &exit_status);
  vt::cli::AddCorrectCommand(app, &exit_status);
  vt::cli::AddConvertCommand(app, &exit_status);
  vt::cli::AddScoreCommand(app, &exit_status);
  vt::cli::AddSimulateCommand(app, &exit_status);
  vt::cli::AddReportCommand(app, &exit_status);
  vt::cli::AddRenderCommand(app, &exit_status);
  vt::cli::AddSynthDepthCommand(app, &exit_status);
  vt::cli::AddTrackCommand(app, &exit_status);
  vt::cli::AddEvalTrackerCommand(app, &exit_status);
  vt::cli::AddEvalRealFramesCommand(app, &exit_status);
  vt::cli::AddTrainPartsCommand(app, &exit_status);
  vt::cli::AddDepthPictureCommand(app, &exit_status);
  vt::cli::AddImportCommand(app, &exit_status);
  vt::cli::AddRecordCommand(app, &exit_status);
  vt::cli::AddSayCommand(app, &exit_status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? 0 : vt::cli::kExitUsage;
  }
  return exit_status;
}
