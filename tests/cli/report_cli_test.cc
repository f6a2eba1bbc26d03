// `vtherapist report` through the real binary, on the database the daemon's main job leaves
// (vtherapistd on config/vtherapist.toml with the virtual clock): JSON, HTML, the input errors,
// and the HTML rendered by headless Chromium, its plots found in the screenshot.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_runner.h"
#include "render/png_io.h"
#include "test_support.h"

namespace vt {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::RunCli;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// One run of the daemon's main job for every test here (it takes seconds).
class CliReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::TempDir("cli_report_" + std::to_string(getpid())));
    const std::string command = vt::test::DaemonBinary() + " --config " + vt::test::ConfigDir() +
                                "/vtherapist.toml --clock virtual --max-ticks 3000 --db " + Db() +
                                " >" + (*dir_ / "daemon.out").string() + " 2>" +
                                (*dir_ / "daemon.err").string();
    daemon_status_ = std::system(command.c_str());
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(*dir_, ignored);
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override {
    ASSERT_EQ(daemon_status_, 0) << ReadFile(*dir_ / "daemon.err");
    ASSERT_TRUE(fs::exists(Db()));
  }
  static std::string Db() { return (*dir_ / "sessions.db").string(); }
  static fs::path Dir() { return *dir_; }

  static inline fs::path* dir_ = nullptr;
  static inline int daemon_status_ = -1;
};

TEST_F(CliReport, PrintsTheMainJobsSessionAsJson) {
  const auto run = RunCli("report --db " + Db() + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const json report = json::parse(run.out);
  EXPECT_EQ(report["database"], Db());
  ASSERT_EQ(report["sessions"].size(), 1u);
  const json& session = report["sessions"][0];
  EXPECT_EQ(session["status"], "completed");
  ASSERT_EQ(session["exercises"].size(), 1u);
  const json& exercise = session["exercises"][0];
  // config/vtherapist.toml prescribes five repetitions at amplitude 0.9.
  EXPECT_EQ(exercise["repetitions_prescribed"], 5);
  EXPECT_EQ(exercise["repetitions_done"], 5);
  EXPECT_DOUBLE_EQ(exercise["prescribed"]["amplitude"].get<double>(), 0.9);
  // The target comes from the shipped demonstration, which the database names.
  ASSERT_TRUE(exercise["rom_target_deg"].is_number()) << exercise["rom_target_note"];
  EXPECT_GT(exercise["rom_target_deg"].get<double>(), 45);
  for (const json& rep : exercise["repetitions"]) {
    EXPECT_TRUE(rep["metrics"]["score"].is_number());
    EXPECT_TRUE(rep["rom_target_deg"].is_number());
    EXPECT_TRUE(rep["metrics"]["rom_elevation_deg"].is_number());
  }
  EXPECT_EQ(report["summary"]["sessions"], 1);
  EXPECT_DOUBLE_EQ(report["summary"]["sessions_per_week"].get<double>(), 1);
}

TEST_F(CliReport, WritesTheHtmlReportAndSaysSoOnStandardError) {
  const std::string out = (Dir() / "report.html").string();
  const auto run = RunCli("report --db " + Db() + " --html " + out);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(run.out.empty());
  EXPECT_NE(run.err.find(out), std::string::npos);
  const std::string html = ReadFile(out);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("Score per repetition"), std::string::npos);
  EXPECT_NE(html.find("(prescribed)"), std::string::npos);  // the ROM target line
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST_F(CliReport, SelectsAPatientAndRefusesOneWithoutSessions) {
  const auto all = json::parse(RunCli("report --db " + Db() + " --json").out);
  const std::string patient = all["sessions"][0]["patient_id"];
  const auto one = RunCli("report --db " + Db() + " --patient " + patient + " --json");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(json::parse(one.out)["sessions"].size(), 1u);
  const auto none = RunCli("report --db " + Db() + " --patient nobody --json");
  EXPECT_EQ(none.status, 65);
  EXPECT_TRUE(none.out.empty());
  EXPECT_NE(none.err.find(Db()), std::string::npos) << none.err;
  EXPECT_NE(none.err.find("nobody"), std::string::npos) << none.err;
  EXPECT_NE(none.err.find(patient), std::string::npos) << none.err;  // the ones it has
}

TEST(CliReportErrors, NamesTheFileOnOneLine) {
  const auto dir = test::TempDir("cli_report_errors_" + std::to_string(getpid()));
  const std::string missing = (dir / "missing.db").string();
  auto run = RunCli("report --db " + missing + " --json");
  EXPECT_EQ(run.status, 66);
  EXPECT_NE(run.err.find(missing), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(missing));  // never created

  const std::string text = (dir / "notes.db").string();
  std::ofstream(text) << "not a database\n";
  run = RunCli("report --db " + text + " --json");
  EXPECT_EQ(run.status, 65);
  EXPECT_EQ(run.err.rfind("vtherapist: " + text + ": ", 0), 0u) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;

  run = RunCli("report --db " + text);
  EXPECT_EQ(run.status, 64) << run.err;
  run = RunCli("report --db " + text + " --json --html x.html");
  EXPECT_EQ(run.status, 64) << run.err;
  std::error_code ignored;
  fs::remove_all(dir, ignored);
}

TEST_F(CliReport, RefusesAnUnwritableOutput) {
  const auto run = RunCli("report --db " + Db() + " --html /nonexistent/dir/report.html");
  EXPECT_EQ(run.status, 73);
  EXPECT_NE(run.err.find("/nonexistent/dir/report.html"), std::string::npos) << run.err;
}

#ifdef VT_CHROMIUM

// Headless Chromium's screenshot of `html`, 1280 CSS pixels wide and `height` tall, at `png`.
bool Screenshot(const fs::path& html, const fs::path& png, int height) {
  const fs::path profile = png.parent_path() / ("chromium-profile-" + png.stem().string());
  const std::string command =
      std::string("timeout 120 ") + VT_CHROMIUM +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --hide-scrollbars --user-data-dir=" +
      profile.string() + " --window-size=1280," + std::to_string(height) +
      " --screenshot=" + png.string() + " file://" + html.string() + " >" +
      (png.parent_path() / "chromium.log").string() + " 2>&1";
  return std::system(command.c_str()) == 0 && fs::exists(png);
}

bool Near(const uint8_t* p, int r, int g, int b) {
  return std::abs(p[0] - r) <= 12 && std::abs(p[1] - g) <= 12 && std::abs(p[2] - b) <= 12;
}

// What the screenshot shows: bands of rows holding plot lines (the series' blue, #0072B2),
// and for each band whether it holds them on the left and the right half (two plots a row).
struct ScreenshotContent {
  int blue = 0;        // pixels of the first series' colour (#0072B2)
  int orange = 0;      // of the second (#D55E00): the patient's range of motion
  int header_ink = 0;  // dark pixels in the top 100 rows: the title
  int bands = 0;       // groups of rows with blue, separated by 20 rows without
  int paired_bands = 0;
};

ScreenshotContent Inspect(const render::Image& image) {
  ScreenshotContent c;
  int gap = 1000;
  bool left = false, right = false;
  auto close_band = [&] {
    if (left && right) ++c.paired_bands;
    left = right = false;
  };
  for (int y = 0; y < image.height; ++y) {
    int row_blue = 0;
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = image.Pixel(x, y);
      if (Near(p, 0x00, 0x72, 0xB2)) {
        ++row_blue;
        (x < image.width / 2 ? left : right) = true;
      }
      if (Near(p, 0xD5, 0x5E, 0x00)) ++c.orange;
      if (y < 100 && p[0] < 60 && p[1] < 60 && p[2] < 60) ++c.header_ink;
    }
    c.blue += row_blue;
    if (row_blue > 0) {
      if (gap >= 20) {
        if (c.bands > 0) close_band();
        ++c.bands;
      }
      gap = 0;
    } else {
      ++gap;
    }
  }
  if (c.bands > 0) close_band();
  return c;
}

TEST_F(CliReport, ChromiumShowsThePlotsOfTheMainJobsSession) {
  const fs::path html = Dir() / "browser.html";
  const auto run = RunCli("report --db " + Db() + " --html " + html.string());
  ASSERT_EQ(run.status, 0) << run.err;
  const fs::path png = Dir() / "browser.png";
  ASSERT_TRUE(Screenshot(html, png, 3600)) << ReadFile(Dir() / "chromium.log");
  auto image = render::ReadPng(png.string());
  ASSERT_TRUE(image.ok()) << image.error().Message();
  EXPECT_EQ(image->width, 1280);
  const ScreenshotContent c = Inspect(*image);
  EXPECT_GT(c.header_ink, 300) << "no title text";
  EXPECT_GT(c.blue, 2000);
  EXPECT_GT(c.orange, 200) << "no range-of-motion line";
  // Overview (weeks, scores) and the session's score/ROM, amplitude/hold and speed/wait rows.
  EXPECT_GE(c.bands, 4);
  EXPECT_GE(c.paired_bands, 4);
}

TEST_F(CliReport, ChromiumCheckFindsNoPlotsOnAPageWithoutThem) {
  // The same inspection on a page of text only, so the test above can tell a broken report.
  const fs::path html = Dir() / "text.html";
  std::ofstream(html) << "<!DOCTYPE html><html><body><h1>Therapy report</h1><p>No plots here."
                         "</p></body></html>";
  const fs::path png = Dir() / "text.png";
  ASSERT_TRUE(Screenshot(html, png, 800)) << ReadFile(Dir() / "chromium.log");
  auto image = render::ReadPng(png.string());
  ASSERT_TRUE(image.ok()) << image.error().Message();
  const ScreenshotContent c = Inspect(*image);
  EXPECT_GT(c.header_ink, 300);
  EXPECT_EQ(c.blue, 0);
  EXPECT_EQ(c.bands, 0);
}

#endif  // VT_CHROMIUM

}  // namespace
}  // namespace vt
