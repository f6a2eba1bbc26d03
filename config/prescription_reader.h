// Reads the per-exercise prescription data of a program entry: the motion::Prescription keys,
// the [compliance] table (motion::ComplianceSettings) and the [adaptation.<strategy>] tables
// (motion::AdaptationSettings). Absent keys keep the structs' defaults. Internal to config/.
#pragma once

#include "config/toml_reader.h"
#include "motion/adaptation_settings.h"
#include "motion/compliance_settings.h"
#include "motion/parameterized_player.h"

namespace vt::config {

// amplitude (0, 1], hold_s [0, 60], wait_s [0, 300], speed [0.1, 3], repetitions [1, 100].
void ReadPrescription(TableReader& table, motion::Prescription* out);
// reaction_time_s [0, 5], hold_tolerance_m and constraint_tolerance_m (0, 1],
// constraint_min_duration_s [0, 10], score_distance_m (0, 2], mirror.
void ReadCompliance(TableReader& table, motion::ComplianceSettings* out);
// The optional sub-tables amplitude, hold, speed and wait of `table` (itself the adaptation
// table); the header (docs of daemon_config.h) lists their keys and ranges.
void ReadAdaptation(TableReader& table, motion::AdaptationSettings* out);

}  // namespace vt::config
