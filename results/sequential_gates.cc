#include "results/sequential_gates.h"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

#include "results/flight_outcome.h"
#include "results/number_format.h"
#include "results/statistics.h"

namespace ridgeline::results {
namespace {

constexpr long kMaxFlightsNeeded = 100'000'000;

/// Quantile level of "pNN[.N]" (validated by ParseGates).
double QuantileLevel(const std::string& statistic) { return std::stod(statistic.substr(1)) / 100.0; }

/// Smallest m in [from, kMaxFlightsNeeded] with decides(m) for a predicate
/// that holds from some m on; 0 when none.
template <class Predicate>
long SmallestFlights(long from, Predicate decides) {
  long high = std::max(1L, from);
  while (!decides(high)) {
    if (high >= kMaxFlightsNeeded) return 0;
    high = std::min(kMaxFlightsNeeded, high * 2);
  }
  long low = std::max(std::max(1L, from), high / 2);
  if (decides(low)) return low;
  while (high - low > 1) {
    const long middle = low + (high - low) / 2;
    (decides(middle) ? high : low) = middle;
  }
  return high;
}

/// x ln(y) with 0 ln(0) = 0.
double XLogY(double x, double y) { return x == 0.0 ? 0.0 : x * std::log(y); }

double StudentQuantile(long degrees_of_freedom, double probability) {
  const boost::math::students_t distribution(static_cast<double>(degrees_of_freedom));
  return boost::math::quantile(distribution, probability);
}

/// Spent error rate at look j: rate / (j (j + 1)).
double Spent(double rate, long look) {
  const auto j = static_cast<double>(look);
  return rate / (j * (j + 1.0));
}

SequentialDecision Decide(bool pass, bool fail) {
  if (pass) return SequentialDecision::kPass;
  if (fail) return SequentialDecision::kFail;
  return SequentialDecision::kContinue;
}

Verdict VerdictOf(SequentialDecision decision) {
  switch (decision) {
    case SequentialDecision::kPass:
      return Verdict::kPass;
    case SequentialDecision::kFail:
      return Verdict::kFail;
    case SequentialDecision::kContinue:
      break;
  }
  return Verdict::kInconclusive;
}

/// Evidence flights of one variant in flight order: their flight index and,
/// for a rate gate, whether it failed; else the metric's value (NaN skipped).
struct Sample {
  long flight = 0;
  double value = 0.0;
};

std::vector<Sample> Samples(const FlightTable& table, const std::string& variant, const GateSpec& gate) {
  std::vector<Sample> samples;
  for (const FlightRow* row : table.RowsOf(variant)) {
    if (!IsEvidence(row->outcome)) continue;
    if (gate.statistic == "rate") {
      const auto found = row->failures.find(gate.metric);
      samples.push_back({row->flight, found != row->failures.end() && found->second ? 1.0 : 0.0});
    } else {
      const auto found = row->metrics.find(gate.metric);
      if (found != row->metrics.end() && !std::isnan(found->second)) samples.push_back({row->flight, found->second});
    }
  }
  return samples;
}

/// Runs the looks of `plan` over `samples`: `decide(first, end, look, flights)`
/// judges samples [first, end) at look `look` with `flights` per variant.
template <class DecideAtLook>
void RunLooks(const std::vector<Sample>& samples, long available, const SequentialPlan& plan, SequentialGateResult* out,
              DecideAtLook decide) {
  std::size_t end = 0;
  for (long look = 1;; ++look) {
    const long flights = plan.LookFlights(look);
    if (flights > available) break;
    while (end < samples.size() && samples[end].flight < flights) ++end;
    out->looks = look;
    const SequentialDecision decision = decide(end, look, flights);
    if (decision != SequentialDecision::kContinue) {
      out->result.verdict = VerdictOf(decision);
      out->decided_at = flights;
      return;
    }
    if (flights >= plan.max_flights) break;
  }
  out->result.verdict = Verdict::kInconclusive;
}

void EvaluateRate(const std::vector<Sample>& samples, long available, const SequentialPlan& plan,
                  SequentialGateResult* out) {
  const GateSpec& gate = out->result.gate;
  const SprtBounds bounds = RateGateBounds(gate);
  const bool upper = gate.comparison == "<=";
  long failures = 0;
  long trials = 0;
  std::vector<double> values;
  RunLooks(samples, available, plan, out, [&](std::size_t end, long look, long) {
    values.clear();
    for (std::size_t i = 0; i < end; ++i) values.push_back(samples[i].value);
    trials = static_cast<long>(end);
    failures = static_cast<long>(std::count(values.begin(), values.end(), 1.0));
    return DecideGateAtLook(gate, values, look);
  });
  GateResult& result = out->result;
  result.flights = trials;
  result.estimate = trials > 0 ? static_cast<double>(failures) / static_cast<double>(trials) : std::nan("");
  result.bound = std::nan("");
  const long bad = upper ? failures : trials - failures;
  const double llr = bounds.LogLikelihoodRatio(bad, trials);
  result.detail = std::to_string(failures) + " of " + std::to_string(trials) + " flights; SPRT of " +
                  FormatNumber(gate.threshold) + " against " +
                  FormatNumber(upper ? bounds.good_rate : 1.0 - bounds.good_rate) + ": log-likelihood ratio " +
                  FormatNumber(llr) + " (pass at " + FormatNumber(std::log(1.0 / bounds.alpha)) + ", fail at " +
                  FormatNumber(std::log(bounds.beta)) + ")";
  if (result.verdict != Verdict::kInconclusive || trials == 0 || !std::isfinite(llr)) return;
  // Wald: the expected log-likelihood ratio per flight at the observed rate carries it to a boundary.
  const double observed = static_cast<double>(bad) / static_cast<double>(trials);
  const double drift = bounds.LogLikelihoodRatio(1, 1) * observed + bounds.LogLikelihoodRatio(0, 1) * (1.0 - observed);
  if (!(std::abs(drift) > 1e-12)) return;
  const double distance = (drift > 0.0 ? std::log(1.0 / bounds.alpha) : std::log(bounds.beta)) - llr;
  const double more = std::ceil(distance / drift);
  if (more + static_cast<double>(trials) < static_cast<double>(kMaxFlightsNeeded)) {
    result.flights_needed = trials + static_cast<long>(std::max(1.0, more));
  }
}

void EvaluateQuantile(const std::vector<Sample>& samples, long available, const SequentialPlan& plan,
                      SequentialGateResult* out) {
  const GateSpec& gate = out->result.gate;
  const bool upper = gate.comparison == "<=";
  // As for fixed gates, ">=" is "<=" on -X: q_p(X) >= T <=> q_{1-p}(-X) <= -T.
  const double level = upper ? QuantileLevel(gate.statistic) : 1.0 - QuantileLevel(gate.statistic);
  const double threshold = upper ? gate.threshold : -gate.threshold;
  const double limit = 1.0 - level;
  const double alpha = 1.0 - gate.confidence;
  long exceedances = 0;
  long trials = 0;
  std::vector<double> values;
  RunLooks(samples, available, plan, out, [&](std::size_t end, long look, long) {
    values.clear();
    exceedances = 0;
    for (std::size_t i = 0; i < end; ++i) {
      values.push_back(samples[i].value);
      exceedances += (upper ? samples[i].value : -samples[i].value) > threshold ? 1 : 0;
    }
    trials = static_cast<long>(end);
    return DecideGateAtLook(gate, values, look);
  });
  GateResult& result = out->result;
  result.flights = trials;
  std::vector<double> sorted;
  for (std::size_t i = 0; i < static_cast<std::size_t>(trials); ++i) sorted.push_back(samples[i].value);
  std::sort(sorted.begin(), sorted.end());
  result.estimate = sorted.empty() ? std::nan("") : SampleQuantile(sorted, QuantileLevel(gate.statistic));
  result.bound = std::nan("");
  const double log_m = ExceedanceLogMartingale(exceedances, trials, limit);
  result.detail = std::to_string(exceedances) + " of " + std::to_string(trials) + " flights beyond " +
                  FormatNumber(gate.threshold) + " (allowed rate " + FormatNumber(limit) +
                  "); confidence sequence ln M = " + FormatNumber(log_m) + " (decides at " +
                  FormatNumber(std::log(1.0 / alpha)) + ")";
  if (result.verdict != Verdict::kInconclusive || trials == 0) return;
  const double observed = static_cast<double>(exceedances) / static_cast<double>(trials);
  if (observed == limit) return;
  result.flights_needed = SmallestFlights(plan.max_flights + 1, [&](long m) {
    const long k = std::min(m, static_cast<long>(std::llround(observed * static_cast<double>(m))));
    return DecideExceedance(k, m, limit, alpha, alpha) != SequentialDecision::kContinue;
  });
}

void EvaluateMean(const std::vector<Sample>& samples, long available, const SequentialPlan& plan,
                  SequentialGateResult* out) {
  const GateSpec& gate = out->result.gate;
  const bool upper = gate.comparison == "<=";
  const double sign = upper ? 1.0 : -1.0;
  const double alpha = 1.0 - gate.confidence;
  std::vector<double> values;
  long last_look = 0;
  std::vector<double> raw;
  RunLooks(samples, available, plan, out, [&](std::size_t end, long look, long) {
    raw.clear();
    values.clear();
    for (std::size_t i = 0; i < end; ++i) {
      raw.push_back(samples[i].value);
      values.push_back(sign * samples[i].value);
    }
    last_look = look;
    return DecideGateAtLook(gate, raw, look);
  });
  GateResult& result = out->result;
  result.flights = static_cast<long>(values.size());
  const double mean = values.empty() ? std::nan("") : Mean(values);
  const double sd = values.size() < 2 ? std::nan("") : StandardDeviation(values);
  result.estimate = sign * mean;
  const long n = result.flights;
  const double spent = Spent(alpha, std::max(1L, last_look));
  result.bound = n < 2 ? std::nan("")
                       : sign * (mean + StudentQuantile(n - 1, 1.0 - spent) * sd / std::sqrt(static_cast<double>(n)));
  result.detail = "one-sided Student-t bound at look " + std::to_string(last_look) + ", spent error rate " +
                  FormatNumber(spent) + " (alpha spending alpha / (j (j + 1)))";
  if (result.verdict != Verdict::kInconclusive || n < 2 || !std::isfinite(mean) || !std::isfinite(sd)) return;
  if (mean == sign * gate.threshold) return;
  result.flights_needed = SmallestFlights(plan.max_flights + 1, [&](long m) {
    return DecideMean(mean, sd, m, (m + plan.batch - 1) / plan.batch, sign * gate.threshold, alpha, alpha) !=
           SequentialDecision::kContinue;
  });
}

}  // namespace

const char* SequentialTestName(SequentialTest test) {
  switch (test) {
    case SequentialTest::kSprt:
      return "sprt";
    case SequentialTest::kConfidenceSequence:
      return "confidence_sequence";
    case SequentialTest::kAlphaSpending:
      return "alpha_spending";
  }
  return "?";
}

long SequentialPlan::LookFlights(long look) const { return std::min(look * batch, max_flights); }

long SequentialPlan::LooksAt(long flights) const {
  if (flights >= max_flights) return (max_flights + batch - 1) / batch;
  return flights / batch;
}

double SprtBounds::LogLikelihoodRatio(long failures, long trials) const {
  const auto k = static_cast<double>(failures);
  const auto n = static_cast<double>(trials);
  // ln [p0^k (1 - p0)^(n - k)] - ln [p1^k (1 - p1)^(n - k)], +-inf where one side is impossible.
  const double good = XLogY(k, good_rate) + XLogY(n - k, 1.0 - good_rate);
  const double bad = XLogY(k, bad_rate) + XLogY(n - k, 1.0 - bad_rate);
  if (std::isinf(good) && std::isinf(bad)) return std::nan("");
  return good - bad;
}

SequentialDecision SprtBounds::Decide(long failures, long trials) const {
  const double llr = LogLikelihoodRatio(failures, trials);
  return results::Decide(llr >= std::log(1.0 / alpha), llr <= std::log(beta));
}

double ExceedanceLogMartingale(long exceedances, long trials, double limit_rate) {
  // M_n(q) = B(a + k, b + n - k) / B(a, b) / (q^k (1 - q)^(n - k)), prior Beta(1, (1 - q*) / q*).
  const double a = 1.0;
  const double b = (1.0 - limit_rate) / limit_rate;
  const auto k = static_cast<double>(exceedances);
  const auto n = static_cast<double>(trials);
  auto log_beta = [](double x, double y) { return std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y); };
  return log_beta(a + k, b + n - k) - log_beta(a, b) - XLogY(k, limit_rate) - XLogY(n - k, 1.0 - limit_rate);
}

SequentialDecision DecideExceedance(long exceedances, long trials, double limit_rate, double alpha, double beta) {
  if (trials == 0) return SequentialDecision::kContinue;
  const double observed = static_cast<double>(exceedances) / static_cast<double>(trials);
  const double log_m = ExceedanceLogMartingale(exceedances, trials, limit_rate);
  return Decide(observed < limit_rate && log_m >= std::log(1.0 / alpha),
                observed > limit_rate && log_m >= std::log(1.0 / beta));
}

SequentialDecision DecideMean(double mean, double standard_deviation, long count, long look, double threshold,
                              double alpha, double beta) {
  if (count < 2) return SequentialDecision::kContinue;
  if (std::isinf(mean)) return mean > 0.0 ? SequentialDecision::kFail : SequentialDecision::kPass;
  const double scale = standard_deviation / std::sqrt(static_cast<double>(count));
  const double upper = mean + StudentQuantile(count - 1, 1.0 - Spent(alpha, look)) * scale;
  const double lower = mean - StudentQuantile(count - 1, 1.0 - Spent(beta, look)) * scale;
  return Decide(upper <= threshold, lower > threshold);
}

SequentialDecision DecideGateAtLook(const GateSpec& gate, const std::vector<double>& values, long look) {
  const bool upper = gate.comparison == "<=";
  const auto n = static_cast<long>(values.size());
  const double alpha = 1.0 - gate.confidence;
  if (gate.statistic == "rate") {
    const auto failures = static_cast<long>(std::count(values.begin(), values.end(), 1.0));
    // For ">=" the successes are the bad events (RateGateBounds).
    return RateGateBounds(gate).Decide(upper ? failures : n - failures, n);
  }
  const double sign = upper ? 1.0 : -1.0;
  if (gate.statistic == "mean") {
    std::vector<double> signed_values;
    signed_values.reserve(values.size());
    for (double value : values) signed_values.push_back(sign * value);
    if (n < 2) return SequentialDecision::kContinue;
    return DecideMean(Mean(signed_values), StandardDeviation(signed_values), n, look, sign * gate.threshold, alpha,
                      alpha);
  }
  const double level = upper ? QuantileLevel(gate.statistic) : 1.0 - QuantileLevel(gate.statistic);
  long exceedances = 0;
  for (double value : values) exceedances += sign * value > sign * gate.threshold ? 1 : 0;
  return DecideExceedance(exceedances, n, 1.0 - level, alpha, alpha);
}

SprtBounds RateGateBounds(const GateSpec& gate) {
  const bool upper = gate.comparison == "<=";
  double good = gate.indifference;
  if (std::isnan(good)) good = upper ? gate.threshold / 2.0 : (1.0 + gate.threshold) / 2.0;
  const bool valid = upper ? good >= 0.0 && good < gate.threshold : good > gate.threshold && good <= 1.0;
  if (!valid) {
    throw InputError("gate " + gate.source_path + "/threshold: a rate gate " + gate.comparison + " " +
                     FormatNumber(gate.threshold) + " has no indifference region (the rate that must pass would be " +
                     FormatNumber(good) + "); it cannot be decided sequentially");
  }
  SprtBounds bounds;
  bounds.alpha = 1.0 - gate.confidence;
  bounds.beta = bounds.alpha;
  // ">=": the rate of successes (1 - rate) must stay <= 1 - threshold.
  bounds.good_rate = upper ? good : 1.0 - good;
  bounds.bad_rate = upper ? gate.threshold : 1.0 - gate.threshold;
  return bounds;
}

std::vector<SequentialGateResult> EvaluateSequentialGates(const FlightTable& table, const std::vector<GateSpec>& gates,
                                                          const SequentialPlan& plan) {
  // The fixed evaluation checks metric and variant names and gives the evidence counts.
  const std::vector<GateResult> fixed = EvaluateGates(table, gates);
  std::vector<SequentialGateResult> results;
  for (const GateResult& base : fixed) {
    SequentialGateResult out;
    out.result.gate = base.gate;
    out.result.variant = base.variant;
    const GateSpec& gate = base.gate;
    const auto declared = table.declared_flights.find(base.variant);
    const long available = declared != table.declared_flights.end()
                               ? declared->second
                               : static_cast<long>(table.RowsOf(base.variant).size());
    const std::vector<Sample> samples = Samples(table, base.variant, gate);
    if (gate.statistic == "rate") {
      out.test = SequentialTest::kSprt;
      EvaluateRate(samples, available, plan, &out);
    } else if (gate.statistic == "mean") {
      out.test = SequentialTest::kAlphaSpending;
      EvaluateMean(samples, available, plan, &out);
    } else {
      out.test = SequentialTest::kConfidenceSequence;
      EvaluateQuantile(samples, available, plan, &out);
    }
    GateResult& result = out.result;
    result.not_flown = base.not_flown;
    result.left_world = base.left_world;
    if (base.not_flown > 0) {
      result.detail = std::to_string(base.not_flown) + " declared flights are no evidence; " + result.detail;
      if (result.verdict == Verdict::kPass) {
        result.verdict = Verdict::kInconclusive;
        out.decided_at = 0;
        result.flights_needed = 0;
      }
    }
    if (result.verdict != Verdict::kInconclusive) result.flights_needed = 0;
    results.push_back(out);
  }
  return results;
}

std::vector<GateResult> GateResults(const std::vector<SequentialGateResult>& results) {
  std::vector<GateResult> plain;
  plain.reserve(results.size());
  for (const SequentialGateResult& result : results) plain.push_back(result.result);
  return plain;
}

nlohmann::json ToJson(const std::vector<SequentialGateResult>& results) {
  nlohmann::json json = ToJson(GateResults(results));
  for (std::size_t i = 0; i < results.size(); ++i) {
    json[i]["test"] = SequentialTestName(results[i].test);
    json[i]["decided_at_flights"] = results[i].decided_at;
    json[i]["looks"] = results[i].looks;
  }
  return json;
}

}  // namespace ridgeline::results
