// The units' resources against HL7's official FHIR R4 JSON schema (issue #23; config/fhir/,
// daemon/hub/fhir_schema.h): every resource real units' sessions write into their outboxes
// conforms, and so do the edge cases of the records (values not measured, empty texts, sessions
// interrupted or still open); resources that break R4 are refused with the element named; the
// schema check's own limits hold; and a file that is not R4's schema is not taken for one.
#include "daemon/hub/fhir_schema.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/fleet/fhir_resources.h"
#include "fleet_resources.h"
#include "test_fhir_schema.h"
#include "test_support.h"
#include "test_unit.h"

namespace vt::daemon::hub {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The schema's verdict on `resource`, as a test's message.
::testing::AssertionResult Conforms(const json& resource) {
  const auto schema = test::UnitResourceSchema();
  if (schema == nullptr) return ::testing::AssertionFailure() << "no schema";
  if (auto checked = schema->Check(resource); !checked) {
    return ::testing::AssertionFailure() << checked.error().reason << "\n" << resource.dump();
  }
  return ::testing::AssertionSuccess();
}

// The reason `resource` is refused; empty when it is not.
std::string Refusal(const json& resource) {
  const auto schema = test::UnitResourceSchema();
  if (schema == nullptr) return "no schema";
  auto checked = schema->Check(resource);
  return checked ? "" : checked.error().reason;
}

class FhirSchemaTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test::TempDir(std::string("fhir_schema_") + info->name());
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

TEST_F(FhirSchemaTest, EveryResourceRealUnitsWriteConformsToFhirR4) {
  // Two units on the virtual clock: a healthy patient over two sessions, and one who bends the
  // elbow (constraint violations, reminders and adaptation changes in the resources).
  test::TestUnit healthy;
  healthy.sessions = 2;
  test::TestUnit bent;
  bent.unit = "unit-b";
  bent.patient_profile = "bent-elbow";
  bent.seed = 7;
  std::map<std::string, int> types;
  int violations = 0;
  for (const test::TestUnit* unit : {&healthy, &bent}) {
    const std::string db = (dir_ / (unit->unit + ".db")).string();
    ASSERT_TRUE(unit->Run(dir_ / unit->unit, db));
    for (const OutboxRow& row : test::OutboxRows(db)) {
      const json resource = json::parse(row.entry.payload);
      ++types[resource.at("resourceType").get<std::string>()];
      violations += static_cast<int>(row.entry.payload.find("\"code\":\"A\"") != std::string::npos);
      EXPECT_TRUE(Conforms(resource)) << unit->unit << " outbox row " << row.seq;
    }
  }
  // Every type a unit sends was checked: 3 sessions of 2 exercises of 4 and 3 repetitions.
  EXPECT_EQ(types["Encounter"], 3);
  EXPECT_EQ(types["ServiceRequest"], 6);
  EXPECT_EQ(types["Observation"], 21);
  EXPECT_EQ(types.size(), 3u);
  EXPECT_GT(violations, 0) << "the bent elbow's violations were not in the resources";
}

TEST(FhirSchema, TheRecordsEdgeCasesConformToo) {
  const auto unit = test::Unit("unit-a");
  StoredSession open = test::FleetSession(4);
  open.end.reset();  // a session still running, or found open after a power cut
  open.record.program = "";
  StoredSession interrupted = test::FleetSession(5);
  interrupted.end->status = SessionStatus::kInterrupted;
  interrupted.end->summary = "";
  Stored<ExerciseRecord> exercise = test::FleetExercise(5);
  exercise.record.name = "";
  exercise.record.target_rom_deg = kNaN;
  Stored<RepetitionRecord> repetition;
  repetition.id = 9;
  RepetitionRecord& r = repetition.record;
  r.start_s = kNaN;  // on an old database's clock
  r.end_s = kNaN;
  r.metrics.tracked = false;
  r.metrics.trajectory_m = kNaN;
  r.metrics.score = kNaN;
  r.metrics.rom_plane = "";
  r.metrics.checks = {{"ElbowRight", "point", "ShoulderRight", kNaN, 0.5, true, ""}};
  r.adaptation = {{"", kNaN, kNaN, ""}};
  const std::vector<Stored<EventRecord>> events = {{1, EventRecord{5, 1.5, "button", ""}},
                                                   {2, EventRecord{5, 2.0, "state", "idle"}}};
  EXPECT_TRUE(Conforms(fleet::EncounterResource(unit, open)));
  EXPECT_TRUE(Conforms(fleet::EncounterResource(unit, interrupted, events)));
  EXPECT_TRUE(Conforms(fleet::ServiceRequestResource(unit, open, exercise)));
  EXPECT_TRUE(Conforms(fleet::ObservationResource(unit, interrupted, exercise, repetition)));
  EXPECT_TRUE(Conforms(fleet::ObservationResource(unit, open, exercise, repetition)));
}

TEST(FhirSchema, ResourcesThatBreakFhirR4AreRefusedNamingTheElement) {
  const json good = json::parse(test::ObservationText(test::Unit("unit-a"), 1, 2));
  ASSERT_TRUE(Conforms(good));
  json unknown = good;
  unknown["patientName"] = "Jane Roe";  // R4's Observation has no such element
  EXPECT_NE(Refusal(unknown), "");
  json no_code = good;
  no_code.erase("code");  // required (the schema leaves status to the hub's own checks)
  EXPECT_NE(Refusal(no_code).find("code"), std::string::npos) << Refusal(no_code);
  json bad_status = good;
  bad_status["status"] = "done";  // not one of R4's observation-status codes
  EXPECT_NE(Refusal(bad_status).find("status"), std::string::npos) << Refusal(bad_status);
  json string_value = good;
  string_value["component"][0]["valueQuantity"]["value"] = "7";
  EXPECT_NE(Refusal(string_value).find("component[0].valueQuantity.value"), std::string::npos)
      << Refusal(string_value);
  json bad_time = good;
  bad_time["effectiveDateTime"] = "2024-05-01 09:30";
  EXPECT_NE(Refusal(bad_time).find("effectiveDateTime"), std::string::npos) << Refusal(bad_time);
  json empty_text = good;
  empty_text["code"]["text"] = "";  // a FHIR string is never empty
  EXPECT_NE(Refusal(empty_text), "");
  json bad_id = good;
  bad_id["id"] = "obs_1";
  EXPECT_NE(Refusal(bad_id), "");
  json wrong_type = good;
  wrong_type["resourceType"] = "Patient";  // not a type the units send
  EXPECT_NE(Refusal(wrong_type).find("not checked here"), std::string::npos);
  EXPECT_NE(Refusal(json::array()), "");
}

TEST(FhirSchema, AValueIntegerMustBeA32BitInteger) {
  // FHIR R4's integer is 32-bit signed; its JSON schema says only "number" (its pattern is for
  // strings), so without the hub's own check 2^31 or 1.5 would conform.
  const json good = json::parse(test::ObservationText(test::Unit("unit-a"), 1, 2));
  const auto with_integer = [&](const json& value) {
    json resource = good;
    if (!resource.contains("extension")) resource["extension"] = json::array();
    resource["extension"].push_back(
        {{"url", "urn:vtherapist:test-integer"}, {"valueInteger", value}});
    return resource;
  };
  const std::string path =
      "extension[" + std::to_string(with_integer(0)["extension"].size() - 1) + "].valueInteger";
  EXPECT_TRUE(Conforms(with_integer(0)));
  EXPECT_TRUE(Conforms(with_integer(2147483647)));
  EXPECT_TRUE(Conforms(with_integer(-2147483647 - 1)));
  for (const json& bad : {json(2147483648LL), json(-2147483649LL), json(4294967296ULL),
                          json(18446744073709551615ULL), json(1.5), json(1e20), json("7")}) {
    const std::string refusal = Refusal(with_integer(bad));
    EXPECT_NE(refusal.find(path + ": " + bad.dump() + " is not a FHIR integer"),
              std::string::npos)
        << bad.dump() << ": " << refusal;
  }
  // Inside a component too: the walk reaches every element.
  json nested = good;
  nested["component"][0]["extension"] = {
      {{"url", "urn:vtherapist:test-integer"}, {"valueInteger", 3000000000LL}}};
  EXPECT_NE(Refusal(nested).find("component[0].extension[0].valueInteger"), std::string::npos)
      << Refusal(nested);
}

TEST(FhirSchema, StringsAndNestingBeyondTheLimitsAreRefusedNotCrashedOn) {
  // std::regex recurses per character (fhir_schema.h): a megabyte string would end the process.
  json resource = json::parse(test::ObservationText(test::Unit("unit-a"), 1, 2));
  resource["note"] = {{{"text", std::string(kMaxSchemaStringBytes, 'x')}}};
  EXPECT_TRUE(Conforms(resource));
  resource["note"][0]["text"] = std::string(1 << 20, 'x');
  EXPECT_NE(Refusal(resource).find("more than 2048"), std::string::npos) << Refusal(resource);
  resource.erase("note");
  json* level = &resource;
  for (int i = 0; i < 10000; ++i) {
    (*level)["extension"] = json::array({json::object()});
    level = &(*level)["extension"][0];
  }
  EXPECT_NE(Refusal(resource).find("nested deeper than 32"), std::string::npos)
      << Refusal(resource).substr(0, 200);
}

TEST_F(FhirSchemaTest, AFileThatIsNotFhirR4sSchemaIsRefused) {
  auto missing = FhirSchema::Load((dir_ / "none.json").string());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().reason.find("cannot read"), std::string::npos);
  std::ofstream(dir_ / "bad.json") << "{\"id\": ";
  auto bad = FhirSchema::Load((dir_ / "bad.json").string());
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().reason.find("not JSON"), std::string::npos);
  std::ofstream(dir_ / "stu3.json") << R"({"id": "http://hl7.org/fhir/json-schema/3.0",
                                           "definitions": {}})";
  auto stu3 = FhirSchema::Load((dir_ / "stu3.json").string());
  ASSERT_FALSE(stu3);
  EXPECT_NE(stu3.error().reason.find("not FHIR R4"), std::string::npos);
  auto no_type = FhirSchema::Load(test::FhirSchemaPath(), {"Observation", "Therapy"});
  ASSERT_FALSE(no_type);
  EXPECT_NE(no_type.error().reason.find("no definition of Therapy"), std::string::npos);
}

}  // namespace
}  // namespace vt::daemon::hub
