#include <gtest/gtest.h>

#include "hal/buttons.h"

namespace vt::hal {
namespace {

TEST(ButtonNames, SpellButtonsKindsAndStatuses) {
  EXPECT_EQ(ButtonName(Button::kStart), "start");
  EXPECT_EQ(ButtonName(Button::kStop), "stop");
  EXPECT_EQ(PressKindName(PressKind::kShort), "short");
  EXPECT_EQ(PressKindName(PressKind::kLong), "long");
  EXPECT_EQ(ButtonsStatusName(ButtonsStatus::kOk), "ok");
  EXPECT_EQ(ButtonsStatusName(ButtonsStatus::kDisconnected), "disconnected");
}

TEST(ButtonNames, ReadBackWhatTheyWrite) {
  for (Button button : {Button::kStart, Button::kStop}) {
    EXPECT_EQ(ButtonFromName(ButtonName(button)), button);
  }
  EXPECT_EQ(ButtonFromName("Start"), std::nullopt);
  EXPECT_EQ(ButtonFromName(""), std::nullopt);
  static_assert(ButtonFromName("stop") == Button::kStop);
}

TEST(ButtonEvent, ComparesByEveryField) {
  const ButtonEvent event{Button::kStop, PressKind::kLong, 2.5};
  EXPECT_EQ(event, (ButtonEvent{Button::kStop, PressKind::kLong, 2.5}));
  EXPECT_NE(event, (ButtonEvent{Button::kStart, PressKind::kLong, 2.5}));
  EXPECT_NE(event, (ButtonEvent{Button::kStop, PressKind::kShort, 2.5}));
  EXPECT_NE(event, (ButtonEvent{Button::kStop, PressKind::kLong, 2.6}));
}

}  // namespace
}  // namespace vt::hal
