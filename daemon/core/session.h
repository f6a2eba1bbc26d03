// The session state machine (issue #5): idle ("Press START") -> countdown -> exercise
// (repetitions and their waits) -> rest between exercises -> done (score screen, back to idle
// after a while). STOP pauses, a long STOP ends; "step into view" while nobody is tracked;
// "sensor disconnected" while the body source fails, resuming by itself when it returns. An
// interrupted repetition is not counted and is played again. Driven tick by tick with the time
// passed in; never throws.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "config/daemon_config.h"
#include "config/message_catalogue.h"
#include "daemon/core/exercise_runner.h"
#include "daemon/core/prepared_exercises.h"
#include "daemon/core/session_recorder.h"
#include "daemon/core/stage_timing.h"
#include "hal/body_source.h"
#include "hal/buttons.h"
#include "motion/body_points.h"

namespace vt::daemon {

enum class SessionState {
  kIdle,
  kCountdown,
  kExercise,
  kRest,
  kPaused,
  kNoPerson,
  kSensorLost,
  kDone,
};
// "idle", "countdown", "exercise", "rest", "paused", "no-person", "sensor-lost", "done".
std::string_view SessionStateName(SessionState state);

// What one tick sends out to the devices (the loop's write stage; ros2_control's read -> update
// -> write).
struct SessionOutputs {
  // The repetition the therapist started this tick, for the body source (BodySource::Observe).
  std::optional<hal::RepetitionCue> repetition_started;
};

// What one tick brings in from the devices.
struct SessionInputs {
  // The tick's time, seconds.
  double now_s = 0;
  // Presses since the last tick (may be null).
  const std::vector<hal::ButtonEvent>* buttons = nullptr;
  hal::SourceStatus body_status = hal::SourceStatus::kNoNewFrame;
  // The patient's points when this tick brought a new frame with somebody in it, else null.
  const motion::BodyPoints* patient = nullptr;
  // Why the body frames since the last usable one were discarded (FrameFaultName, e.g. "jump");
  // empty when the newest frame was usable. Names the cause when the patient seems gone.
  std::string_view discarded_why;
};

class Session {
 public:
  // Nobody tracked for this long during an exercise: "step into view", seconds.
  static constexpr double kAbsentAfterS = 1.0;
  // Tracked again for this long: the countdown to resume starts, seconds.
  static constexpr double kPresentForS = 0.5;

  // `recorder`, `timings` and `exercises` (each may be null) must outlive the session. `config`
  // is copied: a reloaded configuration takes effect through Reconfigure. The exercises are
  // prepared through `exercises`, shared with whoever else copies them (the service's simulated
  // patient); without it the session keeps its own.
  Session(const config::DaemonConfig& config, ClockKind clock, SessionRecorder* recorder,
          StageTimings* timings, PreparedExercises* exercises = nullptr);

  // One tick's stages (metrics, adaptation, playback); returns what the write stage sends out.
  SessionOutputs Tick(const SessionInputs& inputs);
  // Ends a session in progress as stopped (the service is stopping).
  void Shutdown(double now_s);
  // Takes `config` for the next session; only between sessions (returns false otherwise, and the
  // caller keeps it pending).
  bool Reconfigure(const config::DaemonConfig& config);
  // The languages the texts may be in; the session speaks its configuration's language
  // (config::TextLanguage), English when the catalogue lacks it. Without one, English.
  void SetCatalogue(std::shared_ptr<const config::MessageCatalogue> catalogue);
  // The texts of the session's language, for everything it shows and says.
  const config::Messages& messages() const { return *messages_; }

  SessionState state() const { return state_; }
  // The line the screen shows, e.g. "Shoulder abduction: repetition 2 of 5".
  const std::string& message() const { return message_; }
  // The countdown's whole seconds left (in kCountdown; 0 otherwise).
  int countdown_left() const { return countdown_left_; }
  // The exercise being played (null outside a session).
  const ExerciseRunner* runner() const;
  bool in_session() const { return in_session_; }
  int sessions_ended() const { return sessions_ended_; }
  // Repetitions done and prescribed in the session in progress or the last one.
  int repetitions_done() const { return repetitions_done_; }
  int repetitions_total() const { return repetitions_total_; }
  // The mean score of those done (0 before the first).
  double mean_score() const { return repetitions_done_ > 0 ? score_sum_ / repetitions_done_ : 0.0; }
  // The last repetition's score and text in the session's language (0 and empty before the
  // first).
  double last_score() const { return last_score_; }
  const std::string& last_score_text() const { return last_score_text_; }

 private:
  void Enter(SessionState state, double now_s, std::string_view why);
  void HandleButton(const hal::ButtonEvent& event, double now_s);
  void BeginSession(double now_s);
  bool BeginExercise(double now_s);
  void EndSession(double now_s, SessionStatus status);
  void UpdateMessage(double now_s);
  void Interrupt(SessionState state, double now_s, std::string_view why);

  config::DaemonConfig config_;
  ClockKind clock_;
  SessionRecorder* recorder_;
  StageTimings* timings_;
  PreparedExercises own_exercises_;
  PreparedExercises* exercises_;

  SessionState state_ = SessionState::kIdle;
  double state_since_s_ = 0;
  bool in_session_ = false;
  bool started_ = false;  // the first tick has been seen
  int exercise_index_ = 0;
  std::unique_ptr<ExerciseRunner> runner_;
  std::string message_;
  int countdown_left_ = 0;
  std::shared_ptr<const config::MessageCatalogue> catalogue_;
  std::shared_ptr<const config::Messages> messages_ = config::Messages::English();
  double last_person_s_ = 0;
  double present_since_s_ = -1;
  bool sensor_ok_ = true;
  SessionState state_before_loss_ = SessionState::kIdle;
  int repetitions_done_ = 0;
  int repetitions_total_ = 0;
  double score_sum_ = 0;
  double last_score_ = 0;
  std::string last_score_text_;
  int sessions_ended_ = 0;
};

}  // namespace vt::daemon
