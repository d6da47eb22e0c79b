#pragma once
/// @file
/// Sequential release gates: decisions taken after every batch of flights
/// that keep their error rates however often they look
/// (docs/statistics.md#sequential-gates).
///
/// - `rate`: Wald's SPRT of the bad rate p1 = threshold against the good
///   rate p0 = the gate's indifference (default threshold / 2 for "<=",
///   (1 + threshold) / 2 for ">="). Its log-likelihood ratio L (good over
///   bad) PASSes at L >= ln(1 / alpha) and FAILs at L <= ln(beta); by
///   Ville's inequality P(PASS | p >= p1) <= alpha and P(FAIL | p <= p0) <=
///   beta for any looks.
/// - quantiles: a time-uniform confidence sequence for the exceedance rate
///   q = P(X > threshold) (q_p <= threshold <=> q <= 1 - p), the Beta(1,
///   (1 - q*) / q*) mixture martingale M_n(q) of Robbins; PASS when k/n < q*
///   and M_n(q*) >= 1 / alpha, FAIL when k/n > q* and M_n(q*) >= 1 / beta.
/// - `mean`: alpha spending over the looks, alpha_j = alpha / (j (j + 1)) at
///   look j (summing to alpha), on the one-sided Student-t bound.
/// alpha = beta = 1 - confidence.

#include <vector>

#include "results/flight_table.h"
#include "results/gates.h"

namespace ridgeline::results {

/// Which sequential test decides a gate.
enum class SequentialTest { kSprt, kConfidenceSequence, kAlphaSpending };
const char* SequentialTestName(SequentialTest test);

/// When the sequential gates look: after every `batch` flights per variant
/// and at `max_flights` (the cap).
struct SequentialPlan {
  long batch = 0;        ///< Flights per variant between looks [-], >= 1.
  long max_flights = 0;  ///< Cap on flights per variant [-], >= batch.
  /// Flights per variant at look j (1-based): min(j batch, max_flights).
  long LookFlights(long look) const;
  /// Looks up to and including the one at `flights` (the last look at or below it).
  long LooksAt(long flights) const;
};

/// Outcome of a sequential test at one look.
enum class SequentialDecision { kContinue, kPass, kFail };

/// The SPRT of a rate gate ("<=": failures are bad).
struct SprtBounds {
  double good_rate = 0.0;  ///< p0, the rate that must PASS with probability >= 1 - beta.
  double bad_rate = 0.0;   ///< p1 (the threshold), PASSes with probability <= alpha.
  double alpha = 0.05;     ///< False-PASS rate.
  double beta = 0.05;      ///< False-FAIL rate.
  /// Log-likelihood ratio (good over bad) of `failures` in `trials`.
  double LogLikelihoodRatio(long failures, long trials) const;
  SequentialDecision Decide(long failures, long trials) const;
};

/// The confidence-sequence test of the exceedance rate q against q* ("q <= q*" passes).
SequentialDecision DecideExceedance(long exceedances, long trials, double limit_rate, double alpha, double beta);
/// ln M_n(q*) of that test.
double ExceedanceLogMartingale(long exceedances, long trials, double limit_rate);

/// The alpha-spending test of a mean "<= threshold" at look `look` (1-based).
SequentialDecision DecideMean(double mean, double standard_deviation, long count, long look, double threshold,
                              double alpha, double beta);

/// The sequential test of `gate` at look `look` (1-based) on the evidence
/// values of one variant in flight order up to that look (for `rate` 1 for a
/// failure and 0 otherwise; NaN left out by the caller).
/// @throws InputError for a rate gate without an indifference region.
SequentialDecision DecideGateAtLook(const GateSpec& gate, const std::vector<double>& values, long look);

/// A gate's sequential verdict.
struct SequentialGateResult {
  GateResult result;  ///< verdict, estimate, bound, flights, flights_needed, not_flown and detail as for fixed gates.
  SequentialTest test = SequentialTest::kSprt;
  long decided_at = 0;  ///< Flights per variant at the deciding look; 0 when undecided.
  long looks = 0;       ///< Looks taken.
};

/// The SPRT of `gate` (a rate gate).
/// @throws InputError when its indifference is outside [0, threshold) ("<=") or (threshold, 1] (">=").
SprtBounds RateGateBounds(const GateSpec& gate);

/// Evaluates every gate on every variant it names at each look of `plan` up
/// to the flights in `table` (flight indices below the look's count; flights
/// that are no evidence are left out and keep a gate from passing, as for
/// fixed gates). The first look that decides a gate fixes its verdict.
/// INCONCLUSIVE when no look decided it, with the flights still needed if
/// the observed behaviour held (0 = unknown).
/// @throws InputError for an unknown variant, metric or failure mode, or a bad indifference.
std::vector<SequentialGateResult> EvaluateSequentialGates(const FlightTable& table, const std::vector<GateSpec>& gates,
                                                          const SequentialPlan& plan);

/// The fixed-gate view of `results` (for GateExitCode, GatesTable, ...).
std::vector<GateResult> GateResults(const std::vector<SequentialGateResult>& results);
/// `results` with their test, deciding look and looks.
nlohmann::json ToJson(const std::vector<SequentialGateResult>& results);

}  // namespace ridgeline::results
