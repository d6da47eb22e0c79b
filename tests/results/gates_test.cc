#include "results/gates.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ridgeline::results {
namespace {

/// `n` flights of variant "v": metric error_m = (k + 0.5) / n * scale (evenly
/// spread in [0, scale)), the first `crashes` of them crashed.
FlightTable Table(long n, long crashes, double scale = 1.0) {
  FlightTable table;
  table.campaign = "synthetic";
  table.seed = 42;
  table.variants = {"v"};
  for (long k = 0; k < n; ++k) {
    FlightRow row;
    row.variant = "v";
    row.flight = k;
    row.metrics["error_m"] = (static_cast<double>(k) + 0.5) / static_cast<double>(n) * scale;
    row.failures["crash"] = k < crashes;
    row.outcome = k < crashes ? FlightOutcome::kCrashed : FlightOutcome::kCompleted;
    table.rows.push_back(row);
  }
  return table;
}

std::vector<GateSpec> Gates(const std::string& text) { return ParseGates(nlohmann::json::parse(text), "test.json"); }

TEST(GatesTest, GivenZeroCrashesIn59FlightsWhenGatingAt5PercentThenPass) {
  const auto results = EvaluateGates(Table(59, 0), Gates(R"([
      {"metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.05, "confidence": 0.95},
      {"metric": "error_m", "statistic": "p95", "comparison": "<=", "threshold": 1.0}])"));
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].verdict, Verdict::kPass);
  EXPECT_NEAR(results[0].bound, 1.0 - std::pow(0.05, 1.0 / 59.0), 1e-12);  // 0.0495
  // Wilks: with 59 flights the worst bounds the 95th percentile at 95%.
  EXPECT_EQ(results[1].verdict, Verdict::kPass);
  EXPECT_NEAR(results[1].bound, 58.5 / 59.0, 1e-12);
  EXPECT_EQ(GateExitCode(results), 0);
}

TEST(GatesTest, GivenFiveCrashesWhenGatingAt1PercentThenFail) {
  const auto results = EvaluateGates(Table(59, 5), Gates(R"({"gates": [
      {"name": "crash", "metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.01}]})"));
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].verdict, Verdict::kFail);
  EXPECT_NEAR(results[0].estimate, 5.0 / 59.0, 1e-12);
  EXPECT_EQ(GateExitCode(results), 1);
  EXPECT_NE(GatesJUnitXml(results, "s").find("<failure"), std::string::npos);
}

TEST(GatesTest, GivenTooFewCleanFlightsThenInconclusiveWithTheFlightsNeeded) {
  const auto results = EvaluateGates(Table(20, 0), Gates(R"([
      {"metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.05},
      {"metric": "error_m", "statistic": "p95", "comparison": "<=", "threshold": 1.0},
      {"metric": "error_m", "statistic": "p99", "comparison": "<=", "threshold": 1.0}])"));
  ASSERT_EQ(results.size(), 3u);
  for (const GateResult& result : results) EXPECT_EQ(result.verdict, Verdict::kInconclusive) << result.gate.name;
  // Zero failures: n >= ln(0.05) / ln(0.95) = 58.4 -> 59; Wilks 95/95 -> 59; 99/95 -> 299.
  EXPECT_EQ(results[0].flights_needed, 59);
  EXPECT_EQ(results[1].flights_needed, 59);
  EXPECT_TRUE(std::isinf(results[1].bound));
  EXPECT_EQ(results[2].flights_needed, 299);
  EXPECT_EQ(GateExitCode(results), 2);
  const std::string xml = GatesJUnitXml(results, "s");
  EXPECT_NE(xml.find("<skipped"), std::string::npos);
  EXPECT_EQ(xml.find("<failure"), std::string::npos);
}

TEST(GatesTest, QuantileAndMeanGatesUseTheBoundNotTheEstimate) {
  // 100 flights spread over [0, 1): p50 estimate 0.5; its 95% upper bound is order
  // statistic 59 (P(Bin(100, .5) <= 58) = 0.956) = 0.585.
  const FlightTable table = Table(100, 0);
  const auto results = EvaluateGates(table, Gates(R"([
      {"metric": "error_m", "statistic": "p50", "comparison": "<=", "threshold": 0.55},
      {"metric": "error_m", "statistic": "p50", "comparison": "<=", "threshold": 0.6},
      {"metric": "error_m", "statistic": "p50", "comparison": ">=", "threshold": 0.40},
      {"metric": "error_m", "statistic": "mean", "comparison": "<=", "threshold": 0.6},
      {"metric": "error_m", "statistic": "mean", "comparison": "<=", "threshold": 0.45}])"));
  EXPECT_EQ(results[0].verdict, Verdict::kInconclusive);
  EXPECT_NEAR(results[0].bound, 58.5 / 100.0, 1e-12);
  EXPECT_GT(results[0].flights_needed, 100);
  EXPECT_EQ(results[1].verdict, Verdict::kPass);
  EXPECT_EQ(results[2].verdict, Verdict::kPass);
  EXPECT_NEAR(results[2].bound, 41.5 / 100.0, 1e-12);  // order statistic 42 from below
  EXPECT_EQ(results[3].verdict, Verdict::kPass);       // mean 0.5, sd 0.29: bound about 0.55
  EXPECT_LT(results[3].bound, 0.6);
  EXPECT_GT(results[3].bound, 0.5);
  EXPECT_EQ(results[4].verdict, Verdict::kFail);
}

// The mean gate's 95 % bound against the normal approximation of the
// percentile bootstrap: 100 values (k + 0.5) / 100 have mean 0.5 and
// population standard deviation sqrt((1 - 1 / n^2) / 12) = 0.28866, so the
// bootstrap mean is close to N(0.5, 0.028866^2) and its 95th percentile is
// 0.5 + 1.6449 x 0.028866 = 0.54748 (Monte-Carlo error of 4000 resamples
// about 0.001; the tolerance is 3 of it). Thresholds between the estimate
// and the bound catch a gate deciding on the estimate (0.52 would pass) and
// 0.552, between the 95 % and the 97.5 % bound (0.5566), catches a bound
// taken at the wrong level.
TEST(GatesTest, GivenMeanGateThresholdsBetweenEstimateAndBoundThenTheBoundDecides) {
  const FlightTable table = Table(100, 0);
  const auto results = EvaluateGates(table, Gates(R"([
      {"metric": "error_m", "statistic": "mean", "comparison": "<=", "threshold": 0.52},
      {"metric": "error_m", "statistic": "mean", "comparison": "<=", "threshold": 0.552},
      {"metric": "error_m", "statistic": "mean", "comparison": ">=", "threshold": 0.48},
      {"metric": "error_m", "statistic": "mean", "comparison": ">=", "threshold": 0.448}])"));
  ASSERT_EQ(results.size(), 4u);
  const double standard_error = std::sqrt((1.0 - 1.0 / (100.0 * 100.0)) / 12.0) / 10.0;
  const double z95 = 1.6448536269514722;
  EXPECT_NEAR(results[0].estimate, 0.5, 1e-12);
  EXPECT_NEAR(results[0].bound, 0.5 + z95 * standard_error, 0.003);
  EXPECT_EQ(results[0].verdict, Verdict::kInconclusive);
  EXPECT_GT(results[0].flights_needed, 100);
  EXPECT_EQ(results[1].verdict, Verdict::kPass);
  EXPECT_NEAR(results[2].bound, 0.5 - z95 * standard_error, 0.003);
  EXPECT_EQ(results[2].verdict, Verdict::kInconclusive);
  EXPECT_EQ(results[3].verdict, Verdict::kPass);
}

// An errored flight (no metric values) is not a clean flight: 58 clean
// flights and one infrastructure error leave the Wilks 95/95 gate one clean
// flight short. Catches a gate counting every row as a flight of the metric.
TEST(GatesTest, GivenTooFewCleanFlightsAndAnErroredOneThenTheErroredFlightIsNotCountedAsClean) {
  FlightTable table = Table(58, 0);
  FlightRow errored;
  errored.variant = "v";
  errored.flight = 58;
  errored.outcome = FlightOutcome::kInfrastructureError;
  errored.metrics["error_m"] = std::nan("");
  table.rows.push_back(errored);
  const auto results = EvaluateGates(table, Gates(R"([
      {"metric": "error_m", "statistic": "p95", "comparison": "<=", "threshold": 1.0},
      {"metric": "error_m", "statistic": "p99", "comparison": "<=", "threshold": 1.0}])"));
  ASSERT_EQ(results.size(), 2u);
  for (const GateResult& result : results) {
    EXPECT_EQ(result.verdict, Verdict::kInconclusive) << result.gate.name;
    EXPECT_EQ(result.flights, 58) << result.gate.name;
  }
  EXPECT_EQ(results[0].flights_needed, 59);
  EXPECT_EQ(results[1].flights_needed, 299);
  EXPECT_EQ(GateExitCode(results), 2);
}

TEST(GatesTest, BadGatesAreRefusedWithTheirJsonPath) {
  try {
    Gates(R"([{"metric": "x", "statistic": "p100", "comparison": "<", "threshold": "a", "colour": 1}])");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("/0/statistic"), std::string::npos) << message;
    EXPECT_NE(message.find("/0/comparison"), std::string::npos) << message;
    EXPECT_NE(message.find("/0/threshold"), std::string::npos) << message;
    EXPECT_NE(message.find("/0/colour: unknown field"), std::string::npos) << message;
  }
  EXPECT_THROW(EvaluateGates(Table(5, 0),
                             Gates(R"([{"metric": "nope", "statistic": "mean", "comparison": "<=", "threshold": 1}])")),
               InputError);
  EXPECT_THROW(
      EvaluateGates(
          Table(5, 0),
          Gates(R"([{"variant": "w", "metric": "error_m", "statistic": "mean", "comparison": "<=", "threshold": 1}])")),
      InputError);
}

/// `table` plus `count` flights of variant "v" that left their world.
FlightTable WithLeftWorld(FlightTable table, long count) {
  for (long k = 0; k < count; ++k) {
    FlightRow row;
    row.variant = "v";
    row.flight = static_cast<long>(table.rows.size());
    row.outcome = FlightOutcome::kLeftWorld;
    row.metrics["error_m"] = std::nan("");
    row.failures["crash"] = true;  // even if marked, no evidence is nobody's failure
    table.rows.push_back(row);
  }
  return table;
}

TEST(GatesTest, GivenFlightsThatLeftTheirWorldThenAGateThatWouldPassIsInconclusiveAndTheyAreNoFailures) {
  const auto gates = Gates(R"([
      {"metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.05, "confidence": 0.95},
      {"metric": "error_m", "statistic": "p95", "comparison": "<=", "threshold": 1.0}])");
  const auto results = EvaluateGates(WithLeftWorld(Table(59, 0), 3), gates);
  ASSERT_EQ(results.size(), 2u);
  for (const GateResult& result : results) {
    EXPECT_EQ(result.verdict, Verdict::kInconclusive) << result.detail;
    EXPECT_EQ(result.flights, 59);
    EXPECT_EQ(result.flights_needed, 0);  // more flights of the same spec cannot decide it
    EXPECT_EQ(result.detail.rfind("3 flights left their world", 0), 0u) << result.detail;
  }
  // The bound is that of the 59 flights in their world: 0 of 59 crashed.
  EXPECT_EQ(results[0].estimate, 0.0);
  EXPECT_NEAR(results[0].bound, 1.0 - std::pow(0.05, 1.0 / 59.0), 1e-12);
  EXPECT_EQ(GateExitCode(results), 2);
  // Failing evidence still fails.
  const auto failing = EvaluateGates(WithLeftWorld(Table(59, 5), 3), gates);
  EXPECT_EQ(failing[0].verdict, Verdict::kFail);
  EXPECT_NEAR(failing[0].estimate, 5.0 / 59.0, 1e-12);
}

}  // namespace
}  // namespace ridgeline::results

namespace ridgeline::results {
namespace {

TEST(GatesTest, GivenADeclaredFlightThatIsNoEvidenceThenAPassIsInconclusiveAndAFailStaysFail) {
  // 59 clean flights pass a 5% crash gate (bound 0.0495); a 60th flight was
  // declared and errored, and a 61st has no record at all.
  FlightTable table = Table(59, 0);
  FlightRow errored;
  errored.variant = "v";
  errored.flight = 59;
  errored.outcome = FlightOutcome::kInfrastructureError;
  errored.failures["crash"] = false;
  errored.metrics["error_m"] = std::nan("");
  table.rows.push_back(errored);
  table.declared_flights["v"] = 61;
  const auto results = EvaluateGates(table, Gates(R"([
      {"metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.05},
      {"metric": "error_m", "statistic": "p50", "comparison": "<=", "threshold": 0.1}])"));
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].verdict, Verdict::kInconclusive);
  EXPECT_EQ(results[0].flights, 59);  // the errored flight is no trial
  EXPECT_NEAR(results[0].bound, 1.0 - std::pow(0.05, 1.0 / 59.0), 1e-12);
  EXPECT_EQ(results[0].not_flown, 2);
  EXPECT_EQ(results[0].flights_needed, 61);
  EXPECT_NE(results[0].detail.find("2 of 61 declared flights did not fly"), std::string::npos) << results[0].detail;
  EXPECT_EQ(results[1].verdict, Verdict::kFail);  // the median 0.5 misses 0.1 on the flown flights already
  EXPECT_EQ(results[1].not_flown, 2);
  EXPECT_EQ(GateExitCode(results), 1);
}

// Too few clean flights plus an errored flight and one that left its world:
// both are declared flights that are no evidence (results/gates.h), so each
// gate reports not_flown 2 (left_world 1 of them), uses the 20 clean flights
// only, and the left-world flight's crash mark is nobody's failure. Catches a
// gate that drops errored or left-world rows silently (not_flown 0), counts
// them as flights of the metric, or counts the left-world crash as a failure.
TEST(GatesTest, GivenTooFewCleanFlightsPlusAnErroredAndALeftWorldFlightThenTheyAreCountedAsMissingEvidence) {
  FlightTable table = WithLeftWorld(Table(20, 0), 1);
  FlightRow errored;
  errored.variant = "v";
  errored.flight = 21;
  errored.outcome = FlightOutcome::kInfrastructureError;
  errored.failures["crash"] = false;
  errored.metrics["error_m"] = std::nan("");
  table.rows.push_back(errored);
  const auto results = EvaluateGates(table, Gates(R"([
      {"metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.05},
      {"metric": "error_m", "statistic": "p95", "comparison": "<=", "threshold": 1.0},
      {"metric": "error_m", "statistic": "mean", "comparison": "<=", "threshold": 1.0}])"));
  ASSERT_EQ(results.size(), 3u);
  for (const GateResult& result : results) {
    EXPECT_EQ(result.verdict, Verdict::kInconclusive) << result.gate.name << ": " << result.detail;
    EXPECT_EQ(result.flights, 20) << result.gate.name;
    EXPECT_EQ(result.not_flown, 2) << result.gate.name;
    EXPECT_EQ(result.left_world, 1) << result.gate.name;
    EXPECT_NE(result.detail.find("1 flights left their world"), std::string::npos) << result.detail;
  }
  EXPECT_EQ(results[0].estimate, 0.0);  // 0 crashes in the 20 clean flights
  // Zero failures in 20: Clopper-Pearson upper bound 1 - 0.05^(1/20).
  EXPECT_NEAR(results[0].bound, 1.0 - std::pow(0.05, 1.0 / 20.0), 1e-12);
  EXPECT_TRUE(std::isinf(results[1].bound));  // Wilks 95/95 needs 59 flights
  EXPECT_EQ(GateExitCode(results), 2);
  const std::string table_text = GatesTable(results);
  EXPECT_NE(table_text.find("NOT EVIDENCE: "), std::string::npos) << table_text;
}

TEST(GatesTest, GivenNoFlownFlightThenTheRateGateIsInconclusive) {
  FlightTable table = Table(0, 0);
  FlightRow errored;
  errored.variant = "v";
  errored.outcome = FlightOutcome::kInfrastructureError;
  errored.failures["crash"] = false;
  table.rows.push_back(errored);
  const auto results = EvaluateGates(
      table, Gates(R"([{"metric": "crash", "statistic": "rate", "comparison": "<=", "threshold": 0.5}])"));
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].verdict, Verdict::kInconclusive);
  EXPECT_EQ(results[0].flights, 0);
  EXPECT_EQ(results[0].not_flown, 1);
  EXPECT_TRUE(std::isnan(results[0].estimate));
}

}  // namespace
}  // namespace ridgeline::results
