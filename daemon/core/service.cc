#include "daemon/core/service.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "daemon/core/devices.h"
#include "daemon/core/screen_scene.h"
#include "daemon/fleet/fhir_outbox_encoder.h"

namespace vt::daemon {

namespace {

// How often an overrun or a failed frame is logged at most, seconds (the counts are in every
// STATUS= line).
constexpr double kOverrunLogIntervalS = 10.0;

}  // namespace

Service::Service(const ServiceOptions& options, SignalWatch* signals)
    : options_(options), signals_(signals) {
  std::vector<Error> errors;
  auto config = config::LoadDaemonConfig(options.config_path, &errors);
  if (!config) {
    std::string message = config.error().Message();
    for (size_t i = 1; i < errors.size(); ++i) message += "\n" + errors[i].Message();
    throw StartupError(kExitConfig, message);
  }
  config_ = std::move(*config);
  if (options_.clock == ClockKind::kVirtual) {
    clock_ = std::make_unique<VirtualClock>(0.0);
  } else {
    clock_ = std::make_unique<MonotonicClock>();
    if (config_.loop.own_core) {
      loop_core_ = std::make_unique<LoopCore>();
      std::fprintf(stderr, "vtherapistd: %s\n", loop_core_->Describe().c_str());
    }
  }
  const std::string db = options_.db_path.empty() ? config_.store.database : options_.db_path;
  auto store = SessionStore::Open(db, options_.store_vfs);
  if (!store) throw StartupError(kExitCantCreate, store.error().Message());
  store_.emplace(std::move(*store));
  if (config_.uplink.enabled) {
    // Results leave the unit (issue #23): every record also goes into the outbox, in its
    // transaction, for vtherapist-uplink to send. The identity is the one at start; a reload
    // that changes [uplink] takes effect at the next start.
    const config::UplinkConfig& uplink = config_.uplink;
    store_->SetOutboxEncoder(std::make_shared<fleet::FhirOutboxEncoder>(fleet::FleetIdentity{
                                 uplink.site_id, uplink.unit_id, uplink.pseudonym_key}),
                             uplink.outbox_max_rows);
  }
  if (auto interrupted = store_->EndOpenSessionsAsInterrupted(Timestamp(ClockKind::kMonotonic, 0));
      interrupted && *interrupted > 0) {
    std::fprintf(stderr,
                 "vtherapistd: %d session(s) left open by an earlier run marked interrupted\n",
                 *interrupted);
  }
  // On the real clock a commit waiting for the disk must not stall the loop; on the virtual
  // clock writing inline keeps every run the same (daemon/core/session_recorder.h).
  recorder_ = std::make_unique<StoreRecorder>(&*store_, options_.clock == ClockKind::kVirtual
                                                            ? StoreWriting::kInline
                                                            : StoreWriting::kBackground);
  if (config_.uplink.enabled) recorder_->WatchOutbox();
  OpenDevices(config_);
  auto display = KioskDisplay::Open(config_.render, config_.program, Drawing());
  if (!display) throw StartupError(kExitUnavailable, "render: " + display.error().Message());
  display_ = std::move(*display);
  if (display_) std::fprintf(stderr, "vtherapistd: display: %s\n", display_->Describe().c_str());
  session_ =
      std::make_unique<Session>(config_, options_.clock, recorder_.get(), &timings_, &exercises_);
  LoadMessages(config_);
  OpenSpeech(config_.voice);
  record_ = std::make_unique<RecordMode>(config_.record, options_.clock);
}

Service::~Service() = default;

void Service::OpenDevices(const config::DaemonConfig& config) {
  // Everything is opened before anything is replaced, so a failure keeps the running devices.
  std::shared_ptr<const motion::PreparedExercise> patient_exercise;
  if (config.body_source.kind == config::BodySourceKind::kSimulated) {
    // The program's first exercise, as the loop will play it, copied from the start.
    auto prepared = exercises_.Get(config.program.exercises.front().entry);
    if (!prepared) throw StartupError(kExitConfig, prepared.error().Message());
    patient_exercise = std::move(*prepared);
  }
  auto body = OpenBodySource(config.body_source, std::move(patient_exercise));
  if (!body) {
    throw StartupError(
        config.body_source.kind == config::BodySourceKind::kOpenNi ? kExitUnavailable : kExitConfig,
        body.error().Message());
  }
  auto buttons = OpenButtons(config.buttons);
  if (!buttons) throw StartupError(kExitConfig, buttons.error().Message());
  body_ = std::move(*body);
  buttons_ = std::move(*buttons);
  hotplug_ = OpenSensorHotplug(config.body_source);
  UseBodyJoints();
  std::fprintf(stderr, "vtherapistd: body source: %s; buttons: %s\n", body_->Describe().c_str(),
               buttons_ ? buttons_->Describe().c_str() : "none");
}

void Service::ReplaceBodySource(std::unique_ptr<hal::BodySource> source) {
  body_ = std::move(source);
  UseBodyJoints();
}

void Service::UseBodyJoints() {
  body_joint_names_ = body_->joint_names();
  body_points_ = std::make_unique<motion::StreamBodyPoints>(body_joint_names_);
  plausibility_.Reset();
}

void Service::Write(const SessionOutputs& outputs) {
  if (!outputs.repetition_started) return;
  if (auto followed = body_->Observe(*outputs.repetition_started); !followed) {
    std::fprintf(stderr, "vtherapistd: %s: %s\n", body_->Describe().c_str(),
                 followed.error().Message().c_str());
  }
  // A simulated patient copying another exercise may carry other joints.
  if (body_->joint_names() != body_joint_names_) UseBodyJoints();
}

void Service::Capture(double now_s) {
  button_events_.clear();
  if (buttons_) {
    const hal::ButtonsStatus status = buttons_->Poll(now_s, &button_events_);
    if (status != buttons_status_) {
      std::fprintf(stderr, "vtherapistd: buttons %s%s%s\n",
                   std::string(hal::ButtonsStatusName(status)).c_str(),
                   buttons_->LastError().empty() ? "" : ": ", buttons_->LastError().c_str());
      buttons_status_ = status;
    }
  }
  if (hotplug_) {
    ForwardHotplugEvents(hotplug_->Poll(), body_.get());
  }
  body_status_ = body_->Poll(now_s, &polled_);
  if (body_status_ == hal::SourceStatus::kNewFrame) {
    // An implausible frame is discarded: this tick goes on as if no frame had come.
    frame_fault_ = plausibility_.Check(polled_);
    if (frame_fault_ != FrameFault::kNone) {
      body_status_ = hal::SourceStatus::kNoNewFrame;
      if (now_s - last_discard_log_s_ >= kOverrunLogIntervalS) {
        std::fprintf(stderr, "vtherapistd: body frame discarded: %s (%lld in all)\n",
                     std::string(FrameFaultName(frame_fault_)).c_str(),
                     static_cast<long long>(plausibility_.discarded_total()));
        last_discard_log_s_ = now_s;
      }
    }
  } else if (body_status_ == hal::SourceStatus::kDisconnected) {
    plausibility_.Reset();  // it may come back with its clock started over
    frame_fault_ = FrameFault::kNone;
  }
  if (body_status_ == hal::SourceStatus::kNewFrame ||
      body_status_ == hal::SourceStatus::kNoPerson) {
    std::swap(frame_, polled_);
    last_frame_s_ = now_s;
    if (body_status_ == hal::SourceStatus::kNoPerson) frame_fault_ = FrameFault::kNone;
  }
  if (body_status_ == hal::SourceStatus::kNewFrame) {
    points_ = body_points_->Extract(frame_.positions, frame_.tracked);
  }
}

void Service::Reload(double now_s) {
  notifier_.Reloading();
  std::vector<Error> errors;
  auto config = config::LoadDaemonConfig(options_.config_path, &errors);
  if (!config) {
    std::string message = config.error().Message();
    for (size_t i = 1; i < errors.size(); ++i) message += "\n  " + errors[i].Message();
    std::fprintf(stderr, "vtherapistd: reload rejected, keeping the running configuration: %s\n",
                 message.c_str());
  } else {
    pending_config_ = std::move(*config);
    std::fprintf(stderr, "vtherapistd: configuration reloaded%s\n",
                 session_->in_session() ? "; it takes effect after this session" : "");
    ApplyPendingConfig(now_s);
  }
  notifier_.Ready();
}

void Service::ApplyPendingConfig(double now_s) {
  if (!pending_config_ || session_->in_session() || record_->active()) return;
  // The library may have changed with the configuration: exercises are prepared afresh.
  exercises_.Clear();
  try {
    OpenDevices(*pending_config_);
  } catch (const StartupError& e) {
    std::fprintf(stderr,
                 "vtherapistd: the reloaded configuration's devices failed, keeping the "
                 "running ones: %s\n",
                 e.what());
    pending_config_.reset();
    return;
  }
  session_->Reconfigure(*pending_config_);
  LoadMessages(*pending_config_);  // the files may have changed too
  record_->Reconfigure(pending_config_->record);
  const config::ProgramConfig& program = pending_config_->program;
  if (!(pending_config_->render == config_.render) ||
      program.patient_body != config_.program.patient_body ||
      program.patient_skin_tone != config_.program.patient_skin_tone) {
    ReopenDisplay(*pending_config_);
  }
  if (pending_config_->loop.rate_hz != config_.loop.rate_hz) {
    schedule_ = StartSchedule(now_s, pending_config_->loop.rate_hz);
  }
  config_ = std::move(*pending_config_);
  pending_config_.reset();
}

void Service::LoadMessages(const config::DaemonConfig& config) {
  std::vector<Error> errors;
  catalogue_ = std::make_shared<const config::MessageCatalogue>(
      config::LoadMessageCatalogue(config.kiosk.messages_dir, &errors));
  for (const Error& error : errors) {
    std::fprintf(stderr, "vtherapistd: messages: %s (that language shows English)\n",
                 error.Message().c_str());
  }
  session_->SetCatalogue(catalogue_);
  const std::string& wanted = config::TextLanguage(config);
  if (!catalogue_->Find(wanted)) {
    std::fprintf(stderr, "vtherapistd: no texts in \"%s\" in %s: the kiosk shows English\n",
                 wanted.c_str(), config.kiosk.messages_dir.c_str());
  }
}

void Service::OpenSpeech(const config::VoiceConfig& voice) {
  if (!voice.enabled) return;
  // Never fatal: a unit without speakers, or with a language no voice speaks, goes on silent
  // after one line in the log.
  hal::SpeechOptions options;
  options.language = config::SpeechLanguage(voice, session_->messages().language());
  options.voice = voice.voice;
  options.rate_wpm = voice.rate_wpm;
  if (auto checked = hal::CheckSpeechOptions(options); !checked.ok()) {
    std::fprintf(stderr, "vtherapistd: no spoken guidance: %s\n",
                 checked.error().Message().c_str());
    return;
  }
  auto output = voice.output == config::VoiceOutput::kWav
                    ? hal::OpenWavSpeechOutput(voice.wav_dir)
                    : hal::OpenAlsaSpeechOutput(voice.alsa_device);
  if (!output) {
    std::fprintf(stderr, "vtherapistd: no spoken guidance: %s\n", output.error().Message().c_str());
    return;
  }
  speech_ = std::make_unique<hal::SpeechPlayer>(std::move(*output), options, voice.volume);
  std::fprintf(stderr, "vtherapistd: voice: %s, %s\n", speech_->Describe().c_str(),
               options.language.c_str());
}

void Service::Speak() {
  // What one tick starts is said as one text: said apart, the newest would cut off the rest (the
  // instruction, then at once the countdown's first number).
  std::string text;
  for (const std::string& part : guidance_.Update(*session_)) {
    if (!text.empty()) text += (text.back() == '.' || text.back() == '!') ? " " : ". ";
    text += part;
  }
  if (!text.empty()) {
    speech_->Say(std::move(text),
                 config::SpeechLanguage(config_.voice, session_->messages().language()));
  }
  if (auto failure = speech_->TakeFailure()) {
    const double now = clock_->Now();
    if (now - last_speech_log_s_ >= kOverrunLogIntervalS) {
      std::fprintf(stderr, "vtherapistd: not spoken: %s\n", failure->Message().c_str());
      last_speech_log_s_ = now;
    }
  }
}

KioskDisplay::Drawing Service::Drawing() const {
  // On the virtual clock every frame is drawn inline, so a run is the same every time; on the
  // real clock the display draws on its own thread and a slow frame never delays the loop.
  return options_.clock == ClockKind::kVirtual ? KioskDisplay::Drawing::kInline
                                               : KioskDisplay::Drawing::kOwnThread;
}

void Service::ReopenDisplay(const config::DaemonConfig& config) {
  // The old display goes first: a KMS card has one master, and one GL context is current.
  display_.reset();
  auto display = KioskDisplay::Open(config.render, config.program, Drawing());
  if (!display) {
    std::fprintf(stderr,
                 "vtherapistd: the reloaded [render] failed, reopening the running one: %s\n",
                 display.error().Message().c_str());
    display = KioskDisplay::Open(config_.render, config_.program, Drawing());
    if (!display) {
      std::fprintf(stderr, "vtherapistd: no display: %s\n", display.error().Message().c_str());
      return;
    }
  }
  display_ = std::move(*display);
  if (display_) std::fprintf(stderr, "vtherapistd: display: %s\n", display_->Describe().c_str());
}

void Service::Render() {
  const double start = StopwatchNow();
  PatientView patient;
  if (!frame_.positions.empty()) {
    patient.joint_names = body_->joint_names();
    patient.positions = frame_.positions;
    patient.tracked = frame_.tracked;
  }
  render::Scene scene =
      record_->active()
          ? BuildRecordScreen(*record_, session_->messages(), patient, display_->aspect(),
                              display_->therapist_avatar())
          : BuildScreenScene(*session_, patient, display_->layout(), display_->aspect(),
                             recorder_->ScreenNotice(clock_->Now()),
                             {display_->therapist_avatar(), display_->patient_avatar()});
  if (auto shown = display_->Show(std::move(scene)); !shown) {
    ++render_failures_;
    const double now = clock_->Now();
    if (now - last_render_log_s_ >= kOverrunLogIntervalS) {
      std::fprintf(stderr, "vtherapistd: frame not shown (%lld in all): %s\n",
                   static_cast<long long>(render_failures_), shown.error().Message().c_str());
      last_render_log_s_ = now;
    }
  }
  timings_.Record(Stage::kRender, StopwatchNow() - start);
}

void Service::RecordDemonstration(double now_s) {
  // A long START between sessions starts a recording; while one runs, the presses are its own.
  if (!record_->active() && config_.record.enabled && !session_->in_session()) {
    for (auto it = button_events_.begin(); it != button_events_.end(); ++it) {
      if (it->button == hal::Button::kStart && it->kind == hal::PressKind::kLong) {
        button_events_.erase(it);
        record_->Begin(now_s);
        break;
      }
    }
  }
  if (!record_->active()) return;
  record_->Tick(now_s, button_events_, body_status_, frame_, body_->joint_names());
  button_events_.clear();
}

void Service::ReportStatus(double now_s) {
  if (now_s - last_status_s_ < 1.0) return;
  last_status_s_ = now_s;
  char text[240];
  const std::string state =
      record_->active() ? "record" : std::string(SessionStateName(session_->state()));
  const std::string message =
      record_->active() ? record_->title() + ": " + record_->detail() : session_->message();
  std::snprintf(text, sizeof text, "%s: %s; overruns %lld; frames failed %lld", state.c_str(),
                message.c_str(), static_cast<long long>(schedule_.overruns),
                static_cast<long long>(render_failures_));
  status_text_ = text;
  // Frames the display thread could not keep up with (newest wins): a display slower than the
  // loop, never a slower loop.
  if (display_ && display_->scenes_replaced() > 0) {
    std::snprintf(text, sizeof text, "; frames skipped %lld",
                  static_cast<long long>(display_->scenes_replaced()));
    status_text_ += text;
  }
  // Why the patient may be "gone": body frames discarded (daemon/core/frame_plausibility.h), or
  // none coming from a source that still says it works.
  if (const std::string discards = plausibility_.DescribeDiscards(); !discards.empty()) {
    status_text_ += "; " + discards;
    if (frame_fault_ != FrameFault::kNone) {
      status_text_ += "; frames discarded now: " + std::string(FrameFaultName(frame_fault_));
    }
  }
  if (body_status_ != hal::SourceStatus::kDisconnected && last_frame_s_ > -1e9 &&
      now_s - last_frame_s_ >= 1.0) {
    std::snprintf(text, sizeof text, "; no usable body frame for %.0f s", now_s - last_frame_s_);
    status_text_ += text;
  }
  if (const std::string store = recorder_->StatusText(); !store.empty()) {
    status_text_ += "; " + store;
  }
  notifier_.Status(status_text_);
}

void Service::Tick() {
  const double tick_start = StopwatchNow();
  const double now = clock_->Now();
  if (options_.clock == ClockKind::kMonotonic) {
    timings_.Record(Stage::kStartJitter, std::max(0.0, now - schedule_.next_deadline_s));
  }
  if (signals_ != nullptr) {
    const PendingSignals pending = signals_->Poll();
    if (pending.terminate) {
      std::fprintf(stderr, "vtherapistd: signal %d: stopping\n", pending.terminate_signal);
      stop_ = true;
      return;
    }
    if (pending.reload) Reload(now);
    if (pending.report_timings) {
      // What the loop's stages took so far, then from nothing: a measurement of the steady loop
      // leaves the start-up out (scripts/appliance-real-clock).
      std::fprintf(stderr, "vtherapistd: SIGUSR1: %lld ticks timed; %s; the timings start over\n",
                   static_cast<long long>(ticks_ - timed_from_tick_), timings_.Report().c_str());
      timings_.Reset();
      timed_from_tick_ = ticks_;
    }
  }
  if (pending_config_) ApplyPendingConfig(now);

  Capture(now);
  const double captured = StopwatchNow();
  timings_.Record(Stage::kCapture, captured - tick_start);

  RecordDemonstration(now);

  SessionInputs inputs;
  inputs.now_s = now;
  inputs.buttons = &button_events_;
  inputs.body_status = body_status_;
  inputs.patient = body_status_ == hal::SourceStatus::kNewFrame ? &points_ : nullptr;
  if (frame_fault_ != FrameFault::kNone) inputs.discarded_why = FrameFaultName(frame_fault_);
  const SessionOutputs outputs = session_->Tick(inputs);  // metrics, adaptation, playback
  Write(outputs);
  recorder_->Retry(now);  // results the store could not take yet
  if (speech_) Speak();
  if (display_ && ticks_ % config_.render.every_n_ticks == 0) Render();

  notifier_.MaybeKickWatchdog(now);
  ReportStatus(now);
  timings_.Record(Stage::kTick, StopwatchNow() - tick_start);
}

bool Service::Step() {
  if (!running_) {
    running_ = true;
    schedule_ = StartSchedule(clock_->Now(), config_.loop.rate_hz);
    notifier_.Ready();
  }
  if (stop_ || (options_.max_ticks > 0 && ticks_ >= options_.max_ticks)) return false;
  clock_->SleepUntil(schedule_.next_deadline_s);
  Tick();
  ++ticks_;
  const int64_t skipped = AdvanceSchedule(&schedule_, clock_->Now());
  if (skipped > 0 && clock_->Now() - last_overrun_log_s_ >= kOverrunLogIntervalS) {
    std::fprintf(stderr,
                 "vtherapistd: loop overran: %lld period(s) skipped in all (%lld overruns)\n",
                 static_cast<long long>(schedule_.skipped_periods),
                 static_cast<long long>(schedule_.overruns));
    last_overrun_log_s_ = clock_->Now();
  }
  return !stop_;
}

int Service::Run() {
  while (Step()) {
  }
  notifier_.Stopping();
  session_->Shutdown(clock_->Now());
  recorder_->FlushAtShutdown();
  if (timed_from_tick_ == 0) {
    std::fprintf(stderr, "vtherapistd: %lld ticks; %s\n", static_cast<long long>(ticks_),
                 timings_.Report().c_str());
  } else {
    std::fprintf(stderr, "vtherapistd: %lld ticks (timed: the %lld since SIGUSR1); %s\n",
                 static_cast<long long>(ticks_), static_cast<long long>(ticks_ - timed_from_tick_),
                 timings_.Report().c_str());
  }
  return 0;
}

std::string Service::SummaryJson() {
  nlohmann::json out = nlohmann::json::array();
  auto sessions = store_->Sessions();
  if (!sessions) return out.dump(2);
  for (const StoredSession& s : *sessions) {
    nlohmann::json session = {{"id", s.id},
                              {"patient", s.record.patient_id},
                              {"program", s.record.program},
                              {"started", s.record.started},
                              {"clock", std::string(ClockKindName(s.record.clock))}};
    if (s.end) {
      session["status"] = std::string(SessionStatusName(s.end->status));
      session["summary"] = s.end->summary;
    }
    nlohmann::json exercises = nlohmann::json::array();
    if (auto stored = store_->Exercises(s.id)) {
      for (const auto& e : *stored) {
        nlohmann::json reps = nlohmann::json::array();
        if (auto stored_reps = store_->Repetitions(e.id)) {
          for (const auto& r : *stored_reps) {
            const RepetitionRecord& rep = r.record;
            reps.push_back({{"index", rep.index},
                            {"amplitude", rep.parameters.amplitude},
                            {"hold_s", rep.parameters.hold_s},
                            {"wait_s", rep.parameters.wait_s},
                            {"speed", rep.parameters.speed},
                            {"trajectory_m", rep.metrics.trajectory_m},
                            {"apex_m", rep.metrics.apex_m},
                            {"hold_m", rep.metrics.hold_m},
                            {"score", rep.metrics.score},
                            {"score_text", rep.metrics.score_text}});
          }
        }
        exercises.push_back({{"name", e.record.name}, {"repetitions", reps}});
      }
    }
    session["exercises"] = exercises;
    out.push_back(session);
  }
  return out.dump(2);
}

}  // namespace vt::daemon
