// HL7's FHIR R4 schema as the shipped configuration has it (config/fhir/fhir.schema.json), read
// once per test program: the check every hub in the tests runs (daemon/hub/fhir_schema.h).
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "daemon/hub/fhir_schema.h"
#include "test_paths.h"

namespace vt::test {

inline std::string FhirSchemaPath() { return ConfigDir() + "/fhir/fhir.schema.json"; }

// The schema of the resource types the units send; null, with a failure recorded, when it cannot
// be read.
inline std::shared_ptr<const daemon::hub::FhirSchema> UnitResourceSchema() {
  static const std::shared_ptr<const daemon::hub::FhirSchema> schema =
      []() -> std::shared_ptr<const daemon::hub::FhirSchema> {
    auto loaded = daemon::hub::FhirSchema::Load(FhirSchemaPath());
    if (!loaded) {
      ADD_FAILURE() << loaded.error().Message();
      return nullptr;
    }
    return std::move(*loaded);
  }();
  return schema;
}

}  // namespace vt::test
