#include "daemon/core/spoken_guidance.h"

#include <cstdio>

#include "daemon/core/exercise_runner.h"

namespace vt::daemon {
namespace {

// "Repetition 2 of 5: score 82. Keep your elbow straight."
std::string RepetitionSentence(int done, int total, double score, const std::string& why) {
  char text[400];  // room for any double: a %.0f of one is at most 309 digits
  std::snprintf(text, sizeof text, "Repetition %d of %d: score %.0f.", done, total, score);
  if (why.empty()) return text;
  const char last = why.back();
  return std::string(text) + " " + why + (last == '.' || last == '!' || last == '?' ? "" : ".");
}

}  // namespace

std::vector<std::string> SpokenGuidance::Update(const Session& session) {
  std::vector<std::string> say;
  const SessionState state = session.state();
  const ExerciseRunner* runner = session.runner();
  const bool state_changed = state != state_;

  if (runner != nullptr && &runner->program_exercise() != exercise_) {
    // A new exercise: its instruction first, before its countdown's numbers.
    exercise_ = &runner->program_exercise();
    completed_ = runner->completed();
    reminders_ = 0;
    say.push_back(runner->program_exercise().entry.title);
  }
  if (state == SessionState::kCountdown && session.message() != message_) {
    // "Get ready: 3" says "3".
    const std::string& line = session.message();
    const size_t colon = line.rfind(':');
    say.push_back(colon == std::string::npos ? line : line.substr(colon + 2));
  }
  if (runner != nullptr) {
    if (runner->completed() > completed_) {
      completed_ = runner->completed();
      say.push_back(RepetitionSentence(completed_, runner->total(), session.last_score(),
                                       session.last_score_text()));
    }
    // A reminder the moment its constraint is violated, not again while it stays violated.
    const motion::TickFeedback& feedback = runner->feedback();
    const uint32_t now =
        state == SessionState::kExercise && feedback.tracked ? feedback.reminders : 0;
    for (int i = 0; i < runner->tracker().check_count() && i < 32; ++i) {
      const uint32_t bit = 1u << i;
      if ((now & bit) != 0 && (reminders_ & bit) == 0) say.push_back(runner->tracker().reminder(i));
    }
    reminders_ = now;
  }
  if (state_changed && state == SessionState::kDone) {
    char line[400];
    std::snprintf(line, sizeof line, "Well done! Your score is %.0f.", session.mean_score());
    say.push_back(session.repetitions_done() > 0 ? std::string(line) : "Well done!");
    exercise_ = nullptr;
  }
  if (state == SessionState::kIdle) exercise_ = nullptr;
  state_ = state;
  message_ = session.message();
  return say;
}

}  // namespace vt::daemon
