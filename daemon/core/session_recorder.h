// Where a session's results go as they happen. The session state machine talks to this small
// interface, so it is tested without a database; StoreRecorder writes to the SQLite store, each
// completed repetition in its own transaction, and never throws: a failed write is reported on
// standard error and counted, and the loop goes on.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "config/daemon_config.h"
#include "daemon/core/exercise_runner.h"
#include "daemon/core/session_records.h"
#include "daemon/core/session_store.h"

namespace vt::daemon {

class SessionRecorder {
 public:
  virtual ~SessionRecorder() = default;
  virtual void SessionStarted(const SessionRecord& session) = 0;
  virtual void ExerciseStarted(int index, const config::ProgramExercise& exercise) = 0;
  virtual void RepetitionDone(const RepetitionOutcome& outcome) = 0;
  virtual void Event(double time_s, std::string_view kind, std::string_view detail) = 0;
  virtual void SessionEnded(const SessionEnd& end) = 0;
};

// The store's record of an outcome: parameters, every metric, the violations as JSON, the
// adaptation's log.
RepetitionRecord ToRecord(const RepetitionOutcome& outcome, int64_t exercise_id);

class StoreRecorder : public SessionRecorder {
 public:
  // `store` must outlive the recorder.
  explicit StoreRecorder(SessionStore* store) : store_(store) {}

  void SessionStarted(const SessionRecord& session) override;
  void ExerciseStarted(int index, const config::ProgramExercise& exercise) override;
  void RepetitionDone(const RepetitionOutcome& outcome) override;
  void Event(double time_s, std::string_view kind, std::string_view detail) override;
  void SessionEnded(const SessionEnd& end) override;

  // Writes that failed (each reported once on standard error).
  int failed_writes() const { return failed_writes_; }
  int64_t session_id() const { return session_id_; }

 private:
  void Report(const motion::Error& error);

  SessionStore* store_;
  int64_t session_id_ = 0;
  int64_t exercise_id_ = 0;
  int failed_writes_ = 0;
};

}  // namespace vt::daemon
