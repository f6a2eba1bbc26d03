// The keys that choose an on-screen avatar (issue #20), read the same way in [render] (the
// therapist's) and in a program's [patient] table (the patient's). Internal to config/.
#pragma once

#include <string>
#include <string_view>

#include "config/toml_reader.h"
#include "render/render_options.h"

namespace vt::config {

// A body's name ("female_elderly_short"), checked by the one body-name parser
// (vision::ParseBodyName) and refused when it is a blend; whether its file exists is the
// display's to say when it opens (a missing body file is a device that cannot be used).
void ReadBodyName(TableReader& t, std::string_view key, std::string* out);

// "light" | "medium-light" | "medium" | "medium-dark" | "dark".
void ReadSkinTone(TableReader& t, std::string_view key, render::SkinTone* out);

}  // namespace vt::config
