#include "results/sequential_operating.h"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>

#include "results/statistics.h"

namespace ridgeline::results {

OperatingCharacteristic SimulateSequentialGate(const GateSpec& gate, const SequentialPlan& plan,
                                               const SyntheticFlight& flight, long runs, std::uint64_t seed) {
  OperatingCharacteristic out;
  out.runs = runs;
  double flights_sum = 0.0;
  std::vector<double> values;
  for (long run = 0; run < runs; ++run) {
    RandomStream stream(seed, static_cast<std::uint64_t>(run), "sequential." + gate.name);
    values.clear();
    SequentialDecision decision = SequentialDecision::kContinue;
    long flights = 0;
    for (long look = 1; decision == SequentialDecision::kContinue; ++look) {
      flights = plan.LookFlights(look);
      while (static_cast<long>(values.size()) < flights) values.push_back(flight(stream));
      decision = DecideGateAtLook(gate, values, look);
      if (flights >= plan.max_flights) break;
    }
    out.passes += decision == SequentialDecision::kPass ? 1 : 0;
    out.fails += decision == SequentialDecision::kFail ? 1 : 0;
    out.inconclusive += decision == SequentialDecision::kContinue ? 1 : 0;
    flights_sum += static_cast<double>(flights);
    out.max_flights = std::max(out.max_flights, flights);
  }
  out.mean_flights = runs > 0 ? flights_sum / static_cast<double>(runs) : 0.0;
  return out;
}

OperatingCharacteristic ExactSprtCharacteristic(const SprtBounds& bounds, double rate, long max_flights) {
  // undecided[k]: probability of k bad events in the first n flights with no decision yet.
  std::vector<double> undecided{1.0};
  double pass = 0.0;
  double fail = 0.0;
  double flights = 0.0;
  for (long n = 1; n <= max_flights; ++n) {
    std::vector<double> next(undecided.size() + 1, 0.0);
    for (std::size_t k = 0; k < undecided.size(); ++k) {
      next[k] += undecided[k] * (1.0 - rate);
      next[k + 1] += undecided[k] * rate;
    }
    for (std::size_t k = 0; k < next.size(); ++k) {
      if (next[k] == 0.0) continue;
      const SequentialDecision decision = bounds.Decide(static_cast<long>(k), n);
      if (decision == SequentialDecision::kContinue) continue;
      (decision == SequentialDecision::kPass ? pass : fail) += next[k];
      flights += next[k] * static_cast<double>(n);
      next[k] = 0.0;
    }
    undecided = std::move(next);
  }
  double left = 0.0;
  for (double probability : undecided) left += probability;
  flights += left * static_cast<double>(max_flights);
  // Probabilities as counts per 10^9 runs keep the struct's meaning.
  constexpr double kRuns = 1e9;
  OperatingCharacteristic out;
  out.runs = static_cast<long>(kRuns);
  out.passes = std::llround(pass * kRuns);
  out.fails = std::llround(fail * kRuns);
  out.inconclusive = std::llround(left * kRuns);
  out.mean_flights = flights;
  out.max_flights = max_flights;
  return out;
}

double WaldPassProbability(const SprtBounds& bounds, double rate) {
  // Wald: P(PASS) = (1 - B^h) / (A^h - B^h) with h != 0 solving
  // rate (p1 / p0)^h + (1 - rate) ((1 - p1) / (1 - p0))^h = 1 (for the ratio good over bad).
  const double up = std::log(1.0 / bounds.alpha);
  const double down = std::log(bounds.beta);
  const double g1 = std::log(bounds.good_rate / bounds.bad_rate);
  const double g0 = std::log((1.0 - bounds.good_rate) / (1.0 - bounds.bad_rate));
  const double drift = rate * g1 + (1.0 - rate) * g0;
  if (std::abs(drift) < 1e-12) return -down / (up - down);
  auto moment = [&](double h) { return rate * std::exp(h * g1) + (1.0 - rate) * std::exp(h * g0) - 1.0; };
  // The root h has the sign opposite to the drift.
  double low = drift > 0.0 ? -1.0 : 1e-9;
  double high = drift > 0.0 ? -1e-9 : 1.0;
  if (drift > 0.0) {
    while (moment(low) < 0.0) low *= 2.0;
  } else {
    while (moment(high) < 0.0) high *= 2.0;
  }
  for (int i = 0; i < 200; ++i) {
    const double middle = 0.5 * (low + high);
    const bool positive = moment(middle) > 0.0;
    if (drift > 0.0) {
      (positive ? low : high) = middle;
    } else {
      (positive ? high : low) = middle;
    }
  }
  const double h = 0.5 * (low + high);
  return (1.0 - std::exp(h * down)) / (std::exp(h * up) - std::exp(h * down));
}

long FixedBinomialFlights(double good_rate, double bad_rate, double alpha, double beta) {
  // Scan from 0.8 of the normal approximation ((z_a sqrt(p1 q1) + z_b sqrt(p0 q0)) / (p1 - p0))^2 on.
  const boost::math::normal normal;
  const double spread = boost::math::quantile(normal, 1.0 - alpha) * std::sqrt(bad_rate * (1.0 - bad_rate)) +
                        boost::math::quantile(normal, 1.0 - beta) * std::sqrt(good_rate * (1.0 - good_rate));
  const double approximate = std::pow(spread / (bad_rate - good_rate), 2.0);
  const long start = std::max(1L, static_cast<long>(0.8 * approximate));
  for (long n = start; n < 10'000'000; ++n) {
    // Largest cut c with P(K <= c | bad) <= alpha (-1: none).
    long low = -1;
    long high = n;
    while (high - low > 1) {
      const long middle = low + (high - low) / 2;
      (BinomialCdf(middle, n, bad_rate) <= alpha ? low : high) = middle;
    }
    if (low >= 0 && 1.0 - BinomialCdf(low, n, good_rate) <= beta) return n;
  }
  return 0;
}

long FixedMeanFlights(double shift, double alpha, double beta) {
  const boost::math::normal normal;
  const double z = boost::math::quantile(normal, 1.0 - alpha) + boost::math::quantile(normal, 1.0 - beta);
  return static_cast<long>(std::ceil((z / shift) * (z / shift)));
}

}  // namespace ridgeline::results
