// Simulated patient profiles as TOML files (shipped in config/patients/*.toml): every field of
// motion::PatientProfile, each optional with the struct's default; unknown keys are errors.
//
// Keys, ranges and defaults:
//   name                string, 1..100 bytes; default: the file name without .toml
//   reachable_fraction  (0, 1], default 1
//   hold_endurance_s    [0, 1e9] s, default 1e9 (never tires)
//   fatigue_s_per_rep   [0, 600] s per repetition, default 0
//   sag_fraction        [0, 1], default 0.4
//   lag_s               [0, 10] s, default 0.15
//   speed_fraction      (0, 1], default 1
//   tremor_m            [0, 0.2] m, default 0
//   tremor_hz           [0, 30] Hz, default 5
//   jitter_m            [0, 0.1] m, default 0.004
//   constraint_error    "none" | "bent-elbow", default "none"
//   elbow_bend_deg      [0, 150] degrees, default 35
//   arm                 "same" | "left" | "right", default "same"
//   mirrors             boolean, default false
//   seed                integer in [0, 2^63 - 1], default 1
#pragma once

#include <string>
#include <vector>

#include "base/result.h"
#include "motion/patient_profile.h"

namespace vt::config {

// Reads the profile at `path`. Errors carry the file, the key's line and a reason starting with
// the key. The first error (in file order) is returned; `all_errors` (may be null) receives
// every error found.
Result<motion::PatientProfile> LoadPatientProfile(const std::string& path,
                                                  std::vector<Error>* all_errors = nullptr);

}  // namespace vt::config
