#include "daemon/core/session_recorder.h"

#include <cstdio>
#include <string>
#include <utility>

#include "daemon/core/metrics_json.h"

namespace vt::daemon {

RepetitionRecord ToRecord(const RepetitionOutcome& outcome, int64_t exercise_id) {
  RepetitionRecord r;
  r.exercise_id = exercise_id;
  r.index = outcome.index;
  r.start_s = outcome.start_s;
  r.end_s = outcome.end_s;
  r.parameters = {outcome.parameters.amplitude, outcome.parameters.hold_s,
                  outcome.parameters.wait_s, outcome.parameters.speed};
  const motion::RepetitionMetrics& m = outcome.metrics;
  r.metrics.trajectory_m = m.trajectory_m;
  r.metrics.apex_m = m.apex_m;
  r.metrics.hold_m = m.hold_m;
  r.metrics.hold_completion = m.hold_completion;
  r.metrics.rom_elevation_deg = m.rom.elevation_deg;
  r.metrics.rom_plane_deg = m.rom.plane_deg;
  r.metrics.rom_plane = std::string(motion::ElevationPlaneName(m.rom.plane_deg));
  r.metrics.score = m.score;
  r.metrics.score_text = m.score_text;
  r.metrics.violations_json = ViolationsJson(m).dump();
  std::string log;
  for (const std::string& line : outcome.adaptation.log) log += (log.empty() ? "" : "\n") + line;
  r.adaptation_log = log;
  return r;
}

void StoreRecorder::Journal(const std::string& line) {
  std::fprintf(stderr, "vtherapistd: session store: %s\n", line.c_str());
}

void StoreRecorder::Record(PendingWrite write, bool now) {
  const bool waiting = !pending_.empty();
  if (!pending_.Push(std::move(write))) {
    ++lost_;
    ++dropped_past_capacity_;
    if (dropped_past_capacity_ == 1 || now_s_ - last_journal_s_ >= kJournalIntervalS) {
      Journal(std::to_string(pending_.capacity()) +
              " records already wait to be saved: newer ones are dropped (" +
              std::to_string(dropped_past_capacity_) + " so far)");
      last_journal_s_ = now_s_;
    }
  }
  if (!waiting || now) Flush();
}

void StoreRecorder::Flush() {
  const StoreFault before = fault_;
  last_try_s_ = now_s_;
  FlushResult result = pending_.Flush(store_);
  if (before != StoreFault::kNone) {
    written_late_ += result.written;
    late_this_fault_ += result.written;
  }
  lost_ += result.dropped;
  for (const motion::Error& error : result.refused) Journal(error.Message() + " (not kept)");
  if (result.fault != StoreFault::kNone) {
    ++failed_tries_;
    fault_ = result.fault;
    const std::string what = std::string(StoreFaultText(fault_));
    if (before == StoreFault::kNone) {
      fault_since_s_ = now_s_;
      late_this_fault_ = 0;
      Journal("results not saved (" + what + "): " + result.error->Message() + "; " +
              std::to_string(pending_.size()) + " record(s) kept in memory, retried every " +
              std::to_string(static_cast<int>(kRetryIntervalS)) + " s");
      last_journal_s_ = now_s_;
    } else if (fault_ != before || now_s_ - last_journal_s_ >= kJournalIntervalS) {
      Journal("results still not saved (" + what + "): " + result.error->Message() + "; " +
              std::to_string(pending_.size()) + " record(s) waiting");
      last_journal_s_ = now_s_;
    }
    return;
  }
  if (before != StoreFault::kNone) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "results saved again: %lld record(s) written late, after %.0f s of %s",
                  static_cast<long long>(late_this_fault_), now_s_ - fault_since_s_,
                  std::string(StoreFaultText(before)).c_str());
    Journal(line);
    last_journal_s_ = now_s_;
    saved_at_s_ = now_s_;
    fault_ = StoreFault::kNone;
  }
}

void StoreRecorder::Retry(double now_s) {
  now_s_ = now_s;
  if (pending_.empty() || now_s - last_try_s_ < kRetryIntervalS) return;
  Flush();
}

size_t StoreRecorder::FlushAtShutdown() {
  if (pending_.empty()) return 0;
  Flush();
  if (!pending_.empty()) {
    Journal(std::to_string(pending_.size()) + " record(s) could not be saved (" +
            std::string(StoreFaultText(fault_)) + ") and are lost as the service stops");
  }
  return pending_.size();
}

std::string StoreRecorder::ScreenNotice(double now_s) const {
  if (fault_ != StoreFault::kNone) {
    return "Results not saved yet: " + std::string(StoreFaultText(fault_));
  }
  if (now_s - saved_at_s_ < kSavedNoticeS) return "All results saved";
  return "";
}

std::string StoreRecorder::StatusText() const {
  if (fault_ == StoreFault::kNone) return "";
  return "results not saved: " + std::string(StoreFaultText(fault_)) + " (" +
         std::to_string(pending_.size()) + " waiting)";
}

void StoreRecorder::SessionStarted(const SessionRecord& session) {
  session_key_ = next_key_++;
  exercise_key_ = 0;
  Record({session, session_key_, 0}, false);
}

void StoreRecorder::ExerciseStarted(int index, const config::ProgramExercise& exercise) {
  if (session_key_ == 0) return;
  ExerciseRecord record;
  record.index = index;
  record.name = exercise.entry.name;
  record.demonstration = exercise.entry.demonstration;
  record.prescription = exercise.prescription;
  record.sets = exercise.sets;
  exercise_key_ = next_key_++;
  Record({std::move(record), exercise_key_, session_key_}, false);
}

void StoreRecorder::RepetitionDone(const RepetitionOutcome& outcome) {
  if (exercise_key_ == 0) return;
  Record({ToRecord(outcome, 0), 0, exercise_key_}, false);
}

void StoreRecorder::Event(double time_s, std::string_view kind, std::string_view detail) {
  if (session_key_ == 0) return;  // events outside a session go to the log only
  now_s_ = time_s;
  Record({EventRecord{0, time_s, std::string(kind), std::string(detail)}, 0, session_key_}, false);
}

void StoreRecorder::SessionEnded(const SessionEnd& end) {
  if (session_key_ == 0) return;
  // The end is tried at once, with everything still waiting before it.
  Record({end, 0, session_key_}, true);
  session_key_ = exercise_key_ = 0;
  if (pending_.empty()) pending_.ForgetKeys();
}

}  // namespace vt::daemon
