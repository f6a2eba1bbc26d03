// The daemon's configuration (config/daemon_config.h) on arbitrary TOML, written beside links to
// the shipped library, patients and button scripts so that the files it names can be found.
// Invariants: a refusal is the first of every error listed, each naming a file and why; an
// accepted configuration keeps every value inside the schema's ranges.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "config_fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = vt::fuzz::ConfigScratch() / "vtherapist.toml";
  vt::fuzz::WriteInput(path, data, size);
  std::vector<vt::Error> all;
  const auto config = vt::config::LoadDaemonConfig(path.string(), &all);
  if (!config.ok()) {
    vt::fuzz::CheckErrors(config.error(), all);
    return 0;
  }
  VT_FUZZ_CHECK(all.empty(), "accepted with errors: " + all.front().Message());
  vt::fuzz::CheckDaemonConfig(*config);
  return 0;
}
