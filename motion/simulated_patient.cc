#include "motion/simulated_patient.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "motion/forward_kinematics.h"
#include "motion/kinect_joints.h"
#include "motion/pose_blend.h"

namespace vt::motion {

namespace {

using Eigen::Vector3d;

Status ValidateProfile(const PatientProfile& p) {
  auto bad = [&](const std::string& what) {
    return Error{"", 0, "patient profile '" + p.name + "': " + what};
  };
  if (!(p.reachable_fraction > 0 && p.reachable_fraction <= 1)) {
    return bad("reachable_fraction must be in (0, 1]");
  }
  if (!(p.speed_fraction > 0 && p.speed_fraction <= 1)) {
    return bad("speed_fraction must be in (0, 1]");
  }
  for (double v : {p.hold_endurance_s, p.fatigue_s_per_rep, p.lag_s, p.tremor_m, p.tremor_hz,
                   p.jitter_m, p.elbow_bend_deg}) {
    if (!(v >= 0)) return bad("times, distances and angles must be >= 0");
  }
  if (!(p.sag_fraction >= 0 && p.sag_fraction < 1)) return bad("sag_fraction must be in [0, 1)");
  return {};
}

// "WristLeft" <-> "WristRight"; other names unchanged.
std::string OtherSideName(std::string_view name) {
  std::string s(name);
  if (s.ends_with("Left")) return s.substr(0, s.size() - 4) + "Right";
  if (s.ends_with("Right")) return s.substr(0, s.size() - 5) + "Left";
  return s;
}

}  // namespace

SimulatedPatient::SimulatedPatient(const Skeleton& skeleton, const Clip& clip,
                                   const ExerciseAnalysis& analysis)
    : skeleton_(&skeleton), clip_(&clip), analysis_(&analysis) {}

Result<SimulatedPatient> SimulatedPatient::Create(const Skeleton& skeleton, const Clip& clip,
                                                  const ExerciseAnalysis& analysis,
                                                  const PatientProfile& profile) {
  if (!analysis.parameterizable) {
    return Error{"", 0, "the exercise cannot be parameterized: " + analysis.reason};
  }
  if (auto ok = ValidateProfile(profile); !ok) return ok.error();
  SimulatedPatient patient(skeleton, clip, analysis);
  patient.profile_ = patient.next_profile_ = profile;
  patient.rng_.seed(profile.seed);
  const JointRoles& roles = analysis.roles;
  for (std::string_view kinect : kKinectJointNames) {
    for (int r = 0; r < kJointRoleCount; ++r) {
      const auto role = static_cast<JointRole>(r);
      if (KinectNameForRole(role) == kinect && roles.has(role)) {
        patient.joint_names_.emplace_back(kinect);
        patient.columns_.push_back(roles.joint(role));
      }
    }
  }
  for (const std::string& name : patient.joint_names_) {
    const std::string other = OtherSideName(name);
    int joint = -1;
    for (size_t c = 0; c < patient.joint_names_.size(); ++c) {
      if (patient.joint_names_[c] == other) joint = patient.columns_[c];
    }
    patient.mirror_columns_.push_back(joint);
  }
  const bool left = roles.RoleOf(analysis.effector) == JointRole::kWristLeft;
  patient.elbow_ = roles.joint(left ? JointRole::kElbowLeft : JointRole::kElbowRight);
  patient.effector_shoulder_ =
      roles.joint(left ? JointRole::kShoulderLeft : JointRole::kShoulderRight);
  patient.shoulder_left_ = roles.joint(JointRole::kShoulderLeft);
  patient.shoulder_right_ = roles.joint(JointRole::kShoulderRight);
  patient.pelvis_ = roles.joint(JointRole::kPelvis);
  if (patient.elbow_ < 0 || patient.shoulder_left_ < 0 || patient.shoulder_right_ < 0 ||
      patient.pelvis_ < 0 || patient.effector_shoulder_ < 0) {
    return Error{"", 0, "the skeleton lacks a shoulder, elbow or pelvis"};
  }
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (skeleton.IsAncestor(patient.elbow_, j)) patient.forearm_joints_.push_back(j);
    if (j == analysis.effector || skeleton.IsAncestor(analysis.effector, j)) {
      patient.hand_joints_.push_back(j);
    }
  }
  const int n = skeleton.joint_count();
  patient.local_.Resize(n);
  patient.model_pose_.Resize(n);
  patient.model_.resize(n);
  clip.FramePose(0, &patient.local_);
  LocalToModel(skeleton, patient.local_, &patient.model_pose_);
  patient.placement_ = PlaceInFrontOfSensor(patient.model_pose_.positions, roles);
  if (auto ok = patient.SetProfile(profile); !ok) return ok.error();
  return patient;
}

Status SimulatedPatient::SetProfile(const PatientProfile& profile) {
  if (auto ok = ValidateProfile(profile); !ok) return ok.error();
  next_profile_ = profile;
  return {};
}

Status SimulatedPatient::BeginRepetition(int index, double start_s,
                                         const Prescription& prescription) {
  profile_ = next_profile_;
  const bool exercise_left = analysis_->roles.RoleOf(analysis_->effector) == JointRole::kWristLeft;
  switch (profile_.arm) {
    case SimulatedArm::kSame:
      moves_other_arm_ = profile_.mirrors;
      break;
    case SimulatedArm::kLeft:
      moves_other_arm_ = !exercise_left;
      break;
    case SimulatedArm::kRight:
      moves_other_arm_ = exercise_left;
      break;
  }
  Prescription therapist = prescription;
  therapist.repetitions = 1;
  auto shown = ParameterizedPlayer::Prepare(*skeleton_, *clip_, *analysis_, therapist);
  if (!shown) return shown.error();

  // The patient's own repetition: no further than they reach, no faster than they move, holding
  // until the therapist's return begins.
  Prescription own = therapist;
  own.amplitude = std::min(therapist.amplitude, profile_.reachable_fraction);
  own.speed = std::min(therapist.speed, profile_.speed_fraction);
  own.wait_s = 0;
  own.hold_s = 0;
  auto probe = ParameterizedPlayer::Prepare(*skeleton_, *clip_, *analysis_, own);
  if (!probe) return probe.error();
  own.hold_s = std::max(0.0, shown->init_duration() + therapist.hold_s - probe->init_duration());
  auto player = ParameterizedPlayer::Prepare(*skeleton_, *clip_, *analysis_, own);
  if (!player) return player.error();
  player_ = std::move(*player);
  hold_s_ = own.hold_s;
  start_s_ = start_s;

  endurance_s_ = std::max(0.0, profile_.hold_endurance_s - profile_.fatigue_s_per_rep * index);
  sags_ = own.hold_s > endurance_s_ && profile_.sag_fraction > 0;
  if (sags_) {
    Prescription low = own;
    low.amplitude = own.amplitude * (1.0 - profile_.sag_fraction);
    auto sag = ParameterizedPlayer::Prepare(*skeleton_, *clip_, *analysis_, low);
    if (!sag) return sag.error();
    sag_pose_.Resize(skeleton_->joint_count());
    sag->Sample(sag->init_duration(), &sag_pose_);
  }
  return {};
}

void SimulatedPatient::FrameAt(double time_s, std::vector<Eigen::Vector3d>* positions,
                               std::vector<uint8_t>* tracked) {
  if (player_) {
    const double t = std::clamp(time_s - start_s_ - profile_.lag_s, 0.0, player_->duration());
    player_->Sample(t, &local_);
    if (sags_) {
      const PlaybackState state = player_->StateAt(t);
      double weight = 0;  // toward the sagged posture
      if (state.phase == PlaybackPhase::kHold) {
        weight = SmoothStep((state.phase_time_s - endurance_s_) / kSagBlendS);
      } else if (state.phase == PlaybackPhase::kReturn) {
        // The return starts from where the arm sagged to and leaves it gradually.
        const double sagged = SmoothStep((hold_s_ - endurance_s_) / kSagBlendS);
        weight = sagged * (1.0 - SmoothStep(state.phase_time_s / kSagBlendS));
      }
      if (weight > 0) BlendFrom(sag_pose_, 1.0 - weight, &local_);
    }
  } else {
    clip_->FramePose(0, &local_);
  }
  LocalToModel(*skeleton_, local_, &model_pose_);
  std::copy(model_pose_.positions.begin(), model_pose_.positions.end(), model_.begin());
  Modify(time_s, &model_);

  const size_t columns = columns_.size();
  positions->resize(columns);
  tracked->assign(columns, 1);
  for (size_t c = 0; c < columns; ++c) {
    const int joint =
        moves_other_arm_ && mirror_columns_[c] >= 0 ? mirror_columns_[c] : columns_[c];
    Vector3d p = model_[joint];
    (*positions)[c] = placement_.Apply(p);
  }
  if (moves_other_arm_) {
    // Reflect through the body's mid-sagittal plane (the other arm does the mirror image).
    const Vector3d sl = placement_.Apply(model_[shoulder_left_]);
    const Vector3d sr = placement_.Apply(model_[shoulder_right_]);
    const Vector3d origin = 0.5 * (sl + sr);
    const Vector3d up = (origin - placement_.Apply(model_[pelvis_])).normalized();
    Vector3d lateral = sl - sr;
    lateral -= lateral.dot(up) * up;
    lateral.normalize();
    for (Vector3d& p : *positions) p -= 2.0 * (p - origin).dot(lateral) * lateral;
  }
  if (profile_.jitter_m > 0) {
    for (Vector3d& p : *positions) {
      p += profile_.jitter_m * Vector3d(noise_(rng_), noise_(rng_), noise_(rng_));
    }
  }
}

void SimulatedPatient::Modify(double time_s, std::vector<Eigen::Vector3d>* model) {
  std::vector<Eigen::Vector3d>& m = *model;
  if (profile_.constraint_error == SimulatedConstraintError::kBentElbow &&
      profile_.elbow_bend_deg > 0) {
    // Bend about the axis that brings the forearm forward (flexion), from the body's facing.
    const Vector3d lateral = m[shoulder_left_] - m[shoulder_right_];
    const Vector3d up = 0.5 * (m[shoulder_left_] + m[shoulder_right_]) - m[pelvis_];
    const Vector3d forward = lateral.cross(up).normalized();
    const Vector3d upper = (m[elbow_] - m[effector_shoulder_]).normalized();
    Vector3d axis = upper.cross(forward);
    if (axis.norm() < 1e-3) axis = upper.cross(up.normalized());
    const Eigen::AngleAxisd bend(profile_.elbow_bend_deg * M_PI / 180.0, axis.normalized());
    const Vector3d pivot = m[elbow_];
    for (int j : forearm_joints_) m[j] = pivot + bend * (m[j] - pivot);
  }
  if (profile_.tremor_m > 0) {
    const Vector3d direction = Vector3d(1, 1, 0.5).normalized();
    const Vector3d offset =
        profile_.tremor_m * std::sin(2 * M_PI * profile_.tremor_hz * time_s) * direction;
    for (int j : hand_joints_) m[j] += offset;
  }
}

}  // namespace vt::motion
