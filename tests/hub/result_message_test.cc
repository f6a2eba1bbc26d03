// The hub's checks of a message (daemon/hub/result_message.h): the three resource types a unit
// sends are accepted as they are, with what the table extracts; each rule refuses what breaks it,
// naming the field; a topic and a resource that disagree on the site or unit are refused.
#include "daemon/hub/result_message.h"

#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/fleet/fhir_time.h"
#include "fleet_resources.h"

namespace vt::daemon::hub {
namespace {

using nlohmann::json;

constexpr char kTopic[] = "vtherapist/clinic/unit-a/results";

// The reason a message is refused for, or "accepted".
std::string Reason(const std::string& payload, const std::string& topic = kTopic,
                   size_t max_bytes = kDefaultMaxMessageBytes) {
  auto message = ParseResultMessage(topic, payload, max_bytes);
  if (message) return "accepted";
  EXPECT_EQ(message.error().file, topic.substr(0, 200));
  return message.error().reason;
}

// A unit's Observation with `edit` applied.
template <typename Edit>
std::string EditedObservation(Edit edit) {
  json observation = json::parse(test::ObservationText(test::Unit("unit-a"), 7, 2));
  edit(observation);
  return observation.dump();
}

TEST(ResultsTopic, ReadsTheSiteAndUnit) {
  auto topic = ParseResultsTopic("vtherapist/clinic-7/unit-3/results");
  ASSERT_TRUE(topic) << topic.error().Message();
  EXPECT_EQ(topic->site, "clinic-7");
  EXPECT_EQ(topic->unit, "unit-3");
  for (const char* bad : {"vtherapist/clinic/results", "vtherapist/a/b/c/results",
                          "vtherapist//unit/results", "other/clinic/unit/results",
                          "vtherapist/clinic/unit/status", "vtherapist/cli nic/unit/results",
                          "vtherapist/clinic/unit-with-a-name-longer-than-32-bytes/results"}) {
    EXPECT_FALSE(ParseResultsTopic(bad)) << bad;
  }
}

TEST(ResultMessage, AcceptsEachResourceTypeAUnitSends) {
  const auto unit = test::Unit("unit-a");
  const std::string observation = test::ObservationText(unit, 7, 2);
  auto message = ParseResultMessage(kTopic, observation);
  ASSERT_TRUE(message) << message.error().Message();
  EXPECT_EQ(message->resource_type, "Observation");
  EXPECT_EQ(message->id, json::parse(observation)["id"]);
  EXPECT_EQ(message->site, "clinic");
  EXPECT_EQ(message->unit, "unit-a");
  EXPECT_EQ(message->patient, json::parse(observation)["subject"]["identifier"]["value"]);
  EXPECT_EQ(message->patient.size(), 64u);
  EXPECT_EQ("Encounter/" + message->encounter, json::parse(observation)["encounter"]["reference"]);
  EXPECT_EQ(message->effective, json::parse(observation)["effectiveDateTime"]);
  EXPECT_EQ(message->payload, observation);

  const std::string encounter = test::EncounterText(unit, 7);
  auto encounter_message = ParseResultMessage(kTopic, encounter);
  ASSERT_TRUE(encounter_message) << encounter_message.error().Message();
  EXPECT_EQ(encounter_message->resource_type, "Encounter");
  EXPECT_EQ(encounter_message->encounter, encounter_message->id);
  EXPECT_EQ(encounter_message->encounter, message->encounter);
  EXPECT_EQ(encounter_message->effective, json::parse(encounter)["period"]["start"]);

  auto request = ParseResultMessage(kTopic, test::ServiceRequestText(unit, 7));
  ASSERT_TRUE(request) << request.error().Message();
  EXPECT_EQ(request->resource_type, "ServiceRequest");
  EXPECT_EQ(request->encounter, message->encounter);
  EXPECT_FALSE(request->effective.empty());
}

TEST(ResultMessage, RefusesWhatIsNotAResourceOfOurs) {
  EXPECT_EQ(Reason(""), "an empty message");
  EXPECT_EQ(Reason("{\"resourceType\": \"Observation\", "), "not JSON (byte 33)");
  EXPECT_EQ(Reason("[1, 2]"), "expected a FHIR resource (a JSON object), got array");
  EXPECT_EQ(Reason("{\"resourceType\": \"Patient\", \"id\": \"x\"}"),
            "resourceType: \"Patient\" is not Observation, Encounter or ServiceRequest");
  EXPECT_EQ(Reason(EditedObservation([](json& o) { o["id"] = "enc-0123"; })),
            "id: \"enc-0123\" is not obs-<32 hex digits> (a Observation of a unit)");
  // Invalid UTF-8 inside a string.
  EXPECT_EQ(Reason("{\"resourceType\": \"\xff\"}").substr(0, 8), "not JSON");
  // A number beyond a double: nlohmann's parser throws out_of_range, not parse_error (a fuzzer
  // finding, tests/fuzz/regressions/result_message/).
  EXPECT_EQ(Reason("{\"resourceType\": -5844569e819}"), "not JSON: a number out of range");
}

TEST(ResultMessage, RefusesAMessageLargerThanTheLimit) {
  const std::string observation = test::ObservationText(test::Unit("unit-a"), 7, 2);
  EXPECT_EQ(Reason(observation, kTopic, observation.size()), "accepted");
  EXPECT_EQ(Reason(observation, kTopic, observation.size() - 1),
            "a message of " + std::to_string(observation.size()) + " bytes, more than " +
                std::to_string(observation.size() - 1));
}

TEST(ResultMessage, RefusesAResourceOfAnotherUnitOrSite) {
  const std::string of_b = test::ObservationText(test::Unit("unit-b"), 7, 2);
  EXPECT_EQ(Reason(of_b).substr(Reason(of_b).find(": ") + 2),
            "identifier[0].system: \"urn:vtherapist:unit:unit-b\" is not this topic's unit "
            "\"unit-a\"");
  const std::string other_site = test::ObservationText(test::Unit("unit-a", "elsewhere"), 7, 2);
  const std::string reason = Reason(other_site);
  EXPECT_NE(reason.find("subject.identifier.system: \"urn:vtherapist:site:elsewhere:patient\" is "
                        "not this topic's site \"clinic\""),
            std::string::npos)
      << reason;
}

TEST(ResultMessage, NamesTheFieldThatBreaksTheShape) {
  struct Case {
    std::function<void(json&)> edit;
    std::string field_and_reason;
  };
  const std::vector<Case> cases = {
      {[](json& o) { o.erase("subject"); }, "subject: expected an object, got nothing"},
      {[](json& o) { o["subject"]["identifier"]["value"] = "Jane Roe"; },
       "subject.identifier.value: \"Jane Roe\" is not a pseudonym (64 hex)"},
      {[](json& o) { o["status"] = "done"; }, "status: \"done\" is not one of FHIR R4's codes"},
      {[](json& o) { o["status"] = 3; }, "status: expected a string, got number"},
      {[](json& o) { o["component"] = json::array(); },
       "component: expected a non-empty array, got array"},
      {[](json& o) { o["component"][1].erase("code"); },
       "component[1].code: expected an object, got nothing"},
      {[](json& o) { o["encounter"]["reference"] = "Encounter/123"; },
       "encounter.reference: \"Encounter/123\" is not Encounter/enc-<32 hex digits>"},
      {[](json& o) { o["effectiveDateTime"] = "2024-02-30T10:00:00Z"; },
       "effectiveDateTime: \"2024-02-30T10:00:00Z\" is not a FHIR dateTime with seconds and a "
       "zone"},
      {[](json& o) { o["identifier"] = "x"; },
       "identifier: expected an array of identifiers, got string"},
  };
  for (const Case& c : cases) {
    const std::string reason = Reason(EditedObservation(c.edit));
    EXPECT_NE(reason.find(": " + c.field_and_reason), std::string::npos)
        << "got: " << reason << "\nexpected: " << c.field_and_reason;
  }
  // Without a time the resource is still one of ours (the unit could not read its clock).
  auto timeless =
      ParseResultMessage(kTopic, EditedObservation([](json& o) { o.erase("effectiveDateTime"); }));
  ASSERT_TRUE(timeless) << timeless.error().Message();
  EXPECT_EQ(timeless->effective, "");
}

TEST(ResultMessage, ChecksTheEncounterAndServiceRequestRules) {
  const auto unit = test::Unit("unit-a");
  json encounter = json::parse(test::EncounterText(unit, 7));
  encounter.erase("class");
  EXPECT_NE(Reason(encounter.dump()).find("class: expected an object"), std::string::npos);
  json request = json::parse(test::ServiceRequestText(unit, 7));
  request["intent"] = "wish";
  EXPECT_NE(Reason(request.dump()).find("intent: \"wish\" is not one of FHIR R4's codes"),
            std::string::npos);
}

TEST(ResultMessage, QuotesAPeersTextShortAndOnOneLine) {
  const std::string long_type = "Patient\n" + std::string(500, 'x');
  const std::string reason = Reason(json({{"resourceType", long_type}}).dump());
  EXPECT_EQ(reason.find('\n'), std::string::npos);
  EXPECT_LT(reason.size(), 160u) << reason;
}

TEST(FhirDateTime, IsCheckedAsPostgresqlWillReadIt) {
  for (const char* good : {"2024-05-01T07:30:00.250Z", "2024-02-29T23:59:59+14:00",
                           "2024-05-01T07:30:00-03:30", "2024-05-01T07:30:00.123456789Z"}) {
    EXPECT_TRUE(fleet::IsFhirDateTimeWithZone(good)) << good;
  }
  for (const char* bad :
       {"2023-02-29T00:00:00Z", "2024-05-01T24:00:00Z", "2024-05-01T07:30:60Z", "2024-05-01",
        "2024-05-01T07:30:00", "2024-05-01T07:30:00.Z", "2024-05-01T07:30:00+15:00",
        "2024-05-01T07:30:00.1234567890Z", "2024-13-01T00:00:00Z"}) {
    EXPECT_FALSE(fleet::IsFhirDateTimeWithZone(bad)) << bad;
  }
}

TEST(RejectedResourceId, IsTheIdOfARefusedResourceWhenItIsAFhirId) {
  json invalid = json::parse(test::ObservationText(test::Unit("unit-a"), 7, 2));
  const std::string id = invalid["id"];
  invalid.erase("subject");
  EXPECT_EQ(RejectedResourceId(invalid.dump()), id);
  EXPECT_EQ(RejectedResourceId("{\"id\": \"obs-1.a\"}"), "obs-1.a");
  EXPECT_EQ(RejectedResourceId("{\"id\": \"a b\"}"), "");
  EXPECT_EQ(RejectedResourceId("{\"id\": \"" + std::string(65, 'a') + "\"}"), "");
  EXPECT_EQ(RejectedResourceId("{\"id\": 7}"), "");
  EXPECT_EQ(RejectedResourceId("[\"id\"]"), "");
  EXPECT_EQ(RejectedResourceId("{\"id\": \"obs-1\""), "");  // not JSON
  EXPECT_EQ(RejectedResourceId("{\"n\": 1e999999, \"id\": \"obs-1\"}"), "");
  EXPECT_EQ(RejectedResourceId(invalid.dump(), 16), "");  // larger than the limit
}

}  // namespace
}  // namespace vt::daemon::hub
