// `vtherapist eval-tracker`, `eval-real-frames` and `depth-picture` on the real binary: a small
// manifest is synthesised, tracked and reported per split and scene, with and without a recovery
// event; a bad manifest names its line; the annotated real frames are scored; a depth frame
// becomes a picture with the truth skeleton drawn over it.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "motion/skeleton_stream_csv.h"
#include "render/png_io.h"
#include "test_support.h"

namespace vt {
namespace {

using test::RunCli;

TEST(DepthWorldCli, EvalTrackerReportsEachSplitAndScene) {
  const auto dir = test::TempDir("eval_tracker_small");
  const std::string manifest = (dir / "manifest.csv").string();
  {
    std::ofstream out(manifest);
    out << "# two rows, one per split\n"
           "recording,body,scene,sensor,seed,split\n"
           "kimore_es1_p1.csv,male_average,standing,kinect1,3,train\n"
           "uiprmd_m07_s01_e01_correct.csv,female_thin,chair,tof,5,validation\n"
           "uiprmd_m07_s01_e01_correct.csv,female_thin,standing,capsule-legacy,5,validation\n";
  }
  const auto run = RunCli("eval-tracker --manifest " + manifest +
                          " --json --max-frames 12 --jobs 2 --per-recording");
  ASSERT_EQ(run.status, 0) << run.err;
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["failed_rows"], 0);
  const auto& train = json["splits"]["train"];
  EXPECT_EQ(train["overall"]["recordings"], 1);
  EXPECT_EQ(train["overall"]["frames"], 12);
  EXPECT_TRUE(train["scenes"].contains("standing"));
  const auto& validation = json["splits"]["validation"];
  EXPECT_EQ(validation["overall"]["recordings"], 2);
  EXPECT_EQ(validation["overall"]["frames"], 24);
  EXPECT_TRUE(validation["scenes"].contains("chair"));
  // Per sensor model too: the chair row through time of flight, the capsule row on its own.
  EXPECT_EQ(validation["sensors"]["tof"]["recordings"], 1);
  EXPECT_EQ(validation["sensors"]["capsule-legacy"]["recordings"], 1);
  EXPECT_EQ(train["sensors"]["kinect1"]["frames"], 12);
  EXPECT_FALSE(validation["scenes"].contains("sensor tof"));
  for (const char* key : {"arm_m", "shoulder_elevation_deg", "joints_m", "joint_off_share",
                          "lost_share", "ms_per_frame"}) {
    EXPECT_TRUE(train["overall"].contains(key)) << key;
  }
  // The capsule row is today's tracker on its own capsules: it tracks.
  EXPECT_LT(validation["scenes"]["standing"]["lost_share"].get<double>(), 0.5);
  // --per-recording: each row on its own, named by its line, in the manifest's order.
  const auto& recordings = json["recordings"];
  ASSERT_EQ(recordings.size(), 3u);
  EXPECT_EQ(recordings[0]["line"], 3);
  EXPECT_EQ(recordings[0]["split"], "train");
  EXPECT_EQ(recordings[1]["line"], 4);
  EXPECT_EQ(recordings[1]["recording"], "uiprmd_m07_s01_e01_correct.csv");
  EXPECT_EQ(recordings[1]["body"], "female_thin");
  EXPECT_EQ(recordings[1]["scene"], "chair");
  EXPECT_EQ(recordings[1]["sensor"], "tof");
  EXPECT_EQ(recordings[2]["sensor"], "capsule-legacy");
  for (const auto& recording : recordings) {
    EXPECT_EQ(recording["frames"], 12);
    EXPECT_TRUE(recording.contains("arm_m"));
  }
  EXPECT_EQ(recordings[2]["lost_share"], validation["scenes"]["standing"]["lost_share"])
      << "a scene of one recording is that recording";
}

TEST(DepthWorldCli, EvalTrackerNamesTheBadLineOfAManifest) {
  const auto dir = test::TempDir("eval_tracker_bad");
  const std::string manifest = (dir / "manifest.csv").string();
  {
    std::ofstream out(manifest);
    out << "recording,body,scene,sensor,seed,split\n"
           "kimore_es1_p1.csv,male_average,sofa,kinect1,3,train\n";
  }
  const auto run = RunCli("eval-tracker --manifest " + manifest);
  EXPECT_EQ(run.status, 65);
  EXPECT_NE(run.err.find("manifest.csv:2"), std::string::npos) << run.err;
  EXPECT_EQ(RunCli("eval-tracker --manifest " + (dir / "none.csv").string()).status, 66);
}

TEST(DepthWorldCli, EvalTrackerWithAnEventReportsHowSoonTheTrackerCameBack) {
  const auto dir = test::TempDir("eval_tracker_event");
  const std::string manifest = (dir / "manifest.csv").string();
  {
    std::ofstream out(manifest);
    out << "recording,body,scene,sensor,seed,split\n"
           "kimore_es1_p1.csv,male_average,arms-front,kinect1,3,train\n";
  }
  for (const char* event : {"leave", "occlude"}) {
    const auto run =
        RunCli("eval-tracker --manifest " + manifest + " --json --max-frames 60 --event " + event);
    ASSERT_EQ(run.status, 0) << run.err;
    const auto json = nlohmann::json::parse(run.out);
    EXPECT_EQ(json["recovery"]["event"], event);
    const auto& counts = json["recovery"]["splits"]["train"]["arms-front"];
    EXPECT_EQ(counts["recordings"], 1) << json.dump(2);
    EXPECT_LE(counts["back_to_undisturbed_within_3_frames"].get<int>(), 1);
    // The undisturbed run is the one the errors are of: 60 frames, as without --event.
    EXPECT_EQ(json["splits"]["train"]["overall"]["frames"], 60);
  }
  const auto bad = RunCli("eval-tracker --manifest " + manifest + " --event vanish");
  EXPECT_EQ(bad.status, 64);
  EXPECT_NE(bad.err.find("leave or occlude"), std::string::npos) << bad.err;
}

TEST(DepthWorldCli, EvalRealFramesScoresTheAnnotatedRealFrames) {
  const std::string annotations = test::ConfigDir() + "/../eval/real-frames.csv";
  const auto run = RunCli("eval-real-frames --annotations " + annotations);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("of 16 frames tracked"), std::string::npos) << run.out;
  for (const char* joint : {"Head", "ShoulderLeft", "WristRight", "all"}) {
    EXPECT_NE(run.out.find(joint), std::string::npos) << joint;
  }
  // A bad annotation names its line; a frame that is not in the folder is refused.
  const auto dir = test::TempDir("eval_real_frames_bad");
  const std::string bad = (dir / "bad.csv").string();
  {
    std::ofstream out(bad);
    out << "# one good line, then a joint the tracker does not give\n"
           "file,person,joint,u,v\n"
           "pcl_five_people_640x480.raw,1,Head,88,100\n"
           "pcl_five_people_640x480.raw,1,Knee,88,300\n";
  }
  const auto refused = RunCli("eval-real-frames --annotations " + bad);
  EXPECT_EQ(refused.status, 65);
  EXPECT_NE(refused.err.find("bad.csv:4"), std::string::npos) << refused.err;
  const std::string unknown = (dir / "unknown.csv").string();
  {
    std::ofstream out(unknown);
    out << "file,person,joint,u,v\nnobody_640x480.raw,1,Head,10,10\n";
  }
  const auto missing = RunCli("eval-real-frames --annotations " + unknown);
  EXPECT_EQ(missing.status, 65);
  EXPECT_NE(missing.err.find("unknown.csv:2"), std::string::npos) << missing.err;
}

TEST(DepthWorldCli, DepthPictureDrawsTheFrameAndTheSkeleton) {
  const auto dir = test::TempDir("depth_picture");
  const std::string oni = (dir / "k.oni").string();
  const std::string truth = (dir / "truth.csv").string();
  ASSERT_EQ(RunCli("synth-depth " + test::SharedData("uiprmd_m07_s01_e01_correct.csv") + " -o " +
                   oni + " --seed 2 --truth " + truth)
                .status,
            0);
  const std::string plain = (dir / "plain.png").string();
  const std::string drawn = (dir / "drawn.png").string();
  ASSERT_EQ(RunCli("depth-picture " + oni + " --frame 3 --png " + plain).status, 0);
  const auto run =
      RunCli("depth-picture " + oni + " --frame 3 --png " + drawn + " --skeleton " + truth);
  ASSERT_EQ(run.status, 0) << run.err;
  auto a = render::ReadPng(plain);
  auto b = render::ReadPng(drawn);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->width, 640);
  EXPECT_EQ(a->height, 480);
  // The skeleton beside the frame: the left panel is the plain picture, the right one differs
  // where the dots and bones are drawn.
  ASSERT_EQ(b->width, 2 * a->width);
  ASSERT_EQ(b->height, a->height);
  size_t left_differs = 0, skeleton = 0, dark = 0;
  for (int y = 0; y < a->height; ++y) {
    for (int x = 0; x < a->width; ++x) {
      const uint8_t* plain_px = &a->rgba[(static_cast<size_t>(y) * a->width + x) * 4];
      const uint8_t* left_px = &b->rgba[(static_cast<size_t>(y) * b->width + x) * 4];
      const uint8_t* right_px = &b->rgba[(static_cast<size_t>(y) * b->width + a->width + x) * 4];
      left_differs += plain_px[0] != left_px[0] || plain_px[2] != left_px[2];
      skeleton += right_px[0] > plain_px[0] / 2 + 1 || right_px[2] > plain_px[2] / 2 + 1;
      dark += plain_px[0] == 0;
    }
  }
  EXPECT_EQ(left_differs, 0u);
  EXPECT_GT(skeleton, 200u);                                       // The skeleton's dots and bones.
  EXPECT_LT(dark, static_cast<size_t>(a->width * a->height / 2));  // Mostly surfaces.
  EXPECT_EQ(RunCli("depth-picture " + oni + " --frame 100000 --png " + plain).status, 65);
}

}  // namespace
}  // namespace vt
