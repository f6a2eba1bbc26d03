// The loaders read every field of the motion/ settings structs. These tests count the structs'
// fields, so adding one without reading it in config/ (and documenting it in the header and the
// shipped file) fails here instead of silently never being configurable.
#include <gtest/gtest.h>

#include "motion/adaptation_settings.h"
#include "motion/compliance_settings.h"
#include "motion/parameterized_player.h"
#include "motion/patient_profile.h"

namespace vt::config {
namespace {

// Converts to any field type, so T{AnyField{}, ...} compiles with up to T's field count.
struct AnyField {
  template <typename T>
  operator T() const;  // NOLINT(google-explicit-constructor): declared only, never called
};

template <typename T, typename... Fields>
constexpr int FieldCount() {
  if constexpr (requires { T{Fields{}..., AnyField{}}; }) {
    return FieldCount<T, Fields..., AnyField>();
  } else {
    return static_cast<int>(sizeof...(Fields));
  }
}

TEST(SchemaCoverage, ReadsEveryPrescriptionField) {
  // amplitude, hold_s, wait_s, speed, repetitions (config/prescription_reader.cc).
  EXPECT_EQ(FieldCount<motion::Prescription>(), 5);
}

TEST(SchemaCoverage, ReadsEveryComplianceField) {
  // reaction_time_s, hold_tolerance_m, constraint_tolerance_m, constraint_min_duration_s,
  // score_distance_m, mirror.
  EXPECT_EQ(FieldCount<motion::ComplianceSettings>(), 6);
}

TEST(SchemaCoverage, ReadsEveryAdaptationField) {
  EXPECT_EQ(FieldCount<motion::AdaptationSettings>(), 4);
  EXPECT_EQ(FieldCount<motion::AmplitudeAdaptationSettings>(), 5);
  EXPECT_EQ(FieldCount<motion::HoldAdaptationSettings>(), 5);
  EXPECT_EQ(FieldCount<motion::SpeedAdaptationSettings>(), 5);
  EXPECT_EQ(FieldCount<motion::WaitAdaptationSettings>(), 6);
}

TEST(SchemaCoverage, ReadsEveryPatientProfileField) {
  // config/patient_profile_file.cc reads all 15.
  EXPECT_EQ(FieldCount<motion::PatientProfile>(), 15);
}

}  // namespace
}  // namespace vt::config
