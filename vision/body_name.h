// The names of the skinned bodies (assets/human/, config/bodies/): one body ("male_average") or a
// blend of two ("male_average+male_heavy@0.3"). The one parser of body names: the command line,
// the depth manifest (vision/depth_manifest.h) and the configuration's avatar keys all read them
// with it. Pure text, so config/ may include it like an option header.
#pragma once

#include <string>
#include <string_view>

#include "base/result.h"

namespace vt::vision {

// A body named "A+B@W": W (in [0, 1]) of body B blended into body A. A plain "A" is A with W = 0
// and an empty B.
struct BodyBlendName {
  std::string a;
  std::string b;  // Empty for a single body.
  double weight_b = 0;

  bool is_blend() const { return !b.empty(); }
};

// Parses "A" or "A+B@W" (e.g. "male_average+male_heavy@0.3"): names are [a-z][a-z0-9_]* (so a
// name cannot reach outside the bodies' folder), A and B differ, W is digits[.digits] in [0, 1].
// Errors quote the text and say what is wrong.
Result<BodyBlendName> ParseBodyName(std::string_view text);

// The text ParseBodyName reads back to `name` exactly (the weight's shortest fixed digits).
std::string FormatBodyName(const BodyBlendName& name);

}  // namespace vt::vision
