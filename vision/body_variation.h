// Variation of the skinned bodies (vision/human_body.h) for synthetic depth of people: blends of
// two bodies of one topology, bone lengths fitted to a recording's, and clothes and hair drawn
// from a seed. Everything works on the bind pose and keeps the skin weights, so posing and
// skinning (SkinningTransforms, SkinVertices) work unchanged on the result. No GL.
//
// Why: the depth tracker fails most on loose clothing and on bodies unlike the one it was tuned
// on, so the synthetic recordings must vary the shape, the proportions and what covers the skin.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "vision/body_name.h"
#include "vision/human_body.h"
#include "vision/kinect_frame.h"

namespace vt::vision {

// ---- Blending two bodies of one topology ----

// The linear blend (1 - weight_b) * a + weight_b * b of two bodies of one topology (the same
// vertex count, triangles, rig and influence joints; assets/human/PROVENANCE.md says which files
// share one): positions, normals (renormalised), skin weights, joint heads and tails and the
// Kinect bind points. weight_b in [0, 1]. Errors name both bodies and what differs. The result
// is named "a.name+b.name@weight_b".
Result<HumanBody> BlendBodies(const HumanBody& a, const HumanBody& b, double weight_b);

// ---- Bone lengths fitted to a recording ----

// Lengths between Kinect v2 joints, metres; empty where not known. The same definitions serve a
// body (its Kinect bind points) and a recording (its tracked joints), so a ratio of the two is
// the change a body needs to match the recorded person.
struct BodyLengths {
  std::optional<double> upper_arm_left, upper_arm_right;  // Shoulder -> Elbow
  std::optional<double> forearm_left, forearm_right;      // Elbow -> Wrist
  std::optional<double> shoulder_width;                   // ShoulderLeft -> ShoulderRight
  std::optional<double> trunk;                            // SpineBase -> SpineShoulder
  std::optional<double> leg_left, leg_right;              // Hip -> Knee + Knee -> Ankle
};

// The lengths of one frame; a length is empty unless both of its joints (all three for a leg)
// are present.
BodyLengths MeasureKinectLengths(const KinectFrame& joints);

// The per-length median over frames (each over the frames where it is known): robust to the
// frames where the tracker swaps or loses a limb. Empty where no frame knows it.
BodyLengths MedianKinectLengths(std::span<const KinectFrame> frames);

// The lengths of a body, from its Kinect bind points (all known for the shared assets).
BodyLengths MeasureBodyLengths(const HumanBody& body);

// Each side gets the mean of the sides that are known: for recordings whose left and right
// disagree by tracking noise more than by anatomy.
BodyLengths SymmetricLengths(const BodyLengths& lengths);

// Factors by which each length is scaled (1 keeps it).
struct LengthRatios {
  double upper_arm_left = 1, upper_arm_right = 1;
  double forearm_left = 1, forearm_right = 1;
  double shoulder_width = 1;
  double trunk = 1;
  double leg_left = 1, leg_right = 1;
};

struct LengthLimits {
  // Every ratio is clamped to [min_ratio, max_ratio], so a bad recording cannot make a monster.
  double min_ratio = 0.8;
  double max_ratio = 1.25;
  // Legs are often occluded or seated in upper-body recordings; false keeps the body's legs.
  bool scale_legs = true;
};

// target / current for each length known in both (1 elsewhere), clamped to `limits`.
LengthRatios RatiosToward(const BodyLengths& current, const BodyLengths& target,
                          const LengthLimits& limits = {});

// The body with its bones lengthened by `ratios`, girth unchanged. Each joint's offset from its
// parent is scaled by the ratio of the bone it spans (the shoulder width by moving each arm half
// the change along the shoulder line; the trunk lifts the clavicles with the neck's base, so the
// neck keeps its length). Each vertex moves by the weighted displacement of its influences' bones
// at its place along each (a translation, stretched along the bone, never across it), each
// Kinect bind point with the rig points it is defined by (PROVENANCE.md, "Kinect v2 mapping").
// Scaled legs lift the body so its feet stay on y = 0. Normals are kept. Ratios outside (0, 10]
// are a programming error and are clamped there.
HumanBody ScaledByRatios(const HumanBody& body, const LengthRatios& ratios);

// ScaledByRatios(body, RatiosToward(MeasureBodyLengths(body), target, limits)).
HumanBody ScaledToLengths(const HumanBody& body, const BodyLengths& target,
                          const LengthLimits& limits = {});

// ---- Clothes and hair ----

enum class Sleeve : uint8_t { kNone, kShort, kLong };

// What covers the body: offsets outward from the skin (metres) and near-infrared albedos (0..1;
// a structured-light sensor drops very dark surfaces, so dark clothes and hair must appear).
struct Clothing {
  Sleeve sleeve = Sleeve::kShort;
  // The sleeve's widest offset, just above its cuff, in [0.01, 0.05]: it grows from the shirt's
  // ease at the shoulder and closes onto the skin over the last 3-7.5 cm (mid upper arm for a
  // short sleeve, the wrist for a long one).
  double sleeve_looseness_m = 0.02;
  // The shirt's offset over chest and back, in [0.003, 0.01].
  double shirt_ease_m = 0.005;
  // The shirt's offset at its hem (hip height), growing from the waist, in [0.01, 0.04].
  double hem_flare_m = 0.02;
  // The trousers' offset over the legs, in [0.005, 0.02]; they end above the ankle.
  double trousers_m = 0.01;
  // Hair thickness on the crown, in [0, 0.04], thinning toward the hairline.
  double hair_m = 0.02;
  float skin_albedo = 0.6f;      // [0.5, 0.7]
  float shirt_albedo = 0.5f;     // [0.15, 0.8]
  float trousers_albedo = 0.4f;  // [0.15, 0.8]
  float hair_albedo = 0.2f;      // dark [0.1, 0.3] two times in three, else [0.3, 0.6]
};

// Clothes drawn uniformly in the ranges above (sleeves: none 1/5, short 2/5, long 2/5). Uses
// only the generator's raw 32-bit outputs, not std:: distributions, so a seed gives the same
// clothes with every standard library.
Clothing RandomClothing(std::mt19937* rng);

struct DressedBody {
  // The body with its bind positions moved outward along the bind normals by the clothing's
  // offset there; same rig, weights, triangles, normals and Kinect bind points.
  HumanBody body;
  std::vector<float> vertex_albedo;  // per vertex, in positions' order, 0..1
  // Per vertex: the index of the joint with the largest skin weight (TriangleMesh::vertex_parts).
  std::vector<uint8_t> vertex_parts;
};

// Dresses `body`. Each vertex's offset is the skin-weighted mean of what covers each of its
// influencing joints at that vertex (torso and legs by height: shirt, hem, trousers; arms by the
// distance along the arm: sleeve; head by height and facing: hair), so offsets change smoothly
// across the mesh and vertices that share a place keep sharing it: no tears. Offsets are never
// negative (clothing never moves skin inward). Hands and feet stay bare. In the armpit's crease
// the offsets along diverging normals cross (edges there grow by up to 4.5 cm in the bind pose).
DressedBody Dress(const HumanBody& body, const Clothing& clothing);

// The dominant influence joint of each vertex (kNoBodyPart where all weights are zero).
std::vector<uint8_t> DominantJoints(const HumanBody& body);

}  // namespace vt::vision
