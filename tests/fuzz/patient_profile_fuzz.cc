// Simulated patient profiles (config/patient_profile_file.h) on arbitrary TOML. Invariants: a
// refusal names the profile and is the first of every error listed; an accepted profile keeps
// every field inside the ranges the header lists.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "config/patient_profile_file.h"
#include "config_fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = vt::fuzz::ScratchDir() / "profile.toml";
  vt::fuzz::WriteInput(path, data, size);
  std::vector<vt::Error> all;
  const auto profile = vt::config::LoadPatientProfile(path.string(), &all);
  if (!profile.ok()) {
    vt::fuzz::CheckErrors(profile.error(), all);
    vt::fuzz::CheckError(profile.error(), path.string());
    return 0;
  }
  VT_FUZZ_CHECK(all.empty(), "accepted with errors: " + all.front().Message());
  const auto& p = *profile;
  VT_FUZZ_CHECK(!p.name.empty() && p.name.size() <= 100, p.name);
  VT_FUZZ_RANGE(p.reachable_fraction, 0, 1, true);
  VT_FUZZ_RANGE(p.hold_endurance_s, 0, 1e9);
  VT_FUZZ_RANGE(p.fatigue_s_per_rep, 0, 600);
  VT_FUZZ_RANGE(p.sag_fraction, 0, 1);
  VT_FUZZ_RANGE(p.lag_s, 0, 10);
  VT_FUZZ_RANGE(p.speed_fraction, 0, 1, true);
  VT_FUZZ_RANGE(p.tremor_m, 0, 0.2);
  VT_FUZZ_RANGE(p.tremor_hz, 0, 30);
  VT_FUZZ_RANGE(p.jitter_m, 0, 0.1);
  VT_FUZZ_RANGE(p.elbow_bend_deg, 0, 150);
  VT_FUZZ_CHECK(p.seed <= (uint64_t{1} << 63) - 1, std::to_string(p.seed));
  return 0;
}
