// Reads a program's table (the daemon's inline [program] or a program file's root): name,
// library and the exercises. Internal to config/; the keys are documented in program_file.h.
#pragma once

#include "config/program_file.h"
#include "config/toml_reader.h"

namespace vt::config {

// The library defaults to "exercises" next to the table's file.
void ReadProgramTable(TableReader& t, ProgramConfig* out);

}  // namespace vt::config
