// The hub's message checks (daemon/hub/result_message.h) on arbitrary bytes from a unit: the
// first byte picks the topic (the unit's own, another unit's, a bad one), the rest is the
// payload. Invariants: never a crash; a refusal names the topic and gives a one-line reason; an
// accepted message has an id of its type's prefix and 32 hex digits, the topic's site and unit, a
// 64-digit pseudonym and an encounter id; the id of a refused one, for its receipt, is a FHIR id
// or empty. A message the hub's own checks accept is checked again with HL7's FHIR R4 schema
// (config/fhir/fhir.schema.json, as vtherapist-hub does; daemon/hub/fhir_schema.h): the schema
// may refuse it, with the same one-line reason rules, never crash on it (valijson's std::regex
// and its recursion are what the schema check's limits guard), and what it accepts is what the
// checks without it accepted.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "daemon/hub/fhir_schema.h"
#include "daemon/hub/result_message.h"
#include "fuzz_support.h"
#include "test_paths.h"

namespace {

// The schema, read once (about 0.1 s): a harness that cannot read it stops at once, rather than
// fuzz without it.
const vt::daemon::hub::FhirSchema& Schema() {
  static const std::unique_ptr<vt::daemon::hub::FhirSchema> schema = [] {
    auto loaded =
        vt::daemon::hub::FhirSchema::Load(vt::test::ConfigDir() + "/fhir/fhir.schema.json");
    if (!loaded) {
      std::fprintf(stderr, "result_message_fuzz: %s\n", loaded.error().Message().c_str());
      std::abort();
    }
    return std::move(*loaded);
  }();
  return *schema;
}

void CheckRefusal(const vt::Error& error, std::string_view topic) {
  VT_FUZZ_CHECK(error.file == topic, "the error names " + error.file);
  VT_FUZZ_CHECK(!error.reason.empty() && error.reason.find('\n') == std::string::npos,
                error.reason);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static constexpr std::string_view kTopics[] = {"vtherapist/clinic/unit-a/results",
                                                 "vtherapist/clinic/unit-b/results",
                                                 "vtherapist/clinic/results"};
  const std::string_view topic = kTopics[data[0] % 3];
  const std::string_view payload(reinterpret_cast<const char*>(data + 1), size - 1);
  auto message = vt::daemon::hub::ParseResultMessage(topic, payload, 65536);
  if (!message) {
    CheckRefusal(message.error(), topic);
    // The id a rejection's receipt names, when it can be read: a FHIR id, never more.
    const std::string id = vt::daemon::hub::RejectedResourceId(payload, 65536);
    VT_FUZZ_CHECK(id.size() <= 64 && id.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                          "0123456789-.") == std::string::npos,
                  id);
    return 0;
  }
  VT_FUZZ_CHECK(topic != kTopics[2], "accepted on a bad topic");
  VT_FUZZ_CHECK(message->unit == (data[0] % 3 == 0 ? "unit-a" : "unit-b"), message->unit);
  VT_FUZZ_CHECK(message->site == "clinic", message->site);
  VT_FUZZ_CHECK(message->patient.size() == 64, message->patient);
  VT_FUZZ_CHECK(message->id.size() >= 35 && message->id.size() <= 36, message->id);
  VT_FUZZ_CHECK(message->encounter.size() == 36 && message->encounter.rfind("enc-", 0) == 0,
                message->encounter);
  VT_FUZZ_CHECK(message->payload == payload, "the payload is not the one received");
  // The schema runs only on what the hub's own checks let through, as in the hub.
  auto checked = vt::daemon::hub::ParseResultMessage(topic, payload, 65536, &Schema());
  if (!checked) {
    CheckRefusal(checked.error(), topic);
    // A schema refusal names the resource it refused.
    VT_FUZZ_CHECK(checked.error().reason.find(message->id) != std::string::npos,
                  checked.error().reason);
    return 0;
  }
  VT_FUZZ_CHECK(checked->id == message->id && checked->patient == message->patient &&
                    checked->encounter == message->encounter &&
                    checked->effective == message->effective,
                "the schema changed what the message says");
  return 0;
}
