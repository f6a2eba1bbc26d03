// The shipped configuration folder (config/) of the tree this program was built from: where
// `vtherapist simulate` finds a patient profile given by name.
//
// Defined in a source that daemon/CMakeLists.txt generates, so that no other file's command line
// holds the clone's path and ccache can reuse their objects from a build in another clone.
#pragma once

#include <string>

namespace vt::cli {

std::string ShippedConfigDir();

}  // namespace vt::cli
