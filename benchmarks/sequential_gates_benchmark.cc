// Operating characteristic of the sequential gates (results/sequential_gates.h)
// on synthetic flights with a known truth: false-PASS and false-FAIL rates
// over many seeded campaigns and the mean flights used against the flights of
// the fixed-size test with the same error rates. Prints the Markdown table of
// docs/statistics.md#sequential-gates.
//
//   sequential_gates_benchmark [RUNS]     (default 1000 campaigns per row)

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>

#include "results/sequential_operating.h"

namespace {

using ridgeline::RandomStream;
using ridgeline::results::FixedBinomialFlights;
using ridgeline::results::FixedMeanFlights;
using ridgeline::results::GateSpec;
using ridgeline::results::OperatingCharacteristic;
using ridgeline::results::SequentialPlan;
using ridgeline::results::SimulateSequentialGate;
using ridgeline::results::SyntheticFlight;

constexpr double kAlpha = 0.05;

GateSpec Gate(const std::string& statistic, double threshold, double indifference = std::nan("")) {
  GateSpec gate;
  gate.name = statistic;
  gate.metric = statistic == "rate" ? "crash" : "value";
  gate.statistic = statistic;
  gate.comparison = "<=";
  gate.threshold = threshold;
  gate.confidence = 1.0 - kAlpha;
  gate.indifference = indifference;
  return gate;
}

/// `truth` tells whether the gate should pass ("good"), fail ("bad") or either ("indifferent").
void Row(const char* gate_text, const char* truth_text, const char* truth, const GateSpec& gate,
         const SequentialPlan& plan, const SyntheticFlight& flight, long fixed, long runs) {
  const OperatingCharacteristic oc = SimulateSequentialGate(gate, plan, flight, runs, 2026);
  const auto share = [&](long count) { return static_cast<double>(count) / static_cast<double>(runs); };
  const std::string wrong = std::string(truth) == "bad"    ? std::to_string(share(oc.passes)).substr(0, 6) + " PASS"
                            : std::string(truth) == "good" ? std::to_string(share(oc.fails)).substr(0, 6) + " FAIL"
                                                           : "-";
  std::printf("| %s | %s | %.4f | %.4f | %.4f | %s | %.1f | %ld | %s |\n", gate_text, truth_text, share(oc.passes),
              share(oc.fails), share(oc.inconclusive), wrong.c_str(), oc.mean_flights, oc.max_flights,
              fixed > 0 ? std::to_string(fixed).c_str() : "-");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const long runs = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 1000;
  if (runs < 1) {
    std::fprintf(stderr, "usage: sequential_gates_benchmark [RUNS >= 1]\n");
    return 64;
  }
  const SequentialPlan plan{10, 3000};
  std::printf("%ld seeded campaigns per row, batches of %ld, cap %ld, alpha = beta = %.2f\n\n", runs, plan.batch,
              plan.max_flights, kAlpha);
  std::printf(
      "| gate (test) | truth | PASS | FAIL | cap | wrong answers | mean flights | most flights | fixed-size N |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  const GateSpec rate = Gate("rate", 0.10, 0.05);
  const long rate_fixed = FixedBinomialFlights(0.05, 0.10, kAlpha, kAlpha);
  for (const auto& [rate_text, p, truth] :
       {std::tuple{"p = 0.01", 0.01, "good"}, std::tuple{"p = 0.05 (indifference end)", 0.05, "good"},
        std::tuple{"p = 0.075 (inside the region)", 0.075, "indifferent"},
        std::tuple{"p = 0.10 (threshold)", 0.10, "bad"}, std::tuple{"p = 0.20", 0.20, "bad"}}) {
    const double failure = p;
    Row(
        "rate <= 0.10, indifference 0.05 (SPRT)", rate_text, truth, rate, plan,
        [failure](RandomStream& stream) { return stream.Uniform() < failure ? 1.0 : 0.0; }, rate_fixed, runs);
  }
  // Uniform [0, 1] flights: P(X > T) = 1 - T; the 95th percentile is 0.95.
  const auto uniform = [](RandomStream& stream) { return stream.Uniform(); };
  for (const auto& [threshold, truth_text, truth] :
       {std::tuple{0.98, "p95 = 0.95, exceedance 0.02", "good"}, std::tuple{0.97, "exceedance 0.03", "good"},
        std::tuple{0.95, "exceedance 0.05 (at the threshold)", "good"}, std::tuple{0.93, "exceedance 0.07", "bad"},
        std::tuple{0.90, "exceedance 0.10", "bad"}}) {
    const double exceedance = 1.0 - threshold;
    const long fixed = std::abs(exceedance - 0.05) < 1e-9 ? 0
                       : exceedance < 0.05                ? FixedBinomialFlights(exceedance, 0.05, kAlpha, kAlpha)
                                                          : FixedBinomialFlights(0.05, exceedance, kAlpha, kAlpha);
    char gate_text[96];
    std::snprintf(gate_text, sizeof gate_text, "p95 <= %.2f (confidence sequence)", threshold);
    Row(gate_text, truth_text, truth, Gate("p95", threshold), plan, uniform, fixed, runs);
  }
  for (const auto& [mean, truth_text, truth] :
       {std::tuple{-0.5, "mean -0.5 sd", "good"}, std::tuple{-0.25, "mean -0.25 sd", "good"},
        std::tuple{0.0, "mean 0 (at the threshold)", "good"}, std::tuple{0.25, "mean +0.25 sd", "bad"},
        std::tuple{0.5, "mean +0.5 sd", "bad"}}) {
    const double shift = mean;
    const long fixed = shift == 0.0 ? 0 : FixedMeanFlights(std::abs(shift), kAlpha, kAlpha);
    Row(
        "mean <= 0 (alpha spending, Student t)", truth_text, truth, Gate("mean", 0.0), plan,
        [shift](RandomStream& stream) { return stream.Normal(shift, 1.0); }, fixed, runs);
  }
  return 0;
}
