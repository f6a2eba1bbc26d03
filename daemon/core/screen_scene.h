// What the kiosk shows at one tick (issue #6; the paper's Fig. 6): the exercise screen while a
// session plays (the blue therapist, the patient's red figure, the correction arrow, violated
// joints, the instruction, "Repetition 3 of 10" and the last score), a status screen otherwise
// ("Press START", "Step into view", "Sensor disconnected", "Well done!"). Pure: what to draw, not
// how, so it is tested without a GL context.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>

#include "config/message_catalogue.h"
#include "config/message_text.h"
#include "daemon/core/record_mode.h"
#include "daemon/core/session.h"
#include "render/avatar.h"
#include "render/layout.h"
#include "render/scene.h"

namespace vt::daemon {

// The patient's last captured frame (all empty when nobody was seen).
struct PatientView {
  std::span<const std::string> joint_names;
  std::span<const Eigen::Vector3d> positions;
  std::span<const uint8_t> tracked;
};

// The human bodies the figures are drawn as (issue #20); a null one is drawn as capsules.
struct ScreenAvatars {
  render::Avatar* therapist = nullptr;
  render::Avatar* patient = nullptr;
};

// The scene for `session`'s state, framed for `aspect` (width / height), in the session's
// language. `store_notice`, when not empty, is the line about the results
// (StoreRecorder::ScreenNotice: "Results not saved yet: disk full"), said in that language on a
// light panel under the screen's top line, on every screen.
render::Scene BuildScreenScene(const Session& session, const PatientView& patient,
                               render::FigureLayout layout, double aspect,
                               const config::MessageText& store_notice = {},
                               ScreenAvatars avatars = {});

// Where the store's notice goes, fractions of the screen height: its top and its line height.
inline constexpr double kStoreNoticeY = 0.21;  // under an instruction of two lines
inline constexpr double kStoreNoticeHeight = 0.05;

// The scene while `record` is active: its title and line, in the language of `messages`, over
// the demonstrator's live figure. `avatar`, when set, draws the demonstrator (as the therapist).
render::Scene BuildRecordScreen(const RecordMode& record, const config::Messages& messages,
                                const PatientView& demonstrator, double aspect,
                                render::Avatar* avatar = nullptr);

}  // namespace vt::daemon
