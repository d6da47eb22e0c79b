#include "results/flight_table_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "campaign_directory.h"

namespace ridgeline::results {
namespace {

using testing::FreshDirectory;
using testing::Result;
using testing::WriteCampaign;

TEST(FlightTableLoaderTest, GivenRecordsWhenLoadedThenRowsCarryMetricsEventsAndFailures) {
  const std::string directory = FreshDirectory("loader");
  const nlohmann::json settled = {{"kind", "step_up"}, {"t_s", 5.0}, {"settled", true}, {"adjustment_time_s", 0.6}, {"overshoot_m", 0.02}};
  const nlohmann::json unsettled = {{"kind", "step_down"}, {"t_s", 8.0}, {"settled", false}, {"adjustment_time_s", nullptr}, {"overshoot_m", 0.07}};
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

TEST(FlightTableLoaderTest, RecordedTimeBelowFloorDecidesUnlessAFloorIsGiven) {
  nlohmann::json record = {{"variant", "a"}, {"flight", 0}, {"seed", 1}, {"result", Result(1.2, "completed", nlohmann::json::array())}};
  record["result"]["time_below_floor_s"] = 0.25;  // the spec's floor was above 1.2 m
  EXPECT_TRUE(FlightRowFromRecord(record, "r.json", {}).failures.at("floor_breach"));
  FlightTableOptions options;
  options.floor_clearance_m = 1.0;
  options.floor_given = true;
  EXPECT_FALSE(FlightRowFromRecord(record, "r.json", options).failures.at("floor_breach"));
}

TEST(FlightTableLoaderTest, ParametersAndWorldHashOfNewerRecordsAreRead) {
  nlohmann::json record = {{"variant", "a"}, {"flight", 4}, {"seed", 1}, {"world_hash", "abc"},
                           {"parameters", {{"world.boxes.0.size_m.2", 0.5}}}, {"result", Result(1.2, "completed", nlohmann::json::array())}};
  const FlightRow row = FlightRowFromRecord(record, "r.json", {});
  EXPECT_EQ(row.world_hash, "abc");
  EXPECT_DOUBLE_EQ(row.parameters.at("world.boxes.0.size_m.2"), 0.5);
}

TEST(FlightTableLoaderTest, BadInputIsRefusedNamingFileAndPath) {
  const std::string directory = FreshDirectory("loader_bad");
  EXPECT_THROW(LoadFlightTable(directory), InputError);  // no manifest
  WriteCampaign(directory, {"a"}, 1, 1, [](const std::string&, int) { return Result(1.0, "completed", nlohmann::json::array()); });
  nlohmann::json broken = {{"variant", "a"}, {"flight", 0}, {"seed", 1}, {"result", {{"min_clearance_m", 1.0}}}};
  testing::WriteJson(std::filesystem::path(directory) / "flights/a/000000.json", broken);
  try {
    LoadFlightTable(directory);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("000000.json"), std::string::npos) << message;
    EXPECT_NE(message.find("/result/outcome"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace ridgeline::results
