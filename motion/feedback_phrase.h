// The phrases the compliance measures tell the patient (paper §5: "an overall performance score
// with explanatory text"), as values rather than text, so the kiosk can say them in the patient's
// language (config/message_catalogue.h). The English wording, which the stored results and the
// clinician's report carry, is defined here once.
#pragma once

#include <string_view>

namespace vt::motion {

enum class FeedbackPhrase {
  kNone,
  // The score's band (repetition_score.h): >= 85, >= 70, >= 50, below.
  kExcellent,
  kGood,
  kKeepGoing,
  kTryAgain,
  // The weakest part of a repetition.
  kFollowedClosely,
  kReachFurther,
  kHoldPosition,
  kFollowPace,
  kNotSeen,
  // A violated constraint's reminder (constraint_check.h).
  kKeepElbowStraight,
  kKeepElbowBent,
  kKeepUpperArmStill,
  kKeepArmToSide,
  kKeepArmInFront,
  kKeepArmInPlane,
};

// Every phrase but kNone, in declaration order.
inline constexpr FeedbackPhrase kFeedbackPhrases[] = {
    FeedbackPhrase::kExcellent,       FeedbackPhrase::kGood,
    FeedbackPhrase::kKeepGoing,       FeedbackPhrase::kTryAgain,
    FeedbackPhrase::kFollowedClosely, FeedbackPhrase::kReachFurther,
    FeedbackPhrase::kHoldPosition,    FeedbackPhrase::kFollowPace,
    FeedbackPhrase::kNotSeen,         FeedbackPhrase::kKeepElbowStraight,
    FeedbackPhrase::kKeepElbowBent,   FeedbackPhrase::kKeepUpperArmStill,
    FeedbackPhrase::kKeepArmToSide,   FeedbackPhrase::kKeepArmInFront,
    FeedbackPhrase::kKeepArmInPlane,
};

// The English text ("Keep your elbow straight"; reminders carry no final full stop); empty for
// kNone.
std::string_view EnglishFeedback(FeedbackPhrase phrase);

// Whether `phrase` is a constraint's reminder (kKeepElbowStraight .. kKeepArmInPlane).
constexpr bool IsReminder(FeedbackPhrase phrase) {
  return phrase >= FeedbackPhrase::kKeepElbowStraight;
}

}  // namespace vt::motion
