// Lengths through the real binary's files: a skeleton stream converted to BVH and back comes back
// where it was, with or without legs, and a demonstration recorded through the depth tracker (a
// synthetic .oni) is saved in the library at the person's size, its unit stated in exercise.toml.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "motion/bvh.h"
#include "motion/skeleton_stream_csv.h"
#include "stream_subset.h"
#include "test_support.h"

namespace vt {
namespace {

using nlohmann::json;
using test::RunCli;

// UI-PRMD: joint positions by forward kinematics of a fixed skeleton, legs included, as a Vicon
// system gives them.
const std::string kFullBody = test::SharedData("uiprmd_m07_s01_e01_correct.csv");
// The bounds: CSV -> BVH -> CSV per joint and frame; saved against tracked amplitude.
constexpr double kRoundTripM = 0.01;
constexpr double kAmplitudeM = 0.02;

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

motion::SkeletonStream ReadStream(const std::string& path) {
  auto stream = motion::ReadSkeletonStreamCsvFile(path);
  EXPECT_TRUE(stream.ok()) << stream.error().Message();
  return stream.ok() ? std::move(stream).value() : motion::SkeletonStream{};
}

// `vtherapist convert` CSV -> BVH -> CSV; the largest joint error against `convert` CSV -> CSV,
// the same fit written straight back. The fit itself (a skeleton of fixed bone lengths placed on
// the recording's joints) is not what a round trip through BVH changes; the BVH's unit is.
double ConvertRoundTrip(const std::string& input_csv, const std::filesystem::path& dir) {
  const std::string bvh = (dir / "motion.bvh").string();
  const std::string direct = (dir / "direct.csv").string();
  const std::string back = (dir / "back.csv").string();
  for (const std::string& args :
       {input_csv + " " + direct, input_csv + " " + bvh, bvh + " " + back}) {
    const auto run = RunCli("convert " + args);
    EXPECT_EQ(run.status, 0) << args << ": " << run.err;
  }
  const motion::SkeletonStream fitted = ReadStream(direct);
  const motion::SkeletonStream round_trip = ReadStream(back);
  EXPECT_EQ(round_trip.joint_count(), fitted.joint_count());
  const double error = test::LargestJointError(fitted, round_trip);
  std::printf("convert %s -> BVH -> CSV: %.4f cm from CSV -> CSV (%.2f cm from the input)\n",
              std::filesystem::path(input_csv).filename().c_str(), 100 * error,
              100 * test::LargestJointError(ReadStream(input_csv), round_trip));
  return error;
}

TEST(CliUnits, ConvertRoundTripsAFullBodyStreamWithinACentimetre) {
  const auto dir = test::TempDir("cli_units_full");
  EXPECT_LT(ConvertRoundTrip(kFullBody, dir), kRoundTripM);
}

// Without legs the BVH figure is 61 cm tall: it must not come back 2.54 times larger.
TEST(CliUnits, ConvertRoundTripsAnUpperBodyStreamWithinACentimetre) {
  const auto dir = test::TempDir("cli_units_upper");
  const std::string upper = (dir / "upper.csv").string();
  ASSERT_TRUE(motion::WriteSkeletonStreamCsvFile(
                  upper, test::KeepJoints(ReadStream(kFullBody), test::UpperBodyJoints()))
                  .ok());
  EXPECT_LT(ConvertRoundTrip(upper, dir), kRoundTripM);
}

// The median over tracked frames of the distance between two joints of `stream` (metres).
double MedianDistance(const motion::SkeletonStream& stream, const char* a, const char* b) {
  const int i = stream.JointIndex(a), k = stream.JointIndex(b);
  if (i < 0 || k < 0) return 0.0;
  std::vector<double> distances;
  for (int f = 0; f < stream.frame_count(); ++f) {
    if (stream.is_tracked(f, i) && stream.is_tracked(f, k)) {
      distances.push_back((stream.position(f, i) - stream.position(f, k)).norm());
    }
  }
  if (distances.empty()) return 0.0;
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  return distances[distances.size() / 2];
}

// `record --sensor X.oni` into the library: the tracker sees no legs, the entry says its BVH is in
// centimetres, the motion reads back at the tracked person's size (with the unit stated or
// guessed), and the saved amplitude is the tracked stream's.
TEST(CliUnits, ARecordedDemonstrationIsSavedAtThePersonsSize) {
  const auto dir = test::TempDir("cli_units_record");
  const std::string oni = (dir / "m07.oni").string();
  const std::string tracked_csv = (dir / "tracked.csv").string();
  const auto synth = RunCli("synth-depth " + kFullBody + " -o " + oni + " --sensor capsule-legacy");
  ASSERT_EQ(synth.status, 0) << synth.err;
  const auto track = RunCli("track " + oni + " -o " + tracked_csv);
  ASSERT_EQ(track.status, 0) << track.err;
  const auto library = dir / "library";
  std::filesystem::create_directories(library);
  // The same tracker as `track` above: the fit alone (record's default is the shipped part model).
  const auto record = RunCli("record --sensor " + oni +
                             " --model \"\" --name abduction --library " + library.string());
  ASSERT_EQ(record.status, 0) << record.err;
  // A part model that cannot be read is refused, naming it.
  const auto bad_model =
      RunCli("record --sensor " + oni + " --model " + (dir / "none.forest").string() + " -o " +
             (dir / "unused.csv").string());
  EXPECT_EQ(bad_model.status, 65);
  EXPECT_NE(bad_model.err.find("none.forest"), std::string::npos) << bad_model.err;

  const auto folder = library / "abduction";
  EXPECT_NE(ReadText(folder / "exercise.toml").find("\ndemonstration_unit = \"cm\"\n"),
            std::string::npos);
  auto guessed = motion::ReadBvhFile((folder / "motion.bvh").string());
  ASSERT_TRUE(guessed.ok()) << guessed.error().Message();
  EXPECT_DOUBLE_EQ(guessed->metres_per_unit, 0.01);

  // Sizes: the saved figure's arm and trunk against the tracked stream's.
  const std::string saved_csv = (dir / "saved.csv").string();
  const auto exported = RunCli("convert " + (folder / "motion.bvh").string() + " " + saved_csv);
  ASSERT_EQ(exported.status, 0) << exported.err;
  const motion::SkeletonStream tracked = ReadStream(tracked_csv);
  const motion::SkeletonStream saved = ReadStream(saved_csv);
  for (const auto& [a, b] :
       std::vector<std::pair<const char*, const char*>>{{"SpineBase", "Head"},
                                                        {"ShoulderLeft", "ShoulderRight"},
                                                        {"ShoulderRight", "WristRight"}}) {
    const double tracked_m = MedianDistance(tracked, a, b);
    const double saved_m = MedianDistance(saved, a, b);
    std::printf("%s-%s: tracked %.1f cm, saved %.1f cm\n", a, b, 100 * tracked_m, 100 * saved_m);
    EXPECT_GT(tracked_m, 0.2) << a << "-" << b;
    EXPECT_NEAR(saved_m, tracked_m, 0.02) << a << "-" << b;
  }

  const auto analyzed = RunCli("analyze " + tracked_csv + " --json");
  ASSERT_EQ(analyzed.status, 0) << analyzed.err;
  const double tracked_amplitude = json::parse(analyzed.out)["amplitude_m"].get<double>();
  std::ifstream analysis_file(folder / "analysis.json");
  const double saved_amplitude = json::parse(analysis_file)["amplitude_m"].get<double>();
  std::printf("amplitude: tracked %.3f m, saved %.3f m\n", tracked_amplitude, saved_amplitude);
  EXPECT_GT(tracked_amplitude, 0.3);
  EXPECT_NEAR(saved_amplitude, tracked_amplitude, kAmplitudeM);
}

}  // namespace
}  // namespace vt
