#include "daemon/report/report_html.h"

#include <gtest/gtest.h>

#include <cmath>

#include "report_fixture.h"

namespace vt::daemon::report {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

ReportData Sample() {
  ReportData data;
  data.db_path = "/var/lib/vtherapist/sessions.db";
  data.patient_filter = "p1";
  data.schema_version = 2;
  for (const char* started : {"2024-05-01T09:30:00+02:00", "2024-05-09T09:30:00+02:00"}) {
    SessionReport s;
    s.session.id = 1;
    s.session.record = {"p1", "Shoulder <abduction>", started, ClockKind::kMonotonic, "cfg"};
    s.session.end = SessionEnd{started, SessionStatus::kCompleted, "3 of 3 repetitions"};
    ExerciseReport exercise;
    exercise.record.name = "Abduction & raise";
    exercise.record.prescription = {0.9, 2, 3, 1, 3};
    exercise.record.target_rom_deg = 88;
    for (int i = 0; i < 3; ++i) {
      RepetitionReport rep;
      rep.record = test::MakeRepetition(1, i, 0.9 - 0.05 * i, 60 + 10 * i, i == 1);
      rep.record.metrics.checks = {{"ElbowRight", "point", "ShoulderRight", 0.09, i == 1 ? 1.5 : 0,
                                    i == 1, "Keep your <elbow> straight"}};
      rep.record.metrics.target_rom_deg = 88 - 3 * i;
      exercise.repetitions.push_back(rep);
    }
    s.exercises.push_back(exercise);
    s.events.push_back({1, {1, 2.5, "button", "start <pressed>"}});
    data.sessions.push_back(s);
  }
  return data;
}

TEST(ReportHtml, IsOneSelfContainedPageWithoutScriptOrExternalResources) {
  const std::string html = ReportHtml(Sample(), "2024-06-01T12:00:00+00:00");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  // The only URL is the SVG namespace, which names and loads nothing.
  EXPECT_EQ(Count(html, "http"), Count(html, "xmlns=\"http://www.w3.org/2000/svg\""));
}

TEST(ReportHtml, PrintsAPagePerSession) {
  const std::string html = ReportHtml(Sample(), "now");
  EXPECT_NE(html.find("@media print"), std::string::npos);
  EXPECT_NE(html.find(".session { break-before: page; }"), std::string::npos);
  EXPECT_EQ(Count(html, "<section class=\"session\">"), 2);
}

TEST(ReportHtml, ShowsThePlotsOfEveryExerciseAndTheOverview) {
  const std::string html = ReportHtml(Sample(), "now");
  // Per exercise: score, ROM, amplitude, hold, speed, wait; overview: weeks and scores.
  EXPECT_EQ(Count(html, "<svg "), 2 * 6 + 2);
  for (const char* title :
       {"Score per repetition", "Range of motion per repetition", "Amplitude per repetition",
        "Hold per repetition", "Speed per repetition", "Wait per repetition", "Sessions per week",
        "Mean score per session"}) {
    EXPECT_NE(html.find(std::string("<title>") + title), std::string::npos) << title;
  }
  EXPECT_NE(html.find("target 88 deg (prescribed)"), std::string::npos);
  EXPECT_NE(html.find(">2024-W18<"), std::string::npos);
  EXPECT_NE(html.find(">2024-W19<"), std::string::npos);
  EXPECT_NE(html.find("3 done of 3 prescribed"), std::string::npos);
  EXPECT_NE(html.find("1.0 sessions per week over 2 ISO week(s)"), std::string::npos);
}

TEST(ReportHtml, ListsWarningsAndAdaptationsPerRepetitionEscaped) {
  const std::string html = ReportHtml(Sample(), "now");
  EXPECT_EQ(Count(html, "Keep your &lt;elbow&gt; straight"), 2);  // one per session
  EXPECT_NE(html.find("amplitude 0.9 -&gt; 0.85: apex missed by 9 cm"), std::string::npos);
  EXPECT_NE(html.find("Shoulder &lt;abduction&gt;"), std::string::npos);
  EXPECT_NE(html.find("Abduction &amp; raise"), std::string::npos);
  EXPECT_NE(html.find("start &lt;pressed&gt;"), std::string::npos);
  EXPECT_EQ(html.find("<elbow>"), std::string::npos);
  EXPECT_EQ(html.find("<abduction>"), std::string::npos);
}

TEST(ReportHtml, SaysWhenTheRangeOfMotionTargetIsUnavailable) {
  ReportData data = Sample();
  for (SessionReport& s : data.sessions) {
    s.exercises[0].record.target_rom_deg = std::nan("");
    s.exercises[0].rom_target_note = "target range of motion unavailable: /x.csv: missing";
    for (RepetitionReport& rep : s.exercises[0].repetitions) {
      rep.record.metrics.target_rom_deg = std::nan("");
    }
  }
  const std::string html = ReportHtml(data, "now");
  EXPECT_EQ(Count(html, "The range-of-motion target is not shown"), 2);
  EXPECT_NE(html.find("/x.csv: missing"), std::string::npos);
  EXPECT_EQ(html.find("(prescribed)"), std::string::npos);  // no invented target line
}

TEST(ReportHtml, SaysWhenThereIsNoSession) {
  ReportData data;
  data.patient_filter = "nobody";
  const std::string html = ReportHtml(data, "now");
  EXPECT_NE(html.find("No session is stored for patient nobody."), std::string::npos);
  EXPECT_EQ(html.find("<svg"), std::string::npos);
}

}  // namespace
}  // namespace vt::daemon::report
