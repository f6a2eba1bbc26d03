#include "motion/skeleton_stream_csv.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "motion/kinect_joints.h"
#include "test_support.h"

namespace vt::motion {
namespace {

constexpr std::string_view kFormatLine = "# format: skeleton-stream-csv 1";
// Printed precision: t with 3 decimals, positions with 4 (shared/data/README.md), so half a unit
// of the last decimal, plus slack for values whose binary form lies just off a decimal tie.
constexpr double kTimeTolerance = 5e-4 + 1e-12;
constexpr double kPositionTolerance = 5e-5 + 1e-12;

// The 19 joints of the UI-PRMD recordings, in their header order (58 fields with t).
const std::vector<std::string> kUiPrmdJoints = {
    "SpineBase", "SpineMid",   "Neck",          "Head",         "ShoulderLeft",
    "ElbowLeft", "WristLeft",  "ShoulderRight", "ElbowRight",   "WristRight",
    "HipLeft",   "KneeLeft",   "AnkleLeft",     "FootLeft",     "HipRight",
    "KneeRight", "AnkleRight", "FootRight",     "SpineShoulder"};

// A valid file built in code: format line, metadata, header for `joints`, then `frames` rows at
// 30 fps with distinct positions (joint j of frame f at (0.1 j + 0.01 f, 1 - 0.05 j, 2 + 0.001 f)).
// Line numbers: 1 format, 2 source, 3 fps, 4 header, 5.. rows.
std::vector<std::string> CsvLines(const std::vector<std::string>& joints, int frames) {
  std::vector<std::string> lines = {std::string(kFormatLine), "# source: unit test", "# fps: 30"};
  std::string header = "t";
  for (const std::string& joint : joints) {
    header += "," + joint + ".x," + joint + ".y," + joint + ".z";
  }
  lines.push_back(header);
  for (int f = 0; f < frames; ++f) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.3f", f / 30.0);
    std::string row = buffer;
    for (size_t j = 0; j < joints.size(); ++j) {
      std::snprintf(buffer, sizeof buffer, ",%.4f,%.4f,%.4f",
                    0.1 * static_cast<double>(j) + 0.01 * f, 1.0 - 0.05 * static_cast<double>(j),
                    2.0 + 0.001 * f);
      row += buffer;
    }
    lines.push_back(row);
  }
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// The default fixture: ElbowLeft and WristLeft, three frames (rows on lines 5, 6, 7).
std::vector<std::string> ArmLines() { return CsvLines({"ElbowLeft", "WristLeft"}, 3); }

// Parses `text`, expecting an error at `line`; returns its reason.
std::string ParseErrorAt(const std::string& text, int line) {
  auto result = ParseSkeletonStreamCsv(text, "fixture.csv");
  if (result.ok()) {
    ADD_FAILURE() << "parsed without error";
    return {};
  }
  EXPECT_EQ(result.error().file, "fixture.csv");
  EXPECT_EQ(result.error().line, line) << result.error().Message();
  return result.error().reason;
}

std::string ParseErrorAt(const std::vector<std::string>& lines, int line) {
  return ParseErrorAt(Join(lines), line);
}

SkeletonStream ParseOk(const std::string& text) {
  auto result = ParseSkeletonStreamCsv(text, "fixture.csv");
  EXPECT_TRUE(result.ok()) << result.error().Message();
  return result.ok() ? *result : SkeletonStream{};
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string FileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// labels.csv of shared/data: file name -> its row, by column name.
std::map<std::string, std::map<std::string, std::string>> ReadLabels() {
  std::istringstream in(ReadText(test::SharedData("labels.csv")));
  auto split = [](const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream fields_in(line);
    std::string field;
    while (std::getline(fields_in, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    return fields;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> columns = split(line);
  std::map<std::string, std::map<std::string, std::string>> labels;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> fields = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < columns.size() && i < fields.size(); ++i) row[columns[i]] = fields[i];
    labels[row["file"]] = row;
  }
  return labels;
}

// Expects `b` to equal `a` within the printed precision: t within 5e-4 s, each coordinate within
// 5e-5 m.
void ExpectSameWithinPrecision(const SkeletonStream& a, const SkeletonStream& b,
                               const std::string& what) {
  ASSERT_EQ(a.joint_names, b.joint_names) << what;
  ASSERT_EQ(a.frame_count(), b.frame_count()) << what;
  EXPECT_EQ(a.metadata, b.metadata) << what;
  EXPECT_EQ(a.tracked, b.tracked) << what;
  for (int f = 0; f < a.frame_count(); ++f) {
    ASSERT_NEAR(a.times[static_cast<size_t>(f)], b.times[static_cast<size_t>(f)], kTimeTolerance)
        << what << ", frame " << f;
    for (int j = 0; j < a.joint_count(); ++j) {
      if (!a.is_tracked(f, j)) continue;
      // Each coordinate is rounded on its own, so each is within the tolerance.
      ASSERT_LE((a.position(f, j) - b.position(f, j)).cwiseAbs().maxCoeff(), kPositionTolerance)
          << what << ", frame " << f << ", joint " << a.joint_names[static_cast<size_t>(j)];
    }
  }
}

// --- Validity: every rule of the format, with the line and the reason. ---

TEST(SkeletonStreamCsv, RejectsMissingFormatLine) {
  EXPECT_EQ(ParseErrorAt(std::string(), 1), "first line must be '# format: skeleton-stream-csv 1'");
  std::vector<std::string> lines = ArmLines();
  lines.erase(lines.begin());
  EXPECT_EQ(ParseErrorAt(lines, 1), "first line must be '# format: skeleton-stream-csv 1'");
  lines = ArmLines();
  std::swap(lines[0], lines[1]);
  EXPECT_EQ(ParseErrorAt(lines, 1), "first line must be '# format: skeleton-stream-csv 1'");
}

TEST(SkeletonStreamCsv, RejectsUnsupportedFormatVersion) {
  std::vector<std::string> lines = ArmLines();
  lines[0] = "# format: skeleton-stream-csv 2";
  EXPECT_EQ(ParseErrorAt(lines, 1), "unsupported format version '2'");
}

TEST(SkeletonStreamCsv, RejectsFileWithoutHeader) {
  EXPECT_EQ(ParseErrorAt(std::string(kFormatLine) + "\n", 1), "no header row");
  EXPECT_EQ(ParseErrorAt(std::string(kFormatLine) + "\n# fps: 30\n# units: m\n", 3),
            "no header row");
}

TEST(SkeletonStreamCsv, RejectsHeaderNotStartingWithT) {
  std::vector<std::string> lines = ArmLines();
  lines[3] = "time" + lines[3].substr(1);
  EXPECT_EQ(ParseErrorAt(lines, 4), "header must start with 't'");
  // A data row where the header should be.
  lines = ArmLines();
  lines.erase(lines.begin() + 3);
  EXPECT_EQ(ParseErrorAt(lines, 4), "header must start with 't'");
}

TEST(SkeletonStreamCsv, RejectsHeaderFieldThatIsNotJointAxis) {
  std::vector<std::string> lines = ArmLines();
  lines[3] = "t,ElbowLeft.x,ElbowLeft.q,ElbowLeft.z,WristLeft.x,WristLeft.y,WristLeft.z";
  EXPECT_EQ(ParseErrorAt(lines, 4), "header field 'ElbowLeft.q' is not <Joint>.x/.y/.z");
  lines[3] = "t,ElbowLeft,ElbowLeft.y,ElbowLeft.z,WristLeft.x,WristLeft.y,WristLeft.z";
  EXPECT_EQ(ParseErrorAt(lines, 4), "header field 'ElbowLeft' is not <Joint>.x/.y/.z");
  lines[3] = "t,ElbowLeft.x,ElbowLeft.y,ElbowLeft.z,WristLeft.x,WristLeft.y,WristLeft.z,";
  EXPECT_EQ(ParseErrorAt(lines, 4), "header field '' is not <Joint>.x/.y/.z");
}

TEST(SkeletonStreamCsv, RejectsJointNameThatIsNotKinect) {
  std::vector<std::string> lines = ArmLines();
  lines[3] = "t,LeftForeArm.x,LeftForeArm.y,LeftForeArm.z,WristLeft.x,WristLeft.y,WristLeft.z";
  EXPECT_EQ(ParseErrorAt(lines, 4),
            "header field 'LeftForeArm.x': 'LeftForeArm' is not a Kinect v2 joint name");
  // Names are case-sensitive.
  lines[3] = "t,elbowleft.x,elbowleft.y,elbowleft.z,WristLeft.x,WristLeft.y,WristLeft.z";
  EXPECT_EQ(ParseErrorAt(lines, 4),
            "header field 'elbowleft.x': 'elbowleft' is not a Kinect v2 joint name");
}

TEST(SkeletonStreamCsv, RejectsHeaderTripletsOutOfOrder) {
  std::vector<std::string> lines = ArmLines();
  lines[3] = "t,ElbowLeft.x,ElbowLeft.z,ElbowLeft.y,WristLeft.x,WristLeft.y,WristLeft.z";
  EXPECT_EQ(ParseErrorAt(lines, 4), "expected header field 'ElbowLeft.y', found 'ElbowLeft.z'");
  lines[3] = "t,ElbowLeft.x,ElbowLeft.y,WristLeft.z,WristLeft.x,WristLeft.y,WristLeft.z";
  EXPECT_EQ(ParseErrorAt(lines, 4), "expected header field 'ElbowLeft.z', found 'WristLeft.z'");
  lines[3] = "t,ElbowLeft.y,ElbowLeft.x,ElbowLeft.z";
  EXPECT_EQ(ParseErrorAt(lines, 4), "expected header field 'ElbowLeft.x', found 'ElbowLeft.y'");
  lines[3] = "t,ElbowLeft.x,ElbowLeft.y";
  EXPECT_EQ(ParseErrorAt(lines, 4), "header ends inside joint 'ElbowLeft': expected 'ElbowLeft.z'");
}

TEST(SkeletonStreamCsv, RejectsJointTwiceInHeader) {
  std::vector<std::string> lines = ArmLines();
  lines[3] = "t,ElbowLeft.x,ElbowLeft.y,ElbowLeft.z,ElbowLeft.x,ElbowLeft.y,ElbowLeft.z";
  EXPECT_EQ(ParseErrorAt(lines, 4), "joint 'ElbowLeft' appears twice in the header");
}

TEST(SkeletonStreamCsv, ReportsWrongFieldCountWithLine) {
  std::vector<std::string> lines = CsvLines(kUiPrmdJoints, 4);
  lines[6].resize(lines[6].rfind(','));  // Line 7, the third row, loses its last field.
  EXPECT_EQ(ParseErrorAt(lines, 7), "expected 58 fields, found 57");
  lines = CsvLines(kUiPrmdJoints, 4);
  lines[4] += ",0.5000";
  EXPECT_EQ(ParseErrorAt(lines, 5), "expected 58 fields, found 59");
}

TEST(SkeletonStreamCsv, ReportsBadNumberWithField) {
  std::vector<std::string> lines = ArmLines();
  lines[5] = "0.033,0.1000,abc,0.3000,0.4000,0.5000,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 6), "bad number 'abc' in field 'ElbowLeft.y'");
  // Strict: no spaces, no '+', no trailing text, no decimal comma.
  lines[5] = "0.033,0.1000,0.2000,0.3000,0.4000,0.5000, 0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 6), "bad number ' 0.6000' in field 'WristLeft.z'");
  lines[5] = "0.033,+0.1000,0.2000,0.3000,0.4000,0.5000,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 6), "bad number '+0.1000' in field 'ElbowLeft.x'");
  lines[5] = "0.033,0.1000,0.2000,0.3000m,0.4000,0.5000,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 6), "bad number '0.3000m' in field 'ElbowLeft.z'");
  lines[5] = "0x1p3,0.1000,0.2000,0.3000,0.4000,0.5000,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 6), "bad number '0x1p3' in field 't'");
  lines[5] = ",0.1000,0.2000,0.3000,0.4000,0.5000,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 6), "field 't' is empty");
}

TEST(SkeletonStreamCsv, RejectsNonFiniteNumbers) {
  std::vector<std::string> lines = ArmLines();
  for (const std::string text : {"nan", "NaN", "-nan", "inf", "-inf", "infinity"}) {
    lines[6] = "0.067,0.1000,0.2000,0.3000,0.4000," + text + ",0.6000";
    EXPECT_EQ(ParseErrorAt(lines, 7), "non-finite number '" + text + "' in field 'WristLeft.y'");
  }
  lines[6] = "inf,0.1000,0.2000,0.3000,0.4000,0.5000,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 7), "non-finite number 'inf' in field 't'");
  lines[6] = "0.067,1e999,0.2000,0.3000,0.4000,0.5000,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 7), "number '1e999' is out of range in field 'ElbowLeft.x'");
}

TEST(SkeletonStreamCsv, RejectsPartlyEmptyJoint) {
  std::vector<std::string> lines = ArmLines();
  lines[4] = "0.000,0.1000,,0.3000,0.4000,0.5000,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 5),
            "joint 'ElbowLeft' is partly empty (all three fields must be numbers or all empty)");
  lines[4] = "0.000,0.1000,0.2000,0.3000,,,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 5),
            "joint 'WristLeft' is partly empty (all three fields must be numbers or all empty)");
}

TEST(SkeletonStreamCsv, RejectsTimeThatDoesNotIncrease) {
  std::vector<std::string> lines = CsvLines({"ElbowLeft"}, 6);
  lines[9] = "0.100,0.5000,0.6000,0.7000";  // Line 10, after 0.133 on line 9.
  EXPECT_EQ(ParseErrorAt(lines, 10), "t must increase: 0.100 after 0.133");
  lines = CsvLines({"ElbowLeft"}, 6);
  lines[5] = "0.000,0.5000,0.6000,0.7000";  // Equal to the first row's t.
  EXPECT_EQ(ParseErrorAt(lines, 6), "t must increase: 0.000 after 0.000");
}

TEST(SkeletonStreamCsv, RejectsCommentAfterHeader) {
  std::vector<std::string> lines = ArmLines();
  lines.insert(lines.begin() + 4, "# note: too late");
  EXPECT_EQ(ParseErrorAt(lines, 5), "comment lines must come before the header");
  lines = ArmLines();
  lines.push_back("# end");
  EXPECT_EQ(ParseErrorAt(lines, 8), "comment lines must come before the header");
}

TEST(SkeletonStreamCsv, RejectsEmptyLineExceptAtTheEnd) {
  const std::string reason =
      "empty line in the middle of the file (only the end may have empty lines)";
  std::vector<std::string> lines = ArmLines();
  lines.insert(lines.begin() + 5, "");  // Line 6, between the first and second rows.
  EXPECT_EQ(ParseErrorAt(lines, 6), reason);
  lines = ArmLines();
  lines.insert(lines.begin() + 2, "");  // Line 3, among the comments.
  EXPECT_EQ(ParseErrorAt(lines, 3), reason);
  lines = ArmLines();
  lines.insert(lines.begin() + 6, "  \r");  // Blank counts as empty.
  lines.insert(lines.begin() + 6, "");
  EXPECT_EQ(ParseErrorAt(lines, 7), reason);
}

TEST(SkeletonStreamCsv, ReportsErrorInLastOfManyRows) {
  std::vector<std::string> lines = CsvLines({"ElbowLeft"}, 100);
  lines.back() = "9.000,0.1000,x,0.3000";
  EXPECT_EQ(ParseErrorAt(lines, 104), "bad number 'x' in field 'ElbowLeft.y'");
}

TEST(SkeletonStreamCsv, ErrorMessageIsFileLineReason) {
  std::vector<std::string> lines = ArmLines();
  lines[5] = "0.033,0.1000,abc,0.3000,0.4000,0.5000,0.6000";
  auto result = ParseSkeletonStreamCsv(Join(lines), "recordings/arm.csv");
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().Message(),
            "recordings/arm.csv:6: bad number 'abc' in field 'ElbowLeft.y'");
}

TEST(SkeletonStreamCsv, QuotesLongFieldsShortened) {
  std::vector<std::string> lines = ArmLines();
  lines[4] = "0.000," + std::string(100, '7') + "x,0.2000,0.3000,0.4000,0.5000,0.6000";
  EXPECT_EQ(ParseErrorAt(lines, 5),
            "bad number '" + std::string(40, '7') + "...' in field 'ElbowLeft.x'");
}

// --- Reading ---

TEST(SkeletonStreamCsv, ReadsJointsTimesPositionsAndMetadata) {
  const SkeletonStream s = ParseOk(Join(ArmLines()));
  EXPECT_EQ(s.joint_names, (std::vector<std::string>{"ElbowLeft", "WristLeft"}));
  ASSERT_EQ(s.frame_count(), 3);
  ASSERT_EQ(s.positions.size(), 6u);
  ASSERT_EQ(s.tracked.size(), 6u);
  EXPECT_DOUBLE_EQ(s.times[0], 0.0);
  EXPECT_DOUBLE_EQ(s.times[1], 0.033);
  EXPECT_DOUBLE_EQ(s.times[2], 0.067);
  EXPECT_EQ(s.position(2, 1), Eigen::Vector3d(0.12, 0.95, 2.002));
  EXPECT_EQ(s.position(0, 0), Eigen::Vector3d(0.0, 1.0, 2.0));
  EXPECT_TRUE(s.is_tracked(2, 1));
  EXPECT_EQ(s.JointIndex("WristLeft"), 1);
  using Entry = std::pair<std::string, std::string>;
  EXPECT_EQ(s.metadata, (std::vector<Entry>{{"source", "unit test"}, {"fps", "30"}}));
}

TEST(SkeletonStreamCsv, ReadsUntrackedJointAsNotTracked) {
  std::vector<std::string> lines = ArmLines();
  lines[5] = "0.033,,,,0.4100,0.5100,0.6100";
  const SkeletonStream s = ParseOk(Join(lines));
  ASSERT_EQ(s.frame_count(), 3);
  EXPECT_FALSE(s.is_tracked(1, 0));
  EXPECT_EQ(s.tracked[2], 0);
  EXPECT_TRUE(s.is_tracked(1, 1));
  EXPECT_TRUE(s.is_tracked(0, 0));
  EXPECT_EQ(s.position(1, 1), Eigen::Vector3d(0.41, 0.51, 0.61));
}

TEST(SkeletonStreamCsv, KeepsKeyValueCommentsInOrder) {
  const std::string text = std::string(kFormatLine) +
                           "\n"
                           "# source: KIMORE, repo @ c8116f2 : file.csv\n"
                           "# a comment without a key\n"
                           "#\n"
                           "#   spaced key  :   spaced value  \n"
                           "#time: t = index / 30\n"
                           "# note:\n"
                           "# : no key\n"
                           "# fps: 30\n"
                           "t,Head.x,Head.y,Head.z\n";
  const SkeletonStream s = ParseOk(text);
  using Entry = std::pair<std::string, std::string>;
  EXPECT_EQ(s.metadata, (std::vector<Entry>{{"source", "KIMORE, repo @ c8116f2 : file.csv"},
                                            {"spaced key", "spaced value"},
                                            {"time", "t = index / 30"},
                                            {"note", ""},
                                            {"fps", "30"}}));
  EXPECT_EQ(s.Metadata("time"), "t = index / 30");
  EXPECT_EQ(s.Metadata("format"), "");
  EXPECT_EQ(s.frame_count(), 0);
  EXPECT_EQ(s.joint_names, std::vector<std::string>{"Head"});
}

TEST(SkeletonStreamCsv, AcceptsCrlfBomTrailingEmptyLinesAndNoFinalNewline) {
  const SkeletonStream reference = ParseOk(Join(ArmLines()));
  std::string crlf;
  for (const std::string& line : ArmLines()) crlf += line + "\r\n";
  ExpectSameWithinPrecision(reference, ParseOk(crlf), "CRLF");
  ExpectSameWithinPrecision(reference, ParseOk("\xEF\xBB\xBF" + Join(ArmLines())), "BOM");
  ExpectSameWithinPrecision(reference, ParseOk(Join(ArmLines()) + "\n\n  \n\r\n"), "empty lines");
  std::string unterminated = Join(ArmLines());
  unterminated.pop_back();
  ExpectSameWithinPrecision(reference, ParseOk(unterminated), "no final newline");
}

TEST(SkeletonStreamCsv, AcceptsAnySubsetOfJointsInAnyOrder) {
  const SkeletonStream s = ParseOk(Join(CsvLines({"ThumbRight", "SpineBase"}, 2)));
  EXPECT_EQ(s.joint_names, (std::vector<std::string>{"ThumbRight", "SpineBase"}));
  EXPECT_EQ(s.frame_count(), 2);
  const SkeletonStream all = ParseOk(Join(
      CsvLines(std::vector<std::string>(kKinectJointNames.begin(), kKinectJointNames.end()), 2)));
  EXPECT_EQ(all.joint_count(), 25);
}

TEST(SkeletonStreamCsv, ReadFileNamesThePath) {
  const std::string missing = (test::TempDir("csv_missing") / "absent.csv").string();
  auto result = ReadSkeletonStreamCsvFile(missing);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().file, missing);
  EXPECT_EQ(result.error().line, 0);
  EXPECT_NE(result.error().reason.find("cannot open"), std::string::npos);
}

// Deterministic pseudo-random numbers for the fixtures below.
class Lcg {
 public:
  explicit Lcg(uint32_t seed) : state_(seed) {}
  uint32_t Next() {
    state_ = state_ * 1664525u + 1013904223u;
    return state_ >> 8;
  }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(Next()) / static_cast<double>(1u << 24);
  }

 private:
  uint32_t state_;
};

TEST(SkeletonStreamCsv, ParsesNumbersToTheSameDoubleAsFromChars) {
  // Decimals of 1 to 18 digits (the reader's direct path covers up to 15), with and without a
  // sign, and a few other forms std::from_chars accepts.
  std::vector<std::string> texts = {"0.0",
                                    "-0.0000",
                                    "1e-5",
                                    "-2.5E+2",
                                    "0.1e1",
                                    "12",
                                    "-7",
                                    "00.50",
                                    "9007199254740993.0",
                                    "0.30000000000000004",
                                    "123456789012.345",
                                    "1234567890123.4567"};
  Lcg random(7);
  for (int i = 0; i < 3000; ++i) {
    const int integer_digits = 1 + static_cast<int>(random.Next() % 9);
    const int fraction_digits = 1 + static_cast<int>(random.Next() % 9);
    std::string text = random.Next() % 2 == 0 ? "-" : "";
    for (int d = 0; d < integer_digits; ++d) text += static_cast<char>('0' + random.Next() % 10);
    text += '.';
    for (int d = 0; d < fraction_digits; ++d) text += static_cast<char>('0' + random.Next() % 10);
    texts.push_back(text);
  }
  std::vector<std::string> lines = CsvLines({"Head"}, 0);
  for (size_t i = 0; i < texts.size(); ++i) {
    lines.push_back(std::to_string(i) + "," + texts[i] + "," + texts[i] + ",0.5");
  }
  const SkeletonStream s = ParseOk(Join(lines));
  ASSERT_EQ(s.frame_count(), static_cast<int>(texts.size()));
  for (size_t i = 0; i < texts.size(); ++i) {
    double expected = 0.0;
    std::from_chars(texts[i].data(), texts[i].data() + texts[i].size(), expected);
    const double x = s.position(static_cast<int>(i), 0).x();
    EXPECT_EQ(std::memcmp(&x, &expected, sizeof x), 0)
        << texts[i] << ": " << x << " vs " << expected;
  }
}

TEST(SkeletonStreamCsv, ReadingDirectoryFailsWithPath) {
  const std::string dir = test::TempDir("csv_directory").string();
  auto result = ReadSkeletonStreamCsvFile(dir);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().file, dir);
  EXPECT_EQ(result.error().line, 0);
  EXPECT_EQ(result.error().reason, "cannot read: Is a directory");
}

// --- Writing ---

TEST(SkeletonStreamCsv, WritesNumbersRoundedLikeToChars) {
  // Random values of the format's range, values near and at decimal ties, and large values.
  std::vector<double> values = {0.00005,   -0.00005,  0.00015,    0.12345, 1.00005,
                                2.5e-5,    4.9999e-5, -4.9999e-5, 0.99995, 9.99995,
                                123.45675, 1e6,       -1e7,       1e15,    5e-324};
  Lcg random(11);
  for (int i = 0; i < 5000; ++i) values.push_back(random.Uniform(-5.0, 5.0));
  for (int i = 0; i < 1000; ++i) {
    // On or next to a multiple of 0.00005, where rounding to 4 decimals is decided.
    const double tie = static_cast<double>(random.Next() % 200000) * 0.00005 - 5.0;
    values.push_back(tie);
    values.push_back(std::nextafter(tie, 10.0));
    values.push_back(std::nextafter(tie, -10.0));
  }
  SkeletonStream s;
  s.joint_names = {"Head"};
  for (size_t i = 0; i < values.size(); ++i) {
    s.AppendFrame(static_cast<double>(i), {{values[i], 0.0, 0.0}}, {1});
  }
  std::istringstream text(FormatSkeletonStreamCsv(s));
  std::string line;
  while (std::getline(text, line) && line.rfind("t,", 0) != 0) {
  }
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_TRUE(std::getline(text, line));
    char buffer[400];
    const auto [end, ec] =
        std::to_chars(buffer, buffer + sizeof buffer, values[i], std::chars_format::fixed, 4);
    ASSERT_EQ(ec, std::errc());
    std::string expected(buffer, end);
    if (expected.find_first_not_of("-0.") == std::string::npos) expected = "0.0000";
    const size_t x_begin = line.find(',') + 1;
    EXPECT_EQ(line.substr(x_begin, line.find(',', x_begin) - x_begin), expected)
        << "value " << values[i];
  }
}

SkeletonStream ArmStream() {
  SkeletonStream s;
  s.joint_names = {"ElbowLeft", "WristLeft"};
  s.metadata = {{"source", "unit test"}, {"fps", "30"}};
  s.AppendFrame(0.0, {{0.1, -0.2, 2.0}, {0.123456, 1.0, -0.00001}}, {1, 1});
  s.AppendFrame(1.0 / 30.0, {{0.0, 0.0, 0.0}, {-1.5, 2.25, 3.0}}, {0, 1});
  return s;
}

TEST(SkeletonStreamCsv, WritesFormatLineMetadataHeaderAndFixedDecimals) {
  EXPECT_EQ(FormatSkeletonStreamCsv(ArmStream()),
            "# format: skeleton-stream-csv 1\n"
            "# source: unit test\n"
            "# fps: 30\n"
            "t,ElbowLeft.x,ElbowLeft.y,ElbowLeft.z,WristLeft.x,WristLeft.y,WristLeft.z\n"
            "0.000,0.1000,-0.2000,2.0000,0.1235,1.0000,0.0000\n"
            "0.033,,,,-1.5000,2.2500,3.0000\n");
}

TEST(SkeletonStreamCsv, WritesUntrackedAndNonFiniteJointsAsEmptyFields) {
  SkeletonStream s = ArmStream();
  s.positions[1].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string text = FormatSkeletonStreamCsv(s);
  EXPECT_NE(text.find("\n0.000,0.1000,-0.2000,2.0000,,,\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n0.033,,,,-1.5000"), std::string::npos) << text;
  const SkeletonStream back = ParseOk(text);
  EXPECT_EQ(back.tracked, (std::vector<uint8_t>{1, 0, 0, 1}));
}

TEST(SkeletonStreamCsv, WriterKeepsEveryValueOnItsLine) {
  SkeletonStream s = ArmStream();
  s.metadata = {{"note", "two\nlines"}, {"format", "ignored"}};
  const std::string text = FormatSkeletonStreamCsv(s);
  EXPECT_EQ(text.substr(0, text.find("t,")),
            "# format: skeleton-stream-csv 1\n"
            "# note: two lines\n");
}

TEST(SkeletonStreamCsv, RoundTripIsEqualWithinPrintedPrecision) {
  SkeletonStream s;
  s.joint_names = {"SpineBase", "HandTipLeft", "ThumbRight"};
  s.metadata = {{"source", "round trip"}, {"fps", "29.97"}, {"note", "a: b: c"}};
  Lcg random(12345);
  auto uniform = [&random] { return random.Uniform(-2.0, 2.0); };
  for (int f = 0; f < 200; ++f) {
    std::vector<Eigen::Vector3d> p;
    std::vector<uint8_t> t;
    for (int j = 0; j < 3; ++j) {
      p.emplace_back(uniform(), uniform(), uniform());
      t.push_back(static_cast<uint8_t>((f + j) % 7 != 0));
    }
    s.AppendFrame(f * 0.0337 + 0.0001 * (f % 3), p, t);
  }
  const SkeletonStream back = ParseOk(FormatSkeletonStreamCsv(s));
  ExpectSameWithinPrecision(s, back, "round trip");
  // Formatting what was read reproduces the text exactly.
  EXPECT_EQ(FormatSkeletonStreamCsv(back), FormatSkeletonStreamCsv(s));
}

TEST(SkeletonStreamCsv, WritesFileAndReadsItBack) {
  const std::string path = (test::TempDir("csv_write") / "arm.csv").string();
  auto written = WriteSkeletonStreamCsvFile(path, ArmStream());
  ASSERT_TRUE(written.ok()) << written.error().Message();
  EXPECT_EQ(ReadText(path), FormatSkeletonStreamCsv(ArmStream()));
  auto read = ReadSkeletonStreamCsvFile(path);
  ASSERT_TRUE(read.ok()) << read.error().Message();
  ExpectSameWithinPrecision(ArmStream(), *read, path);
}

TEST(SkeletonStreamCsv, WriteErrorNamesThePath) {
  const std::string path = (test::TempDir("csv_write_error") / "no_such_dir" / "arm.csv").string();
  auto written = WriteSkeletonStreamCsvFile(path, ArmStream());
  ASSERT_FALSE(written.ok());
  EXPECT_EQ(written.error().file, path);
  EXPECT_NE(written.error().Message().find(path + ": cannot open for writing"), std::string::npos)
      << written.error().Message();
}

// --- The real recordings (shared/data) ---

TEST(SkeletonStreamCsv, ParsesEveryRealRecordingWithLabelledFrameCount) {
  const auto labels = ReadLabels();
  const std::vector<std::string> files = test::SharedKinectRecordings();
  ASSERT_FALSE(files.empty());
  EXPECT_EQ(files.size(), labels.size()) << "labels.csv has one row per recording";
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    auto result = ReadSkeletonStreamCsvFile(path);
    ASSERT_TRUE(result.ok()) << result.error().Message();
    const SkeletonStream& s = *result;
    const auto label = labels.find(FileName(path));
    ASSERT_NE(label, labels.end()) << "not in labels.csv";
    EXPECT_EQ(s.frame_count(), std::stoi(label->second.at("frames")));
    EXPECT_EQ(s.Metadata("fps"), label->second.at("fps"));
    EXPECT_DOUBLE_EQ(s.NominalFps(), std::stod(label->second.at("fps")));
    EXPECT_FALSE(s.Metadata("source").empty());
    EXPECT_EQ(s.Metadata("units"), "m");
    EXPECT_TRUE(s.joint_count() == 19 || s.joint_count() == 25) << s.joint_count();
    EXPECT_EQ(s.positions.size(), static_cast<size_t>(s.frame_count() * s.joint_count()));
    EXPECT_DOUBLE_EQ(s.times.front(), 0.0);
  }
}

TEST(SkeletonStreamCsv, RoundTripsEveryRealRecording) {
  for (const std::string& path : test::SharedKinectRecordings()) {
    SCOPED_TRACE(path);
    auto original = ReadSkeletonStreamCsvFile(path);
    ASSERT_TRUE(original.ok()) << original.error().Message();
    const std::string text = FormatSkeletonStreamCsv(*original);
    auto back = ParseSkeletonStreamCsv(text, FileName(path));
    ASSERT_TRUE(back.ok()) << back.error().Message();
    ExpectSameWithinPrecision(*original, *back, path);
    // The recordings are written with the same precision, so the text comes back unchanged.
    EXPECT_EQ(text, ReadText(path));
  }
}

TEST(SkeletonStreamCsv, ReadsKinectV2RecordingInJointTypeOrder) {
  auto result = ReadSkeletonStreamCsvFile(test::SharedData("kimore_es1_p1.csv"));
  ASSERT_TRUE(result.ok()) << result.error().Message();
  ASSERT_EQ(result->joint_count(), 25);
  for (size_t j = 0; j < kKinectJointNames.size(); ++j) {
    EXPECT_EQ(result->joint_names[j], kKinectJointNames[j]);
  }
  EXPECT_EQ(result->frame_count(), 505);
  // README: the person's right shoulder is on the sensor's left (larger x).
  const int left = result->JointIndex("ShoulderLeft");
  const int right = result->JointIndex("ShoulderRight");
  for (int f = 0; f < result->frame_count(); ++f) {
    ASSERT_GT(result->position(f, right).x(), result->position(f, left).x()) << "frame " << f;
  }
}

// --- SkeletonStream::NominalFps ---

TEST(SkeletonStream, NominalFpsComesFromFpsMetadata) {
  std::vector<std::string> lines = CsvLines({"Head"}, 5);  // Rows 1/30 s apart.
  lines[2] = "# fps: 15";
  EXPECT_DOUBLE_EQ(ParseOk(Join(lines)).NominalFps(), 15.0);
}

TEST(SkeletonStream, NominalFpsFallsBackToMedianInterval) {
  std::vector<std::string> lines = CsvLines({"Head"}, 0);
  lines.erase(lines.begin() + 2);  // No fps line.
  for (const char* row : {"0.000", "0.040", "0.080", "0.200", "0.240"}) {
    lines.push_back(std::string(row) + ",0.1000,0.2000,0.3000");
  }
  const SkeletonStream s = ParseOk(Join(lines));
  EXPECT_EQ(s.Metadata("fps"), "");
  EXPECT_NEAR(s.NominalFps(), 25.0, 1e-9);  // Intervals 40, 40, 120, 40 ms.
  // A non-positive fps is ignored.
  lines.insert(lines.begin() + 2, "# fps: 0");
  EXPECT_NEAR(ParseOk(Join(lines)).NominalFps(), 25.0, 1e-9);
}

TEST(SkeletonStream, NominalFpsIs30WithoutFpsOrFrames) {
  EXPECT_DOUBLE_EQ(ParseOk(std::string(kFormatLine) + "\nt,Head.x,Head.y,Head.z\n").NominalFps(),
                   30.0);
}

// --- Kinect v2 joint names and bone tree ---

TEST(KinectJoints, NamesAreInJointTypeOrder) {
  EXPECT_EQ(kKinectJointNames[0], "SpineBase");
  EXPECT_EQ(kKinectJointNames[3], "Head");
  EXPECT_EQ(kKinectJointNames[11], "HandRight");
  EXPECT_EQ(kKinectJointNames[20], "SpineShoulder");
  EXPECT_EQ(kKinectJointNames[24], "ThumbRight");
  for (size_t i = 0; i < kKinectJointNames.size(); ++i) {
    EXPECT_EQ(KinectJointIndex(kKinectJointNames[i]), static_cast<int>(i));
  }
  EXPECT_EQ(KinectJointIndex("Hips"), -1);
  EXPECT_EQ(KinectJointIndex("spinebase"), -1);
  EXPECT_EQ(KinectJointIndex(""), -1);
}

TEST(KinectJoints, ParentsFollowTheKinectBoneList) {
  const std::map<std::string_view, std::string_view> expected = {
      {"SpineBase", ""},
      {"SpineMid", "SpineBase"},
      {"SpineShoulder", "SpineMid"},
      {"Neck", "SpineShoulder"},
      {"Head", "Neck"},
      {"ShoulderLeft", "SpineShoulder"},
      {"ElbowLeft", "ShoulderLeft"},
      {"WristLeft", "ElbowLeft"},
      {"HandLeft", "WristLeft"},
      {"HandTipLeft", "HandLeft"},
      {"ThumbLeft", "WristLeft"},
      {"ShoulderRight", "SpineShoulder"},
      {"ElbowRight", "ShoulderRight"},
      {"WristRight", "ElbowRight"},
      {"HandRight", "WristRight"},
      {"HandTipRight", "HandRight"},
      {"ThumbRight", "WristRight"},
      {"HipLeft", "SpineBase"},
      {"KneeLeft", "HipLeft"},
      {"AnkleLeft", "KneeLeft"},
      {"FootLeft", "AnkleLeft"},
      {"HipRight", "SpineBase"},
      {"KneeRight", "HipRight"},
      {"AnkleRight", "KneeRight"},
      {"FootRight", "AnkleRight"},
  };
  ASSERT_EQ(expected.size(), kKinectJointNames.size());
  for (const auto& [joint, parent] : expected) EXPECT_EQ(KinectJointParent(joint), parent) << joint;
  EXPECT_EQ(KinectJointParent("Hips"), "");
}

TEST(KinectJoints, EveryJointReachesSpineBase) {
  for (const std::string_view name : kKinectJointNames) {
    std::string_view joint = name;
    int steps = 0;
    while (!KinectJointParent(joint).empty() && steps < 25) {
      joint = KinectJointParent(joint);
      ++steps;
    }
    EXPECT_EQ(joint, "SpineBase") << name;
  }
}

}  // namespace
}  // namespace vt::motion
