// What the unit says aloud (issue #21), decided from the session's state tick by tick: the
// exercise's instruction when it begins, the countdown's numbers, the reminder when a constraint
// is first violated, each repetition's count and score with its reason, and the session's end.
// Pure, so it is tested without audio; the service hands each utterance to the speech thread
// (hal/speech_player.h), where a newer one replaces one not yet spoken.
#pragma once

#include <string>
#include <vector>

#include "daemon/core/session.h"

namespace vt::daemon {

class SpokenGuidance {
 public:
  // The utterances this tick starts, in order (usually none; the service says them as one).
  std::vector<std::string> Update(const Session& session);

 private:
  SessionState state_ = SessionState::kIdle;
  int countdown_left_ = -1;
  const void* exercise_ = nullptr;  // the runner's entry spoken last (identity only)
  int completed_ = -1;
  uint32_t reminders_ = 0;
};

}  // namespace vt::daemon
