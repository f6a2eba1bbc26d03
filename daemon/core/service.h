// vtherapistd: the fixed-rate loop that wires the devices, the session and the store
// (DESIGN.md). Each tick: capture (buttons, the newest body frame, non-blocking) -> compliance
// metrics -> adaptation (at repetition boundaries) -> pose playback -> render, then a sleep to the
// next absolute deadline. Start-up errors throw StartupError with a sysexits status; once running
// the loop never throws: a failed device is marked, shown and retried.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/loop_core.h"
#include "config/daemon_config.h"
#include "daemon/core/clock.h"
#include "daemon/core/frame_plausibility.h"
#include "daemon/core/kiosk_display.h"
#include "daemon/core/record_mode.h"
#include "daemon/core/session.h"
#include "daemon/core/session_recorder.h"
#include "daemon/core/signal_watch.h"
#include "daemon/core/spoken_guidance.h"
#include "daemon/core/stage_timing.h"
#include "daemon/core/systemd_notifier.h"
#include "daemon/core/tick_schedule.h"
#include "daemon/store/session_store.h"
#include "hal/body_frame.h"
#include "hal/body_source.h"
#include "hal/buttons.h"
#include "hal/speech_player.h"
#include "hal/usb_hotplug.h"
#include "motion/body_points.h"

namespace vt::daemon {

// Exit statuses (sysexits.h) of the service.
inline constexpr int kExitConfig = 78;       // EX_CONFIG: the configuration is bad
inline constexpr int kExitUnavailable = 69;  // EX_UNAVAILABLE: a device cannot be used
inline constexpr int kExitCantCreate = 73;   // EX_CANTCREAT: the database cannot be opened
inline constexpr int kExitOsErr = 71;        // EX_OSERR: signals could not be set up

class StartupError : public std::runtime_error {
 public:
  StartupError(int exit_status, const std::string& message)
      : std::runtime_error(message), exit_status_(exit_status) {}
  int exit_status() const { return exit_status_; }

 private:
  int exit_status_;
};

struct ServiceOptions {
  std::string config_path;
  // Overrides [store] database when not empty.
  std::string db_path;
  ClockKind clock = ClockKind::kMonotonic;
  // Ends the loop by itself after this many ticks; 0 runs until SIGTERM or SIGINT.
  int64_t max_ticks = 0;
  // The SQLite VFS the store opens its database with; empty: the default (tests name one that
  // fails writes on demand).
  std::string store_vfs;
};

class Service {
 public:
  // Reads the configuration, opens the store and the devices. `signals` (may be null: no signal
  // handling, as in tests) must outlive the service. Throws StartupError.
  Service(const ServiceOptions& options, SignalWatch* signals);
  ~Service();

  // Runs the loop until a stop signal or max_ticks; ends a session in progress as stopped and
  // returns 0.
  int Run();
  // One pass of the loop: sleep to the next deadline, one tick, the next deadline. Returns false
  // once a stop signal arrived or max_ticks were run. Run() is Step() until false, then the
  // shutdown; benchmarks and tests drive it directly.
  bool Step();

  // The sessions in the store with their exercises and repetitions, as JSON text (the summary
  // the main job prints). On the real clock only after Run(): until then the store belongs to
  // the recorder's writer thread.
  std::string SummaryJson();

  const StageTimings& timings() const { return timings_; }
  const TickSchedule& schedule() const { return schedule_; }
  const Session& session() const { return *session_; }
  // Where the session's results go: what waits for the store, and why.
  const StoreRecorder& recorder() const { return *recorder_; }
  const RecordMode& record_mode() const { return *record_; }
  int64_t ticks() const { return ticks_; }
  // The kiosk's screen; null for [render] sink = "none".
  const KioskDisplay* display() const { return display_.get(); }
  // Frames that could not be drawn or shown.
  int64_t render_failures() const { return render_failures_; }
  // The speech thread, or null when [voice] is off or no output could be opened.
  hal::SpeechPlayer* speech() const { return speech_.get(); }
  // The body frames discarded as implausible, by reason (daemon/core/frame_plausibility.h).
  const FramePlausibility& frame_checks() const { return plausibility_; }
  // The last STATUS= line (sent once a second, whether or not systemd listens); empty before.
  const std::string& status_text() const { return status_text_; }

  // For fault injection in tests: hands the body source over, to be wrapped (e.g. in one that
  // fails mid-session) and put back with ReplaceBodySource before Run.
  std::unique_ptr<hal::BodySource> TakeBodySource() { return std::move(body_); }
  void ReplaceBodySource(std::unique_ptr<hal::BodySource> source);

 private:
  void Tick();
  void Capture(double now_s);
  void Reload(double now_s);
  void ApplyPendingConfig(double now_s);
  void OpenDevices(const config::DaemonConfig& config);
  void ReopenDisplay(const config::DaemonConfig& config);
  void OpenSpeech(const config::VoiceConfig& voice);
  // Reads `config`'s message catalogue ([kiosk] messages) and hands it to the session (which
  // has taken `config`); a bad file is one log line per problem, and its language shows English.
  void LoadMessages(const config::DaemonConfig& config);
  void Speak();
  KioskDisplay::Drawing Drawing() const;
  void Render();
  void RecordDemonstration(double now_s);
  // The write stage: what the tick sends to the devices (the cue of a repetition that started).
  void Write(const SessionOutputs& outputs);
  // Reads the body source's joints afresh (a new source, or one whose joints changed).
  void UseBodyJoints();
  void ReportStatus(double now_s);

  ServiceOptions options_;
  SignalWatch* signals_;
  config::DaemonConfig config_;
  std::optional<config::DaemonConfig> pending_config_;
  std::unique_ptr<Clock> clock_;
  // The loop's own core on the real clock ([loop] own_core); made before any thread is started,
  // so each of them can keep off it.
  std::unique_ptr<LoopCore> loop_core_;
  std::optional<SessionStore> store_;
  std::unique_ptr<StoreRecorder> recorder_;
  SystemdNotifier notifier_;
  StageTimings timings_;
  TickSchedule schedule_;
  // Shared by the session's runner and the simulated patient; declared before the session, which
  // refers to it.
  PreparedExercises exercises_;
  std::unique_ptr<Session> session_;
  std::shared_ptr<const config::MessageCatalogue> catalogue_;
  std::unique_ptr<RecordMode> record_;

  std::unique_ptr<hal::BodySource> body_;
  std::unique_ptr<hal::Buttons> buttons_;
  std::unique_ptr<hal::UsbHotplugWatch> hotplug_;
  std::unique_ptr<KioskDisplay> display_;
  // Spoken guidance ([voice]); null when off or when no output could be opened.
  std::unique_ptr<hal::SpeechPlayer> speech_;
  SpokenGuidance guidance_;
  std::unique_ptr<motion::StreamBodyPoints> body_points_;
  std::vector<std::string> body_joint_names_;  // what body_points_ was made for
  // The last usable body frame (what metrics, recording and the screen see), and the one the
  // source writes into, swapped in once it passed plausibility_.
  hal::BodyFrame frame_;
  hal::BodyFrame polled_;
  FramePlausibility plausibility_;
  // Why the frames since the last usable one were discarded; kNone after a usable one.
  FrameFault frame_fault_ = FrameFault::kNone;
  double last_frame_s_ = -1e9;  // when the last usable (or nobody-tracked) frame came
  double last_discard_log_s_ = -1e9;
  std::string status_text_;
  motion::BodyPoints points_;
  std::vector<hal::ButtonEvent> button_events_;
  hal::SourceStatus body_status_ = hal::SourceStatus::kNoNewFrame;
  hal::ButtonsStatus buttons_status_ = hal::ButtonsStatus::kOk;
  bool stop_ = false;
  bool running_ = false;
  int64_t ticks_ = 0;
  // The tick the stage timings start from (the last SIGUSR1's; 0: the first).
  int64_t timed_from_tick_ = 0;
  double last_status_s_ = -1e9;
  double last_overrun_log_s_ = -1e9;
  int64_t render_failures_ = 0;
  double last_render_log_s_ = -1e9;
  double last_speech_log_s_ = -1e9;
};

}  // namespace vt::daemon
