#include "results/gates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "results/campaign_statistics.h"
#include "results/flight_outcome.h"
#include "results/number_format.h"
#include "results/statistics.h"

namespace ridgeline::results {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr long kMaxFlightsNeeded = 100'000'000;

std::string Format(double value) { return FormatNumber(value); }

/// Quantile level of "pNN[.N]" in (0, 1), or NaN when `statistic` is not one.
double QuantileLevel(const std::string& statistic) {
  if (statistic.size() < 2 || statistic[0] != 'p') return std::nan("");
  const std::string digits = statistic.substr(1);
  if (digits.find_first_not_of("0123456789.") != std::string::npos) return std::nan("");
  try {
    const double percent = std::stod(digits);
    return percent > 0.0 && percent < 100.0 ? percent / 100.0 : std::nan("");
  } catch (const std::exception&) {
    return std::nan("");
  }
}

/// Smallest m (searching up to kMaxFlightsNeeded) with decides(m); 0 if none.
template <class Predicate>
long SmallestFlights(long from, Predicate decides) {
  long high = std::max(1L, from);
  while (!decides(high)) {
    if (high >= kMaxFlightsNeeded) return 0;
    high = std::min(kMaxFlightsNeeded, high * 2);
  }
  long low = std::max(1L, high / 2);
  if (decides(low)) return low;
  while (high - low > 1) {
    const long middle = low + (high - low) / 2;
    (decides(middle) ? high : low) = middle;
  }
  return high;
}

void Decide(bool bound_meets, bool estimate_meets, GateResult* result) {
  if (bound_meets) {
    result->verdict = Verdict::kPass;
  } else if (!estimate_meets) {
    result->verdict = Verdict::kFail;
  } else {
    result->verdict = Verdict::kInconclusive;
  }
}

/// A failure-rate gate.
void EvaluateRate(const FlightTable& table, const std::string& variant, GateResult* result) {
  const GateSpec& gate = result->gate;
  long failures = 0;
  long trials = 0;
  for (const FlightRow* row : table.RowsOf(variant)) {
    if (!IsEvidence(row->outcome)) continue;  // counted apart (EvaluateGates)
    ++trials;
    const auto found = row->failures.find(gate.metric);
    if (found != row->failures.end() && found->second) ++failures;
  }
  result->flights = trials;
  if (trials == 0) {
    result->verdict = Verdict::kInconclusive;
    result->estimate = std::nan("");
    result->bound = std::nan("");
    result->detail = "no flight is evidence";
    return;
  }
  const double rate = static_cast<double>(failures) / static_cast<double>(trials);
  result->estimate = rate;
  const bool upper = gate.comparison == "<=";
  result->bound = upper ? ClopperPearsonUpper(failures, trials, gate.confidence)
                        : ClopperPearsonLower(failures, trials, gate.confidence);
  const bool bound_meets = upper ? result->bound <= gate.threshold : result->bound >= gate.threshold;
  const bool estimate_meets = upper ? rate <= gate.threshold : rate >= gate.threshold;
  Decide(bound_meets, estimate_meets, result);
  result->detail = std::to_string(failures) + " of " + std::to_string(trials) + " flights; one-sided " +
                   Format(gate.confidence * 100) + "% Clopper-Pearson " + (upper ? "upper" : "lower") + " bound";
  if (result->verdict == Verdict::kInconclusive) {
    result->flights_needed = SmallestFlights(trials, [&](long m) {
      const long k = std::min(m, static_cast<long>(std::llround(rate * static_cast<double>(m))));
      return upper ? ClopperPearsonUpper(k, m, gate.confidence) <= gate.threshold
                   : ClopperPearsonLower(k, m, gate.confidence) >= gate.threshold;
    });
  }
}

/// A quantile gate: order-statistic bound (distribution-free; Wilks for the top quantiles).
void EvaluateQuantile(const std::vector<double>& values, double p, GateResult* result) {
  const GateSpec& gate = result->gate;
  const bool upper = gate.comparison == "<=";
  // Work on "statistic <= threshold": for ">=" negate (q_p(X) >= T  <=>  q_{1-p}(-X) <= -T).
  std::vector<double> sorted;
  sorted.reserve(values.size());
  for (double value : values) sorted.push_back(upper ? value : -value);
  std::sort(sorted.begin(), sorted.end());
  const double level = upper ? p : 1.0 - p;
  const double threshold = upper ? gate.threshold : -gate.threshold;
  const long n = static_cast<long>(sorted.size());
  const long index = QuantileUpperBoundIndex(n, level, gate.confidence);
  const double bound = OrderStatistic(sorted, index);
  const double estimate = SampleQuantile(sorted, level);
  result->estimate = upper ? estimate : -estimate;
  result->bound = upper ? bound : -bound;
  Decide(bound <= threshold, estimate <= threshold, result);
  result->detail = index > n ? "too few flights to bound this quantile (Wilks)"
                             : "order statistic " + std::to_string(index) + " of " + std::to_string(n);
  if (result->verdict == Verdict::kInconclusive) {
    const double meeting =
        static_cast<double>(std::upper_bound(sorted.begin(), sorted.end(), threshold) - sorted.begin()) /
        static_cast<double>(n);
    result->flights_needed = SmallestFlights(n, [&](long m) {
      const auto within = static_cast<long>(std::floor(meeting * static_cast<double>(m) + 1e-9));
      return QuantileUpperBoundIndex(m, level, gate.confidence) <= within;
    });
  }
}

/// A mean gate: one-sided percentile-bootstrap bound.
void EvaluateMean(const std::vector<double>& values, std::uint64_t seed, GateResult* result) {
  const GateSpec& gate = result->gate;
  const bool upper = gate.comparison == "<=";
  const double estimate = Mean(values);
  // A two-sided interval at 2c - 1 has the one-sided c bound as its ends.
  const Interval interval =
      BootstrapInterval(values, Mean, 2.0 * gate.confidence - 1.0, 4000, seed, "gate." + gate.name);
  result->estimate = estimate;
  result->bound = upper ? interval.upper : interval.lower;
  const bool bound_meets = upper ? result->bound <= gate.threshold : result->bound >= gate.threshold;
  const bool estimate_meets = upper ? estimate <= gate.threshold : estimate >= gate.threshold;
  Decide(bound_meets, estimate_meets, result);
  result->detail = "one-sided " + Format(gate.confidence * 100) + "% percentile bootstrap (4000 resamples)";
  if (result->verdict == Verdict::kInconclusive) {
    // The bound's distance from the estimate shrinks as 1/sqrt(n).
    const double margin = std::abs(result->bound - estimate);
    const double room = std::abs(gate.threshold - estimate);
    const double ratio = room > 0.0 ? margin / room : kInfinity;
    const double needed = std::ceil(static_cast<double>(values.size()) * ratio * ratio);
    result->flights_needed = needed < static_cast<double>(kMaxFlightsNeeded) ? static_cast<long>(needed) : 0;
  }
}

long LeftWorld(const std::vector<const FlightRow*>& rows) {
  return static_cast<long>(std::count_if(
      rows.begin(), rows.end(), [](const FlightRow* row) { return row->outcome == FlightOutcome::kLeftWorld; }));
}

/// A pass needs every declared flight to be evidence. `not_evidence` counts
/// the declared flights that are not (not flown, missing or left their
/// world), `left_world` those of them that left their world: more flights of
/// the same spec cannot replace those, so no flights-needed figure then.
void DecideOnMissingEvidence(long not_evidence, long left_world, GateResult* result) {
  result->not_flown = not_evidence;
  result->left_world = left_world;
  if (not_evidence == 0) return;
  const long declared = result->flights + not_evidence;
  const long not_flown = not_evidence - left_world;
  std::string prefix;
  if (left_world > 0) {
    prefix += std::to_string(left_world) + " flights left their world (no evidence; fix the spec's extent or track); ";
  }
  if (not_flown > 0) {
    prefix +=
        std::to_string(not_flown) + " of " + std::to_string(declared) + " declared flights did not fly (no evidence); ";
  }
  result->detail = prefix + result->detail;
  if (result->verdict == Verdict::kPass) {
    result->verdict = Verdict::kInconclusive;
    result->flights_needed = left_world > 0 ? 0 : declared;
  } else if (result->verdict == Verdict::kInconclusive && result->flights_needed > 0) {
    result->flights_needed = left_world > 0 ? 0 : std::max(result->flights_needed, declared);
  }
}

/// One line per variant with flights that are no evidence, for the head of a table.
std::string NotFlownLines(const std::vector<GateResult>& results, const char* prefix) {
  std::string lines;
  std::set<std::string> seen;
  for (const GateResult& result : results) {
    if (result.not_flown == 0 || !seen.insert(result.variant).second) continue;
    const long not_flown = result.not_flown - result.left_world;
    if (not_flown > 0) {
      lines += std::string(prefix) + "variant " + result.variant + ": " + std::to_string(not_flown) +
               " declared flights did not fly (no evidence); no gate on it can pass\n";
    }
    if (result.left_world > 0) {
      lines += std::string(prefix) + "variant " + result.variant + ": " + std::to_string(result.left_world) +
               " flights left their world (no evidence); no gate on it can pass\n";
    }
  }
  return lines;
}

}  // namespace

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass:
      return "PASS";
    case Verdict::kFail:
      return "FAIL";
    case Verdict::kInconclusive:
      return "INCONCLUSIVE";
  }
  return "?";
}

std::vector<GateSpec> ParseGates(const nlohmann::json& document, const std::string& source) {
  std::vector<std::string> errors;
  const nlohmann::json* list = &document;
  std::string base;
  if (document.is_object()) {
    if (!document.contains("gates")) throw InputError(source + ": /gates: missing (expected an array of gates)");
    list = &document["gates"];
    base = "/gates";
  }
  if (!list->is_array()) throw InputError(source + ": " + (base.empty() ? "/" : base) + ": expected an array of gates");
  std::vector<GateSpec> gates;
  static const std::set<std::string> kKnown = {"name",       "variant",   "metric",     "statistic",
                                               "comparison", "threshold", "confidence", "indifference"};
  for (std::size_t i = 0; i < list->size(); ++i) {
    const nlohmann::json& node = (*list)[i];
    const std::string path = base + "/" + std::to_string(i);
    GateSpec gate;
    gate.source_path = path;
    if (!node.is_object()) {
      errors.push_back(path + ": expected an object");
      continue;
    }
    for (const auto& [key, value] : node.items()) {
      if (kKnown.count(key) == 0) {
        errors.push_back(
            path + "/" + key +
            ": unknown field (expected one of: comparison, confidence, indifference, metric, name, statistic, "
            "threshold, variant)");
      }
    }
    auto string_field = [&](const char* key, bool required, std::string* out) {
      if (!node.contains(key)) {
        if (required) errors.push_back(path + "/" + key + ": missing (expected a string)");
        return;
      }
      if (!node[key].is_string()) {
        errors.push_back(path + "/" + key + ": expected a string");
        return;
      }
      *out = node[key].get<std::string>();
    };
    string_field("name", false, &gate.name);
    string_field("variant", false, &gate.variant);
    string_field("metric", true, &gate.metric);
    string_field("statistic", true, &gate.statistic);
    string_field("comparison", true, &gate.comparison);
    if (!node.contains("threshold") || !node["threshold"].is_number()) {
      errors.push_back(
          path + "/threshold: " + (node.contains("threshold") ? "expected a number" : "missing (expected a number)"));
    } else {
      gate.threshold = node["threshold"].get<double>();
    }
    if (node.contains("confidence")) {
      if (!node["confidence"].is_number() || !(node["confidence"].get<double>() > 0.5) ||
          !(node["confidence"].get<double>() < 1.0)) {
        errors.push_back(path + "/confidence: expected a number in (0.5, 1)");
      } else {
        gate.confidence = node["confidence"].get<double>();
      }
    }
    if (!gate.comparison.empty() && gate.comparison != "<=" && gate.comparison != ">=") {
      errors.push_back(path + "/comparison: expected \"<=\" or \">=\", got \"" + gate.comparison + "\"");
    }
    if (!gate.statistic.empty() && gate.statistic != "mean" && gate.statistic != "rate" &&
        std::isnan(QuantileLevel(gate.statistic))) {
      errors.push_back(path + "/statistic: expected \"mean\", \"rate\" or a quantile \"pNN\" (0 < NN < 100), got \"" +
                       gate.statistic + "\"");
    }
    if (gate.statistic == "rate" && (gate.threshold < 0.0 || gate.threshold > 1.0)) {
      errors.push_back(path + "/threshold: a rate threshold must be in [0, 1]");
    }
    if (node.contains("indifference")) {
      const bool upper = gate.comparison != ">=";
      const nlohmann::json& value = node["indifference"];
      if (gate.statistic != "rate") {
        errors.push_back(path + "/indifference: only a \"rate\" gate has an indifference region");
      } else if (!value.is_number() ||
                 (upper ? !(value.get<double>() >= 0.0 && value.get<double>() < gate.threshold)
                        : !(value.get<double>() > gate.threshold && value.get<double>() <= 1.0))) {
        errors.push_back(path + "/indifference: expected a rate in " + (upper ? "[0, threshold)" : "(threshold, 1]") +
                         " (the rate that must pass)");
      } else {
        gate.indifference = value.get<double>();
      }
    }
    if (gate.name.empty()) {
      gate.name = gate.metric + " " + gate.statistic + " " + gate.comparison + " " + Format(gate.threshold);
    }
    gates.push_back(gate);
  }
  if (!errors.empty()) {
    std::string message = source + ": gates refused:";
    for (const std::string& error : errors) message += "\n  " + source + ": " + error;
    throw InputError(message);
  }
  return gates;
}

std::vector<GateResult> EvaluateGates(const FlightTable& table, const std::vector<GateSpec>& gates) {
  const std::vector<std::string> metrics = table.MetricNames();
  const std::vector<std::string> failures = table.FailureNames();
  auto known = [](const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
    return text;
  };
  std::vector<GateResult> results;
  for (const GateSpec& gate : gates) {
    const std::vector<std::string>& names = gate.statistic == "rate" ? failures : metrics;
    if (std::find(names.begin(), names.end(), gate.metric) == names.end()) {
      throw InputError("gate " + gate.source_path + "/metric: unknown " +
                       (gate.statistic == "rate" ? "failure mode" : "metric") + " \"" + gate.metric +
                       "\" (known: " + known(names) + ")");
    }
    std::vector<std::string> variants = table.variants;
    if (!gate.variant.empty()) {
      if (std::find(variants.begin(), variants.end(), gate.variant) == variants.end()) {
        throw InputError("gate " + gate.source_path + "/variant: unknown variant \"" + gate.variant +
                         "\" (known: " + known(variants) + ")");
      }
      variants = {gate.variant};
    }
    for (const std::string& variant : variants) {
      GateResult result;
      result.gate = gate;
      result.variant = variant;
      if (gate.statistic == "rate") {
        EvaluateRate(table, variant, &result);
      } else {
        std::vector<double> values;
        for (double value : table.Values(variant, gate.metric)) {
          if (!std::isnan(value)) values.push_back(value);  // +inf (never settled) counts
        }
        result.flights = static_cast<long>(values.size());
        if (values.empty()) {
          result.verdict = Verdict::kInconclusive;
          result.estimate = std::nan("");
          result.bound = std::nan("");
          result.detail = "no flight has a value of this metric";
        } else if (gate.statistic == "mean") {
          EvaluateMean(values, table.seed, &result);
        } else {
          EvaluateQuantile(values, QuantileLevel(gate.statistic), &result);
        }
      }
      DecideOnMissingEvidence(table.NotFlown(variant), LeftWorld(table.RowsOf(variant)), &result);
      results.push_back(result);
    }
  }
  return results;
}

int GateExitCode(const std::vector<GateResult>& results) {
  bool inconclusive = false;
  for (const GateResult& result : results) {
    if (result.verdict == Verdict::kFail) return 1;
    if (result.verdict == Verdict::kInconclusive) inconclusive = true;
  }
  return inconclusive ? 2 : 0;
}

namespace {
std::string Requirement(const GateResult& result) {
  return result.gate.statistic + "(" + result.gate.metric + ") " + result.gate.comparison + " " +
         Format(result.gate.threshold) + " @" + Format(result.gate.confidence * 100) + "%";
}
std::string Needed(const GateResult& result) {
  if (result.verdict != Verdict::kInconclusive) return "";
  return result.flights_needed > 0 ? std::to_string(result.flights_needed) : "unknown";
}
std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}
}  // namespace

std::string GatesTable(const std::vector<GateResult>& results) {
  // Columns as wide as their longest cell: text left-aligned, numbers right-aligned.
  const std::array<bool, 7> right_aligned{false, false, false, true, true, true, true};
  std::vector<std::array<std::string, 7>> rows;
  rows.push_back({"verdict", "variant", "gate", "estimate", "bound", "flights", "needed"});
  for (const GateResult& result : results) {
    rows.push_back({VerdictName(result.verdict), result.variant, Requirement(result), Format(result.estimate),
                    Format(result.bound), std::to_string(result.flights), Needed(result)});
  }
  std::array<std::size_t, 7> widths{};
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  std::ostringstream out;
  out << NotFlownLines(results, "NOT EVIDENCE: ");
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string padding(widths[c] - row[c].size(), ' ');
      if (c > 0) line += ' ';
      line += right_aligned[c] ? padding + row[c] : row[c] + padding;
    }
    line.erase(line.find_last_not_of(' ') + 1);
    out << line << "\n";
  }
  return out.str();
}

std::string GatesJUnitXml(const std::vector<GateResult>& results, const std::string& suite_name) {
  long failures = 0;
  long skipped = 0;
  for (const GateResult& result : results) {
    if (result.verdict == Verdict::kFail) ++failures;
    if (result.verdict == Verdict::kInconclusive) ++skipped;
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites name=\"ridgeline gates\" tests=\"" << results.size() << "\" failures=\"" << failures
      << "\" skipped=\"" << skipped << "\">\n";
  out << "  <testsuite name=\"" << XmlEscape(suite_name) << "\" tests=\"" << results.size() << "\" failures=\""
      << failures << "\" errors=\"0\" skipped=\"" << skipped << "\">\n";
  for (const GateResult& result : results) {
    const std::string message = Requirement(result) + ": estimate " + Format(result.estimate) + ", bound " +
                                Format(result.bound) + " (" + result.detail + ")";
    out << "    <testcase classname=\"" << XmlEscape(suite_name + "." + result.variant) << "\" name=\""
        << XmlEscape(result.gate.name) << "\">\n";
    if (result.verdict == Verdict::kFail) {
      out << "      <failure message=\"" << XmlEscape(message) << "\" type=\"FAIL\"/>\n";
    } else if (result.verdict == Verdict::kInconclusive) {
      out << "      <skipped message=\"INCONCLUSIVE: " << XmlEscape(message)
          << "; flights needed: " << XmlEscape(Needed(result)) << "\"/>\n";
    }
    out << "      <system-out>" << XmlEscape(message) << "</system-out>\n";
    out << "    </testcase>\n";
  }
  out << "  </testsuite>\n</testsuites>\n";
  return out.str();
}

std::string GatesMarkdown(const std::vector<GateResult>& results) {
  std::ostringstream out;
  const int code = GateExitCode(results);
  out << "## Ridgeline gates: " << (code == 0 ? "PASS" : code == 1 ? "FAIL" : "INCONCLUSIVE") << "\n\n";
  const std::string not_flown = NotFlownLines(results, "- **not evidence**: ");
  if (!not_flown.empty()) out << not_flown << "\n";
  out << "| verdict | variant | gate | requirement | estimate | bound | flights | flights needed |\n";
  out << "|---|---|---|---|---|---|---|---|\n";
  for (const GateResult& result : results) {
    out << "| " << VerdictName(result.verdict) << " | " << result.variant << " | " << result.gate.name << " | `"
        << Requirement(result) << "` | " << Format(result.estimate) << " | " << Format(result.bound) << " | "
        << result.flights << " | " << Needed(result) << " |\n";
  }
  return out.str();
}

nlohmann::json ToJson(const std::vector<GateResult>& results) {
  nlohmann::json json = nlohmann::json::array();
  for (const GateResult& result : results) {
    json.push_back({{"name", result.gate.name},
                    {"variant", result.variant},
                    {"metric", result.gate.metric},
                    {"statistic", result.gate.statistic},
                    {"comparison", result.gate.comparison},
                    {"threshold", result.gate.threshold},
                    {"confidence", result.gate.confidence},
                    {"verdict", VerdictName(result.verdict)},
                    {"estimate", JsonNumber(result.estimate)},
                    {"bound", JsonNumber(result.bound)},
                    {"flights", result.flights},
                    {"flights_needed", result.flights_needed},
                    {"not_flown", result.not_flown},
                    {"detail", result.detail}});
  }
  return json;
}

}  // namespace ridgeline::results
