#include "campaigns/sensitivity_analysis.h"

#include <gtest/gtest.h>

#include <cmath>

#include "campaigns/sampling_design.h"

namespace ridgeline::campaigns {
namespace {

constexpr std::uint64_t kSeed = 20261217;

/// Resolved-spec JSON of a campaign with uniform dispersions x0..x(d-1) on [0, 1].
nlohmann::json SpecJson(const std::string& design, int d) {
  nlohmann::json spec = {{"name", "synthetic"}, {"seed", kSeed}, {"design", design}};
  for (int i = 0; i < d; ++i)
    spec["dispersions"]["x" + std::to_string(i)] = {{"kind", "uniform"}, {"low", 0.0}, {"high", 1.0}};
  return spec;
}

/// A table of `flights` completed flights whose metric "y" is `model` at the design's coordinates.
results::FlightTable Table(SamplingDesign design, int d, int flights,
                           const std::function<double(const std::vector<double>&)>& model) {
  results::FlightTable table;
  table.campaign = "synthetic";
  table.seed = kSeed;
  table.variants = {"baseline"};
  table.declared_flights["baseline"] = flights;
  std::vector<std::string> factors;
  factors.reserve(static_cast<std::size_t>(d));
  for (int i = 0; i < d; ++i) factors.push_back("x" + std::to_string(i));
  for (int k = 0; k < flights; ++k) {
    results::FlightRow row;
    row.variant = "baseline";
    row.flight = k;
    row.seed = kSeed;
    row.outcome = results::FlightOutcome::kCompleted;
    const std::vector<double> u = DesignCoordinates(design, kSeed, flights, factors, static_cast<std::uint64_t>(k));
    row.metrics["y"] = model(u);
    row.metrics["flat"] = 1.0;
    row.failures["crash"] = false;
    table.rows.push_back(row);
  }
  return table;
}

double Ishigami(const std::vector<double>& u) {
  const double x1 = -M_PI + 2 * M_PI * u[0], x2 = -M_PI + 2 * M_PI * u[1], x3 = -M_PI + 2 * M_PI * u[2];
  return std::sin(x1) + 7.0 * std::sin(x2) * std::sin(x2) + 0.1 * std::pow(x3, 4) * std::sin(x1);
}

const nlohmann::json& Output(const nlohmann::json& analysis, const std::string& name) {
  for (const nlohmann::json& output : analysis["variants"][0]["outputs"]) {
    if (output["name"] == name) return output;
  }
  throw std::runtime_error("no output " + name);
}

TEST(SensitivityAnalysisTest, SaltelliDesignRecoversTheIshigamiIndices) {
  // Analytic (a = 7, b = 0.1): S1 = 0.3139, 0.4424, 0; ST = 0.5576, 0.4424, 0.2437.
  const int rows = 4096;
  const results::FlightTable table = Table(SamplingDesign::kSaltelli, 3, rows * 5, Ishigami);
  const nlohmann::json analysis = AnalyzeSensitivity(table, SpecJson("saltelli", 3), 300);
  const nlohmann::json& y = Output(analysis, "y");
  ASSERT_EQ(y["status"], "ok");
  const double first[] = {0.3139, 0.4424, 0.0}, total[] = {0.5576, 0.4424, 0.2437};
  for (std::size_t i = 0; i < 3; ++i) {
    const nlohmann::json& index = y["indices"][i];
    EXPECT_EQ(index["factor"], "x" + std::to_string(i));
    EXPECT_LE(index["first_order"]["low"].get<double>(), first[i]) << i;
    EXPECT_GE(index["first_order"]["high"].get<double>(), first[i]) << i;
    EXPECT_LE(index["total"]["low"].get<double>(), total[i]) << i;
    EXPECT_GE(index["total"]["high"].get<double>(), total[i]) << i;
    EXPECT_NEAR(index["first_order"]["value"].get<double>(), first[i], 0.03) << i;
    EXPECT_NEAR(index["total"]["value"].get<double>(), total[i], 0.03) << i;
  }
  EXPECT_EQ(Output(analysis, "flat")["status"], "constant");
  EXPECT_EQ(Output(analysis, "crash")["status"], "constant");
  EXPECT_EQ(analysis["variants"][0]["not_flown"], 0);
}

TEST(SensitivityAnalysisTest, SaltelliDesignRecoversALinearModel) {
  // Y = x0 + 2 x1 + 3 x2 on U(0, 1)^3: S_i = S_Ti = c_i^2 / 14.
  const results::FlightTable table = Table(SamplingDesign::kSaltelli, 3, 512 * 5,
                                           [](const std::vector<double>& u) { return u[0] + 2 * u[1] + 3 * u[2]; });
  const nlohmann::json y = Output(AnalyzeSensitivity(table, SpecJson("saltelli", 3), 300), "y");
  for (std::size_t i = 0; i < 3; ++i) {
    const double expected = static_cast<double>((i + 1) * (i + 1)) / 14.0;
    for (const char* key : {"first_order", "total"}) {
      EXPECT_LE(y["indices"][i][key]["low"].get<double>(), expected) << i << key;
      EXPECT_GE(y["indices"][i][key]["high"].get<double>(), expected) << i << key;
    }
  }
}

TEST(SensitivityAnalysisTest, MorrisEffectsOfALinearModelAreItsCoefficients) {
  // Y = sum c_i x_i on the grid x = (p u - 1/2) / (p - 1): every elementary effect of factor i is c_i.
  const double c[] = {4.0, -1.0, 0.0};
  auto model = [&](const std::vector<double>& u) {
    double y = 0.0;
    for (std::size_t i = 0; i < 3; ++i) y += c[i] * (kMorrisLevels * u[i] - 0.5) / (kMorrisLevels - 1);
    return y;
  };
  const nlohmann::json y =
      Output(AnalyzeSensitivity(Table(SamplingDesign::kMorris, 3, 20 * 4, model), SpecJson("morris", 3), 100), "y");
  ASSERT_EQ(y["status"], "ok");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(y["indices"][i]["mu"].get<double>(), c[i], 1e-9) << i;
    EXPECT_NEAR(y["indices"][i]["mu_star"]["value"].get<double>(), std::fabs(c[i]), 1e-9) << i;
    EXPECT_NEAR(y["indices"][i]["sigma"].get<double>(), 0.0, 1e-9) << i;
  }
}

TEST(SensitivityAnalysisTest, FlightsThatDidNotFlyAreCountedAndTheirColumnsGetNoIndices) {
  results::FlightTable table = Table(SamplingDesign::kSaltelli, 3, 64 * 5, Ishigami);
  table.rows[7].outcome = results::FlightOutcome::kInfrastructureError;
  table.rows.erase(table.rows.begin() + 12);  // declared, no record
  table.rows[20].metrics["y"] = std::nan("");
  const nlohmann::json analysis = AnalyzeSensitivity(table, SpecJson("saltelli", 3), 0);
  EXPECT_EQ(analysis["variants"][0]["not_flown"], 2);
  EXPECT_EQ(analysis["variants"][0]["not_flown_flights"], nlohmann::json::array({7, 12}));
  const nlohmann::json& y = Output(analysis, "y");
  EXPECT_EQ(y["status"], "unavailable");
  EXPECT_EQ(y["not_computable"], 1);
  EXPECT_FALSE(y.contains("indices"));
  const std::string text = SensitivityText(analysis);
  EXPECT_NE(text.find("not flown 2 (flights 7, 12)"), std::string::npos) << text;
  EXPECT_LT(text.find("not flown 2"), text.find("y: unavailable")) << text;
}

TEST(SensitivityAnalysisTest, ARandomDesignOrAPartialBlockIsRefused) {
  const results::FlightTable table = Table(SamplingDesign::kSaltelli, 3, 10, Ishigami);
  EXPECT_THROW(AnalyzeSensitivity(table, SpecJson("random", 3), 0), results::InputError);
  results::FlightTable partial = table;
  partial.declared_flights["baseline"] = 12;
  EXPECT_THROW(AnalyzeSensitivity(partial, SpecJson("saltelli", 3), 0), results::InputError);
}

}  // namespace
}  // namespace ridgeline::campaigns
