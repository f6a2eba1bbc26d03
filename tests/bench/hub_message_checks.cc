// hub_bench: what the hub's checks of one message cost (daemon/hub/result_message.h), with and
// without HL7's FHIR R4 schema (daemon/hub/fhir_schema.h), per resource type a unit sends: the
// price of "validates every message (schema, ...)" beside the hub's commit per message
// (BENCHMARKS.md, "The fleet at scale"). The resources are a real unit's (tests/hub/
// fleet_resources.h builds them with the fleet's encoder), an Observation with constraint checks
// and adaptation notes as a unit writes them.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "daemon/fleet/fhir_resources.h"
#include "daemon/hub/fhir_schema.h"
#include "daemon/hub/result_message.h"
#include "hub/fleet_resources.h"
#include "test_paths.h"

namespace vt::bench {
namespace {

const daemon::hub::FhirSchema& Schema() {
  static const std::unique_ptr<daemon::hub::FhirSchema> schema = [] {
    auto loaded = daemon::hub::FhirSchema::Load(test::ConfigDir() + "/fhir/fhir.schema.json");
    if (!loaded) {
      std::fprintf(stderr, "hub_bench: %s\n", loaded.error().Message().c_str());
      std::exit(1);
    }
    return std::move(*loaded);
  }();
  return *schema;
}

// An Observation as a unit with a bent elbow writes it: every metric, two constraint checks, an
// adaptation change.
std::string FullObservation() {
  const auto unit = test::Unit("unit-a");
  daemon::Stored<daemon::RepetitionRecord> repetition;
  repetition.id = 7;
  daemon::RepetitionRecord& r = repetition.record;
  r.index = 2;
  r.start_s = 126.0;
  r.end_s = 133.5;
  r.parameters = {0.85, 1.0, 2.0, 1.2};
  r.metrics.trajectory_m = 0.041;
  r.metrics.apex_m = 0.024;
  r.metrics.hold_m = 0.012;
  r.metrics.hold_completion = 0.9;
  r.metrics.rom_elevation_deg = 121.5;
  r.metrics.rom_plane_deg = 12.25;
  r.metrics.rom_plane = "scapular";
  r.metrics.score = 84.5;
  r.metrics.score_text = "Good!";
  r.metrics.target_rom_deg = 118.25;
  r.metrics.checks = {
      {"ElbowRight", "point", "ShoulderRight", 0.031, 1.25, true, "Keep your elbow straight"},
      {"WristRight", "plane", "ElbowRight", 0.012, 0.0, false, ""}};
  r.adaptation = {{"amplitude", 0.8, 0.85, "apex reached with margin"}};
  return daemon::fleet::ObservationResource(unit, test::FleetSession(1), test::FleetExercise(1),
                                            repetition)
      .dump();
}

void Check(benchmark::State& state, const std::string& payload) {
  const daemon::hub::FhirSchema* schema = state.range(0) != 0 ? &Schema() : nullptr;
  const std::string topic = "vtherapist/clinic/unit-a/results";
  for (auto _ : state) {
    auto message = daemon::hub::ParseResultMessage(topic, payload,
                                                   daemon::hub::kDefaultMaxMessageBytes, schema);
    if (!message) state.SkipWithError(message.error().Message().c_str());
    benchmark::DoNotOptimize(message);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * payload.size()));
}

void BM_CheckObservation(benchmark::State& state) { Check(state, FullObservation()); }
void BM_CheckEncounter(benchmark::State& state) {
  Check(state, test::EncounterText(test::Unit("unit-a"), 1));
}
void BM_CheckServiceRequest(benchmark::State& state) {
  Check(state, test::ServiceRequestText(test::Unit("unit-a"), 1));
}
// Arg 0: the hub's own checks only; 1: and the FHIR R4 schema.
BENCHMARK(BM_CheckObservation)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CheckEncounter)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CheckServiceRequest)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Reading the schema at the hub's start.
void BM_LoadSchema(benchmark::State& state) {
  for (auto _ : state) {
    auto schema = daemon::hub::FhirSchema::Load(test::ConfigDir() + "/fhir/fhir.schema.json");
    benchmark::DoNotOptimize(schema);
  }
}
BENCHMARK(BM_LoadSchema)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vt::bench
