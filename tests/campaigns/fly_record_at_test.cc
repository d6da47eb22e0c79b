// FlyRecordAt: a flight flown at given dispersion values carries them, its
// margins and its log-density, and replays bit for bit from its record.
#include <gtest/gtest.h>

#include <cmath>

#include "campaigns/atomic_file.h"
#include "campaigns/campaign_runner.h"
#include "campaigns/flight_replay.h"
#include "campaigns/record_store.h"
#include "results/flight_margins.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline::campaigns {
namespace {

TEST(FlyRecordAtTest, GivenASetSpeedThenTheRecordFliesItCarriesMarginsAndLogDensityAndReplaysBitForBit) {
  const CampaignSpec spec = LoadCampaignSpec(test::SmallCampaign());
  const VariantSpec& variant = *spec.FindVariant("cascade");
  const test::TempPath directory("fly_record_at");
  RunOptions options;
  options.output_directory = directory.str();
  options.flights = 2;
  options.variants = {"cascade"};
  RunCampaign(spec, options);

  nlohmann::json parameters = DrawParameters(spec, 1);
  ASSERT_NE(parameters["mission.speed_m_s"].get<double>(), 1.25);
  parameters["mission.speed_m_s"] = 1.25;
  const results::FlightRecord record = FlyRecordAt(spec, variant, 1, parameters, {"mission.speed_m_s"});
  ASSERT_EQ(record.outcome, results::FlightOutcome::kCompleted);
  EXPECT_EQ(record.parameters.at("mission.speed_m_s"), 1.25);
  EXPECT_EQ(record.set_paths, std::vector<std::string>{"mission.speed_m_s"});
  // 1.25 m/s over 4 s: the flown track is 5 m (flown_s 4).
  EXPECT_DOUBLE_EQ(record.summary.at("flown_s").get<double>(), 4.0);
  const results::FlightRecord drawn = FlyRecord(spec, variant, 1);
  EXPECT_NE(record.summary.at("max_tracking_error_m"), drawn.summary.at("max_tracking_error_m"));
  ASSERT_TRUE(record.margins.has_value());
  EXPECT_GT(record.margins->at(results::kCrashRequirement), 0.0);
  EXPECT_GT(record.margins->at(results::kDivergedRequirement), 0.0);
  EXPECT_DOUBLE_EQ(record.margins->at(results::kFloorBreachRequirement),
                   record.summary.at("min_clearance_m").get<double>() - 1.0);
  // The speed's uniform law on [1.2, 1.8] contributes -ln 0.6 at either value.
  ASSERT_TRUE(record.log_density && drawn.log_density);
  EXPECT_NEAR(*record.log_density, *drawn.log_density, 1e-12);

  WriteFileAtomically(results::RecordPath(directory.path(), "cascade", 1).string(),
                      RecordFileText(SealRecord(record.ToJson())));
  const ReplayResult replay = ReplayFlight(directory.str(), "cascade", 1);
  EXPECT_TRUE(replay.identical) << replay.replayed.dump();
  EXPECT_EQ(replay.replayed.at("parameters").at("mission.speed_m_s"), 1.25);
}

TEST(FlyRecordAtTest, GivenCoordinatesThenTheFlightFliesDispersionsAtCoordinates) {
  const CampaignSpec spec = LoadCampaignSpec(test::SmallCampaign());
  const std::vector<std::string> factors = DesignFactors(spec.dispersions);
  const std::vector<double> u(factors.size(), 0.25);
  const results::FlightRecord record = FlyRecordAtCoordinates(spec, *spec.FindVariant("pid"), 0, u);
  const nlohmann::json expected = DispersionsAtCoordinates(spec.dispersions, spec.correlations, u, 0);
  EXPECT_EQ(nlohmann::json(record.parameters), expected);
  EXPECT_EQ(record.set_paths, factors);
  EXPECT_TRUE(record.margins.has_value());
}

}  // namespace
}  // namespace ridgeline::campaigns
