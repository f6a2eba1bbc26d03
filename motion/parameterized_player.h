// Parameterized playback of an analysed exercise (paper §4, "Overall Parameterization"):
// amplitude a, hold h, wait w, speed s and a number of repetitions. Prepared once; sampling at a
// time then does only interpolation and blending, allocation-free (STYLE.md: the player never
// reads a clock, the caller passes the time).
#pragma once

#include <string_view>
#include <vector>

#include "base/result.h"
#include "motion/clip.h"
#include "motion/exercise_analysis.h"
#include "motion/pose.h"
#include "motion/skeleton.h"

namespace vt::motion {

// A patient's prescription for one exercise.
struct Prescription {
  // a in (0, 1]: the fraction of the wrist's init-phase path at which the motion turns into
  // the hold (§4: "if 80% is given then the produced parameterized motion should go into hold or
  // return phase when 80% of the original amplitude is reached").
  double amplitude = 1.0;
  // h >= 0, seconds held at the reached posture.
  double hold_s = 0.0;
  // w >= 0, seconds at rest between repetitions.
  double wait_s = 0.0;
  // s > 0, multiplies the original speed: init and return take their original time / s.
  double speed = 1.0;
  // Repetitions >= 1.
  int repetitions = 1;
};

// Rules: amplitude in (0, 1], hold and wait finite and >= 0, speed finite and > 0,
// repetitions >= 1. The error names the offending parameter.
Status ValidatePrescription(const Prescription& p);

enum class PlaybackPhase { kInit, kHold, kReturn, kWait, kDone };
std::string_view PlaybackPhaseName(PlaybackPhase phase);

// Where playback is at one time.
struct PlaybackState {
  PlaybackPhase phase = PlaybackPhase::kInit;
  int repetition = 0;       // 0-based
  double phase_time_s = 0;  // seconds since the phase began
};

class ParameterizedPlayer {
 public:
  // Fraction of a phase's duration eased in at its start and out at its end (trapezoidal
  // velocity): no phase starts or stops with a jump in velocity (§4, re-timing); the middle
  // runs at 1 / (1 - kEaseFraction) of the original speed so the phase keeps its duration.
  static constexpr double kEaseFraction = 0.2;
  // Longest blend from the held posture into the return posture at the matching amplitude
  // (§4, Fig. 5c-d), seconds at speed 1. It opens the return phase, between two still
  // postures, so it neither shortens the hold nor adds speed to the return motion; it lasts at
  // most half the original return and scales with the speed like the rest of the return.
  static constexpr double kReturnBlendS = 0.5;

  // Prepares playback of `clip` (constant rate) with `analysis` of that clip, which must be
  // parameterizable. The skeleton, clip and analysis must outlive the player.
  static Result<ParameterizedPlayer> Prepare(const Skeleton& skeleton, const Clip& clip,
                                             const ExerciseAnalysis& analysis,
                                             const Prescription& prescription);

  // Total playback duration, seconds.
  double duration() const { return duration_; }
  // Duration of one repetition's phases, seconds.
  double init_duration() const { return init_duration_; }
  double return_duration() const { return return_duration_; }
  // Clip times (seconds) where the init phase is left (amplitude reached) and the return phase
  // entered.
  double init_cut_time() const { return init_cut_; }
  double return_entry_time() const { return return_entry_; }

  // The phase at `time_s` (clamped to [0, duration()]; after the end, kDone).
  PlaybackState StateAt(double time_s) const;
  // The local pose at `time_s`. `pose` must hold skeleton.joint_count() joints to avoid
  // allocation (LocalPose::Resize once).
  void Sample(double time_s, LocalPose* pose) const;

 private:
  ParameterizedPlayer() = default;
  void Breathe(double t_s, double duration_s, LocalPose* pose) const;

  const Clip* clip_ = nullptr;
  Prescription prescription_;
  double init_cut_ = 0, return_entry_ = 0, clip_end_ = 0;
  double init_duration_ = 0, return_duration_ = 0, repetition_duration_ = 0, duration_ = 0;
  double return_blend_ = 0, start_blend_ = 0;
  LocalPose held_, return_start_, start_, end_;
  std::vector<int> breathing_joints_;
};

// Samples the whole playback at `fps` into a clip (frame f at time f / fps, up to duration()).
Clip RenderPlayback(const ParameterizedPlayer& player, int joint_count, double fps);

}  // namespace vt::motion
