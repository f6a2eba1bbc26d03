// Every text the kiosk shows or says (issue #21), named: the screen's status lines, the session's
// lines, what is spoken, and the compliance measures' phrases (motion/feedback_phrase.h). English
// is built in (message_id.cc), so the unit always has every text; a catalogue file of another
// language (config/message_catalogue.h) gives each key its translation with the same
// placeholders. A placeholder is a lower-case name in braces, "{count}", filled when the text is
// used; no other brace may appear.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "motion/feedback_phrase.h"

namespace vt::config {

enum class MessageId {
  // Status screens: a big title and a line under it.
  kPressStartTitle,
  kPressStartHint,
  kStepIntoViewTitle,
  kStepIntoViewHint,
  kSensorLostTitle,
  kSensorLostHint,
  kWellDoneTitle,
  kWellDoneHint,
  // The exercise screen and the session's lines.
  kScore,
  kRepetitionCount,
  kIdleLine,
  kCountdownLine,
  kExerciseLine,
  kRestLine,
  kPausedLine,
  kNoPersonLine,
  kSensorLostLine,
  kSessionDoneLine,
  // Spoken.
  kSpokenRepetition,
  kSpokenWellDone,
  kSpokenWellDoneScore,
  // The therapist's recording screen: daemon/core/record_mode.h hands them to the screen with
  // their values (config/message_text.h), which says them in its language; its journal, in English.
  kRecordCountdownTitle,
  kRecordCountdownHint,
  kRecordingTitle,
  kRecordingProgress,
  kRecordingProgressNoSensor,
  kRecordSavedTitle,
  kRecordSavedLeftArm,
  kRecordSavedRightArm,
  kRecordSavedBothArms,
  kRecordNotSavedTitle,
  kRecordCancelled,
  kRecordNobodySeen,
  // The store's line on every screen (daemon/core/session_recorder.h, ScreenNotice), handed over
  // the same way, and the reasons it names (daemon/core/store_fault.h; the journal's words too).
  kStoreNotSaved,
  kStoreDiskFull,
  kStoreReadOnly,
  kStoreDiskError,
  kStoreCannotOpen,
  kStoreBusy,
  kStoreRefused,
  kStoreAllSaved,
  kOutboxFull,
  kOutboxWaiting,
  // The compliance measures' phrases, in motion::kFeedbackPhrases' order.
  kBandExcellent,
  kBandGood,
  kBandKeepGoing,
  kBandTryAgain,
  kAdviceFollowedClosely,
  kAdviceReachFurther,
  kAdviceHoldPosition,
  kAdviceFollowPace,
  kAdviceNotSeen,
  kReminderElbowStraight,
  kReminderElbowBent,
  kReminderUpperArmStill,
  kReminderArmToSide,
  kReminderArmInFront,
  kReminderArmInPlane,
};
inline constexpr int kMessageCount = static_cast<int>(MessageId::kReminderArmInPlane) + 1;

// The key a catalogue file names it by ("countdown_line").
std::string_view MessageKey(MessageId id);
// Its built-in English text ("Get ready: {seconds}").
std::string_view EnglishMessage(MessageId id);
// The id of `key`, if it is one.
std::optional<MessageId> MessageIdOfKey(std::string_view key);
// The message of a compliance phrase (none for kNone).
std::optional<MessageId> MessageOf(motion::FeedbackPhrase phrase);

}  // namespace vt::config
