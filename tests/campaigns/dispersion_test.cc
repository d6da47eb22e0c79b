#include "campaigns/dispersion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "campaigns/record_store.h"
#include "campaigns/shard_selection.h"
#include "results/flight_record.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline::campaigns {
namespace {

nlohmann::json SmallSpecJson() { return nlohmann::json::parse(test::ReadFile(test::SmallCampaign())); }

CampaignSpec SmallSpec(const nlohmann::json& document) { return ParseCampaignSpec(document, test::SmallCampaign()); }

/// The dispersion `body` at `path` of the small campaign, parsed.
DispersionSpec Dispersion(const std::string& path, const nlohmann::json& body) {
  nlohmann::json document = SmallSpecJson();
  document["dispersions"] = {{path, body}};
  const CampaignSpec spec = SmallSpec(document);
  return spec.dispersions.at(0);
}

std::vector<double> Draws(const DispersionSpec& dispersion, int count) {
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(count));
  for (int flight = 0; flight < count; ++flight)
    values.push_back(DrawDispersion(dispersion, 7, static_cast<std::uint64_t>(flight)).get<double>());
  return values;
}

double Mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (const double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double Variance(const std::vector<double>& values) {
  const double mean = Mean(values);
  double sum = 0.0;
  for (const double v : values) sum += (v - mean) * (v - mean);
  return sum / static_cast<double>(values.size() - 1);
}

constexpr int kDraws = 20000;

TEST(DispersionTest, UniformStaysInBoundsWithMeanAndVarianceOfTheUniformLaw) {
  const auto values =
      Draws(Dispersion("mission.speed_m_s", {{"kind", "uniform"}, {"low", 1.0}, {"high", 3.0}}), kDraws);
  for (const double v : values) ASSERT_TRUE(v >= 1.0 && v < 3.0) << v;
  // U(a, b): mean (a+b)/2 = 2, variance (b-a)^2/12 = 1/3; 5-sigma tolerances for n = 20000.
  EXPECT_NEAR(Mean(values), 2.0, 5 * std::sqrt(1.0 / 3.0 / kDraws));
  EXPECT_NEAR(Variance(values), 1.0 / 3.0, 0.02);
}

TEST(DispersionTest, NormalHasTheGivenMeanAndStandardDeviation) {
  const auto values =
      Draws(Dispersion("vehicle.mass_kg", {{"kind", "normal"}, {"mean", 1.1}, {"standard_deviation", 0.05}}), kDraws);
  EXPECT_NEAR(Mean(values), 1.1, 5 * 0.05 / std::sqrt(kDraws));
  EXPECT_NEAR(std::sqrt(Variance(values)), 0.05, 0.002);
}

TEST(DispersionTest, TruncatedNormalStaysInsideAndMatchesTheHalfNormalMean) {
  // Truncated to [mean, +inf) in effect: the half-normal's mean is mean + sigma * sqrt(2/pi).
  const auto values = Draws(
      Dispersion(
          "vehicle.mass_kg",
          {{"kind", "truncated_normal"}, {"mean", 1.0}, {"standard_deviation", 0.1}, {"low", 1.0}, {"high", 2.0}}),
      kDraws);
  for (const double v : values) ASSERT_TRUE(v >= 1.0 && v <= 2.0) << v;
  EXPECT_NEAR(Mean(values), 1.0 + 0.1 * std::sqrt(2.0 / M_PI), 0.002);
}

TEST(DispersionTest, LogUniformHasAUniformLogarithm) {
  const auto values =
      Draws(Dispersion("vehicle.mass_kg", {{"kind", "log_uniform"}, {"low", 0.1}, {"high", 10.0}}), kDraws);
  int below_one = 0;
  for (const double v : values) {
    ASSERT_TRUE(v >= 0.1 && v <= 10.0) << v;
    below_one += v < 1.0;
  }
  // log10 uniform on [-1, 1]: half the mass below 1 (a plain uniform would give 0.9/9.9 = 9 %).
  EXPECT_NEAR(static_cast<double>(below_one) / kDraws, 0.5, 0.02);
}

TEST(DispersionTest, IntegerUniformHitsEveryIntegerOfTheClosedRangeEquallyAndNothingElse) {
  const DispersionSpec dispersion =
      Dispersion("sensors.rangefinder.rate_hz", {{"kind", "integer_uniform"}, {"low", 398}, {"high", 402}});
  std::map<long long, int> counts;
  for (int flight = 0; flight < kDraws; ++flight) {
    const nlohmann::json value = DrawDispersion(dispersion, 7, static_cast<std::uint64_t>(flight));
    ASSERT_TRUE(value.is_number_integer());
    ++counts[value.get<long long>()];
  }
  ASSERT_EQ(counts.size(), 5u);
  EXPECT_EQ(counts.begin()->first, 398);
  EXPECT_EQ(counts.rbegin()->first, 402);
  for (const auto& [value, count] : counts)
    EXPECT_NEAR(count, kDraws * 0.2, 5 * std::sqrt(kDraws * 0.2 * 0.8)) << value;
}

TEST(DispersionTest, WeightedChoiceFollowsTheWeights) {
  const DispersionSpec dispersion =
      Dispersion("world.boxes.0.size_m.2", {{"kind", "choice"}, {"values", {0.3, 0.4, 0.5}}, {"weights", {1, 2, 1}}});
  std::map<double, int> counts;
  for (const double v : Draws(dispersion, kDraws)) ++counts[v];
  ASSERT_EQ(counts.size(), 3u);
  EXPECT_NEAR(counts[0.4] / static_cast<double>(kDraws), 0.5, 0.02);
  EXPECT_NEAR(counts[0.3] / static_cast<double>(kDraws), 0.25, 0.02);
}

TEST(DispersionTest, CsvColumnGivesRowFlightModRowsOrARandomRow) {
  const DispersionSpec by_flight =
      Dispersion("mission.heading_deg", {{"kind", "csv"}, {"file", "headings.csv"}, {"column", "heading_deg"}});
  ASSERT_EQ(by_flight.values.size(), 3u);
  EXPECT_EQ(DrawDispersion(by_flight, 7, 0).get<double>(), 0.0);
  EXPECT_EQ(DrawDispersion(by_flight, 7, 1).get<double>(), 2.5);
  EXPECT_EQ(DrawDispersion(by_flight, 7, 5).get<double>(), -2.5);
  const DispersionSpec random =
      Dispersion("mission.heading_deg",
                 {{"kind", "csv"}, {"file", "headings.csv"}, {"column", "heading_deg"}, {"pick", "random"}});
  std::map<double, int> counts;
  for (const double v : Draws(random, 3000)) ++counts[v];
  EXPECT_EQ(counts.size(), 3u);
}

TEST(DispersionTest, GivenCsvProblemsThenErrorsNameFileColumnAndLine) {
  nlohmann::json document = SmallSpecJson();
  document["dispersions"] = {{"mission.heading_deg", {{"kind", "csv"}, {"file", "headings.csv"}, {"column", "nope"}}}};
  try {
    SmallSpec(document);
    FAIL() << "accepted a missing column";
  } catch (const SpecError& error) {
    EXPECT_NE(std::string(error.what()).find("/dispersions/mission.heading_deg/column: "), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("headings.csv: no column \"nope\""), std::string::npos) << error.what();
  }
}

TEST(DispersionTest, AddingADispersionLeavesEveryOtherParameterOfEveryFlightUnchanged) {
  const CampaignSpec before = SmallSpec(SmallSpecJson());
  nlohmann::json document = SmallSpecJson();
  document["dispersions"]["mission.duration_s"] = {{"kind", "uniform"}, {"low", 3.5}, {"high", 4.5}};
  document["dispersions"]["world.boxes.0.center_xy_m.0"] = {
      {"kind", "normal"}, {"mean", 3.0}, {"standard_deviation", 0.2}};
  const CampaignSpec after = SmallSpec(document);
  ASSERT_EQ(after.dispersions.size(), before.dispersions.size() + 2);
  for (int flight = 0; flight < 200; ++flight) {
    const nlohmann::json old_parameters = DrawParameters(before, flight);
    nlohmann::json new_parameters = DrawParameters(after, flight);
    EXPECT_TRUE(new_parameters.contains("mission.duration_s"));
    new_parameters.erase("mission.duration_s");
    new_parameters.erase("world.boxes.0.center_xy_m.0");
    ASSERT_EQ(new_parameters, old_parameters) << "flight " << flight;
  }
}

TEST(DispersionTest, EveryVariantFliesTheSameDrawnScenario) {
  const CampaignSpec spec = SmallSpec(SmallSpecJson());
  const nlohmann::json parameters = DrawParameters(spec, 3);
  const FlightSetup pid = PrepareFlight(spec, *spec.FindVariant("pid"), 3, parameters);
  const FlightSetup cascade = PrepareFlight(spec, *spec.FindVariant("cascade"), 3, parameters);
  ASSERT_TRUE(pid.problems.empty());
  EXPECT_EQ(pid.scenario.mission.speed_m_s, parameters["mission.speed_m_s"].get<double>());
  EXPECT_EQ(pid.scenario.mission.speed_m_s, cascade.scenario.mission.speed_m_s);
  EXPECT_EQ(pid.scenario.world.boxes[0].size_m[2], cascade.scenario.world.boxes[0].size_m[2]);
  EXPECT_NE(pid.scenario.gnc.height.controller, cascade.scenario.gnc.height.controller);
}

TEST(DispersionTest, ResolvedSpecRoundTripsWithoutTheCsvFile) {
  const CampaignSpec spec = SmallSpec(SmallSpecJson());
  const CampaignSpec again = ParseCampaignSpec(spec.ToResolvedJson(), "/nonexistent/manifest.json");
  EXPECT_EQ(again.ToResolvedJson(), spec.ToResolvedJson());
  for (int flight = 0; flight < 10; ++flight) EXPECT_EQ(DrawParameters(again, flight), DrawParameters(spec, flight));
}

TEST(InverseNormalCdfTest, InvertsTheNormalCdfAtTabulatedQuantiles) {
  // Standard normal table: z_0.975 = 1.959963984540054, z_0.999 = 3.090232306167814.
  EXPECT_NEAR(InverseNormalCdf(0.975), 1.959963984540054, 1e-13);
  EXPECT_NEAR(InverseNormalCdf(0.001), -3.090232306167814, 1e-13);
  EXPECT_NEAR(InverseNormalCdf(0.5), 0.0, 1e-15);
  // Probabilities visited geometrically to 1; their number is not significant.
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter)
  for (double p = 1e-10; p < 1.0; p = p < 0.5 ? p * 3 : p + (1 - p) * 0.5) {
    EXPECT_NEAR(0.5 * std::erfc(-InverseNormalCdf(p) / std::sqrt(2.0)), p, 1e-14 * std::max(1.0, p / 1e-3)) << p;
    if (1 - p < 1e-9) break;
  }
}

TEST(CorrelationTest, GroupedNormalsHaveTheGivenCorrelationAndUniformMarginalsStayUniform) {
  nlohmann::json document = SmallSpecJson();
  document["dispersions"] = {
      {"vehicle.mass_kg", {{"kind", "normal"}, {"mean", 1.1}, {"standard_deviation", 0.05}}},
      {"mission.set_clearance_m", {{"kind", "normal"}, {"mean", 1.5}, {"standard_deviation", 0.1}}},
      {"mission.speed_m_s", {{"kind", "uniform"}, {"low", 1.0}, {"high", 2.0}}}};
  document["correlations"] = {{{"paths", {"vehicle.mass_kg", "mission.set_clearance_m", "mission.speed_m_s"}},
                               {"matrix", {{1.0, 0.8, 0.0}, {0.8, 1.0, -0.5}, {0.0, -0.5, 1.0}}}}};
  const CampaignSpec spec = SmallSpec(document);
  std::vector<double> mass, clearance, speed;
  for (int flight = 0; flight < kDraws; ++flight) {
    const nlohmann::json parameters = DrawParameters(spec, flight);
    mass.push_back(parameters["vehicle.mass_kg"].get<double>());
    clearance.push_back(parameters["mission.set_clearance_m"].get<double>());
    speed.push_back(parameters["mission.speed_m_s"].get<double>());
  }
  auto correlation = [](const std::vector<double>& a, const std::vector<double>& b) {
    const double mean_a = Mean(a), mean_b = Mean(b);
    double ab = 0, aa = 0, bb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ab += (a[i] - mean_a) * (b[i] - mean_b);
      aa += (a[i] - mean_a) * (a[i] - mean_a);
      bb += (b[i] - mean_b) * (b[i] - mean_b);
    }
    return ab / std::sqrt(aa * bb);
  };
  EXPECT_NEAR(correlation(mass, clearance), 0.8, 0.01);
  EXPECT_NEAR(correlation(mass, speed), 0.0, 0.03);
  // Normal scores correlated -0.5 -> Pearson of a normal and a uniform: -0.5 * sqrt(3/pi) (Gaussian copula).
  EXPECT_NEAR(correlation(clearance, speed), -0.5 * std::sqrt(3.0 / M_PI), 0.015);
  EXPECT_NEAR(Mean(mass), 1.1, 5 * 0.05 / std::sqrt(kDraws));
  EXPECT_NEAR(Mean(speed), 1.5, 5 * std::sqrt(1.0 / 12.0 / kDraws));
  EXPECT_NEAR(Variance(speed), 1.0 / 12.0, 0.003);
  for (const double v : speed) ASSERT_TRUE(v >= 1.0 && v <= 2.0);
}

TEST(CorrelationTest, GivenBadGroupsThenErrorsNameThePath) {
  nlohmann::json document = SmallSpecJson();
  document["correlations"] = {
      {{"paths", {"mission.speed_m_s", "vehicle.mas_kg"}}, {"matrix", {{1.0, 0.5}, {0.5, 1.0}}}},
      {{"paths", {"mission.set_clearance_m", "vehicle.mass_kg"}}, {"matrix", {{1.0, 1.5}, {1.5, 1.0}}}},
      {{"paths", {"vehicle.thrust_coefficient", "world.boxes.0.size_m.2"}}, {"matrix", {{1.0, 0.99}, {0.9, 1.0}}}}};
  try {
    SmallSpec(document);
    FAIL() << "accepted bad correlation groups";
  } catch (const SpecError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("/correlations/0/paths/1: expected the path of a dispersion, found \"vehicle.mas_kg\""),
              std::string::npos)
        << text;
    EXPECT_NE(
        text.find("/correlations/1/matrix/0/1: expected a symmetric matrix of correlations in [-1, 1], found 1.5"),
        std::string::npos)
        << text;
    EXPECT_NE(text.find("/correlations/2/matrix/0/1: expected a symmetric matrix"), std::string::npos) << text;
  }
}

TEST(CorrelationTest, AGroupChangesOnlyItsMembers) {
  const CampaignSpec before = SmallSpec(SmallSpecJson());
  nlohmann::json document = SmallSpecJson();
  document["correlations"] = {
      {{"paths", {"mission.speed_m_s", "vehicle.mass_kg"}}, {"matrix", {{1.0, 0.3}, {0.3, 1.0}}}}};
  const CampaignSpec after = SmallSpec(document);
  for (int flight = 0; flight < 100; ++flight) {
    nlohmann::json old_parameters = DrawParameters(before, flight), new_parameters = DrawParameters(after, flight);
    for (const char* member : {"mission.speed_m_s", "vehicle.mass_kg"}) {
      old_parameters.erase(member);
      new_parameters.erase(member);
    }
    ASSERT_EQ(new_parameters, old_parameters) << flight;
  }
  EXPECT_EQ(ParseCampaignSpec(after.ToResolvedJson(), "m.json").ToResolvedJson(), after.ToResolvedJson());
}

TEST(FlightRecordTest, ExceptionsAndWallTimeLimitsBecomeInfrastructureErrorsAfterTheRetries) {
  const CampaignSpec spec = SmallSpec(SmallSpecJson());
  const results::FlightRecord record =
      FlyRecord(spec, *spec.FindVariant("pid"), 0, /*max_attempts=*/2, /*wall_time_limit_s=*/1e-9);
  EXPECT_EQ(record.outcome, results::FlightOutcome::kInfrastructureError);
  EXPECT_EQ(record.attempts, 2);
  EXPECT_NE(record.error.value_or("").find("wall-time limit"), std::string::npos);
  EXPECT_TRUE(record.summary.contains("events"));  // the results code reads every record the same way
}

TEST(FlightRecordTest, ADeterministicExceptionIsRecordedAtOnceWithoutRetry) {
  // A DEM that vanished after the spec was read: the world build throws on
  // every attempt alike, so one attempt is recorded, not max_attempts.
  CampaignSpec spec = SmallSpec(SmallSpecJson());
  VariantSpec& variant = spec.variants.front();
  variant.scenario.world.terrain.dem_file = "/nonexistent/vanished.asc";
  variant.scenario_json["world"]["terrain"]["dem_file"] = "/nonexistent/vanished.asc";
  const results::FlightRecord record = FlyRecord(spec, variant, 0, /*max_attempts=*/3);
  EXPECT_EQ(record.outcome, results::FlightOutcome::kInfrastructureError);
  EXPECT_EQ(record.attempts, 1);
  EXPECT_NE(record.error.value_or("").find("vanished.asc"), std::string::npos) << record.error.value_or("");
}

TEST(FlightRecordTest, InvalidDrawnScenarioIsRecordedNotThrown) {
  nlohmann::json document = SmallSpecJson();
  document["dispersions"]["mission.speed_m_s"] = {{"kind", "uniform"}, {"low", -2.0}, {"high", -1.0}};
  const CampaignSpec spec = SmallSpec(document);
  const results::FlightRecord record = FlyRecord(spec, *spec.FindVariant("pid"), 0);
  EXPECT_EQ(record.outcome, results::FlightOutcome::kInfrastructureError);
  EXPECT_NE(record.error.value_or("").find("/scenario/mission/speed_m_s"), std::string::npos)
      << record.error.value_or("");
}

TEST(RecordStoreTest, CorruptRecordFailsItsChecksum) {
  const nlohmann::json sealed = SealRecord({{"flight", 1}, {"result", {{"outcome", "completed"}}}});
  EXPECT_EQ(ParseRecord(RecordFileText(sealed), "r.json"), sealed);
  std::string text = RecordFileText(sealed);
  text.replace(text.find("completed"), 9, "crashed!!");
  EXPECT_THROW(ParseRecord(text, "r.json"), RecordError);
  EXPECT_THROW(ParseRecord(text.substr(0, text.size() / 2), "r.json"), RecordError);
}

TEST(RecordStoreTest, ReaderIteratesRecordsInVariantThenFlightOrder) {
  const test::TempPath out("store_order");
  ASSERT_EQ(
      test::Ridgeline("run " + test::SmallCampaign() + " --out " + out.str() + " --flights 3 --variants pid,cascade")
          .exit_code,
      0);
  // Constructed from a path, not a copy (cppcheck misreads the explicit constructor).
  // cppcheck-suppress redundantCopyLocalConst
  const RecordStore store(out.path());
  std::vector<std::string> order;
  store.ForEach([&](const results::FlightRecord& record) {
    order.push_back(record.variant + std::to_string(record.flight));
    EXPECT_EQ(record.world_hash.value_or("").rfind("fnv1a64:", 0), 0u);
  });
  EXPECT_EQ(order, (std::vector<std::string>{"pid0", "pid1", "pid2", "cascade0", "cascade1", "cascade2"}));
  EXPECT_TRUE(store.Missing().empty());
}

TEST(ShardSelectionTest, FlagThenSlurmThenIndexedJobsThenAwsBatch) {
  std::map<std::string, std::string> environment;
  auto lookup = [&](const std::string& name) -> std::optional<std::string> {
    const auto found = environment.find(name);
    return found == environment.end() ? std::nullopt : std::optional<std::string>(found->second);
  };
  EXPECT_EQ(SelectShard(std::nullopt, 0, lookup).count, 1);
  EXPECT_EQ(SelectShard(std::string("2/5"), 0, lookup).index, 2);
  EXPECT_THROW(SelectShard(std::string("5/5"), 0, lookup), std::invalid_argument);
  EXPECT_THROW(SelectShard(std::string("x"), 0, lookup), std::invalid_argument);
  environment["AWS_BATCH_JOB_ARRAY_INDEX"] = "3";
  EXPECT_THROW(SelectShard(std::nullopt, 0, lookup), std::invalid_argument);  // count needed
  EXPECT_EQ(SelectShard(std::nullopt, 4, lookup).index, 3);
  environment["JOB_COMPLETION_INDEX"] = "1";
  EXPECT_EQ(SelectShard(std::nullopt, 4, lookup).index, 1);
  environment["SLURM_ARRAY_TASK_ID"] = "7";
  environment["SLURM_ARRAY_TASK_MIN"] = "5";
  environment["SLURM_ARRAY_TASK_COUNT"] = "3";
  const ShardSpec slurm = SelectShard(std::nullopt, 0, lookup);
  EXPECT_EQ(slurm.index, 2);
  EXPECT_EQ(slurm.count, 3);
}

}  // namespace
}  // namespace ridgeline::campaigns
