#include "config/avatar_keys.h"

#include "vision/body_name.h"

namespace vt::config {

void ReadBodyName(TableReader& t, std::string_view key, std::string* out) {
  std::string name;
  if (!t.Has(key) || !t.String(key, &name)) return;
  auto parsed = vision::ParseBodyName(name);
  if (!parsed) {
    t.Fail(key, parsed.error().reason);
  } else if (parsed->is_blend()) {
    t.Fail(key, TableReader::Quote(name) + " is a blend; an avatar is one body");
  } else {
    *out = name;
  }
}

void ReadSkinTone(TableReader& t, std::string_view key, render::SkinTone* out) {
  using render::SkinTone;
  using render::SkinToneName;
  t.Choice(key,
           {{SkinToneName(SkinTone::kLight), SkinTone::kLight},
            {SkinToneName(SkinTone::kMediumLight), SkinTone::kMediumLight},
            {SkinToneName(SkinTone::kMedium), SkinTone::kMedium},
            {SkinToneName(SkinTone::kMediumDark), SkinTone::kMediumDark},
            {SkinToneName(SkinTone::kDark), SkinTone::kDark}},
           out);
}

}  // namespace vt::config
