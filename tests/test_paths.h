// Where the tests find the project's files and programs.
//
// The paths live in one generated source (tests/CMakeLists.txt, `vt_test_paths`), not in every
// test's command line: a test's object code then does not depend on where the clone is, so
// ccache can hand it to a build in another clone (scripts/build, BENCHMARKS.md "Build and CI").
#pragma once

#include <string>

namespace vt::test {

std::string ConfigDir();      // config/: the shipped configuration and exercise library
std::string SharedDataDir();  // ../shared/data: the real recordings
std::string TestDataDir();    // tests/data: the project's own test inputs
std::string SystemdDir();     // systemd/: the shipped unit and udev rule
std::string DaemonBinary();   // the built vtherapistd
std::string CliBinary();      // the built vtherapist
std::string UplinkBinary();   // the built vtherapist-uplink
std::string HubBinary();      // the built vtherapist-hub
std::string ScriptsDir();     // scripts/: the demonstrations

}  // namespace vt::test
