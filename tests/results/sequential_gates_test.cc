#include "results/sequential_gates.h"

#include <gtest/gtest.h>

#include <cmath>

#include "results/sequential_operating.h"
#include "results/statistics.h"

namespace ridgeline::results {
namespace {

GateSpec RateGate(double threshold, double indifference, double confidence = 0.95) {
  GateSpec gate;
  gate.name = "crash rate";
  gate.metric = "crash";
  gate.statistic = "rate";
  gate.comparison = "<=";
  gate.threshold = threshold;
  gate.indifference = indifference;
  gate.confidence = confidence;
  return gate;
}

GateSpec MetricGate(const std::string& statistic, const std::string& comparison, double threshold) {
  GateSpec gate;
  gate.name = statistic + " gate";
  gate.metric = "value";
  gate.statistic = statistic;
  gate.comparison = comparison;
  gate.threshold = threshold;
  return gate;
}

/// A table of `flights` rows of variant "v" (flight order); failure and value per flight from `row`.
template <class Fill>
FlightTable Table(long flights, Fill fill) {
  FlightTable table;
  table.campaign = "synthetic";
  table.seed = 7;
  table.variants = {"v"};
  table.declared_flights["v"] = flights;
  for (long k = 0; k < flights; ++k) {
    FlightRow row;
    row.variant = "v";
    row.flight = k;
    row.outcome = FlightOutcome::kCompleted;
    row.failures["crash"] = false;
    row.metrics["value"] = 0.0;
    fill(k, &row);
    table.rows.push_back(row);
  }
  return table;
}

double StandardError(double rate, long runs) { return std::sqrt(rate * (1.0 - rate) / static_cast<double>(runs)); }

// Exact operating characteristic (dynamic programming over the failure
// count, looking after every flight) against Ville's bound and Wald's
// approximation, at the two ends of the indifference region and beyond.
TEST(SequentialGatesTest, SprtExactErrorRatesStayWithinAlphaAndBetaAndFollowWald) {
  const SprtBounds bounds = RateGateBounds(RateGate(0.10, 0.05));
  for (const double rate : {0.02, 0.05, 0.075, 0.10, 0.15}) {
    const OperatingCharacteristic exact = ExactSprtCharacteristic(bounds, rate, 4000);
    const double pass = static_cast<double>(exact.passes) / static_cast<double>(exact.runs);
    const double fail = static_cast<double>(exact.fails) / static_cast<double>(exact.runs);
    EXPECT_LT(static_cast<double>(exact.inconclusive) / static_cast<double>(exact.runs), 1e-6) << rate;
    if (rate >= 0.10) {
      EXPECT_LE(pass, 0.05) << "false PASS at rate " << rate;
    }
    if (rate <= 0.05) {
      EXPECT_LE(fail, 0.05) << "false FAIL at rate " << rate;
    }
    // Wald ignores the overshoot past the boundaries, which only lowers both error rates.
    EXPECT_NEAR(pass, WaldPassProbability(bounds, rate), 0.03) << rate;
  }
  // Wald's fixed points: P(PASS | p1) = alpha-ish and P(PASS | p0) = 1 - beta-ish by construction.
  EXPECT_NEAR(WaldPassProbability(bounds, 0.10), 0.05 * (1.0 - 0.05) / (1.0 - 0.05 * 0.05), 0.002);
}

TEST(SequentialGatesTest, SprtUsesFewerFlightsThanTheFixedTestAwayFromTheThreshold) {
  const SprtBounds bounds = RateGateBounds(RateGate(0.10, 0.05));
  const long fixed = FixedBinomialFlights(0.05, 0.10, 0.05, 0.05);
  // Normal approximation: ((1.645 sqrt(0.1 0.9) + 1.645 sqrt(0.05 0.95)) / 0.05)^2 = 290.
  EXPECT_GT(fixed, 270);
  EXPECT_LT(fixed, 320);
  EXPECT_LT(ExactSprtCharacteristic(bounds, 0.01, 4000).mean_flights, 0.3 * static_cast<double>(fixed));
  EXPECT_LT(ExactSprtCharacteristic(bounds, 0.05, 4000).mean_flights, static_cast<double>(fixed));
  EXPECT_LT(ExactSprtCharacteristic(bounds, 0.20, 4000).mean_flights, 0.3 * static_cast<double>(fixed));
}

TEST(SequentialGatesTest, FixedBinomialFlightsIsTheSmallestNWithACut) {
  const long n = FixedBinomialFlights(0.05, 0.10, 0.05, 0.05);
  auto works = [](long m) {
    for (long c = 0; c <= m; ++c) {
      if (BinomialCdf(c, m, 0.10) <= 0.05 && 1.0 - BinomialCdf(c, m, 0.05) <= 0.05) return true;
    }
    return false;
  };
  EXPECT_TRUE(works(n));
  EXPECT_FALSE(works(n - 1));
}

// Seeded simulated sequences with a known truth, batches of 10.
TEST(SequentialGatesTest, SimulatedRateGateKeepsItsErrorRates) {
  const SequentialPlan plan{10, 3000};
  const GateSpec gate = RateGate(0.10, 0.05);
  const long runs = 300;
  auto at = [&](double rate) {
    return SimulateSequentialGate(
        gate, plan, [rate](RandomStream& stream) { return stream.Uniform() < rate ? 1.0 : 0.0; }, runs, 11);
  };
  const OperatingCharacteristic bad = at(0.10);
  const OperatingCharacteristic good = at(0.05);
  EXPECT_LE(static_cast<double>(bad.passes) / runs, 0.05 + 2.0 * StandardError(0.05, runs));
  EXPECT_LE(static_cast<double>(good.fails) / runs, 0.05 + 2.0 * StandardError(0.05, runs));
  EXPECT_EQ(bad.inconclusive + good.inconclusive, 0);
}

TEST(SequentialGatesTest, SimulatedQuantileGateKeepsItsErrorRatesWithoutAnIndifferenceRegion) {
  // X uniform on [0, 1]: its 95th percentile is 0.95.
  const SequentialPlan plan{10, 4000};
  const long runs = 200;
  auto at = [&](double threshold) {
    return SimulateSequentialGate(
        MetricGate("p95", "<=", threshold), plan, [](RandomStream& stream) { return stream.Uniform(); }, runs, 12);
  };
  const OperatingCharacteristic bad = at(0.93);       // p95 = 0.95 > 0.93: must not pass
  const OperatingCharacteristic good = at(0.97);      // p95 < 0.97: must not fail
  const OperatingCharacteristic boundary = at(0.95);  // exactly at the threshold: passes are right, fails wrong
  EXPECT_LE(static_cast<double>(bad.passes) / runs, 0.05 + 2.0 * StandardError(0.05, runs));
  EXPECT_LE(static_cast<double>(good.fails) / runs, 0.05 + 2.0 * StandardError(0.05, runs));
  EXPECT_LE(static_cast<double>(boundary.fails) / runs, 0.05 + 2.0 * StandardError(0.05, runs));
  EXPECT_GT(boundary.inconclusive, runs / 2);  // at the threshold it may not answer
  EXPECT_GT(static_cast<double>(bad.fails) / runs, 0.9);
  EXPECT_GT(static_cast<double>(good.passes) / runs, 0.9);
}

TEST(SequentialGatesTest, SimulatedMeanGateKeepsItsErrorRates) {
  const SequentialPlan plan{10, 2000};
  const long runs = 200;
  auto at = [&](double mean) {
    return SimulateSequentialGate(
        MetricGate("mean", "<=", 0.0), plan, [mean](RandomStream& stream) { return stream.Normal(mean, 1.0); }, runs,
        13);
  };
  const OperatingCharacteristic bad = at(0.3);
  const OperatingCharacteristic good = at(-0.3);
  EXPECT_LE(static_cast<double>(bad.passes) / runs, 0.05 + 2.0 * StandardError(0.05, runs));
  EXPECT_LE(static_cast<double>(good.fails) / runs, 0.05 + 2.0 * StandardError(0.05, runs));
  EXPECT_GT(static_cast<double>(bad.fails) / runs, 0.9);
  EXPECT_GT(static_cast<double>(good.passes) / runs, 0.9);
}

TEST(SequentialGatesTest, TheFirstDecidingLookFixesTheVerdict) {
  // No failure: each flight adds ln(0.95 / 0.90) to the log-likelihood ratio,
  // which reaches ln(20) at flight 56, so the look at 60 passes even though
  // flights 60.. all fail.
  const FlightTable table = Table(100, [](long k, FlightRow* row) { row->failures["crash"] = k >= 60; });
  const auto results = EvaluateSequentialGates(table, {RateGate(0.10, 0.05)}, SequentialPlan{10, 100});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(std::ceil(std::log(20.0) / std::log(0.95 / 0.90)), 56.0);
  EXPECT_EQ(results[0].result.verdict, Verdict::kPass);
  EXPECT_EQ(results[0].decided_at, 60);
  EXPECT_EQ(results[0].looks, 6);
  EXPECT_EQ(results[0].test, SequentialTest::kSprt);
}

TEST(SequentialGatesTest, UndecidedAtTheCapIsInconclusiveWithTheFlightsStillNeeded) {
  // No failure in 30 flights against 0.05 vs 0.025: ceil(ln 20 / ln(0.975 / 0.95)) = 116 flights decide.
  const FlightTable table = Table(30, [](long, FlightRow*) {});
  GateSpec gate = RateGate(0.05, 0.025);
  const auto results = EvaluateSequentialGates(table, {gate}, SequentialPlan{10, 30});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].result.verdict, Verdict::kInconclusive);
  EXPECT_EQ(results[0].decided_at, 0);
  EXPECT_EQ(results[0].result.flights_needed, static_cast<long>(std::ceil(std::log(20.0) / std::log(0.975 / 0.95))));
}

TEST(SequentialGatesTest, AFlightThatIsNoEvidenceKeepsAGateFromPassing) {
  const FlightTable table = Table(100, [](long k, FlightRow* row) {
    row->outcome = k == 3 ? FlightOutcome::kInfrastructureError : FlightOutcome::kCompleted;
  });
  const auto results = EvaluateSequentialGates(table, {RateGate(0.10, 0.05)}, SequentialPlan{10, 100});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].result.verdict, Verdict::kInconclusive);
  EXPECT_EQ(results[0].result.not_flown, 1);
}

TEST(SequentialGatesTest, QuantileAndMeanGatesDecideOnClearData) {
  // Values k / 1000: every flight far below 5, so p95 <= 5 passes and mean >= 5 fails.
  const FlightTable table =
      Table(200, [](long k, FlightRow* row) { row->metrics["value"] = static_cast<double>(k % 10) / 10.0; });
  const auto results = EvaluateSequentialGates(table, {MetricGate("p95", "<=", 5.0), MetricGate("mean", ">=", 5.0)},
                                               SequentialPlan{10, 200});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].result.verdict, Verdict::kPass);
  EXPECT_EQ(results[0].test, SequentialTest::kConfidenceSequence);
  // No exceedance in n: ln M(0.05) = ln(19 / (19 + n)) - n ln 0.95 >= ln 20 first at n = 100.
  EXPECT_EQ(results[0].decided_at, 100);
  EXPECT_EQ(results[1].result.verdict, Verdict::kFail);
  EXPECT_EQ(results[1].test, SequentialTest::kAlphaSpending);
  EXPECT_EQ(results[1].decided_at, 10);
}

TEST(SequentialGatesTest, ARateGateWithoutIndifferenceRegionIsRefused) {
  EXPECT_THROW(RateGateBounds(RateGate(0.0, std::nan(""))), InputError);
  EXPECT_NO_THROW(RateGateBounds(RateGate(0.1, std::nan(""))));
  EXPECT_DOUBLE_EQ(RateGateBounds(RateGate(0.1, std::nan(""))).good_rate, 0.05);
}

TEST(SequentialGatesTest, ParseGatesChecksTheIndifference) {
  const auto parse = [](const std::string& text) { return ParseGates(nlohmann::json::parse(text), "g.json"); };
  EXPECT_DOUBLE_EQ(
      parse(R"([{"metric":"crash","statistic":"rate","comparison":"<=","threshold":0.1,"indifference":0.02}])")[0]
          .indifference,
      0.02);
  try {
    parse(R"([{"metric":"crash","statistic":"rate","comparison":"<=","threshold":0.1,"indifference":0.2}])");
    FAIL() << "accepted an indifference above the threshold";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("g.json: /0/indifference: expected a rate in [0, threshold)"),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW(parse(R"([{"metric":"x","statistic":"mean","comparison":"<=","threshold":1,"indifference":0.5}])"),
               InputError);
}

}  // namespace
}  // namespace ridgeline::results
