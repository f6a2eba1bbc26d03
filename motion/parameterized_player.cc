#include "motion/parameterized_player.h"

#include <algorithm>
#include <cmath>

#include "motion/breathing.h"
#include "motion/pose_blend.h"
#include "motion/smoothing.h"

namespace vt::motion {
namespace {

// Time warp of a phase: progress in [0, 1] for u in [0, 1], with velocity ramping linearly up
// over the first `r` of the phase and down over the last `r` (a trapezoid of area 1).
double Ease(double u, double r) {
  u = std::clamp(u, 0.0, 1.0);
  const double peak = 1.0 / (1.0 - r);
  if (u < r) return peak * u * u / (2 * r);
  if (u > 1 - r) return 1.0 - peak * (1 - u) * (1 - u) / (2 * r);
  return peak * (r / 2 + (u - r));
}

void CopyPose(const LocalPose& from, LocalPose* pose) {
  pose->Resize(static_cast<int>(from.rotations.size()));
  std::copy(from.rotations.begin(), from.rotations.end(), pose->rotations.begin());
  std::copy(from.translations.begin(), from.translations.end(), pose->translations.begin());
}

// The fractional frame x in [first, last] where the cumulative value `cum` (non-decreasing
// over frames) reaches `target`.
double FrameWhere(const std::vector<double>& cum, int first, int last, double target) {
  for (int f = first + 1; f <= last; ++f) {
    if (cum[f] >= target) {
      const double span = cum[f] - cum[f - 1];
      return span > 0 ? f - 1 + (target - cum[f - 1]) / span : f;
    }
  }
  return last;
}

}  // namespace

Status ValidatePrescription(const Prescription& p) {
  if (!(p.amplitude > 0 && p.amplitude <= 1)) return Error{"", 0, "amplitude must be in (0, 1]"};
  if (!std::isfinite(p.hold_s) || p.hold_s < 0) return Error{"", 0, "hold must be >= 0 seconds"};
  if (!std::isfinite(p.wait_s) || p.wait_s < 0) return Error{"", 0, "wait must be >= 0 seconds"};
  if (!std::isfinite(p.speed) || p.speed <= 0) return Error{"", 0, "speed must be > 0"};
  if (p.repetitions < 1) return Error{"", 0, "repetitions must be >= 1"};
  return {};
}

std::string_view PlaybackPhaseName(PlaybackPhase phase) {
  switch (phase) {
    case PlaybackPhase::kInit:
      return "init";
    case PlaybackPhase::kHold:
      return "hold";
    case PlaybackPhase::kReturn:
      return "return";
    case PlaybackPhase::kWait:
      return "wait";
    case PlaybackPhase::kDone:
      return "done";
  }
  return "done";
}

Result<ParameterizedPlayer> ParameterizedPlayer::Prepare(const Skeleton& skeleton, const Clip& clip,
                                                         const ExerciseAnalysis& analysis,
                                                         const Prescription& prescription) {
  if (auto valid = ValidatePrescription(prescription); !valid.ok()) return valid.error();
  if (!analysis.parameterizable) {
    return Error{"", 0, "the exercise cannot be parameterized: " + analysis.reason};
  }
  if (analysis.frames != clip.frame_count() || skeleton.joint_count() != clip.joint_count()) {
    return Error{"", 0, "the analysis is not of this clip"};
  }
  ParameterizedPlayer p;
  p.clip_ = &clip;
  p.prescription_ = prescription;
  const double fps = clip.fps();
  const int n = clip.frame_count();
  const int a1 = analysis.apex.apex1, a2 = analysis.apex.apex2;

  // Amplitude as a fraction of the wrist's path (§4): the init phase is left where the path
  // from the start reaches a·(init path); the return phase is entered at its own posture of
  // matching amplitude, where the path still to go to the end is a·(return path) (Fig. 5b).
  // Path lengths on the trajectory smoothed within each phase (sensor jitter would otherwise
  // count as travel; smoothing across the apex would round it off).
  const std::span<const Eigen::Vector3d> path(analysis.effector_path);
  const auto init_path = MovingMean(path.subspan(0, a1 + 1), analysis.smoothing_window);
  const auto return_path = MovingMean(path.subspan(a2), analysis.smoothing_window);
  std::vector<double> cum(n, 0.0);  // path from frame 0 (init) or from a2 (return)
  for (int f = 1; f <= a1; ++f) cum[f] = cum[f - 1] + (init_path[f] - init_path[f - 1]).norm();
  for (int f = a2 + 1; f < n; ++f) {
    cum[f] = cum[f - 1] + (return_path[f - a2] - return_path[f - a2 - 1]).norm();
  }
  const double a = prescription.amplitude;
  p.init_cut_ = FrameWhere(cum, 0, a1, a * cum[a1]) / fps;
  // The path still to go from the return entry to the end is a·(return path).
  p.return_entry_ = FrameWhere(cum, a2, n - 1, (1 - a) * cum[n - 1]) / fps;
  p.clip_end_ = (n - 1) / fps;

  p.init_duration_ = p.init_cut_ / prescription.speed;
  p.return_blend_ =
      std::min(kReturnBlendS, (p.clip_end_ - p.return_entry_) / 2) / prescription.speed;
  p.return_duration_ = p.return_blend_ + (p.clip_end_ - p.return_entry_) / prescription.speed;
  p.repetition_duration_ =
      p.init_duration_ + prescription.hold_s + p.return_duration_ + prescription.wait_s;
  p.duration_ = prescription.repetitions * p.repetition_duration_ - prescription.wait_s;
  p.start_blend_ = std::min(kReturnBlendS, p.init_duration_ / 2);

  clip.Sample(p.init_cut_, &p.held_);
  clip.Sample(p.return_entry_, &p.return_start_);
  clip.FramePose(0, &p.start_);
  clip.FramePose(n - 1, &p.end_);
  // Breathing on two spine joints: one near the root, one mid-torso (§4).
  for (JointRole role : {JointRole::kSpine, JointRole::kChest}) {
    const int j = analysis.roles.joint(role);
    if (j >= 0 && std::find(p.breathing_joints_.begin(), p.breathing_joints_.end(), j) ==
                      p.breathing_joints_.end()) {
      p.breathing_joints_.push_back(j);
    }
  }
  return p;
}

PlaybackState ParameterizedPlayer::StateAt(double time_s) const {
  PlaybackState state;
  if (time_s >= duration_) {
    state.phase = PlaybackPhase::kDone;
    state.repetition = prescription_.repetitions - 1;
    state.phase_time_s = time_s - duration_;
    return state;
  }
  time_s = std::max(time_s, 0.0);
  state.repetition =
      std::min(static_cast<int>(time_s / repetition_duration_), prescription_.repetitions - 1);
  double t = time_s - state.repetition * repetition_duration_;
  const double phases[] = {init_duration_, prescription_.hold_s, return_duration_,
                           prescription_.wait_s};
  const PlaybackPhase names[] = {PlaybackPhase::kInit, PlaybackPhase::kHold, PlaybackPhase::kReturn,
                                 PlaybackPhase::kWait};
  for (int i = 0; i < 4; ++i) {
    if (t < phases[i] || i == 3) {
      state.phase = names[i];
      state.phase_time_s = t;
      return state;
    }
    t -= phases[i];
  }
  return state;
}

void ParameterizedPlayer::Breathe(double t_s, double duration_s, LocalPose* pose) const {
  const double angle = kBreathingAmplitudeRad * BreathingOffset(t_s, duration_s);
  if (angle == 0.0) return;
  // The sagittal degree of freedom: rotation about the joint's lateral (x) axis, which the
  // rest pose of BVH skeletons and of fitted skeletons points to the character's left.
  const Eigen::Quaterniond bend(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
  for (int j : breathing_joints_) pose->rotations[j] = pose->rotations[j] * bend;
}

void ParameterizedPlayer::Sample(double time_s, LocalPose* pose) const {
  const PlaybackState state = StateAt(time_s);
  const double t = state.phase_time_s;
  switch (state.phase) {
    case PlaybackPhase::kInit:
      clip_->Sample(Ease(t / init_duration_, kEaseFraction) * init_cut_, pose);
      // Without a wait, the next repetition starts from where the last one ended.
      if (state.repetition > 0 && prescription_.wait_s == 0.0 && start_blend_ > 0) {
        BlendFrom(end_, SmoothStep(t / start_blend_), pose);
      }
      return;
    case PlaybackPhase::kHold:
      CopyPose(held_, pose);
      Breathe(t, prescription_.hold_s, pose);
      return;
    case PlaybackPhase::kReturn:
      if (t < return_blend_) {
        CopyPose(return_start_, pose);
        BlendFrom(held_, SmoothStep(t / return_blend_), pose);
        return;
      }
      clip_->Sample(return_entry_ + Ease((t - return_blend_) / (return_duration_ - return_blend_),
                                         kEaseFraction) *
                                        (clip_end_ - return_entry_),
                    pose);
      return;
    case PlaybackPhase::kWait:
      CopyPose(start_, pose);
      BlendFrom(end_, SmoothStep(t / prescription_.wait_s), pose);
      Breathe(t, prescription_.wait_s, pose);
      return;
    case PlaybackPhase::kDone:
      CopyPose(end_, pose);
      return;
  }
}

Clip RenderPlayback(const ParameterizedPlayer& player, int joint_count, double fps) {
  const int frames = static_cast<int>(std::floor(player.duration() * fps + 1e-9)) + 1;
  Clip out(joint_count, fps, frames);
  LocalPose pose;
  pose.Resize(joint_count);
  for (int f = 0; f < frames; ++f) {
    player.Sample(f / fps, &pose);
    for (int j = 0; j < joint_count; ++j) {
      out.translation(f, j) = pose.translations[j];
      out.rotation(f, j) = pose.rotations[j];
    }
  }
  return out;
}

}  // namespace vt::motion
