// The on-screen people (issue #20): the virtual therapist and the patient drawn as skinned human
// bodies (the CC0 MakeHuman bodies, assets/human/), posed by the depth world's body module
// (vision/body_pose.h, one posing code for synthesis and screen) and pinned onto the joints they
// show (vision/body_pin.h), so the patient's avatar is where the tracker put the patient.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "base/result.h"
#include "motion/pose.h"
#include "motion/skeleton.h"
#include "render/avatar_mesh.h"
#include "render/render_options.h"
#include "render/scene.h"
#include "vision/body_pose.h"
#include "vision/human_body.h"
#include "vision/kinect_frame.h"

namespace vt::render {

// An outfit: the colour of each AvatarRegion.
struct AvatarLook {
  Rgba skin;
  Rgba top;
  Rgba trousers;
  Rgba shoes;
  Rgba hair;
};

// sRGB of each skin tone.
Rgba SkinToneColour(SkinTone tone);

// The therapist in a clinic uniform: a blue tunic (kTherapistBlue, paper Fig. 6), dark trousers.
AvatarLook TherapistLook(SkinTone skin);
// The patient in a red-orange shirt (kPatientRed's family, paper Fig. 6) and grey trousers.
AvatarLook PatientLook(SkinTone skin);

// The file of body `name` ("female_elderly_short") in `dir`: dir/<name>_lowpoly.glb, the
// 3.2k-triangle version meant for real-time drawing.
std::string AvatarBodyFile(const std::string& dir, std::string_view name);

class Avatar {
 public:
  // Reads the body at `path` (vision::LoadHumanBody: errors name the file) and prepares its mesh.
  static Result<Avatar> Load(const std::string& path, const AvatarLook& look);
  // The body `name` (vision::ParseBodyName's plain names) from `dir`.
  static Result<Avatar> LoadNamed(const std::string& dir, std::string_view name,
                                  const AvatarLook& look);

  Avatar(Avatar&&) noexcept;
  Avatar& operator=(Avatar&&) noexcept;
  ~Avatar();

  // The body posed on `frame` (any right-handed frame; metres), its joints pinned onto the
  // frame's. Stateful as vision::BodyPoser is (a straight elbow keeps the last bent frame's
  // twist); Reset() between people or recordings.
  BodyDrawable Pose(const vision::KinectFrame& frame);
  // The body posed as `skeleton` stands at `pose` (model space): the therapist's demonstration.
  BodyDrawable Pose(const motion::Skeleton& skeleton, const motion::ModelPose& pose);
  void Reset();

  // The Kinect joints of `drawable` (one of this avatar's poses): where its skin puts them.
  vision::KinectFrame KinectJointsOf(const BodyDrawable& drawable) const;

  const vision::HumanBody& body() const { return *body_; }
  const AvatarLook& look() const { return look_; }

 private:
  Avatar(std::unique_ptr<vision::HumanBody> body, std::shared_ptr<const AvatarMesh> mesh,
         const AvatarLook& look);

  std::unique_ptr<vision::HumanBody> body_;  // Heap-held: the poser refers to it.
  std::shared_ptr<const AvatarMesh> mesh_;
  std::unique_ptr<vision::BodyPoser> poser_;
  AvatarLook look_;
  // Vertices at the body's ends (BodyDrawable::extremities).
  std::vector<size_t> extremities_;
};

}  // namespace vt::render
