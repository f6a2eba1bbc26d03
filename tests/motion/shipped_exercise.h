// The shipped demonstration (config/exercises/shoulder-abduction-right, a real UI-PRMD
// recording), loaded once per test binary: the exercise the compliance tests play.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "motion/exercise.h"
#include "test_paths.h"

namespace vt::test {

inline const motion::Exercise& ShippedAbduction() {
  static const std::unique_ptr<motion::Exercise> exercise = [] {
    auto loaded = motion::LoadExercise(vt::test::ConfigDir() +
                                       "/exercises/shoulder-abduction-right/demonstration.csv");
    if (!loaded) ADD_FAILURE() << loaded.error().Message();
    return std::make_unique<motion::Exercise>(std::move(*loaded));
  }();
  return *exercise;
}

}  // namespace vt::test
