// The shared assets' skinned bodies (../shared/assets/human), each read once per test binary.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "test_support.h"
#include "vision/human_body.h"

namespace vt::vision::test {

// `file` without its extension, e.g. "female_average_lowpoly". A body that cannot be read is a
// test failure and an empty body.
inline const HumanBody& SharedBody(const std::string& file) {
  static std::map<std::string, HumanBody> bodies;
  auto it = bodies.find(file);
  if (it == bodies.end()) {
    auto loaded = LoadHumanBody(vt::test::SharedDataDir() + "/../assets/human/" + file + ".glb");
    EXPECT_TRUE(loaded) << loaded.error().Message();
    it = bodies.emplace(file, loaded ? std::move(*loaded) : HumanBody{}).first;
  }
  return it->second;
}

}  // namespace vt::vision::test
