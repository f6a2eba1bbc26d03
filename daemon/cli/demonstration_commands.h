// The record-by-demonstration subcommands of `vtherapist` (issue #8): both make a library entry
// through daemon/core/demonstration_import.h and print what it became as JSON.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "daemon/core/demonstration_import.h"

namespace vt::cli {

// `vtherapist import FILE --name NAME --library DIR [--title T] [--source S] [--no-trim]
// [--replace]`: a BVH or skeleton-stream CSV into the library.
void AddImportCommand(CLI::App& app, int* exit_status);

// `vtherapist record (--sensor URI | --replay FILE.csv) [--seconds S] [--countdown S]
// (-o OUT.csv | --name NAME --library DIR [--title T] [--replace])`: captures a body source's
// skeleton stream (a depth sensor through the tracker, or a recording replayed in real time) and
// writes it, or makes a library entry of it. No depth image is ever stored.
void AddRecordCommand(CLI::App& app, int* exit_status);

// The summary both print: the entry, what was trimmed and the analysis.
nlohmann::json DemonstrationSummary(const daemon::SavedDemonstration& saved);

}  // namespace vt::cli
