// Every shipped campaign (campaigns/specs/*.json) flies: two flights of each
// variant through `ridgeline run`, no infrastructure error, and its gate set
// is judged by `ridgeline gate` with the verdicts and exit code that the
// run's own flights.csv gives when the gates are recomputed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "results/flight_record.h"
#include "test_support/campaign_test_support.h"
#include "test_support/test_paths.h"

namespace ridgeline {
namespace {

std::vector<std::string> ShippedCampaignSpecs() {
  std::vector<std::string> specs;
  for (const auto& entry : std::filesystem::directory_iterator(test::SourcePath("campaigns/specs"))) {
    if (entry.path().extension() == ".json") specs.push_back(entry.path().string());
  }
  std::sort(specs.begin(), specs.end());
  return specs;
}

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

/// flights.csv of `ridgeline report`: header -> column, one map per row
/// (cells as written: "" undefined, "inf" never settled).
struct FlightsCsv {
  std::vector<std::map<std::string, std::string>> rows;
};

FlightsCsv ReadFlightsCsv(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::string line;
  std::vector<std::string> header;
  FlightsCsv csv;
  const auto split = [](const std::string& text) {
    std::vector<std::string> cells;
    std::stringstream stream(text);
    std::string cell;
    while (std::getline(stream, cell, ',')) cells.push_back(cell);
    if (!text.empty() && text.back() == ',') cells.emplace_back();
    return cells;
  };
  if (std::getline(file, line)) header = split(line);
  while (std::getline(file, line)) {
    const std::vector<std::string> cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    csv.rows.push_back(row);
  }
  return csv;
}

double Binomial(int n, int k) {
  double value = 1.0;
  for (int i = 1; i <= k; ++i) value = value * (n - k + i) / i;
  return value;
}

/// P(Bin(n, p) <= k).
double BinomialCdf(int n, int k, double p) {
  double sum = 0.0;
  for (int i = 0; i <= std::min(k, n); ++i) sum += Binomial(n, i) * std::pow(p, i) * std::pow(1.0 - p, n - i);
  return sum;
}

/// One-sided Clopper-Pearson bound at confidence c (bisection): upper solves
/// P(X <= k; p) = 1 - c, lower solves P(X >= k; p) = 1 - c.
double ClopperPearson(int k, int n, double c, bool upper) {
  if (upper && k >= n) return 1.0;
  if (!upper && k <= 0) return 0.0;
  double low = 0.0, high = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double p = 0.5 * (low + high);
    const double tail = upper ? BinomialCdf(n, k, p) : 1.0 - BinomialCdf(n, k - 1, p);
    ((upper ? tail > 1.0 - c : tail < 1.0 - c) ? low : high) = p;
  }
  return 0.5 * (low + high);
}

/// The verdict of one gate on one variant's rows, recomputed from the
/// definitions of docs/statistics.md: PASS when the one-sided bound meets the
/// requirement, FAIL when the bound and the estimate miss it, else
/// INCONCLUSIVE. Rate: Clopper-Pearson; quantile p: order statistic j, the
/// smallest with P(Bin(n, p) <= j - 1) >= c (distribution-free; +inf past
/// the last), estimate type 7; mean: percentile bootstrap, which for n <= 2
/// and c > 0.75 is exactly the worst value (a resample is all-worst with
/// probability 1 / n^n >= 1/4).
std::string ExpectedVerdict(const nlohmann::json& gate,
                            const std::vector<const std::map<std::string, std::string>*>& rows) {
  const std::string statistic = gate.at("statistic"), metric = gate.at("metric");
  const bool upper = gate.at("comparison") == "<=";
  const double threshold = gate.at("threshold"), c = gate.value("confidence", 0.95);
  const auto meets = [&](double value) { return upper ? value <= threshold : value >= threshold; };
  const auto decide = [&](double bound, double estimate) {
    return meets(bound) ? "PASS" : !meets(estimate) ? "FAIL" : "INCONCLUSIVE";
  };
  if (statistic == "rate") {
    int failures = 0;
    for (const auto* row : rows) {
      const auto cell = row->find("failure:" + metric);
      if (cell == row->end()) ADD_FAILURE() << "flights.csv has no column failure:" << metric;
      failures += cell != row->end() && cell->second == "1" ? 1 : 0;
    }
    const int n = static_cast<int>(rows.size());
    return decide(ClopperPearson(failures, n, c, upper), static_cast<double>(failures) / n);
  }
  std::vector<double> values;  // as "statistic <= threshold" on +-X
  for (const auto* row : rows) {
    const auto found = row->find(metric);
    if (found == row->end()) ADD_FAILURE() << "flights.csv has no column " << metric;
    if (found == row->end() || found->second.empty()) continue;
    const std::string& cell = found->second;
    const double value = cell == "inf" ? std::numeric_limits<double>::infinity() : std::stod(cell);
    values.push_back(upper ? value : -value);
  }
  if (values.empty()) return "INCONCLUSIVE";
  std::sort(values.begin(), values.end());
  const double signed_threshold = upper ? threshold : -threshold;
  const auto decide_signed = [&](double bound, double estimate) {
    return bound <= signed_threshold ? "PASS" : estimate > signed_threshold ? "FAIL" : "INCONCLUSIVE";
  };
  const int n = static_cast<int>(values.size());
  if (statistic == "mean") {
    EXPECT_LE(n, 2) << "the exact bootstrap bound below holds for n <= 2";
    EXPECT_GT(c, 0.75);
    double sum = 0.0;
    for (const double value : values) sum += value;
    return decide_signed(values.back(), sum / n);
  }
  const double p_level = std::stod(statistic.substr(1)) / 100.0;
  const double level = upper ? p_level : 1.0 - p_level;
  int j = 1;
  while (j <= n && BinomialCdf(n, j - 1, level) < c) ++j;
  const double bound = j <= n ? values[static_cast<std::size_t>(j - 1)] : std::numeric_limits<double>::infinity();
  const double h = (n - 1) * level;
  const auto below = static_cast<std::size_t>(std::floor(h));
  const double estimate = below + 1 >= values.size() || values[below] == values[below + 1]  // +inf twice: +inf
                              ? values[below]
                              : values[below] + (h - std::floor(h)) * (values[below + 1] - values[below]);
  return decide_signed(bound, estimate);
}

TEST(ShippedCampaignsTest, TheTerrainCampaignsAreShippedWithPidCascadeAndAutopilotAndGates) {
  std::set<std::string> names;
  for (const std::string& spec_path : ShippedCampaignSpecs()) {
    const nlohmann::json spec = ReadJson(spec_path);
    names.insert(spec.at("name").get<std::string>());
    ASSERT_TRUE(spec.contains("gates")) << spec_path;
    // A field-failure campaign (docs/field-failures.md) compares the variants
    // that separate on its failure, not the three controllers.
    if (spec["name"].get<std::string>().starts_with("field_")) {
      EXPECT_GE(spec.at("variants").size(), 2u) << spec_path;
      continue;
    }
    // A rare-event campaign (docs/rare-events.md#on-flights) is estimated on
    // one variant; its gates are rates, which `gate` decides on an estimate.
    if (spec["name"].get<std::string>().starts_with("rare_")) {
      for (const nlohmann::json& gate : spec["gates"]) EXPECT_EQ(gate.at("statistic"), "rate") << spec_path;
      continue;
    }
    for (const char* variant : {"pid", "cascade", "autopilot"}) {
      ASSERT_TRUE(spec.at("variants").contains(variant)) << spec_path << " lacks variant " << variant;
      EXPECT_EQ(spec["variants"][variant].at("gnc.height.controller"), variant) << spec_path;
    }
    ASSERT_TRUE(spec.contains("gates")) << spec_path;
    EXPECT_GE(spec["gates"].size(), 2u) << spec_path;
  }
  const std::set<std::string> expected = {"carton_box", "steps_and_boxes", "undulating", "windy_ridges"};
  for (const std::string& name : expected) EXPECT_EQ(names.count(name), 1u) << "missing shipped campaign " << name;
}

TEST(ShippedCampaignsTest,
     GivenEachShippedSpecWhenTwoFlightsPerVariantFlyThenNoInfrastructureErrorAndTheGatesGiveAVerdict) {
  for (const std::string& spec_path : ShippedCampaignSpecs()) {
    SCOPED_TRACE(spec_path);
    const nlohmann::json spec = ReadJson(spec_path);
    const test::TempPath out("shipped_" + spec.at("name").get<std::string>());

    // Given: the shipped spec. When: two flights of every variant, run from
    // the spec's folder (the DEM and scan paths are relative to it).
    const test::CommandResult run =
        test::Run("cd " + test::SourcePath("campaigns/specs") + " && " + test::RidgelineBinary() + " run " + spec_path +
                  " --flights 2 --no-progress --out " + out.str());
    ASSERT_EQ(run.exit_code, 0) << run.output;

    // Then: one record per (variant, flight), none an infrastructure error.
    std::size_t records = 0;
    for (const auto& [variant, overrides] : spec.at("variants").items()) {
      for (int flight = 0; flight < 2; ++flight) {
        const auto record_path = results::RecordPath(out.path(), variant, flight);
        ASSERT_TRUE(std::filesystem::exists(record_path)) << record_path;
        const nlohmann::json record = ReadJson(record_path);
        const std::string outcome = record.at("result").at("outcome").get<std::string>();
        EXPECT_NE(outcome, "infrastructure_error")
            << variant << " flight " << flight << ": " << record["result"].value("error", "");
        EXPECT_GT(record["result"].at("flown_s").get<double>(), 0.0) << variant << " flight " << flight;
        ++records;
      }
    }
    EXPECT_EQ(records, 2 * spec["variants"].size());

    // And: the spec's own gates give the verdicts recomputed from the run's
    // flights.csv, and the exit code they imply (1 any FAIL, else 2 any
    // INCONCLUSIVE, else 0). Catches a gate deciding on the wrong side, on
    // the estimate, on a wrong bound or a wrong exit code.
    const test::CommandResult report =
        test::Run(test::RidgelineBinary() + " report " + out.str() + " --worst 0 --out " + out.str() + "/report");
    ASSERT_EQ(report.exit_code, 0) << report.output;
    const FlightsCsv csv = ReadFlightsCsv(out.path() / "report" / "flights.csv");
    ASSERT_EQ(csv.rows.size(), records);
    const test::CommandResult gate =
        test::Run("(" + test::RidgelineBinary() + " gate " + out.str() + " --json 2>/dev/null)");
    const nlohmann::json verdicts = nlohmann::json::parse(gate.output);
    std::size_t expected_results = 0;
    bool any_fail = false, any_inconclusive = false;
    for (const nlohmann::json& gate_spec : spec.at("gates")) {
      for (const auto& variant_item : spec.at("variants").items()) {
        const std::string& variant = variant_item.key();
        if (gate_spec.contains("variant") && gate_spec["variant"] != variant) continue;
        std::vector<const std::map<std::string, std::string>*> rows;
        for (const auto& row : csv.rows) {
          if (row.at("variant") == variant) rows.push_back(&row);
        }
        const std::string expected = ExpectedVerdict(gate_spec, rows);
        any_fail = any_fail || expected == "FAIL";
        any_inconclusive = any_inconclusive || expected == "INCONCLUSIVE";
        ++expected_results;
        const auto found = std::find_if(verdicts.begin(), verdicts.end(), [&](const nlohmann::json& result) {
          return result.at("name") == gate_spec.at("name") && result.at("variant") == variant;
        });
        ASSERT_NE(found, verdicts.end()) << gate_spec.at("name") << " / " << variant;
        EXPECT_EQ(found->at("verdict"), expected) << gate_spec.at("name") << " / " << variant << ": " << found->dump();
      }
    }
    EXPECT_EQ(verdicts.size(), expected_results);
    EXPECT_EQ(gate.exit_code, any_fail ? 1 : any_inconclusive ? 2 : 0) << gate.output;
  }
}

}  // namespace
}  // namespace ridgeline
