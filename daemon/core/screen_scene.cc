#include "daemon/core/screen_scene.h"

#include <string_view>
#include <utility>
#include <vector>

#include "daemon/core/exercise_runner.h"
#include "motion/constraint_check.h"
#include "render/exercise_scene.h"
#include "render/recording_scene.h"
#include "render/status_scene.h"

namespace vt::daemon {
namespace {

using config::MessageId;

std::string ScoreLine(const config::Messages& m, double score) {
  return m.Format(MessageId::kScore, {{"score", config::WholeNumber(score)}});
}

// A status screen's words in the session's language.
render::Scene StatusScreenOf(const config::Messages& m, render::StatusScreen screen,
                             std::string_view score = {}) {
  MessageId title = MessageId::kPressStartTitle, hint = MessageId::kPressStartHint;
  switch (screen) {
    case render::StatusScreen::kPressStart:
      break;
    case render::StatusScreen::kStepIntoView:
      title = MessageId::kStepIntoViewTitle;
      hint = MessageId::kStepIntoViewHint;
      break;
    case render::StatusScreen::kSensorDisconnected:
      title = MessageId::kSensorLostTitle;
      hint = MessageId::kSensorLostHint;
      break;
    case render::StatusScreen::kWellDone:
      title = MessageId::kWellDoneTitle;
      hint = MessageId::kWellDoneHint;
      break;
  }
  return render::BuildStatusScene(screen, {m.Text(title), m.Text(hint), score});
}

// The exercise screen: played while the session runs, including its countdown, pauses and
// rests, so the therapist stays on the screen and the patient sees where to start from.
render::Scene ExerciseScreen(const Session& session, const ExerciseRunner& runner,
                             const PatientView& patient, render::FigureLayout layout, double aspect,
                             ScreenAvatars avatars) {
  const bool exercising = session.state() == SessionState::kExercise;
  const config::Messages& m = session.messages();
  const motion::TickFeedback& feedback = runner.feedback();
  const motion::ComplianceTracker& tracker = runner.tracker();

  // The instruction is the exercise's own while it plays; otherwise what the session says
  // ("Get ready: 3", "Paused: press START to continue").
  const std::string instruction =
      exercising ? config::ExerciseTitle(runner.program_exercise().entry, m.language())
                 : session.message();
  const std::string repetition =
      m.Format(MessageId::kRepetitionCount,
               {{"count", std::to_string(std::min(runner.completed() + 1, runner.total()))},
                {"total", std::to_string(runner.total())}});
  const std::string score = runner.completed() > 0 ? ScoreLine(m, session.last_score()) : "";

  // A reminder being violated now says more than the last repetition's explanation.
  std::vector<std::string> violated;
  std::string detail = runner.completed() > 0 ? session.last_score_text() : "";
  if (exercising && feedback.tracked) {
    for (int i = 0; i < tracker.check_count(); ++i) {
      if ((feedback.reminders & (1u << i)) == 0) continue;
      violated.push_back(motion::CheckedJointName(tracker.check(i), tracker.patient_side()));
      if (violated.size() == 1) detail = m.Phrase(tracker.reminder_phrase(i));
    }
  }

  render::ExerciseFrame frame;
  frame.therapist_skeleton = &runner.exercise().skeleton();
  frame.therapist_pose = &runner.therapist_model_pose();
  frame.patient_joint_names = patient.joint_names;
  frame.patient_positions = patient.positions;
  frame.patient_tracked = patient.tracked;
  if (exercising && feedback.tracked && feedback.has_arrow) {
    frame.arrow = render::CorrectionArrow{std::string(feedback.arrow.joint),
                                          feedback.arrow.direction, feedback.arrow.magnitude_m};
  }
  frame.violated_joints = violated;
  frame.instruction = instruction;
  frame.repetition = repetition;
  frame.score = score;
  frame.score_detail = detail;
  frame.layout = layout;
  frame.therapist_avatar = avatars.therapist;
  frame.patient_avatar = avatars.patient;
  return render::BuildExerciseScene(frame, aspect);
}

}  // namespace

namespace {

// The screen of the session's state alone.
render::Scene StateScreen(const Session& session, const PatientView& patient,
                          render::FigureLayout layout, double aspect, ScreenAvatars avatars) {
  const config::Messages& m = session.messages();
  switch (session.state()) {
    case SessionState::kIdle:
      return StatusScreenOf(m, render::StatusScreen::kPressStart);
    case SessionState::kNoPerson:
      return StatusScreenOf(m, render::StatusScreen::kStepIntoView);
    case SessionState::kSensorLost:
      return StatusScreenOf(m, render::StatusScreen::kSensorDisconnected);
    case SessionState::kDone:
      return StatusScreenOf(
          m, render::StatusScreen::kWellDone,
          session.repetitions_done() > 0 ? ScoreLine(m, session.mean_score()) : "");
    case SessionState::kCountdown:
    case SessionState::kExercise:
    case SessionState::kRest:
    case SessionState::kPaused:
      break;
  }
  if (const ExerciseRunner* runner = session.runner(); runner != nullptr) {
    return ExerciseScreen(session, *runner, patient, layout, aspect, avatars);
  }
  // In a session there is always an exercise; should that ever fail, the kiosk still greets.
  return StatusScreenOf(m, render::StatusScreen::kPressStart);
}

}  // namespace

render::Scene BuildScreenScene(const Session& session, const PatientView& patient,
                               render::FigureLayout layout, double aspect,
                               const config::MessageText& store_notice, ScreenAvatars avatars) {
  render::Scene scene = StateScreen(session, patient, layout, aspect, avatars);
  if (!store_notice.empty()) {
    const std::string text = session.messages().Format(store_notice);
    render::TextDrawable notice =
        render::CentredLine(text, kStoreNoticeY, kStoreNoticeHeight, false);
    notice.panel = render::Rgba{1.0f, 1.0f, 1.0f, 0.85f};
    scene.texts.push_back(std::move(notice));
  }
  return scene;
}

render::Scene BuildRecordScreen(const RecordMode& record, const config::Messages& messages,
                                const PatientView& demonstrator, double aspect,
                                render::Avatar* avatar) {
  const std::string title = messages.Format(record.title_message());
  const std::string detail = messages.Format(record.detail_message());
  render::RecordingFrame frame;
  frame.title = title;
  frame.detail = detail;
  // The result screen shows the outcome alone.
  if (record.phase() != RecordMode::Phase::kResult) {
    frame.joint_names = demonstrator.joint_names;
    frame.positions = demonstrator.positions;
    frame.tracked = demonstrator.tracked;
    frame.avatar = avatar;
  }
  return render::BuildRecordingScene(frame, aspect);
}

}  // namespace vt::daemon
