#include "motion/feedback_phrase.h"

namespace vt::motion {

std::string_view EnglishFeedback(FeedbackPhrase phrase) {
  switch (phrase) {
    case FeedbackPhrase::kNone:
      return "";
    case FeedbackPhrase::kExcellent:
      return "Excellent!";
    case FeedbackPhrase::kGood:
      return "Good.";
    case FeedbackPhrase::kKeepGoing:
      return "Keep going.";
    case FeedbackPhrase::kTryAgain:
      return "Let's try again.";
    case FeedbackPhrase::kFollowedClosely:
      return "You followed the movement closely.";
    case FeedbackPhrase::kReachFurther:
      return "Try to reach a little further.";
    case FeedbackPhrase::kHoldPosition:
      return "Hold the position until the therapist moves on.";
    case FeedbackPhrase::kFollowPace:
      return "Follow the therapist's pace more closely.";
    case FeedbackPhrase::kNotSeen:
      return "You were not seen: step into view";
    case FeedbackPhrase::kKeepElbowStraight:
      return "Keep your elbow straight";
    case FeedbackPhrase::kKeepElbowBent:
      return "Keep your elbow bent as the therapist does";
    case FeedbackPhrase::kKeepUpperArmStill:
      return "Keep your upper arm still";
    case FeedbackPhrase::kKeepArmToSide:
      return "Keep your arm out to the side";
    case FeedbackPhrase::kKeepArmInFront:
      return "Keep your arm in front of you";
    case FeedbackPhrase::kKeepArmInPlane:
      return "Keep your arm moving in one plane";
  }
  return "";
}

}  // namespace vt::motion
