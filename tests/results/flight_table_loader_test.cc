#include "results/flight_table_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "campaign_directory.h"
#include "results/flight_outcome.h"

namespace ridgeline::results {
namespace {

using testing::FreshDirectory;
using testing::Result;
using testing::WriteCampaign;

TEST(FlightTableLoaderTest, GivenRecordsWhenLoadedThenRowsCarryMetricsEventsAndFailures) {
  const std::string directory = FreshDirectory("loader");
  const nlohmann::json settled = {
      {"kind", "step_up"}, {"t_s", 5.0}, {"settled", true}, {"adjustment_time_s", 0.6}, {"overshoot_m", 0.02}};
  const nlohmann::json unsettled = {
      {"kind", "step_down"}, {"t_s", 8.0}, {"settled", false}, {"adjustment_time_s", nullptr}, {"overshoot_m", 0.07}};
  WriteCampaign(directory, {"a"}, 3, 9, [&](const std::string&, int k) {
    if (k == 0) return Result(1.5, "completed", nlohmann::json::array({settled}));
    if (k == 1) return Result(0.8, "completed", nlohmann::json::array({settled, unsettled}));
    return Result(0.2, "crashed", nlohmann::json::array());
  });
  const FlightTable table = LoadFlightTable(directory);
  EXPECT_EQ(table.campaign, "synthetic");
  EXPECT_EQ(table.seed, 9u);
  ASSERT_EQ(table.rows.size(), 3u);
  const auto rows = table.RowsOf("a");
  EXPECT_DOUBLE_EQ(rows[0]->metrics.at("adjustment_time_max_s"), 0.6);
  EXPECT_DOUBLE_EQ(rows[0]->metrics.at("estimator.range_rejected"), 2.0);
  EXPECT_FALSE(rows[0]->failures.at("floor_breach"));
  // Flight 1: an unsettled step down -> never settled (+inf), floor (1 m) breached.
  EXPECT_TRUE(std::isinf(rows[1]->metrics.at("adjustment_time_max_s")));
  EXPECT_TRUE(std::isinf(rows[1]->metrics.at("adjustment_time_step_down_s")));
  EXPECT_DOUBLE_EQ(rows[1]->metrics.at("overshoot_max_m"), 0.07);
  EXPECT_DOUBLE_EQ(rows[1]->metrics.at("unsettled_events"), 1.0);
  EXPECT_TRUE(rows[1]->failures.at("unsettled"));
  EXPECT_TRUE(rows[1]->failures.at("floor_breach"));
  EXPECT_TRUE(rows[2]->failures.at("crash"));
  EXPECT_TRUE(std::isnan(rows[2]->metrics.at("adjustment_time_step_up_s")));  // no such event
}

// A diverged flight and a flight that never flew keep their outcome and are
// counted in the outcome rates, but none of their recorded numbers enters a
// metric distribution: a loader that kept them (a diverged flight's huge
// clearance, an errored flight's zeros) would pass the old tests.
TEST(FlightTableLoaderTest, GivenDivergedAndErroredRecordsThenTheirMetricsAreUndefinedAndTheOutcomeIsKept) {
  const std::string directory = FreshDirectory("loader_diverged");
  const nlohmann::json settled = {
      {"kind", "step_up"}, {"t_s", 5.0}, {"settled", true}, {"adjustment_time_s", 0.6}, {"overshoot_m", 0.02}};
  WriteCampaign(directory, {"a"}, 4, 9, [&](const std::string&, int k) {
    nlohmann::json result = Result(1.5, "completed", nlohmann::json::array({settled}));
    if (k == 1) {
      result = Result(250.0, "diverged", nlohmann::json::array({settled}));
      result["divergence"] = "tilt";
    } else if (k == 2) {
      result = Result(0.0, "diverged", nlohmann::json::array());  // a record without its reason
    } else if (k == 3) {
      result = {{"outcome", "infrastructure_error"},
                {"error", "world build failed"},
                {"attempts", 2},
                {"flown_s", 0.0},
                {"min_clearance_m", 0.0}};
    }
    return result;
  });
  const FlightTable table = LoadFlightTable(directory);
  const auto rows = table.RowsOf("a");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_DOUBLE_EQ(rows[0]->metrics.at("min_clearance_m"), 1.5);
  EXPECT_EQ(rows[1]->outcome, FlightOutcome::kDiverged);
  EXPECT_EQ(rows[1]->divergence, "tilt");
  EXPECT_EQ(rows[2]->divergence, "non_finite");
  EXPECT_EQ(rows[3]->outcome, FlightOutcome::kInfrastructureError);
  EXPECT_EQ(rows[3]->divergence, "");
  for (std::size_t k = 1; k < rows.size(); ++k) {
    for (const auto& [name, value] : rows[k]->metrics) EXPECT_TRUE(std::isnan(value)) << "flight " << k << " " << name;
    EXPECT_FALSE(rows[k]->failures.at("crash")) << k;
  }
  EXPECT_TRUE(rows[1]->failures.at("diverged"));
  EXPECT_TRUE(rows[2]->failures.at("diverged"));
  EXPECT_FALSE(rows[3]->failures.at("diverged"));
  const std::vector<double> clearance = table.Values("a", "min_clearance_m");
  EXPECT_EQ(std::count_if(clearance.begin(), clearance.end(), [](double v) { return !std::isnan(v); }), 1);
}

TEST(FlightTableLoaderTest, RecordedTimeBelowFloorDecidesUnlessAFloorIsGiven) {
  nlohmann::json record = {
      {"variant", "a"}, {"flight", 0}, {"seed", 1}, {"result", Result(1.2, "completed", nlohmann::json::array())}};
  record["result"]["time_below_floor_s"] = 0.25;  // the spec's floor was above 1.2 m
  EXPECT_TRUE(FlightRowFromRecord(record, "r.json", {}).failures.at("floor_breach"));
  FlightTableOptions options;
  options.floor_clearance_m = 1.0;
  options.floor_given = true;
  EXPECT_FALSE(FlightRowFromRecord(record, "r.json", options).failures.at("floor_breach"));
}

TEST(FlightTableLoaderTest, ParametersAndWorldHashOfNewerRecordsAreRead) {
  nlohmann::json record = {{"variant", "a"},
                           {"flight", 4},
                           {"seed", 1},
                           {"world_hash", "abc"},
                           {"parameters", {{"world.boxes.0.size_m.2", 0.5}}},
                           {"result", Result(1.2, "completed", nlohmann::json::array())}};
  const FlightRow row = FlightRowFromRecord(record, "r.json", {});
  EXPECT_EQ(row.world_hash, "abc");
  EXPECT_DOUBLE_EQ(row.parameters.at("world.boxes.0.size_m.2"), 0.5);
}

TEST(FlightTableLoaderTest, BadInputIsRefusedNamingFileAndPath) {
  const std::string directory = FreshDirectory("loader_bad");
  EXPECT_THROW(LoadFlightTable(directory), InputError);  // no manifest
  WriteCampaign(directory, {"a"}, 1, 1,
                [](const std::string&, int) { return Result(1.0, "completed", nlohmann::json::array()); });
  nlohmann::json broken = {{"variant", "a"}, {"flight", 0}, {"seed", 1}, {"result", {{"min_clearance_m", 1.0}}}};
  testing::WriteJson(std::filesystem::path(directory) / "flights/a/000000.json", Seal(broken, kRecordChecksumKey));
  try {
    LoadFlightTable(directory);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("000000.json"), std::string::npos) << message;
    EXPECT_NE(message.find("/result/outcome"), std::string::npos) << message;
  }
}

/// The message of the InputError LoadFlightTable(directory) throws ("" if none).
std::string LoadError(const std::string& directory) {
  try {
    LoadFlightTable(directory);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// An outcome no build writes is no flight this loader can classify: it was
// read as a row that was neither evidence nor anyone's failure.
TEST(FlightTableLoaderTest, GivenAnUnknownOutcomeOrANegativeFlightThenTheRecordIsRefusedNamingThePath) {
  const std::string directory = FreshDirectory("loader_unknown_outcome");
  WriteCampaign(directory, {"a"}, 1, 1,
                [](const std::string&, int) { return Result(1.0, "landed", nlohmann::json::array()); });
  const std::string message = LoadError(directory);
  EXPECT_NE(message.find("000000.json: /result/outcome: expected one of completed, crashed, diverged, "
                         "infrastructure_error, left_world, found \"landed\""),
            std::string::npos)
      << message;
  const nlohmann::json negative = {
      {"variant", "a"}, {"flight", -1}, {"seed", 1}, {"result", Result(1.0, "completed", nlohmann::json::array())}};
  EXPECT_THROW(FlightRowFromRecord(negative, "r.json", {}), InputError);
}

nlohmann::json ReadBack(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(FlightTableLoaderTest, GivenATamperedRecordWhenLoadedThenItIsRefusedNamingTheFile) {
  // Given a sealed campaign whose flight 1 has had its clearance edited after writing
  const std::string directory = FreshDirectory("loader_tampered_record");
  WriteCampaign(directory, {"a"}, 3, 1,
                [](const std::string&, int) { return Result(1.0, "completed", nlohmann::json::array()); });
  const std::filesystem::path record_path = std::filesystem::path(directory) / "flights/a/000001.json";
  ASSERT_EQ(LoadError(directory), "");
  nlohmann::json record = ReadBack(record_path);
  record["result"]["min_clearance_m"] = 5.0;  // checksum left as it was
  testing::WriteJson(record_path, record);
  // When it is loaded, then it is refused, naming the file and the mismatch
  const std::string message = LoadError(directory);
  EXPECT_NE(message.find("000001.json"), std::string::npos) << message;
  EXPECT_NE(message.find("checksum mismatch"), std::string::npos) << message;
}

TEST(FlightTableLoaderTest, GivenARecordWithoutChecksumWhenLoadedThenItIsRefused) {
  const std::string directory = FreshDirectory("loader_unsealed_record");
  WriteCampaign(directory, {"a"}, 2, 1,
                [](const std::string&, int) { return Result(1.0, "completed", nlohmann::json::array()); });
  const std::filesystem::path record_path = std::filesystem::path(directory) / "flights/a/000000.json";
  nlohmann::json record = ReadBack(record_path);
  record.erase(kRecordChecksumKey);
  testing::WriteJson(record_path, record);
  const std::string message = LoadError(directory);
  EXPECT_NE(message.find("000000.json"), std::string::npos) << message;
  EXPECT_NE(message.find("no \"record_checksum\""), std::string::npos) << message;
}

TEST(FlightTableLoaderTest, GivenATamperedManifestWhenLoadedThenItIsRefusedNamingTheFile) {
  const std::string directory = FreshDirectory("loader_tampered_manifest");
  WriteCampaign(directory, {"a"}, 2, 1,
                [](const std::string&, int) { return Result(1.0, "completed", nlohmann::json::array()); });
  const std::filesystem::path manifest_path = std::filesystem::path(directory) / "manifest.json";
  nlohmann::json manifest = ReadBack(manifest_path);
  manifest["seed"] = 2;  // another seed would pair the wrong streams
  testing::WriteJson(manifest_path, manifest);
  const std::string message = LoadError(directory);
  EXPECT_NE(message.find("manifest.json"), std::string::npos) << message;
  EXPECT_NE(message.find("checksum mismatch"), std::string::npos) << message;
  EXPECT_THROW(LoadCampaignGates(directory), InputError);
  EXPECT_THROW(LoadCampaignManifest(directory), InputError);
}

TEST(FlightTableLoaderTest, GivenARecordCopiedUnderAnotherIndexWhenLoadedThenItIsRefused) {
  // A sealed record copied over another flight's file would count one flight twice.
  const std::string directory = FreshDirectory("loader_duplicated_record");
  WriteCampaign(directory, {"a"}, 2, 1,
                [](const std::string&, int) { return Result(1.0, "completed", nlohmann::json::array()); });
  const std::filesystem::path flights = std::filesystem::path(directory) / "flights/a";
  std::filesystem::copy_file(flights / "000000.json", flights / "000001.json",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string message = LoadError(directory);
  EXPECT_NE(message.find("000001.json"), std::string::npos) << message;
  EXPECT_NE(message.find("/flight: 0"), std::string::npos) << message;
}

TEST(FlightTableLoaderTest, AFlightThatLeftItsWorldIsNoEvidence) {
  nlohmann::json result = Result(0.4, "left_world", nlohmann::json::array());
  result["time_below_floor_s"] = 0.3;
  result["left_world"] = {{"t_s", 7.7}, {"position_m", {11.5, 0.0, 1.9}}};
  const nlohmann::json record = {{"variant", "a"}, {"flight", 0}, {"seed", 1}, {"result", result}};
  const FlightRow row = FlightRowFromRecord(record, "r.json", {});
  EXPECT_EQ(row.outcome, FlightOutcome::kLeftWorld);
  EXPECT_FALSE(IsEvidence(row.outcome));
  EXPECT_TRUE(std::isnan(row.metrics.at("min_clearance_m")));
  EXPECT_TRUE(std::isnan(row.metrics.at("time_below_floor_s")));
  for (const auto& [name, failed] : row.failures) EXPECT_FALSE(failed) << name;
  EXPECT_TRUE(row.failures.contains("floor_breach"));
  for (const FlightOutcome outcome : {FlightOutcome::kCompleted, FlightOutcome::kCrashed, FlightOutcome::kDiverged}) {
    EXPECT_TRUE(IsEvidence(outcome)) << OutcomeName(outcome);
  }
}

}  // namespace
}  // namespace ridgeline::results
