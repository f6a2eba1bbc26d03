// Record by demonstration through the real binary: `record --replay` of a real recording (IRDS)
// into the library, whose saved analysis is what `analyze` says of the saved motion and matches
// `analyze` of the recording; `record -o`; `import`; and the errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "motion/skeleton_stream_csv.h"
#include "test_support.h"

namespace vt {
namespace {

using nlohmann::json;
using test::RunCli;

const std::string kRecording = test::SharedData("irds_215_shoulder-abduction-left_05_correct.csv");

json ReadJson(const std::filesystem::path& path) {
  std::ifstream file(path);
  return json::parse(file);
}

// The analysis keys that describe the motion (not where it came from).
json Structure(json analysis) {
  for (const char* key : {"file", "source", "trim"}) analysis.erase(key);
  return analysis;
}

TEST(CliRecord, AReplayedRecordingBecomesALibraryEntry) {
  const auto library = test::TempDir("cli_record_" + std::to_string(getpid()));
  const auto run = RunCli("record --replay " + kRecording + " --name abduction --library " +
                          library.string() + " --title 'Raise your right arm to the side'");
  ASSERT_EQ(run.status, 0) << run.err;
  const json out = json::parse(run.out);
  EXPECT_EQ(out["name"], "abduction");
  EXPECT_EQ(out["arm"], "right");
  EXPECT_EQ(out["title"], "Raise your right arm to the side");
  EXPECT_EQ(out["input_frames"], 39);  // every frame of the recording was captured

  const auto folder = library / "abduction";
  const json saved = ReadJson(folder / "analysis.json");
  const auto analyzed = RunCli("analyze " + (folder / "motion.bvh").string() + " --json");
  ASSERT_EQ(analyzed.status, 0) << analyzed.err;
  EXPECT_EQ(Structure(saved), Structure(json::parse(analyzed.out)));

  // Against the recording itself: same arm, parameterizable, the same constraints over the
  // whole motion, the apices within a frame (`analyze` of a CSV counts the file's own frames,
  // with the sensor's dropped ones; the library keeps the motion at a constant rate).
  const auto original = RunCli("analyze " + kRecording + " --json");
  ASSERT_EQ(original.status, 0) << original.err;
  const json a = json::parse(original.out);
  EXPECT_EQ(saved["arm"], a["arm"]);
  EXPECT_EQ(saved["parameterizable"], a["parameterizable"]);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(saved["apex"][i].get<int>(), a["apex"][i].get<int>(), 1) << i;
  }
  EXPECT_NEAR(saved["amplitude_m"].get<double>(), a["amplitude_m"].get<double>(), 0.01);
  const auto whole_motion = [](const json& analysis) {
    std::vector<std::string> found;
    for (const auto& c : analysis["constraints"]) {
      if (c["phase"] == "all") found.push_back(c["joint"].get<std::string>() + " " +
                                               c["type"].get<std::string>());
    }
    return found;
  };
  EXPECT_FALSE(whole_motion(a).empty());
  EXPECT_EQ(whole_motion(saved), whole_motion(a));
  EXPECT_TRUE(std::filesystem::exists(folder / "exercise.toml"));
}

TEST(CliRecord, WritesTheCapturedStream) {
  const auto dir = test::TempDir("cli_record_csv_" + std::to_string(getpid()));
  const std::string out_path = (dir / "capture.csv").string();
  const auto run = RunCli("record --replay " + kRecording + " --seconds 0.5 -o " + out_path);
  ASSERT_EQ(run.status, 0) << run.err;
  auto stream = motion::ReadSkeletonStreamCsvFile(out_path);
  ASSERT_TRUE(stream.ok()) << stream.error().Message();
  EXPECT_GE(stream->times.back(), 0.5);
  EXPECT_LT(stream->times.back(), 0.6);
  EXPECT_EQ(stream->joint_names.size(), 25u);
}

TEST(CliRecord, UsageErrorsSayWhatIsMissing) {
  EXPECT_EQ(RunCli("record -o /tmp/x.csv").status, 64);
  EXPECT_EQ(RunCli("record --replay " + kRecording + " --sensor '' -o /tmp/x.csv").status, 64);
  const auto both = RunCli("record --replay " + kRecording);
  EXPECT_EQ(both.status, 64);
  EXPECT_NE(both.err.find("-o OUT.csv"), std::string::npos) << both.err;
  const auto missing = RunCli("record --sensor /nonexistent/x.oni -o /tmp/x.csv");
  EXPECT_EQ(missing.status, 66);
  EXPECT_NE(missing.err.find("/nonexistent/x.oni"), std::string::npos) << missing.err;
}

TEST(CliImport, ImportsAFileAndRefusesWhatCannotBePlayed) {
  const auto library = test::TempDir("cli_import_" + std::to_string(getpid()));
  const auto run = RunCli("import " + kRecording + " --name abduction --library " +
                          library.string());
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(json::parse(run.out)["arm"], "right");
  const auto again = RunCli("import " + kRecording + " --name abduction --library " +
                            library.string());
  EXPECT_EQ(again.status, 65);
  EXPECT_NE(again.err.find("exists"), std::string::npos) << again.err;

  const std::string unfinished = test::SharedData("irds_215_shoulder-flexion-right_06_incorrect.csv");
  const auto refused = RunCli("import " + unfinished + " --name flexion --library " +
                              library.string());
  EXPECT_EQ(refused.status, 65);
  EXPECT_NE(refused.err.find(unfinished), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("cannot be parameterized"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(library / "flexion"));
  EXPECT_EQ(RunCli("import /nonexistent.csv --name x --library " + library.string()).status, 66);
}

}  // namespace
}  // namespace vt
