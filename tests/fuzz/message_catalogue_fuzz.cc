// The kiosk's message catalogue files (config/message_catalogue.h) on arbitrary TOML.
// Invariants: a refusal names the file and is the first of every error listed; an accepted file
// has every message, non-empty, at most 400 bytes, with exactly English's placeholders, and
// formatting each with every placeholder filled leaves no brace behind.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "config/message_catalogue.h"
#include "config_fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = vt::fuzz::ScratchDir() / "de.toml";
  vt::fuzz::WriteInput(path, data, size);
  std::vector<vt::Error> all;
  const auto messages = vt::config::LoadMessagesFile(path.string(), &all);
  if (!messages.ok()) {
    vt::fuzz::CheckErrors(messages.error(), all);
    vt::fuzz::CheckError(messages.error(), path.string());
    return 0;
  }
  VT_FUZZ_CHECK(all.empty(), "accepted with errors: " + all.front().Message());
  VT_FUZZ_CHECK((*messages)->language() == "de", (*messages)->language());
  for (int i = 0; i < vt::config::kMessageCount; ++i) {
    const auto id = static_cast<vt::config::MessageId>(i);
    const std::string_view text = (*messages)->Text(id);
    VT_FUZZ_CHECK(!text.empty() && text.size() <= 400, std::string(text));
    const auto names = vt::config::MessagePlaceholders(text);
    VT_FUZZ_CHECK(
        names.ok() && *names == *vt::config::MessagePlaceholders(vt::config::EnglishMessage(id)),
        std::string(text));
    const std::string filled = (*messages)->Format(id, {{"score", "1"},
                                                        {"count", "1"},
                                                        {"total", "1"},
                                                        {"done", "1"},
                                                        {"seconds", "1"},
                                                        {"program", "p"},
                                                        {"exercise", "e"}});
    VT_FUZZ_CHECK(filled.find('{') == std::string::npos && filled.find('}') == std::string::npos,
                  filled);
  }
  return 0;
}
