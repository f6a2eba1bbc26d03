// What the kiosk shows in each session state, as scenes (no GL): the status screens, and the
// exercise screen with both figures, the repetition count, the score and, for a patient who
// bends the elbow, the reminder and the highlighted joint.
#include "daemon/core/screen_scene.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "config/patient_profile_file.h"
#include "session_fixture.h"
#include "test_paths.h"

namespace vt::daemon {
namespace {

class ScreenSceneTest : public SessionTest {
 protected:
  render::Scene Screen() const {
    PatientView patient;
    if (!frame_.positions.empty()) {
      patient.joint_names = source_->joint_names();
      patient.positions = frame_.positions;
      patient.tracked = frame_.tracked;
    }
    return BuildScreenScene(*session_, patient, render::FigureLayout::kSideBySide, 16.0 / 9.0);
  }
};

bool HasText(const render::Scene& scene, std::string_view text) {
  return std::any_of(scene.texts.begin(), scene.texts.end(),
                     [&](const render::TextDrawable& t) { return t.text == text; });
}

bool HasTextStartingWith(const render::Scene& scene, std::string_view prefix) {
  return std::any_of(scene.texts.begin(), scene.texts.end(), [&](const render::TextDrawable& t) {
    return t.text.rfind(prefix, 0) == 0;
  });
}

TEST_F(ScreenSceneTest, EachStateHasItsScreen) {
  Run(0.5);
  render::Scene idle = Screen();
  EXPECT_TRUE(HasText(idle, "Press START"));
  EXPECT_TRUE(idle.figures.empty());

  Tick({Press(hal::Button::kStart)});
  render::Scene countdown = Screen();
  EXPECT_TRUE(HasText(countdown, "Get ready: 3"));
  ASSERT_FALSE(countdown.figures.empty());
  EXPECT_EQ(countdown.figures.front().colour.b, render::kTherapistBlue.b);

  RunUntil(SessionState::kExercise);
  Run(2.0);
  render::Scene exercise = Screen();
  EXPECT_TRUE(HasText(exercise, config_.program.exercises[0].entry.title));
  EXPECT_TRUE(HasText(exercise, "Repetition 1 of 5"));
  EXPECT_FALSE(HasTextStartingWith(exercise, "Score"));  // nothing scored yet
  EXPECT_EQ(exercise.figures.size(), 2u);                // the therapist and the patient

  while (session_->state() == SessionState::kExercise && session_->repetitions_done() < 1) Tick();
  Run(0.2);
  render::Scene scored = Screen();
  EXPECT_TRUE(HasText(scored, "Repetition 2 of 5"));
  EXPECT_TRUE(HasTextStartingWith(scored, "Score "));

  Run(3.0, hal::SourceStatus::kDisconnected);
  EXPECT_TRUE(HasText(Screen(), "Sensor disconnected"));
  Run(3.0, hal::SourceStatus::kNoPerson);
  EXPECT_TRUE(HasText(Screen(), "Step into view"));

  RunUntil(SessionState::kDone, 400);
  ASSERT_EQ(session_->state(), SessionState::kDone);
  render::Scene done = Screen();
  EXPECT_TRUE(HasText(done, "Well done!"));
  char score[32];
  std::snprintf(score, sizeof score, "Score %.0f", session_->mean_score());
  EXPECT_TRUE(HasText(done, score));
  EXPECT_TRUE(done.figures.empty());
}

TEST_F(ScreenSceneTest, ABentElbowIsHighlightedWithItsReminder) {
  auto profile = config::LoadPatientProfile(vt::test::ConfigDir() + "/patients/bent-elbow.toml");
  ASSERT_TRUE(profile.ok()) << profile.error().Message();
  UsePatient(*profile);
  Tick({Press(hal::Button::kStart)});
  RunUntil(SessionState::kExercise);
  int highlighted = 0, reminded = 0, arrows = 0;
  for (int i = 0; i < 30 * 8; ++i) {
    Tick();
    const render::Scene scene = Screen();
    highlighted += scene.highlights.empty() ? 0 : 1;
    reminded += HasText(scene, "Keep your elbow straight") ? 1 : 0;
    arrows += scene.arrows.empty() ? 0 : 1;
  }
  EXPECT_GT(highlighted, 30);
  EXPECT_EQ(reminded, highlighted);  // the text and the highlight come and go together
  EXPECT_GT(arrows, 0);              // a bent arm's wrist is off the therapist's
}

TEST_F(ScreenSceneTest, AHealthyPatientIsNotHighlighted) {
  Tick({Press(hal::Button::kStart)});
  RunUntil(SessionState::kExercise);
  int highlighted = 0;
  for (int i = 0; i < 30 * 8; ++i) {
    Tick();
    highlighted += Screen().highlights.empty() ? 0 : 1;
  }
  EXPECT_EQ(highlighted, 0);
}

}  // namespace
}  // namespace vt::daemon
