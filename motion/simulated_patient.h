// A simulated patient: a person in front of the sensor who watches the virtual therapist and
// copies the exercise with the limits of a profile (motion/patient_profile.h): how far they
// reach, how long they can hold, how late and how fast they follow, tremor, sensor jitter, a
// constraint error, which arm and whether they mirror. It produces tracked joint frames, tick by
// tick, as a depth sensor's tracker would, so the adaptation loop of paper §5 can be developed and
// tested without a person. Deterministic: the same profile, seed and calls give the same frames.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "base/result.h"
#include "motion/clip.h"
#include "motion/exercise_analysis.h"
#include "motion/parameterized_player.h"
#include "motion/patient_profile.h"
#include "motion/pose.h"
#include "motion/skeleton.h"
#include "motion/stream_export.h"

namespace vt::motion {

class SimulatedPatient {
 public:
  // Seconds over which a tired arm sags once the hold outlasts the patient's endurance.
  static constexpr double kSagBlendS = 0.8;

  // Copies the exercise `clip` (constant rate) of `skeleton` with its parameterizable
  // `analysis`; all three must outlive the patient. Errors when the analysis cannot be played or
  // the profile is out of range.
  static Result<SimulatedPatient> Create(const Skeleton& skeleton, const Clip& clip,
                                         const ExerciseAnalysis& analysis,
                                         const PatientProfile& profile);

  // Kinect v2 names of the joints each frame holds, in JointType order.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const PatientProfile& profile() const { return profile_; }
  // A new profile (a limit lifted, say) from the next BeginRepetition on. Errors as Create.
  Status SetProfile(const PatientProfile& profile);

  // The therapist starts repetition `index` (0-based) at `start_s` with `prescription` (its
  // repetitions are ignored): what the patient sees on the screen and copies.
  Status BeginRepetition(int index, double start_s, const Prescription& prescription);

  // The patient's joints at `time_s` (sensor frame, metres; one per joint_names(), all tracked):
  // at rest before the first repetition. Allocates only when the vectors have the wrong size.
  void FrameAt(double time_s, std::vector<Eigen::Vector3d>* positions,
               std::vector<uint8_t>* tracked);

 private:
  SimulatedPatient(const Skeleton& skeleton, const Clip& clip, const ExerciseAnalysis& analysis);
  void Modify(double time_s, std::vector<Eigen::Vector3d>* model);

  const Skeleton* skeleton_;
  const Clip* clip_;
  const ExerciseAnalysis* analysis_;
  PatientProfile profile_;
  PatientProfile next_profile_;
  bool moves_other_arm_ = false;
  std::vector<std::string> joint_names_;
  std::vector<int> columns_;         // skeleton joint per output joint
  std::vector<int> mirror_columns_;  // the other side's joint per output joint
  std::vector<int> forearm_joints_;  // the effector's elbow's descendants
  std::vector<int> hand_joints_;     // the effector wrist and its descendants
  int elbow_ = -1, shoulder_left_ = -1, shoulder_right_ = -1, pelvis_ = -1, effector_shoulder_ = -1;
  SensorPlacement placement_;

  std::optional<ParameterizedPlayer> player_;
  double start_s_ = 0;
  double hold_s_ = 0;       // the patient's own hold this repetition
  double endurance_s_ = 0;  // how much of it they manage before sagging
  bool sags_ = false;
  LocalPose sag_pose_;
  LocalPose local_;
  ModelPose model_pose_;
  std::vector<Eigen::Vector3d> model_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace vt::motion
