#include "results/report_html.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace ridgeline::results {
namespace {

FlightTable TwoFlights() {
  FlightTable table;
  table.campaign = "c";
  table.seed = 7;
  table.variants = {"v"};
  for (int k = 0; k < 2; ++k) {
    FlightRow row;
    row.variant = "v";
    row.flight = k;
    row.seed = 7;
    row.world_hash = k == 0 ? "h,0" : "h1";
    row.outcome = FlightOutcome::kCompleted;
    row.parameters["wind.speed_m_s"] = 1.5 * k;
    row.metrics["min_clearance_m"] = 1.25 + k;
    row.metrics["adjustment_time_max_s"] = k == 0 ? 0.5 : std::numeric_limits<double>::infinity();
    row.metrics["rise_time_max_s"] = k == 0 ? 0.25 : std::nan("");
    row.failures["crash"] = k == 1;
    table.rows.push_back(row);
  }
  return table;
}

// The flight that never settled has adjustment time +inf, written "inf" (an
// empty cell would drop it from the charts as if it had no value); an
// undefined metric (NaN) stays empty.
TEST(ReportHtmlTest, FlightsCsvHasOneRowPerFlightWithParametersMetricsAndFailures) {
  EXPECT_EQ(FlightsCsv(TwoFlights()),
            "variant,flight,seed,world_hash,outcome,parameter:wind.speed_m_s,adjustment_time_max_s,min_clearance_m,"
            "rise_time_max_s,failure:crash\n"
            "v,0,7,\"h,0\",completed,0,0.5,1.25,0.25,0\n"
            "v,1,7,h1,completed,1.5,inf,2.25,,1\n");
}

TEST(ReportHtmlTest, GivenAFlightThatNeverSettledThenTheReportDataKeepsItsInfiniteValueForTheCharts) {
  FlightTable table = TwoFlights();
  for (FlightRow& row : table.rows) row.metrics["adjustment_time_max_s"] = std::numeric_limits<double>::infinity();
  const nlohmann::json data = ReportData(table, ComputeCampaignStatistics(table), nullptr, nullptr, nullptr);
  EXPECT_EQ(data["flights"][1]["metrics"]["adjustment_time_max_s"], "inf");
  EXPECT_TRUE(data["flights"][1]["metrics"]["rise_time_max_s"].is_null());
  const auto& charted = data["chart_metrics"];
  EXPECT_NE(std::find(charted.begin(), charted.end(), "adjustment_time_max_s"), charted.end())
      << "a metric every flight of which is +inf is still charted";
  const auto& scatter = data["scatter_metrics"];
  EXPECT_NE(std::find(scatter.begin(), scatter.end(), "adjustment_time_max_s"), scatter.end());
}

TEST(ReportHtmlTest, TraceIsDecimatedWithAlongTrackDistanceAndSensedSurface) {
  FlightTrace trace;
  for (int k = 0; k <= 1000; ++k) {
    TraceSample sample;
    sample.time_s = k * 0.001;
    sample.position_m = {0.3 * sample.time_s, 0.4 * sample.time_s, 2.0};  // 0.5 m/s diagonally
    sample.clearance_m = 2.0;
    sample.height_setpoint_m = 1.9;
    sample.range_valid = k >= 500;
    sample.range_m = 1.98;
    trace.push_back(sample);
  }
  const nlohmann::json samples = TraceForReport(trace, 100);
  // 1001 samples, at most 100: stride ceil(1001 / 100) = 11 -> samples 0, 11, ..., 990 and the last.
  ASSERT_EQ(samples.size(), 92u);
  EXPECT_NEAR(samples.back()["s"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(samples.back()["set"].get<double>(), 1.9, 1e-12);
  EXPECT_NEAR(samples.back()["sensed"].get<double>(), 0.02, 1e-12);
  EXPECT_TRUE(samples.front()["range"].is_null());
}

TEST(ReportHtmlTest, PageInlinesLibrariesAndKeepsDataInsideItsScript) {
  FlightTable table = TwoFlights();
  table.campaign = "</script><b>";
  const CampaignStatistics statistics = ComputeCampaignStatistics(table);
  const nlohmann::json data = ReportData(table, statistics, nullptr, nullptr, nullptr);
  const std::string page = BuildReportHtml(data, {"var vega=1;", "var vegaLite=2;", "var vegaEmbed=3;"});
  EXPECT_NE(page.find("<script>var vega=1;</script>"), std::string::npos);
  EXPECT_NE(page.find("<script>var vegaEmbed=3;</script>"), std::string::npos);
  EXPECT_EQ(page.find("</script><b>"), std::string::npos);  // escaped as <\/script>
  EXPECT_NE(page.find("<\\/script><b>"), std::string::npos);
  EXPECT_EQ(page.find("http"), page.find("https://vega.github.io/schema"));  // no URL but the schema id
  EXPECT_THROW(BuildReportHtml(data, {"x='</script>'", "", ""}), InputError);
  EXPECT_THROW(LoadReportAssets("/nonexistent"), InputError);
}

nlohmann::json SaltelliSensitivity() {
  const nlohmann::json interval = {{"value", 0.5}, {"low", 0.4}, {"high", nullptr}};
  return {{"design", "saltelli"},
          {"factors", {"a"}},
          {"bootstrap", 10},
          {"confidence", 0.95},
          {"variants",
           {{{"name", "pid"},
             {"flights", 6},
             {"not_flown", 0},
             {"outputs",
              {{{"name", "min_clearance_m"},
                {"kind", "metric"},
                {"status", "ok"},
                {"indices", {{{"factor", "a"}, {"first_order", interval}, {"total", interval}}}}},
               {{"name", "crash"}, {"kind", "failure"}, {"status", "constant"}}}}}}}};
}

TEST(ReportHtmlTest, SensitivityForTheReportIsCheckedAndEveryBrokenCopyNamesItsPath) {
  EXPECT_EQ(CheckSensitivityForReport(SaltelliSensitivity(), "s.json"), SaltelliSensitivity());
  const struct {
    const char* pointer;
    nlohmann::json value;
    const char* message;
  } kBroken[] = {
      {"/design", "sobol", "s.json: /design: expected \"saltelli\" or \"morris\", found \"sobol\""},
      {"/factors/0", 3, "s.json: /factors/0: expected a string, found 3"},
      {"/variants/0/flights", "6", "s.json: /variants/0/flights: expected a number, found \"6\""},
      {"/variants/0/outputs/0/indices/0/total/low", "x",
       "s.json: /variants/0/outputs/0/indices/0/total/low: expected a number, found \"x\""},
      {"/variants/0/outputs/0/indices", nlohmann::json::array(),
       "s.json: /variants/0/outputs/0/indices: expected one index per factor (1), found 0"},
      {"/variants", nlohmann::json::object(), "s.json: /variants: expected an array, found {}"},
  };
  for (const auto& broken : kBroken) {
    nlohmann::json copy = SaltelliSensitivity();
    copy[nlohmann::json::json_pointer(broken.pointer)] = broken.value;
    try {
      CheckSensitivityForReport(copy, "s.json");
      ADD_FAILURE() << broken.pointer << " accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()), broken.message);
    }
  }
  nlohmann::json missing = SaltelliSensitivity();
  missing["variants"][0]["outputs"][0]["indices"][0].erase("total");
  EXPECT_THROW(CheckSensitivityForReport(missing, "s.json"), InputError);
  nlohmann::json morris = SaltelliSensitivity();
  morris["design"] = "morris";  // its indices have no mu_star
  EXPECT_THROW(CheckSensitivityForReport(morris, "s.json"), InputError);
}

}  // namespace
}  // namespace ridgeline::results
