// Step sizes, bounds and thresholds of the four adaptation strategies (paper §5). Prescription
// data with documented defaults: a program may set every one per exercise (config/). The
// policies that use them are in motion/adaptation.h.
#pragma once

namespace vt::motion {

// Amplitude adaptation: "the range can vary from 75% to 100% of the target amplitude" (§5).
struct AmplitudeAdaptationSettings {
  bool enabled = true;
  // The therapist's amplitude compliance: when the patient's minimum distance to the apex at
  // the target amplitude exceeds it, the next repetition's target amplitude is lowered, metres.
  double compliance_m = 0.06;
  // The lowest target amplitude, as a fraction of the prescribed one (§5: 75 %).
  double min_fraction = 0.75;
  // The most one repetition lowers it, as a fraction of the prescribed amplitude.
  double max_step_down = 0.10;
  // How much one repetition that reached the reduced target raises it back, fraction of the
  // prescribed amplitude (gradually: "increased towards the original target amplitude").
  double step_up = 0.05;
};

// Hold-time adaptation (§5): the maximum distance from the hold point during the hold.
struct HoldAdaptationSettings {
  bool enabled = true;
  // Above it, the patient is struggling to keep the posture: shorten the next hold, metres.
  double threshold_m = 0.10;
  // The next hold lasts this fraction of the current one when shortened...
  double shorten_factor = 0.75;
  // ...and never less than this fraction of the prescribed hold.
  double min_fraction = 0.25;
  // Each well-held repetition lengthens the hold by this fraction of the prescribed hold, back
  // up to the prescription.
  double step_up = 0.15;
};

// Speed adaptation (§5): the mean end-effector distance over the repetition.
struct SpeedAdaptationSettings {
  bool enabled = true;
  // The trajectory compliance threshold: above it the next repetition is slower, metres. A
  // simulated healthy patient stays near 0.02 m, one with a tremor of 2 cm near 0.03 m.
  double threshold_m = 0.08;
  // The speed multiplier falls by this fraction of the prescribed speed per repetition...
  double step_down = 0.10;
  // ...never below this fraction of the prescribed speed...
  double min_fraction = 0.5;
  // ...and rises back by this fraction per compliant repetition, up to the prescription.
  double step_up = 0.05;
};

// Wait-time adaptation (§5): a performance metric, the mean of the trajectory compliance (as a
// 0..1 score) and the hold completion, sets the rest before the next repetition.
struct WaitAdaptationSettings {
  bool enabled = true;
  // Performing well at or above this: a shorter wait...
  double good_performance = 0.8;
  // ...below this: a longer one; in between the wait moves back toward the prescription.
  double poor_performance = 0.5;
  // Change per repetition, seconds.
  double step_s = 0.5;
  // Bounds, seconds (the therapist's; the wait never leaves them).
  double min_s = 1.0;
  double max_s = 10.0;
};

struct AdaptationSettings {
  AmplitudeAdaptationSettings amplitude;
  HoldAdaptationSettings hold;
  SpeedAdaptationSettings speed;
  WaitAdaptationSettings wait;
};

}  // namespace vt::motion
