#include "vision/depth_manifest.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "test_support.h"

namespace vt::vision {
namespace {

constexpr char kHeader[] = "recording,body,scene,sensor,seed,split\n";

// The error of parsing `text` as "dev.csv"; fails the test when it parses.
Error ParseError(const std::string& text) {
  const auto manifest = ParseDepthManifest(text, "dev.csv");
  EXPECT_FALSE(manifest.ok()) << text;
  return manifest.ok() ? Error{} : manifest.error();
}

// Expects `row` (after the header on line 1) to fail on line 2 with a reason holding `field`
// and `what`.
void ExpectRowError(const std::string& row, const std::string& field, const std::string& what) {
  const Error e = ParseError(std::string(kHeader) + row + "\n");
  EXPECT_EQ(e.file, "dev.csv") << row;
  EXPECT_EQ(e.line, 2) << row;
  EXPECT_NE(e.reason.find(field), std::string::npos) << row << " -> " << e.Message();
  EXPECT_NE(e.reason.find(what), std::string::npos) << row << " -> " << e.Message();
}

TEST(DepthManifest, ParsesRowsWithCommentsBlankLinesAndCrlf) {
  const std::string text =
      "\xEF\xBB\xBF# a comment\r\n"
      "\n"
      "recording,body,scene,sensor,seed,split\r\n"
      "a.csv,male_average,standing,kinect1,0,train\r\n"
      "   # indented comment\n"
      "\t\n"
      " sub/b.bvh , female_thin , wheelchair , capsule-legacy , 4294967295 , validation\n"
      "c.csv,male_heavy,table,tof,17,train";  // no final newline
  const auto manifest = ParseDepthManifest(text, "dev.csv");
  ASSERT_TRUE(manifest.ok()) << manifest.error().Message();
  EXPECT_EQ(manifest->name, "dev.csv");
  ASSERT_EQ(manifest->rows.size(), 3u);
  const DepthManifestRow& a = manifest->rows[0];
  EXPECT_EQ(a.line, 4);
  EXPECT_EQ(a.recording, "a.csv");
  EXPECT_EQ(a.body.a, "male_average");
  EXPECT_FALSE(a.body.is_blend());
  EXPECT_EQ(a.scene, SceneKind::kStanding);
  EXPECT_EQ(a.sensor, DepthSensor::kKinect1);
  EXPECT_EQ(a.seed, 0u);
  EXPECT_EQ(a.split, DepthSplit::kTrain);
  const DepthManifestRow& b = manifest->rows[1];
  EXPECT_EQ(b.line, 7);
  EXPECT_EQ(b.recording, "sub/b.bvh");
  EXPECT_EQ(b.body.a, "female_thin");
  EXPECT_EQ(b.scene, SceneKind::kWheelchair);
  EXPECT_EQ(b.sensor, DepthSensor::kCapsuleLegacy);
  EXPECT_EQ(b.seed, 4294967295u);
  EXPECT_EQ(b.split, DepthSplit::kValidation);
  const DepthManifestRow& c = manifest->rows[2];
  EXPECT_EQ(c.line, 8);
  EXPECT_EQ(c.scene, SceneKind::kTable);
  EXPECT_EQ(c.sensor, DepthSensor::kTof);
  EXPECT_EQ(c.seed, 17u);
}

TEST(DepthManifest, BlendsParse) {
  const auto manifest = ParseDepthManifest(std::string(kHeader) +
                                               "a.csv,male_average+female_tall@0.25,chair,tof,1,"
                                               "train\n"
                                               "b.csv,male_thin+male_heavy@1,chair,tof,1,train\n"
                                               "c.csv,male_thin+male_heavy@0.0,chair,tof,1,train\n",
                                           "dev.csv");
  ASSERT_TRUE(manifest.ok()) << manifest.error().Message();
  const BodyBlendName& a = manifest->rows[0].body;
  EXPECT_TRUE(a.is_blend());
  EXPECT_EQ(a.a, "male_average");
  EXPECT_EQ(a.b, "female_tall");
  EXPECT_NEAR(a.weight_b, 0.25, 1e-12);
  EXPECT_NEAR(manifest->rows[1].body.weight_b, 1.0, 1e-12);
  EXPECT_TRUE(manifest->rows[2].body.is_blend());
  EXPECT_NEAR(manifest->rows[2].body.weight_b, 0.0, 1e-12);
  EXPECT_EQ(FormatBodyName(a), "male_average+female_tall@0.25");
}

TEST(DepthManifest, MalformedRowsNameTheLineAndTheField) {
  ExpectRowError("a.csv,male_average,standing,kinect1,1", "expected 6 fields", "found 5");
  ExpectRowError("a.csv,male_average,standing,kinect1,1,train,x", "expected 6 fields", "found 7");
  ExpectRowError(",male_average,standing,kinect1,1,train", "field 1 (recording)", "empty");
  ExpectRowError("a.csv,,standing,kinect1,1,train", "field 2 (body)", "empty");
  ExpectRowError("a.csv,Male_Average,standing,kinect1,1,train", "field 2 (body)", "lowercase");
  ExpectRowError("a.csv,male average,standing,kinect1,1,train", "field 2 (body)", "'_'");
  ExpectRowError("a.csv,male_average@0.5,standing,kinect1,1,train", "field 2 (body)", "A+B@W");
  ExpectRowError("a.csv,male_average+female_thin,standing,kinect1,1,train", "field 2 (body)",
                 "A+B@W");
  ExpectRowError("a.csv,a+b+c@0.5,standing,kinect1,1,train", "field 2 (body)", "A+B@W");
  ExpectRowError("a.csv,+female_thin@0.5,standing,kinect1,1,train", "field 2 (body)",
                 "empty body name");
  ExpectRowError("a.csv,male_thin+male_thin@0.5,standing,kinect1,1,train", "field 2 (body)",
                 "itself");
  ExpectRowError("a.csv,male_thin+male_heavy@1.5,standing,kinect1,1,train", "field 2 (body)",
                 "not in [0, 1]");
  ExpectRowError("a.csv,male_thin+male_heavy@-0.5,standing,kinect1,1,train", "field 2 (body)",
                 "decimal");
  ExpectRowError("a.csv,male_thin+male_heavy@.5,standing,kinect1,1,train", "field 2 (body)",
                 "decimal");
  ExpectRowError("a.csv,male_thin+male_heavy@5e-1,standing,kinect1,1,train", "field 2 (body)",
                 "decimal");
  ExpectRowError("a.csv,male_thin+male_heavy@nan,standing,kinect1,1,train", "field 2 (body)",
                 "decimal");
  ExpectRowError("a.csv,male_thin+male_heavy@,standing,kinect1,1,train", "field 2 (body)",
                 "decimal");
  ExpectRowError("a.csv,male_average,sofa,kinect1,1,train", "field 3 (scene)", "sofa");
  ExpectRowError("a.csv,male_average,Standing,kinect1,1,train", "field 3 (scene)", "unknown");
  ExpectRowError("a.csv,male_average,standing,kinect2,1,train", "field 4 (sensor)", "'kinect2'");
  ExpectRowError("a.csv,male_average,standing,kinect1,,train", "field 5 (seed)", "empty");
  ExpectRowError("a.csv,male_average,standing,kinect1,-1,train", "field 5 (seed)", "unsigned");
  ExpectRowError("a.csv,male_average,standing,kinect1,+1,train", "field 5 (seed)", "unsigned");
  ExpectRowError("a.csv,male_average,standing,kinect1,0x10,train", "field 5 (seed)", "unsigned");
  ExpectRowError("a.csv,male_average,standing,kinect1,4294967296,train", "field 5 (seed)",
                 "out of range");
  ExpectRowError("a.csv,male_average,standing,kinect1,1,test", "field 6 (split)", "'test'");
}

TEST(DepthManifest, TheErrorNamesTheRowsOwnLine) {
  const Error e = ParseError(
      "# header next\n"
      "recording,body,scene,sensor,seed,split\n"
      "a.csv,male_average,standing,kinect1,1,train\n"
      "\n"
      "# a comment\n"
      "b.csv,male_average,standing,kinect1,1,tran\n");
  EXPECT_EQ(e.line, 6);
  EXPECT_EQ(e.Message().rfind("dev.csv:6: field 6 (split): unknown split 'tran'", 0), 0u)
      << e.Message();
}

TEST(DepthManifest, RefusesAWrongHeaderAndAnEmptyManifest) {
  Error e = ParseError("recording,body,scene,sensor,split,seed\na,b,standing,tof,1,train\n");
  EXPECT_EQ(e.line, 1);
  EXPECT_NE(e.reason.find("field 5 is 'split', expected 'seed'"), std::string::npos) << e.reason;
  e = ParseError("# only\nrecording,body,scene\n");
  EXPECT_EQ(e.line, 2);
  EXPECT_NE(e.reason.find("found 3 fields"), std::string::npos) << e.reason;
  e = ParseError("# nothing but comments\n\n");
  EXPECT_EQ(e.line, 2);
  EXPECT_NE(e.reason.find("no header"), std::string::npos) << e.reason;
  e = ParseError("");
  EXPECT_EQ(e.line, 1);
  e = ParseError(std::string(kHeader) + "# no rows\n");
  EXPECT_EQ(e.line, 2);
  EXPECT_NE(e.reason.find("no rows"), std::string::npos) << e.reason;
}

TEST(DepthManifest, FormatReadsBackToTheSameRows) {
  DepthManifest manifest;
  manifest.rows.push_back({0,
                           "x/a.csv",
                           {"male_average", "", 0.0},
                           SceneKind::kChair,
                           DepthSensor::kTof,
                           123u,
                           DepthSplit::kValidation});
  manifest.rows.push_back({0,
                           "b.bvh",
                           {"female_thin", "male_heavy", 0.1},
                           SceneKind::kTable,
                           DepthSensor::kCapsuleLegacy,
                           4294967295u,
                           DepthSplit::kTrain});
  const std::string text = FormatDepthManifest(manifest);
  const auto again = ParseDepthManifest(text, "again.csv");
  ASSERT_TRUE(again.ok()) << again.error().Message();
  ASSERT_EQ(again->rows.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const DepthManifestRow& want = manifest.rows[i];
    const DepthManifestRow& got = again->rows[i];
    EXPECT_EQ(got.line, static_cast<int>(i) + 2);
    EXPECT_EQ(got.recording, want.recording);
    EXPECT_EQ(got.body.a, want.body.a);
    EXPECT_EQ(got.body.b, want.body.b);
    EXPECT_EQ(got.body.weight_b,
              want.body.weight_b);  // the writer's shortest form reads back exactly
    EXPECT_EQ(got.scene, want.scene);
    EXPECT_EQ(got.sensor, want.sensor);
    EXPECT_EQ(got.seed, want.seed);
    EXPECT_EQ(got.split, want.split);
  }
  EXPECT_EQ(FormatDepthManifest(*again), text);
}

TEST(DepthManifest, ReadNamesAMissingFile) {
  const auto manifest = ReadDepthManifest("/nonexistent/dev.csv");
  ASSERT_FALSE(manifest.ok());
  EXPECT_EQ(manifest.error().file, "/nonexistent/dev.csv");
  EXPECT_NE(manifest.error().reason.find("cannot open"), std::string::npos);
}

// The subject a shared recording comes from, by its file name (../shared/data/README.md).
std::string SubjectOf(const std::string& recording) {
  for (const char* prefix : {"irds_215_", "kimore_", "uiprmd_", "wmft_s01_", "cmu_13_"}) {
    if (recording.rfind(prefix, 0) == 0) {
      if (std::string(prefix) == "uiprmd_") {
        // uiprmd_mMM_sSS_...: the subject is sSS.
        return "uiprmd_" + recording.substr(11, 3);
      }
      return prefix;
    }
  }
  return "";
}

TEST(DepthManifest, TheShippedDevSetCoversTheSharedDataAndItsSplitsShareNoSubjectOrBody) {
  const std::filesystem::path root =
      std::filesystem::path(vt::test::TestDataDir()).parent_path().parent_path();
  const auto manifest = ReadDepthManifest((root / "eval" / "depth-dev-set.csv").string());
  ASSERT_TRUE(manifest.ok()) << manifest.error().Message();

  std::map<DepthSplit, std::set<std::string>> subjects;
  std::map<DepthSplit, std::set<std::string>> bodies;
  std::map<DepthSplit, int> blends;
  std::map<SceneKind, int> scenes;
  std::set<std::string> recordings;
  for (const DepthManifestRow& row : manifest->rows) {
    const std::string subject = SubjectOf(row.recording);
    EXPECT_FALSE(subject.empty()) << row.recording;
    subjects[row.split].insert(subject);
    bodies[row.split].insert(row.body.a);
    if (row.body.is_blend()) {
      bodies[row.split].insert(row.body.b);
      ++blends[row.split];
    }
    ++scenes[row.scene];
    EXPECT_TRUE(recordings.insert(row.recording).second) << "twice: " << row.recording;
    EXPECT_TRUE(std::filesystem::is_regular_file(vt::test::SharedData(row.recording)))
        << row.recording;
    // Seated recordings are never placed standing.
    if (row.recording.rfind("wmft_", 0) == 0) {
      EXPECT_TRUE(IsSeatedScene(row.scene)) << row.recording;
    }
    // The arms-in-front scene is validation's (the training rows made the shipped model).
    if (row.scene == SceneKind::kArmsInFront) {
      EXPECT_EQ(row.split, DepthSplit::kValidation) << row.recording;
    }
  }
  // Every recording of the shared folder: 77 CSV files and the BVH (data/README.md).
  std::set<std::string> shared;
  for (const std::string& path : vt::test::SharedKinectRecordings()) {
    shared.insert(std::filesystem::path(path).filename().string());
  }
  shared.insert("cmu_13_29.bvh");
  EXPECT_EQ(shared.size(), 78u);
  EXPECT_EQ(recordings, shared);

  const auto& train_subjects = subjects[DepthSplit::kTrain];
  const auto& validation_subjects = subjects[DepthSplit::kValidation];
  EXPECT_EQ(train_subjects, (std::set<std::string>{"irds_215_", "kimore_"}));
  EXPECT_EQ(validation_subjects, (std::set<std::string>{"uiprmd_s01", "wmft_s01_", "cmu_13_"}));
  for (const std::string& s : train_subjects) EXPECT_EQ(validation_subjects.count(s), 0u) << s;
  EXPECT_EQ(bodies[DepthSplit::kTrain].size(), 6u);
  EXPECT_EQ(bodies[DepthSplit::kValidation].size(), 4u);
  for (const std::string& b : bodies[DepthSplit::kTrain]) {
    EXPECT_EQ(bodies[DepthSplit::kValidation].count(b), 0u) << b;
  }
  // Each body is one of ../shared/assets/human.
  const std::filesystem::path assets =
      std::filesystem::path(vt::test::SharedDataDir()).parent_path() / "assets" / "human";
  for (const auto& [split, names] : bodies) {
    for (const std::string& b : names) {
      EXPECT_TRUE(std::filesystem::is_regular_file(assets / (b + "_hires.glb"))) << b;
    }
  }
  EXPECT_GT(blends[DepthSplit::kTrain], 0);
  EXPECT_GT(blends[DepthSplit::kValidation], 0);
  EXPECT_GT(scenes[SceneKind::kStanding], scenes[SceneKind::kChair]);
  // Issue #19: arms in front of the body, hands toward the sensor, is a scene of its own.
  EXPECT_GE(scenes[SceneKind::kArmsInFront], 3);
}

}  // namespace
}  // namespace vt::vision
