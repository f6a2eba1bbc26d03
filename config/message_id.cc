#include "config/message_id.h"

namespace vt::config {
namespace {

struct MessageEntry {
  std::string_view key;
  std::string_view english;  // empty: the English is the compliance phrase's own
};

// In MessageId's order.
constexpr std::array<MessageEntry, kMessageCount> kMessages = {{
    {"press_start_title", "Press START"},
    {"press_start_hint", "Press the START button to begin your exercise"},
    {"step_into_view_title", "Step into view"},
    {"step_into_view_hint", "Stand about 2 m in front of the screen"},
    {"sensor_lost_title", "Sensor disconnected"},
    {"sensor_lost_hint", "Check the sensor cable. We will resume."},
    {"well_done_title", "Well done!"},
    {"well_done_hint", "Your session is complete"},
    {"score", "Score {score}"},
    {"repetition_count", "Repetition {count} of {total}"},
    {"idle_line", "Press START to begin: {program}"},
    {"countdown_line", "Get ready: {seconds}"},
    {"exercise_line", "{exercise}: repetition {count} of {total}"},
    {"rest_line", "Rest: the next exercise starts in {seconds} s"},
    {"paused_line", "Paused: press START to continue, hold STOP to end"},
    {"no_person_line", "Please step into view"},
    {"sensor_lost_line", "Sensor disconnected: reconnecting"},
    {"session_done_line", "Well done! {done} of {total} repetitions, mean score {score}"},
    {"spoken_repetition", "Repetition {count} of {total}: score {score}."},
    {"spoken_well_done", "Well done!"},
    {"spoken_well_done_score", "Well done! Your score is {score}."},
    // What daemon/core/record_mode.cc shows.
    {"record_countdown_title", "Recording in {seconds}"},
    {"record_countdown_hint", "Stand still, then show the exercise once"},
    {"recording_title", "Recording"},
    {"recording_progress", "{elapsed} s of {limit}: press START when done"},
    {"recording_progress_no_sensor",
     "{elapsed} s of {limit}: press START when done (sensor disconnected)"},
    {"record_saved_title", "Exercise saved"},
    {"record_saved_left_arm", "{name}: left arm, {count} constraint(s)"},
    {"record_saved_right_arm", "{name}: right arm, {count} constraint(s)"},
    {"record_saved_both_arms", "{name}: both arms, {count} constraint(s)"},
    {"record_not_saved_title", "Not saved"},
    {"record_cancelled", "Recording cancelled"},
    {"record_nobody_seen", "Nobody was seen during the recording"},
    // What daemon/core/session_recorder.cc and store_fault.cc show.
    {"store_not_saved", "Results not saved yet: {reason}"},
    {"store_disk_full", "disk full"},
    {"store_read_only", "storage is read-only"},
    {"store_disk_error", "disk error"},
    {"store_cannot_open", "database cannot be opened"},
    {"store_busy", "database busy"},
    {"store_refused", "record refused"},
    {"store_all_saved", "All results saved"},
    {"outbox_full", "Results outbox full: new results stay on this unit"},
    {"outbox_waiting", "{count} results waiting to be sent to the clinic"},
    {"band_excellent", ""},
    {"band_good", ""},
    {"band_keep_going", ""},
    {"band_try_again", ""},
    {"advice_followed_closely", ""},
    {"advice_reach_further", ""},
    {"advice_hold_position", ""},
    {"advice_follow_pace", ""},
    {"advice_not_seen", ""},
    {"reminder_elbow_straight", ""},
    {"reminder_elbow_bent", ""},
    {"reminder_upper_arm_still", ""},
    {"reminder_arm_to_side", ""},
    {"reminder_arm_in_front", ""},
    {"reminder_arm_in_plane", ""},
}};

constexpr int kFirstPhrase = static_cast<int>(MessageId::kBandExcellent);
static_assert(kMessageCount - kFirstPhrase == std::size(motion::kFeedbackPhrases),
              "one message per compliance phrase");

}  // namespace

std::string_view MessageKey(MessageId id) { return kMessages[static_cast<int>(id)].key; }

std::string_view EnglishMessage(MessageId id) {
  const int index = static_cast<int>(id);
  if (index >= kFirstPhrase)
    return motion::EnglishFeedback(motion::kFeedbackPhrases[index - kFirstPhrase]);
  return kMessages[index].english;
}

std::optional<MessageId> MessageIdOfKey(std::string_view key) {
  for (int i = 0; i < kMessageCount; ++i) {
    if (kMessages[i].key == key) return static_cast<MessageId>(i);
  }
  return std::nullopt;
}

std::optional<MessageId> MessageOf(motion::FeedbackPhrase phrase) {
  for (size_t i = 0; i < std::size(motion::kFeedbackPhrases); ++i) {
    if (motion::kFeedbackPhrases[i] == phrase) return static_cast<MessageId>(kFirstPhrase + i);
  }
  return std::nullopt;
}

}  // namespace vt::config
