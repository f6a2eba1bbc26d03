#include "config/toml_character_check.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "config/exercise_library.h"
#include "config_files.h"
#include "test_paths.h"

namespace vt::config {
namespace {

constexpr char kFile[] = "/etc/vtherapist/p.toml";

// The line of the refusal, or 0 when the text passes.
int RefusedLine(const std::string& text) {
  const auto error = CheckTomlCharacters(text, kFile);
  if (!error) return 0;
  EXPECT_EQ(error->file, kFile);
  EXPECT_FALSE(error->reason.empty());
  return error->line;
}

TEST(TomlCharacterCheck, LetsAnyUtf8ThroughInStringsAndComments) {
  EXPECT_EQ(RefusedLine("title = \"Épaule: abduction à droite\"\n"
                        "note = 'Schulter – Abduktion'\n"
                        "# Überprüft von der Therapeutin, §4\n"
                        "long = \"\"\"\n  Поднимите руку\n\"\"\"\n"
                        "raw = '''\n  手を上げる\n'''\n"),
            0);
}

TEST(TomlCharacterCheck, AllowsAByteOrderMarkAtTheStartOnly) {
  EXPECT_EQ(RefusedLine("\xEF\xBB\xBFtitle = \"x\"\n"), 0);
  EXPECT_EQ(RefusedLine("title = \"x\"\n\xEF\xBB\xBF"), 2);
}

TEST(TomlCharacterCheck, RefusesNonAsciiOutsideStringsWithItsLine) {
  EXPECT_EQ(RefusedLine("é = 1\n"), 1);
  EXPECT_EQ(RefusedLine("a = 1\nb = 2\nc = 3é\n"), 3);
  EXPECT_EQ(RefusedLine("hold_s = 0\npaper §4\n"), 2);  // what the fuzzer found
  // marzer/tomlplusplus #295: two bytes of malformed UTF-8.
  EXPECT_EQ(RefusedLine("\xcc\xaa"), 1);
}

TEST(TomlCharacterCheck, RefusesTheLineEndingBackslashCaseWithAWayOut) {
  // marzer/tomlplusplus #190: valid TOML on which toml++ 3.3 reaches unreachable code.
  const auto error = CheckTomlCharacters("s = \"\"\"\\\n\xC2\xA7\"\"\"\n", kFile);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->line, 2);
  EXPECT_NE(error->reason.find("\\uXXXX"), std::string::npos) << error->reason;
  // Spaces and blank lines between the backslash and the character change nothing.
  EXPECT_EQ(RefusedLine("s = \"\"\"a \\  \r\n\n   \t§\"\"\"\n"), 3);
  // The escape, or the character on the line before, reads fine.
  EXPECT_EQ(RefusedLine("s = \"\"\"\\\n\\u00A7\"\"\"\n"), 0);
  EXPECT_EQ(RefusedLine("s = \"\"\"§ \\\n  a\"\"\"\n"), 0);
}

TEST(TomlCharacterCheck, RefusesABackslashBeforeNonAsciiInAMultiLineString) {
  EXPECT_EQ(RefusedLine("a = 1\ns = \"\"\"x\\é\"\"\"\n"), 2);
  // In a one-line string toml++ reports the bad escape itself.
  EXPECT_EQ(RefusedLine("s = \"x\\é\"\n"), 0);
}

TEST(TomlCharacterCheck, FollowsTheGrammarThatSeparatesStringsFromTheRest) {
  // Quotes in a comment open nothing.
  EXPECT_EQ(RefusedLine("# it's \"quoted\n é = 1\n"), 2);
  // A literal string has no escapes: its backslash does not hide the closing quote.
  EXPECT_EQ(RefusedLine("path = 'C:\\'\né = 1\n"), 2);
  // An escaped quote does not close a basic string.
  EXPECT_EQ(RefusedLine("s = \"a\\\"é\"\n"), 0);
  EXPECT_EQ(RefusedLine("s = \"\"\"a\\\"\"\"é\"\"\"\n"), 0);
  // Up to two quotes before the closing delimiter belong to the string, not to a new one.
  EXPECT_EQ(RefusedLine("s = \"\"\"a\"\"\"\" é\n"), 1);
  EXPECT_EQ(RefusedLine("s = '''a''''' é\n"), 1);
  // A one-line string ends at its line (toml++ refuses it there), so the next line is bare.
  EXPECT_EQ(RefusedLine("s = \"open\né = 1\n"), 2);
  // A quote where no key or value starts opens no string: toml++ reads a number through it to
  // the number's end (what the fuzzers found: "= 10'...", "=5\"...", "=%\"...").
  EXPECT_EQ(RefusedLine("n = 10'x\xef\xbb\xaf'\n"), 1);
  EXPECT_EQ(RefusedLine("title =5\"R\xcd\x9e\"\n"), 1);
  EXPECT_EQ(RefusedLine("a = 1\nb = 1.\"é\"\n"), 2);
  EXPECT_EQ(RefusedLine("b = 1=\"é\"\n"), 1);
  EXPECT_EQ(RefusedLine("s = 'x'\na = [1, 2\"é\"]\n"), 2);
  // Nor after a value: toml++ refuses the quote there, and the check what follows it.
  EXPECT_EQ(RefusedLine("s = '''\na\n''' \"é\"\n"), 3);
  EXPECT_EQ(RefusedLine("t = { k = 1 }'é'\n"), 1);
  // A quote inside a bare value is toml++'s to refuse when nothing non-ASCII follows.
  EXPECT_EQ(RefusedLine("a = 1\nb = x\"\"\n"), 0);
  // Where a string may start, it does.
  EXPECT_EQ(RefusedLine("\"k é\" = 1\na.\"b é\".'c é' = [ \"x\",'y',\n  \"z\" ]\n"
                        "t = { \"k\" = \"é\", 'l' = '''é''' }\n[ \"tab é\" ]\n[[ 'arr é' ]]\n"),
            0);
  // Multi-line strings keep their line count.
  EXPECT_EQ(RefusedLine("s = '''\n\n'''\nx = 1 é\n"), 4);
}

// Every TOML file the product ships, and the fuzzers' valid seeds (hand-written edge cases of
// the grammar: inline tables, arrays of tables, CRLF), pass: the check refuses nothing they use.
TEST(TomlCharacterCheck, PassesEveryShippedFileAndFuzzSeed) {
  int files = 0;
  for (const std::string& folder :
       {vt::test::ConfigDir(), vt::test::ConfigDir() + "/../tests/fuzz/corpus"}) {
    for (const auto& item : std::filesystem::recursive_directory_iterator(folder)) {
      if (item.path().extension() != ".toml") continue;
      std::ifstream in(item.path(), std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      const auto error = CheckTomlCharacters(text, item.path().string());
      EXPECT_FALSE(error.has_value()) << error->Message();
      ++files;
    }
  }
  EXPECT_GE(files, 20);
}

TEST(TomlCharacterCheck, LoadersReportItAsTheFilesError) {
  const auto dir = test::ConfigTestDir();
  test::WriteFile(dir, "exercises/raise/exercise.toml",
                  "title = \"Raise\"\ndemonstration = \"d.csv\"\nnote = \"\"\"\\\n§4\"\"\"\n");
  test::WriteFile(dir, "exercises/raise/d.csv", "");
  const auto entry = LoadExerciseEntry((dir / "exercises").string(), "raise");
  ASSERT_FALSE(entry.ok());
  EXPECT_EQ(entry.error().line, 4);
  EXPECT_NE(entry.error().file.find("exercise.toml"), std::string::npos);
  EXPECT_NE(entry.error().reason.find("line-ending backslash"), std::string::npos);
}

}  // namespace
}  // namespace vt::config
