// How a simulated patient moves (paper §5 is about adapting to real people; a simulated one lets
// the adaptation loop be developed and tested without a person in front of a sensor). Shipped
// profiles live in config/patients/*.toml; the simulation is motion/simulated_patient.h and
// the body source wrapping it hal/simulated_body_source.h.
#pragma once

#include <cstdint>
#include <string>

namespace vt::motion {

enum class SimulatedArm {
  kSame,      // the arm the exercise uses (or, mirroring, the opposite one)
  kLeft,      // always the left arm
  kRight,     // always the right arm
};

enum class SimulatedConstraintError {
  kNone,
  kBentElbow,  // the elbow stays bent by `elbow_bend_deg` through the repetition
};

struct PatientProfile {
  std::string name = "healthy";
  // The largest fraction of the demonstration's init path the patient reaches, (0, 1]: a
  // target amplitude above it is cut short there.
  double reachable_fraction = 1.0;
  // Fatigue: the hold the patient can keep up drops by this many seconds each repetition
  // (from `hold_endurance_s`); past it the arm sags toward rest during the hold.
  double hold_endurance_s = 1e9;
  double fatigue_s_per_rep = 0.0;
  // How far the arm sags when the hold ability is exceeded, fraction of the reached path.
  double sag_fraction = 0.4;
  // The patient follows the therapist this many seconds late...
  double lag_s = 0.15;
  // ...and moves at most this fraction of the demonstration's own speed, (0, 1]: a therapist
  // playing faster is followed at this speed (1: keeps up with speed 1; 0.6: needs speed <= 0.6).
  double speed_fraction = 1.0;
  // Tremor at the hand: amplitude (metres) and frequency (Hz).
  double tremor_m = 0.0;
  double tremor_hz = 5.0;
  // Kinect-like measurement noise on every tracked joint, metres (standard deviation).
  double jitter_m = 0.004;
  SimulatedConstraintError constraint_error = SimulatedConstraintError::kNone;
  double elbow_bend_deg = 35.0;
  // Which arm moves: with kSame the exercise's arm, or the opposite one when `mirrors`; an
  // explicit side otherwise. The other arm does the exercise as a mirror image.
  SimulatedArm arm = SimulatedArm::kSame;
  // Copies the therapist as in a mirror (moves the opposite arm).
  bool mirrors = false;
  // Seed of the noise: the same profile and seed give the same frames.
  uint64_t seed = 1;
};

}  // namespace vt::motion
