#include "config/exercise_library.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "config_files.h"
#include "test_paths.h"

namespace vt::config {
namespace {

namespace fs = std::filesystem;
using test::ConfigTestDir;
using test::FailsWith;
using test::WriteFile;

const std::string kLibrary = vt::test::ConfigDir() + "/exercises";

TEST(ExerciseLibrary, ShippedShoulderAbductionLoads) {
  const auto entry = LoadExerciseEntry(kLibrary, "shoulder-abduction-right");
  ASSERT_TRUE(entry.ok()) << entry.error().Message();
  EXPECT_EQ(entry->name, "shoulder-abduction-right");
  EXPECT_FALSE(entry->title.empty());
  const fs::path folder = (fs::path(kLibrary) / "shoulder-abduction-right").lexically_normal();
  EXPECT_EQ(entry->folder, folder.string());
  EXPECT_EQ(entry->demonstration, (folder / "demonstration.csv").string());
  EXPECT_TRUE(fs::is_regular_file(entry->demonstration));
  EXPECT_EQ(entry->correction_percent, 0.0);
}

TEST(ExerciseLibrary, EveryShippedEntryLoads) {
  int count = 0;
  for (const auto& folder : fs::directory_iterator(kLibrary)) {
    if (!folder.is_directory()) continue;
    const std::string name = folder.path().filename().string();
    SCOPED_TRACE(name);
    const auto entry = LoadExerciseEntry(kLibrary, name);
    EXPECT_TRUE(entry.ok()) << entry.error().Message();
    ++count;
  }
  EXPECT_GE(count, 1);
}

TEST(ExerciseLibrary, OptionalKeysHaveTheirDefaults) {
  const auto dir = ConfigTestDir();
  WriteFile(dir, "lib/raise/exercise.toml", "title = \"Raise\"\ndemonstration = \"d.bvh\"\n");
  WriteFile(dir, "lib/raise/d.bvh", "HIERARCHY\n");
  const auto entry = LoadExerciseEntry((dir / "lib").string(), "raise");
  ASSERT_TRUE(entry.ok()) << entry.error().Message();
  EXPECT_EQ(entry->title, "Raise");
  EXPECT_EQ(entry->correction_percent, ExerciseEntry{}.correction_percent);
  EXPECT_EQ(entry->note, "");
  EXPECT_EQ(entry->demonstration, (dir / "lib/raise/d.bvh").lexically_normal().string());
}

TEST(ExerciseLibrary, ReadsCorrectionAndNote) {
  const auto dir = ConfigTestDir();
  WriteFile(dir, "lib/raise/exercise.toml",
            "title = \"Raise\"\ndemonstration = \"sub/d.csv\"\ncorrection_percent = 60\n"
            "note = \"slowly\"\n");
  WriteFile(dir, "lib/raise/sub/d.csv", "");
  const auto entry = LoadExerciseEntry((dir / "lib").string(), "raise");
  ASSERT_TRUE(entry.ok()) << entry.error().Message();
  EXPECT_EQ(entry->correction_percent, 60.0);
  EXPECT_EQ(entry->note, "slowly");
  EXPECT_EQ(entry->demonstration, (dir / "lib/raise/sub/d.csv").lexically_normal().string());
}

TEST(ExerciseLibrary, BadEntriesNameTheirFileLineAndKey) {
  const auto dir = ConfigTestDir();
  const std::string library = (dir / "lib").string();
  WriteFile(dir, "lib/raise/demo.csv", "");
  WriteFile(dir, "lib/raise/demo.txt", "");
  struct Case {
    const char* text;
    int line;
    std::string reason;
  };
  const std::string folder = (dir / "lib/raise").lexically_normal().string();
  const Case cases[] = {
      {"demonstration = \"demo.csv\"\n", 0, "title: required key missing"},
      {"title = \"T\"\n", 0, "demonstration: required key missing"},
      {"title = \"T\"\ndemonstration = \"gone.csv\"\n", 2,
       "demonstration: \"" + folder + "/gone.csv\" does not exist"},
      {"title = \"T\"\ndemonstration = \"demo.txt\"\n", 2,
       "demonstration: expected a .bvh or .csv file"},
      {"title = \"T\"\ndemonstration = \"demo.csv\"\ncorrection_percent = 150\n", 3,
       "correction_percent: 150 is outside [0, 100]"},
      {"title = \"T\"\ndemonstration = \"demo.csv\"\nside = \"left\"\n", 3, "side: unknown key"},
      {"title = 5\ndemonstration = \"demo.csv\"\n", 1, "title: expected a string, got an integer"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const auto path = WriteFile(dir, "lib/raise/exercise.toml", c.text);
    EXPECT_TRUE(FailsWith(LoadExerciseEntry(library, "raise"), path, c.line, c.reason));
  }
}

TEST(ExerciseLibrary, MissingFolderIsNoSuchFile) {
  const auto dir = ConfigTestDir();
  const auto entry = LoadExerciseEntry(dir.string(), "nope");
  EXPECT_TRUE(FailsWith(entry, (dir / "nope/exercise.toml").string(), 0, "no such file"));
}

TEST(ExerciseLibrary, RejectsNamesThatLeaveTheLibrary) {
  std::string reason;
  EXPECT_TRUE(IsValidExerciseName("shoulder-abduction-right", &reason));
  EXPECT_FALSE(IsValidExerciseName("", &reason));
  EXPECT_FALSE(IsValidExerciseName("..", &reason));
  EXPECT_FALSE(IsValidExerciseName("../etc", &reason));
  EXPECT_FALSE(IsValidExerciseName("a\\b", &reason));
  EXPECT_FALSE(LoadExerciseEntry(kLibrary, "../exercises/shoulder-abduction-right").ok());
}

}  // namespace
}  // namespace vt::config
