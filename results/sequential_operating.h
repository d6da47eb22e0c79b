#pragma once
/// @file
/// Operating characteristic of the sequential gates (results/sequential_gates.h)
/// on synthetic flights with a known truth: how often a gate PASSes, FAILs or
/// reaches its cap, and how many flights it uses, against the flights a
/// fixed-size test of the same error rates needs (docs/statistics.md#sequential-gates).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/random_stream.h"
#include "results/gates.h"
#include "results/sequential_gates.h"

namespace ridgeline::results {

/// One synthetic flight's value (for a rate gate 1 = failure, 0 = none).
using SyntheticFlight = std::function<double(RandomStream&)>;

struct OperatingCharacteristic {
  long runs = 0;
  long passes = 0;
  long fails = 0;
  long inconclusive = 0;      ///< Reached the cap undecided.
  double mean_flights = 0.0;  ///< Mean flights per variant at the stop [-].
  long max_flights = 0;       ///< Most flights any run used [-].
};

/// Runs `gate` sequentially with `plan` on `runs` synthetic campaigns; run r
/// draws its flights from RandomStream(seed, r, "sequential.<gate name>").
OperatingCharacteristic SimulateSequentialGate(const GateSpec& gate, const SequentialPlan& plan,
                                               const SyntheticFlight& flight, long runs, std::uint64_t seed);

/// Exact operating characteristic of a rate gate's SPRT looking after every
/// flight up to `max_flights` when the true failure rate is `rate`: P(PASS),
/// P(FAIL), P(cap) and the expected flights (dynamic programming over the
/// failure count).
OperatingCharacteristic ExactSprtCharacteristic(const SprtBounds& bounds, double rate, long max_flights);

/// Wald's approximation of P(PASS) of that SPRT at `rate` (boundaries
/// ln(1 / alpha) and ln(beta), overshoot ignored).
double WaldPassProbability(const SprtBounds& bounds, double rate);

/// Smallest fixed n at which some cut c makes P(K <= c | bad) <= alpha and
/// P(K > c | good) <= beta for K ~ Binomial(n, rate): the fixed-size test of
/// good_rate against bad_rate with the same error rates (searched from 0.8
/// of the normal approximation up).
long FixedBinomialFlights(double good_rate, double bad_rate, double alpha, double beta);

/// Fixed n of the one-sided z test of a mean shift `shift` (in standard deviations) at alpha and beta.
long FixedMeanFlights(double shift, double alpha, double beta);

}  // namespace ridgeline::results
