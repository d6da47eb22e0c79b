#include "results/flight_record.h"

#include <gtest/gtest.h>

#include <climits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "results/flight_table.h"
#include "results/json_input.h"
#include "results/record_checksum.h"

namespace ridgeline::results {
namespace {

// flights/pid/000001.json of `ridgeline run tests/campaigns/data/small_campaign.json
// --flights 2 --variants pid`, written by the build before FlightRecord existed:
// the bytes every later build must write for the same flight.
constexpr const char* kWrittenRecord = R"RECORD({
  "campaign": "small",
  "flight": 1,
  "parameters": {
    "mission.heading_deg": 2.5,
    "mission.set_clearance_m": 1.5090550362860446,
    "mission.speed_m_s": 1.6045753959693756,
    "sensors.rangefinder.rate_hz": 397,
    "vehicle.mass_kg": 1.1116851321861267,
    "vehicle.thrust_coefficient": 1.4216754159064368e-07,
    "world.boxes.0.size_m.2": 0.5
  },
  "record_checksum": "fnv1a64:5a7fb75b63f338f8",
  "result": {
    "crash": null,
    "crashed": false,
    "estimator": {
      "barometer_fused": 0,
      "barometer_rejected": 0,
      "name": "paper_ekf",
      "range_fused": 1586,
      "range_rejected": 2,
      "terrain_resets": 0
    },
    "events": [
      {
        "adjustment_time_s": null,
        "kind": "step_up",
        "overshoot_m": 0.0,
        "rise_time_s": null,
        "settled": false,
        "step_m": 0.5,
        "t_s": 1.564,
        "x_m": 2.5012973303296406
      },
      {
        "adjustment_time_s": null,
        "kind": "step_down",
        "overshoot_m": 0.0,
        "rise_time_s": null,
        "settled": false,
        "step_m": -0.5,
        "t_s": 2.187,
        "x_m": 3.5006554534655154
      }
    ],
    "flown_s": 4.0,
    "height_estimate_error_max_m": 0.5341184630179518,
    "height_estimate_error_rms_m": 0.02648688088508429,
    "max_tracking_error_m": 0.5031816713437756,
    "min_clearance_3d_m": null,
    "min_clearance_m": 1.005873364942269,
    "motor_saturation_time_s": 0.0040000000000000036,
    "outcome": "completed",
    "p95_tracking_error_m": 0.4773179774900125,
    "rms_tracking_error_m": 0.1887473345465878,
    "time_below_floor_s": 0.0
  },
  "seed": 42,
  "variant": "pid",
  "world_hash": "fnv1a64:2c7c7e436677299b"
}
)RECORD";

/// The result block a flight of `outcome` has in a record the runner writes.
nlohmann::json ResultOf(const std::string& outcome) {
  nlohmann::json result = {{"outcome", outcome},
                           {"crashed", outcome == "crashed"},
                           {"crash", nullptr},
                           {"flown_s", 4.0},
                           {"events", nlohmann::json::array({{{"kind", "step_up"},
                                                              {"settled", true},
                                                              {"adjustment_time_s", 0.61},
                                                              {"overshoot_m", 0.02},
                                                              {"rise_time_s", nullptr}}})},
                           {"min_clearance_m", 1.25},
                           {"min_clearance_3d_m", nullptr},
                           {"estimator", {{"name", "paper_ekf"}, {"range_fused", 1586}, {"range_rejected", 2}}}};
  if (outcome == "crashed") result["crash"] = {{"t_s", 3.0}, {"position_m", {1.0, 0.0, 0.1}}};
  if (outcome == "diverged") result["divergence"] = "tilt";
  if (outcome == "left_world") result["left_world"] = {{"t_s", 3.5}, {"position_m", {20.5, 0.0, 1.9}}};
  if (outcome == "infrastructure_error") {
    result["error"] = "flight wall-time limit of 1e-09 s exceeded";
    result["attempts"] = 2;
    result["events"] = nlohmann::json::array();
  }
  return result;
}

nlohmann::json RecordOf(const std::string& outcome) {
  return {{"campaign", "small"},
          {"variant", "pid"},
          {"flight", 7},
          {"seed", 42},
          {"parameters", {{"mission.speed_m_s", 1.6045753959693756}, {"sensors.rangefinder.rate_hz", 397}}},
          {"world_hash",
           outcome == "infrastructure_error" ? nlohmann::json(nullptr) : nlohmann::json("fnv1a64:2c7c7e436677299b")},
          {"result", ResultOf(outcome)}};
}

/// The InputError message FromJson gives for `record`, or "" when it accepts it.
std::string Refusal(const nlohmann::json& record) {
  try {
    FlightRecord::FromJson(record, "flights/pid/000007.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(FlightRecordTest, ARecordAnEarlierBuildWroteReadsAndWritesBackToTheSameBytes) {
  const nlohmann::json written = ParseJson(kWrittenRecord);
  ASSERT_EQ(ChecksumProblem(written, kRecordChecksumKey), "");
  const FlightRecord record = FlightRecord::FromJson(written, "000001.json");
  EXPECT_EQ(record.campaign, "small");
  EXPECT_EQ(record.variant, "pid");
  EXPECT_EQ(record.flight, 1);
  EXPECT_EQ(record.seed, 42u);
  EXPECT_EQ(record.world_hash, "fnv1a64:2c7c7e436677299b");
  EXPECT_EQ(record.outcome, FlightOutcome::kCompleted);
  EXPECT_FALSE(record.error.has_value());
  EXPECT_FALSE(record.attempts.has_value());
  EXPECT_EQ(record.parameters.at("sensors.rangefinder.rate_hz").dump(), "397");  // an integer stays one
  EXPECT_EQ(record.MinClearance(), 1.005873364942269);
  EXPECT_EQ(record.Events().size(), 2u);
  EXPECT_EQ(record.Divergence(), "");
  EXPECT_EQ(Seal(record.ToJson(), kRecordChecksumKey).dump(2) + "\n", kWrittenRecord);
}

TEST(FlightRecordTest, EveryOutcomeKindRoundTripsThroughItsTypedFields) {
  const struct {
    const char* name;
    FlightOutcome outcome;
  } kCases[] = {{"completed", FlightOutcome::kCompleted},
                {"crashed", FlightOutcome::kCrashed},
                {"diverged", FlightOutcome::kDiverged},
                {"infrastructure_error", FlightOutcome::kInfrastructureError},
                {"left_world", FlightOutcome::kLeftWorld}};
  for (const auto& expected : kCases) {
    const nlohmann::json json = RecordOf(expected.name);
    const FlightRecord record = FlightRecord::FromJson(json, "r.json");
    EXPECT_EQ(record.outcome, expected.outcome) << expected.name;
    EXPECT_FALSE(record.summary.contains("outcome")) << expected.name;
    EXPECT_EQ(record.ToJson(), json) << expected.name;
    EXPECT_EQ(record.ToJson().dump(2), json.dump(2)) << expected.name;
    EXPECT_EQ(FlightRecord::FromJson(record.ToJson(), "again.json").ToJson(), json) << expected.name;
    const bool not_flown = expected.outcome == FlightOutcome::kInfrastructureError;
    EXPECT_EQ(record.error.has_value(), not_flown) << expected.name;
    EXPECT_EQ(record.attempts, not_flown ? std::optional<int>(2) : std::nullopt) << expected.name;
    EXPECT_EQ(record.world_hash.has_value(), !not_flown) << expected.name;
    EXPECT_EQ(record.Divergence(), expected.outcome == FlightOutcome::kDiverged ? "tilt" : "") << expected.name;
    EXPECT_EQ(record.MinClearance(), 1.25) << expected.name;
  }
}

TEST(FlightRecordTest, ADivergedRecordWithoutItsReasonIsNonFinite) {
  nlohmann::json json = RecordOf("diverged");
  json["result"].erase("divergence");
  EXPECT_EQ(FlightRecord::FromJson(json, "r.json").Divergence(), "non_finite");
}

TEST(FlightRecordTest, ABrokenCopyIsRefusedNamingTheFileAndTheJsonPath) {
  const std::string file = "flights/pid/000007.json: ";
  nlohmann::json missing_result = RecordOf("completed");
  missing_result.erase("result");
  EXPECT_EQ(Refusal(missing_result), file + "/result: missing (expected in a flight record)");

  nlohmann::json outcome_number = RecordOf("completed");
  outcome_number["result"]["outcome"] = 3;
  EXPECT_EQ(Refusal(outcome_number),
            file +
                "/result/outcome: expected one of completed, crashed, diverged, infrastructure_error, "
                "left_world, found 3");

  nlohmann::json unknown_outcome = RecordOf("completed");
  unknown_outcome["result"]["outcome"] = "landed";
  EXPECT_EQ(Refusal(unknown_outcome),
            file +
                "/result/outcome: expected one of completed, crashed, diverged, infrastructure_error, "
                "left_world, found \"landed\"");

  nlohmann::json negative_flight = RecordOf("completed");
  negative_flight["flight"] = -1;
  EXPECT_EQ(Refusal(negative_flight), file + "/flight: expected a flight index >= 0, found -1");

  nlohmann::json fractional_flight = RecordOf("completed");
  fractional_flight["flight"] = 1.5;
  EXPECT_EQ(Refusal(fractional_flight), file + "/flight: expected an integer in range, found 1.5");

  nlohmann::json missing_outcome = RecordOf("completed");
  missing_outcome["result"].erase("outcome");
  EXPECT_EQ(Refusal(missing_outcome), file + "/result/outcome: missing (expected in a flight record)");

  nlohmann::json result_array = RecordOf("completed");
  result_array["result"] = nlohmann::json::array();
  EXPECT_EQ(Refusal(result_array), file + "/result: expected an object, found []");

  nlohmann::json variant_number = RecordOf("completed");
  variant_number["variant"] = 1;
  EXPECT_EQ(Refusal(variant_number), file + "/variant: expected a string, found 1");

  nlohmann::json parameters_array = RecordOf("completed");
  parameters_array["parameters"] = {1.0};
  EXPECT_EQ(Refusal(parameters_array), file + "/parameters: expected an object of drawn values, found [1.0]");

  nlohmann::json attempts_zero = RecordOf("infrastructure_error");
  attempts_zero["result"]["attempts"] = 0;
  EXPECT_EQ(Refusal(attempts_zero), file + "/result/attempts: expected an integer >= 1, found 0");

  nlohmann::json events_object = RecordOf("completed");
  events_object["result"]["events"] = nlohmann::json::object();
  EXPECT_EQ(Refusal(events_object), file + "/result/events: expected an array of events");

  EXPECT_EQ(Refusal(nlohmann::json::array()), file + "/variant: missing (expected in a flight record)");
  EXPECT_EQ(Refusal(RecordOf("completed")), "");
}

TEST(FlightRecordTest, RecordPathIsTheZeroPaddedIndexUnderItsVariantsFolder) {
  EXPECT_EQ(RecordFileName(0), "000000.json");
  EXPECT_EQ(RecordFileName(42), "000042.json");
  EXPECT_EQ(RecordFileName(999999), "999999.json");
  EXPECT_EQ(RecordFileName(1000000), "1000000.json");
  EXPECT_EQ(RecordPath("/out/camp", "pid", 3).string(), "/out/camp/flights/pid/000003.json");
  EXPECT_EQ(RecordPath("", "cascade", 12).string(), "flights/cascade/000012.json");
  EXPECT_THROW(RecordFileName(-1), std::invalid_argument);
  EXPECT_THROW(RecordPath("/out", "pid", -3), std::invalid_argument);
}

TEST(FlightRecordTest, EveryRecordFileNameParsesBackToItsIndex) {
  for (const int flight : {0, 1, 9, 10, 42, 99999, 100000, 999999, 1000000, 9999999, INT_MAX}) {
    EXPECT_EQ(ParseRecordFileName(RecordFileName(flight)), flight) << flight;
    EXPECT_EQ(ParseRecordFileName(RecordPath("/out", "pid", flight).filename().string()), flight) << flight;
  }
}

TEST(FlightRecordTest, NamesThatAreNotRecordsAreRefused) {
  for (const char* name : {"12.json", "abc.json", "000001.json.tmp", "000001.json.tmp.4242", "0000001.json",
                           "-00001.json", "+00001.json", " 00001.json", "00001a.json", "000001.JSON", "000001", ".json",
                           "", "manifest.json", "99999999999.json", "0x0001.json"}) {
    EXPECT_FALSE(ParseRecordFileName(name).has_value()) << '"' << name << '"';
  }
}

}  // namespace
}  // namespace ridgeline::results
