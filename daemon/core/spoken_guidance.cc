#include "daemon/core/spoken_guidance.h"

#include "daemon/core/exercise_runner.h"

namespace vt::daemon {
namespace {

using config::MessageId;
using config::WholeNumber;

// "Repetition 2 of 5: score 82. Keep your elbow straight."
std::string RepetitionSentence(const config::Messages& m, int done, int total, double score,
                               const std::string& why) {
  std::string text = m.Format(MessageId::kSpokenRepetition, {{"count", std::to_string(done)},
                                                             {"total", std::to_string(total)},
                                                             {"score", WholeNumber(score)}});
  if (why.empty()) return text;
  const char last = why.back();
  return text + " " + why + (last == '.' || last == '!' || last == '?' ? "" : ".");
}

}  // namespace

std::vector<std::string> SpokenGuidance::Update(const Session& session) {
  std::vector<std::string> say;
  const SessionState state = session.state();
  const ExerciseRunner* runner = session.runner();
  const bool state_changed = state != state_;
  const config::Messages& m = session.messages();

  if (runner != nullptr && &runner->program_exercise() != exercise_) {
    // A new exercise: its instruction first, before its countdown's numbers.
    exercise_ = &runner->program_exercise();
    completed_ = runner->completed();
    reminders_ = 0;
    say.push_back(config::ExerciseTitle(runner->program_exercise().entry, m.language()));
  }
  if (state == SessionState::kCountdown &&
      (session.countdown_left() != countdown_left_ || state_changed)) {
    // "Get ready: 3" says "3".
    say.push_back(std::to_string(session.countdown_left()));
  }
  if (runner != nullptr) {
    if (runner->completed() > completed_) {
      completed_ = runner->completed();
      say.push_back(RepetitionSentence(m, completed_, runner->total(), session.last_score(),
                                       session.last_score_text()));
    }
    // A reminder the moment its constraint is violated, not again while it stays violated.
    const motion::TickFeedback& feedback = runner->feedback();
    const uint32_t now =
        state == SessionState::kExercise && feedback.tracked ? feedback.reminders : 0;
    for (int i = 0; i < runner->tracker().check_count() && i < 32; ++i) {
      const uint32_t bit = 1u << i;
      if ((now & bit) != 0 && (reminders_ & bit) == 0) {
        say.emplace_back(m.Phrase(runner->tracker().reminder_phrase(i)));
      }
    }
    reminders_ = now;
  }
  if (state_changed && state == SessionState::kDone) {
    say.push_back(session.repetitions_done() > 0
                      ? m.Format(MessageId::kSpokenWellDoneScore,
                                 {{"score", WholeNumber(session.mean_score())}})
                      : m.Format(MessageId::kSpokenWellDone));
    exercise_ = nullptr;
  }
  if (state == SessionState::kIdle) exercise_ = nullptr;
  state_ = state;
  countdown_left_ = session.countdown_left();
  return say;
}

}  // namespace vt::daemon
