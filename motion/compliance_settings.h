// The therapist's tolerances for judging one performed repetition (paper §5). They are
// prescription data: each exercise in a program may set its own (config/, [program.exercise]).
// Distances are metres on the demonstration's scale: the patient's positions are compared in a
// body-relative frame scaled by arm length (motion/body_relative.h), then multiplied by the
// demonstrating therapist's arm length.
#pragma once

namespace vt::motion {

struct ComplianceSettings {
  // A patient copies what the screen showed a moment ago: each tick the patient's wrist is
  // compared with the nearest of the therapist's wrist positions over the last this many seconds,
  // and the hold is judged from this long after it began. An attentive patient's reaction time
  // is 0.2-0.5 s; a lag beyond it counts against them.
  double reaction_time_s = 0.5;
  // The end-effector is "at" the target when within this distance: the hold phase counts as
  // held while the wrist stays this close to the hold point (hold completion), metres.
  double hold_tolerance_m = 0.08;
  // A constraint (§3.1, e.g. "elbow straight") is violated when the patient's deviation from it
  // exceeds this tolerance, metres...
  double constraint_tolerance_m = 0.06;
  // ...for at least this long without a break, seconds (a single jittery frame is no violation).
  double constraint_min_duration_s = 0.5;
  // A repetition's distances score full marks at 0 and nothing at this distance, metres
  // (motion/repetition_score.h).
  double score_distance_m = 0.25;
  // Mirror mode: the patient faces the screen and copies the therapist as in a mirror, moving
  // the opposite arm (motion/body_relative.h, MirrorLeftRight).
  bool mirror = false;
};

}  // namespace vt::motion
