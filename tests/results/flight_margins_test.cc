// Per-flight margins against hand-computed values: failure modes, gates of
// either comparison, a rate gate, a variant's gate, a flight that is no
// evidence, and the JSON form of an infinite margin.
#include "results/flight_margins.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ridgeline::results {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<GateSpec> Gates() {
  return ParseGates(nlohmann::json::parse(R"([
    {"name": "crash rate <= 2%", "metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.02},
    {"name": "clearance", "metric": "min_clearance_m", "statistic": "p05", "comparison": ">=", "threshold": 0.8},
    {"name": "adjust", "variant": "cascade", "metric": "adjustment_time_max_s", "statistic": "p95",
     "comparison": "<=", "threshold": 3.0}])"),
                    "gates.json");
}

FlightRow Row(const std::string& variant, FlightOutcome outcome) {
  FlightRow row;
  row.variant = variant;
  row.outcome = outcome;
  row.metrics["min_clearance_m"] = 1.3;
  row.metrics["adjustment_time_max_s"] = 0.75;
  return row;
}

TEST(FlightMarginsTest, GivenAFlownFlightThenEachRequirementHasItsSignedMargin) {
  const MarginInputs inputs{0.42, 0.9, 1.0};
  const std::map<std::string, double> margins =
      FlightMargins(Row("cascade", FlightOutcome::kCompleted), inputs, Gates());
  EXPECT_DOUBLE_EQ(margins.at("crash"), 0.42);
  EXPECT_DOUBLE_EQ(margins.at("diverged"), 0.9);
  EXPECT_DOUBLE_EQ(margins.at("floor_breach"), 1.3 - 1.0);
  EXPECT_DOUBLE_EQ(margins.at("crash rate <= 2%"), 0.42);  // a rate gate takes its failure mode's margin
  EXPECT_DOUBLE_EQ(margins.at("clearance"), 1.3 - 0.8);    // >=: value - threshold
  EXPECT_DOUBLE_EQ(margins.at("adjust"), 3.0 - 0.75);      // <=: threshold - value
  EXPECT_FALSE(FlightMargins(Row("pid", FlightOutcome::kCompleted), inputs, Gates()).contains("adjust"));
}

TEST(FlightMarginsTest, GivenAnUnsettledEventThenItsAdjustmentGateMarginIsMinusInfinityAndSurvivesJson) {
  FlightRow row = Row("cascade", FlightOutcome::kCompleted);
  row.metrics["adjustment_time_max_s"] = kInf;
  const std::map<std::string, double> margins = FlightMargins(row, MarginInputs{0.4, 0.9, 1.0}, Gates());
  EXPECT_EQ(margins.at("adjust"), -kInf);
  const nlohmann::json json = MarginsToJson(margins);
  EXPECT_EQ(json["adjust"], "-inf");
  const std::map<std::string, double> back = MarginsFromJson(json, "r.json", "/margins");
  EXPECT_EQ(back.at("adjust"), -kInf);
  EXPECT_DOUBLE_EQ(back.at("clearance"), 0.5);
  EXPECT_THROW(MarginsFromJson(nlohmann::json{{"crash", "big"}}, "r.json", "/margins"), InputError);
}

TEST(FlightMarginsTest, GivenAFlightThatIsNoEvidenceThenNoRequirementHasAMargin) {
  for (const FlightOutcome outcome : {FlightOutcome::kLeftWorld, FlightOutcome::kInfrastructureError}) {
    const std::map<std::string, double> margins = FlightMargins(Row("cascade", outcome), MarginInputs{}, Gates());
    EXPECT_EQ(margins.size(), 6u);
    for (const auto& [name, margin] : margins) EXPECT_TRUE(std::isnan(margin)) << name;
    EXPECT_TRUE(MarginsToJson(margins)["crash"].is_null());
  }
}

}  // namespace
}  // namespace ridgeline::results
