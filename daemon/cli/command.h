// The subcommands of `vtherapist`, each registered on the CLI11 application by its own file.
//
// Contract (DESIGN.md, "Command-line contracts"): JSON to standard output, messages to standard
// error, a non-zero exit with a one-line reason naming the file (and line) on failure.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace vt::cli {

// Exit statuses from sysexits.h, so scripts can tell bad input from bad usage.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 64;      // EX_USAGE
inline constexpr int kExitDataErr = 65;    // EX_DATAERR: an input file is malformed
inline constexpr int kExitNoInput = 66;    // EX_NOINPUT: an input file cannot be opened
inline constexpr int kExitCantCreat = 73;  // EX_CANTCREAT: an output file cannot be written

// Prints "vtherapist: <message>" on standard error and returns `status`.
int Fail(int status, const std::string& message);

// Each adds its subcommand to `app`; the subcommand's callback stores its exit status in
// `*exit_status`.
void AddAnalyzeCommand(CLI::App& app, int* exit_status);
void AddConvertCommand(CLI::App& app, int* exit_status);
void AddCorrectCommand(CLI::App& app, int* exit_status);
void AddParameterizeCommand(CLI::App& app, int* exit_status);
void AddReportCommand(CLI::App& app, int* exit_status);
void AddScoreCommand(CLI::App& app, int* exit_status);
void AddSimulateCommand(CLI::App& app, int* exit_status);

}  // namespace vt::cli
