#include "daemon/core/session.h"

#include <cmath>
#include <cstdio>

#include "daemon/core/clock.h"

namespace vt::daemon {

namespace {

using config::WholeNumber;

bool SomebodyIn(const motion::BodyPoints* points) {
  return points != nullptr &&
         (points->HasArm(motion::Side::kLeft) || points->HasArm(motion::Side::kRight));
}

}  // namespace

std::string_view SessionStateName(SessionState state) {
  switch (state) {
    case SessionState::kIdle:
      return "idle";
    case SessionState::kCountdown:
      return "countdown";
    case SessionState::kExercise:
      return "exercise";
    case SessionState::kRest:
      return "rest";
    case SessionState::kPaused:
      return "paused";
    case SessionState::kNoPerson:
      return "no-person";
    case SessionState::kSensorLost:
      return "sensor-lost";
    case SessionState::kDone:
      return "done";
  }
  return "unknown";
}

Session::Session(const config::DaemonConfig& config, ClockKind clock, SessionRecorder* recorder,
                 StageTimings* timings, PreparedExercises* exercises)
    : config_(config),
      clock_(clock),
      recorder_(recorder),
      timings_(timings),
      exercises_(exercises != nullptr ? exercises : &own_exercises_) {}

const ExerciseRunner* Session::runner() const { return in_session_ ? runner_.get() : nullptr; }

bool Session::Reconfigure(const config::DaemonConfig& config) {
  if (in_session_) return false;
  config_ = config;
  if (catalogue_) messages_ = catalogue_->ForLanguage(config::TextLanguage(config_));
  return true;
}

void Session::SetCatalogue(std::shared_ptr<const config::MessageCatalogue> catalogue) {
  catalogue_ = std::move(catalogue);
  messages_ = catalogue_ ? catalogue_->ForLanguage(config::TextLanguage(config_))
                         : config::Messages::English();
}

void Session::Enter(SessionState state, double now_s, std::string_view why) {
  if (state == state_) return;
  const std::string detail = std::string(SessionStateName(state_)) + " -> " +
                             std::string(SessionStateName(state)) +
                             (why.empty() ? "" : ": " + std::string(why));
  std::fprintf(stderr, "vtherapistd: %s\n", detail.c_str());
  if (recorder_ != nullptr && in_session_) recorder_->Event(now_s, "state", detail);
  state_ = state;
  state_since_s_ = now_s;
}

void Session::BeginSession(double now_s) {
  in_session_ = true;
  exercise_index_ = 0;
  repetitions_done_ = 0;
  repetitions_total_ = 0;
  score_sum_ = 0;
  for (const config::ProgramExercise& e : config_.program.exercises) {
    repetitions_total_ += e.sets * e.prescription.repetitions;
  }
  if (recorder_ != nullptr) {
    SessionRecord record;
    record.patient_id = config_.session.patient_id;
    record.program = config_.program.name;
    record.started = Timestamp(clock_, now_s);
    record.start_s = now_s;
    record.clock = clock_;
    record.config_path = config_.file;
    recorder_->SessionStarted(record);
  }
  if (BeginExercise(now_s)) Enter(SessionState::kCountdown, now_s, "start");
}

bool Session::BeginExercise(double now_s) {
  const config::ProgramExercise& exercise = config_.program.exercises[exercise_index_];
  auto prepared = exercises_->Get(exercise.entry);
  auto runner = prepared
                    ? ExerciseRunner::Create(exercise, std::move(*prepared), config_.loop.rate_hz)
                    : Result<std::unique_ptr<ExerciseRunner>>(prepared.error());
  if (!runner) {
    // The library changed under us: say so, skip nothing silently, end the session.
    const std::string why = "cannot load " + exercise.entry.name + ": " + runner.error().Message();
    std::fprintf(stderr, "vtherapistd: %s\n", why.c_str());
    if (recorder_ != nullptr) recorder_->Event(now_s, "fault", why);
    EndSession(now_s, SessionStatus::kStopped);
    return false;
  }
  runner_ = std::move(*runner);
  if (recorder_ != nullptr) {
    recorder_->ExerciseStarted(exercise_index_, exercise, runner_->prescribed_target_rom_deg());
  }
  return true;
}

void Session::EndSession(double now_s, SessionStatus status) {
  if (!in_session_) return;
  char summary[160];
  std::snprintf(summary, sizeof summary, "%d of %d repetitions, mean score %.0f", repetitions_done_,
                repetitions_total_, mean_score());
  Enter(SessionState::kDone, now_s, SessionStatusName(status));
  if (recorder_ != nullptr) {
    recorder_->SessionEnded({Timestamp(clock_, now_s), status, summary});
  }
  in_session_ = false;
  ++sessions_ended_;
  message_ = messages_->Format(config::MessageId::kSessionDoneLine,
                               {{"done", std::to_string(repetitions_done_)},
                                {"total", std::to_string(repetitions_total_)},
                                {"score", WholeNumber(mean_score())}});
}

void Session::Interrupt(SessionState state, double now_s, std::string_view why) {
  if (runner_) runner_->Interrupt();
  Enter(state, now_s, why);
}

void Session::Shutdown(double now_s) { EndSession(now_s, SessionStatus::kStopped); }

void Session::HandleButton(const hal::ButtonEvent& event, double now_s) {
  const std::string detail = std::string(hal::ButtonName(event.button)) + " " +
                             std::string(hal::PressKindName(event.kind));
  if (recorder_ != nullptr && in_session_) recorder_->Event(now_s, "button", detail);
  if (event.button == hal::Button::kStart) {
    if (state_ == SessionState::kIdle || state_ == SessionState::kDone) {
      BeginSession(now_s);
    } else if (state_ == SessionState::kPaused) {
      Enter(SessionState::kCountdown, now_s, "resume");
    }
    return;
  }
  if (!in_session_) return;
  if (event.kind == hal::PressKind::kLong) {
    if (runner_) runner_->Interrupt();
    EndSession(now_s, SessionStatus::kStopped);
  } else if (state_ != SessionState::kPaused) {
    Interrupt(SessionState::kPaused, now_s, "stop pressed");
  }
}

SessionOutputs Session::Tick(const SessionInputs& in) {
  const double now = in.now_s;
  if (!started_) {
    started_ = true;
    state_since_s_ = now;
    last_person_s_ = now;
    if (config_.session.auto_start) BeginSession(now);
  }
  if (in.buttons != nullptr) {
    for (const hal::ButtonEvent& event : *in.buttons) HandleButton(event, now);
  }

  // The body source: lost, back, somebody there or not.
  const bool lost = in.body_status == hal::SourceStatus::kDisconnected;
  if (lost && sensor_ok_) {
    sensor_ok_ = false;
    if (recorder_ != nullptr && in_session_) recorder_->Event(now, "fault", "body source lost");
    state_before_loss_ = state_;
    if (in_session_ && state_ != SessionState::kPaused && state_ != SessionState::kDone) {
      Interrupt(SessionState::kSensorLost, now, "body source lost");
    } else if (!in_session_) {
      Enter(SessionState::kSensorLost, now, "body source lost");
    }
  } else if (!lost && !sensor_ok_ && in.body_status != hal::SourceStatus::kNoNewFrame) {
    sensor_ok_ = true;
    if (recorder_ != nullptr && in_session_) recorder_->Event(now, "fault", "body source back");
    if (state_ == SessionState::kSensorLost) {
      Enter(in_session_ ? SessionState::kNoPerson : SessionState::kIdle, now, "body source back");
      present_since_s_ = -1;
    }
  }
  if (SomebodyIn(in.patient)) {
    last_person_s_ = now;
    if (present_since_s_ < 0) present_since_s_ = now;
  } else if (in.body_status == hal::SourceStatus::kNoPerson ||
             now - last_person_s_ > kAbsentAfterS) {
    present_since_s_ = -1;
  }
  const bool absent = now - last_person_s_ > kAbsentAfterS;
  auto absent_why = [&in]() {
    return in.discarded_why.empty() ? std::string("nobody in view")
                                    : "frames discarded: " + std::string(in.discarded_why);
  };

  switch (state_) {
    case SessionState::kIdle:
    case SessionState::kPaused:
    case SessionState::kSensorLost:
      break;
    case SessionState::kDone:
      if (now - state_since_s_ >= config_.session.done_s) Enter(SessionState::kIdle, now, "");
      break;
    case SessionState::kNoPerson:
      if (present_since_s_ >= 0 && now - present_since_s_ >= kPresentForS) {
        Enter(SessionState::kCountdown, now, "patient in view");
      }
      break;
    case SessionState::kCountdown:
      if (absent) {
        Interrupt(SessionState::kNoPerson, now, absent_why());
      } else if (now - state_since_s_ >= config_.session.countdown_s) {
        // Resumed from a pause in the rest: that exercise is done, the next one begins.
        if (runner_->phase() == ExerciseRunner::Phase::kFinished && !BeginExercise(now)) break;
        Enter(SessionState::kExercise, now, "");
        runner_->StartRepetition(now);
      }
      break;
    case SessionState::kRest:
      if (now - state_since_s_ >= config_.session.rest_s) {
        if (BeginExercise(now)) Enter(SessionState::kCountdown, now, "next exercise");
      }
      break;
    case SessionState::kExercise:
      if (absent) {
        Interrupt(SessionState::kNoPerson, now, absent_why());
        break;
      }
      {
        double t0 = StopwatchNow();
        runner_->Measure(now, in.patient);
        double t1 = StopwatchNow();
        auto outcome = runner_->Adapt(now);
        if (outcome) {
          ++repetitions_done_;
          score_sum_ += outcome->metrics.score;
          last_score_ = outcome->metrics.score;
          last_score_text_ =
              messages_->ScoreText(outcome->metrics.score_band, outcome->metrics.score_advice);
          if (recorder_ != nullptr) recorder_->RepetitionDone(*outcome);
        }
        double t2 = StopwatchNow();
        if (timings_ != nullptr) {
          timings_->Record(Stage::kMetrics, t1 - t0);
          timings_->Record(Stage::kAdaptation, t2 - t1);
        }
      }
      if (runner_->phase() == ExerciseRunner::Phase::kFinished) {
        if (++exercise_index_ < static_cast<int>(config_.program.exercises.size())) {
          Enter(SessionState::kRest, now, "exercise done");
        } else {
          EndSession(now, SessionStatus::kCompleted);
        }
      }
      break;
  }
  if (runner_ && in_session_) {
    const double t0 = StopwatchNow();
    runner_->Playback(now);
    if (timings_ != nullptr) timings_->Record(Stage::kPlayback, StopwatchNow() - t0);
  }
  UpdateMessage(now);
  SessionOutputs out;
  if (runner_) out.repetition_started = runner_->TakeStartedRepetition();
  return out;
}

void Session::UpdateMessage(double now_s) {
  using config::MessageId;
  const config::Messages& m = *messages_;
  countdown_left_ = 0;
  switch (state_) {
    case SessionState::kIdle:
      message_ = m.Format(MessageId::kIdleLine, {{"program", config_.program.name}});
      return;
    case SessionState::kCountdown:
      countdown_left_ = static_cast<int>(
          std::ceil(std::max(0.0, config_.session.countdown_s - (now_s - state_since_s_))));
      message_ =
          m.Format(MessageId::kCountdownLine, {{"seconds", std::to_string(countdown_left_)}});
      return;
    case SessionState::kExercise:
      message_ = m.Format(
          MessageId::kExerciseLine,
          {{"exercise", config::ExerciseTitle(runner_->program_exercise().entry, m.language())},
           {"count", std::to_string(std::min(runner_->completed() + 1, runner_->total()))},
           {"total", std::to_string(runner_->total())}});
      return;
    case SessionState::kRest:
      message_ =
          m.Format(MessageId::kRestLine,
                   {{"seconds", WholeNumber(std::ceil(std::max(
                                    0.0, config_.session.rest_s - (now_s - state_since_s_))))}});
      return;
    case SessionState::kPaused:
      message_ = m.Format(MessageId::kPausedLine);
      return;
    case SessionState::kNoPerson:
      message_ = m.Format(MessageId::kNoPersonLine);
      return;
    case SessionState::kSensorLost:
      message_ = m.Format(MessageId::kSensorLostLine);
      return;
    case SessionState::kDone:
      return;  // set by EndSession
  }
}

}  // namespace vt::daemon
