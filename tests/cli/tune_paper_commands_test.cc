// Smoke tests of `ridgeline tune` and `ridgeline paper` (the analysis they
// print is tested against analytic values in tests/gnc/height_loop_analysis_test.cc).

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

struct Result {
  int exit_code = -1;
  std::string out;
};

Result RunTool(const std::string& arguments, bool with_stderr = false) {
  const std::string command =
      std::string(RIDGELINE_BINARY) + " " + arguments + (with_stderr ? " 2>&1" : " 2>/dev/null");
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.out += buffer.data();
  result.exit_code = WEXITSTATUS(pclose(pipe));
  return result;
}

TEST(TunePaperCommandsTest, TuneInnerPrintsGainsAndSpecOverride) {
  const Result result = RunTool("tune --method attenuation --loop inner");
  ASSERT_EQ(result.exit_code, 0) << result.out;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_NEAR(json["p_only"]["decay_ratio"].get<double>(), 0.25, 0.0125);
  EXPECT_DOUBLE_EQ(json["spec_override"]["gnc.height.cascade.inner"]["kp"].get<double>(),
                   json["gains"]["kp"].get<double>());
}

TEST(TunePaperCommandsTest, TuneSingleLoopExplainsWhyNoGainExists) {
  const Result result = RunTool("tune --loop single", true);
  EXPECT_EQ(result.exit_code, 65);
  EXPECT_NE(result.out.find("Routh"), std::string::npos) << result.out;
  EXPECT_EQ(RunTool("tune --loop sideways").exit_code, 64);
}

TEST(TunePaperCommandsTest, TuneOnTheVehiclePrintsItsGainsBesideTheLinearModel) {
  const Result result = RunTool("tune --plant nonlinear --loop inner");
  ASSERT_EQ(result.exit_code, 0) << result.out;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["plant"]["model"], "nonlinear");
  EXPECT_NEAR(json["p_only"]["decay_ratio"].get<double>(), 0.25, 0.0125);
  EXPECT_TRUE(json["linear"]["p_only"]["found"].get<bool>());
  EXPECT_DOUBLE_EQ(json["spec_override"]["gnc.height.cascade.inner"]["kp"].get<double>(),
                   json["gains"]["kp"].get<double>());
}

TEST(TunePaperCommandsTest, TuneOnTheVehicleRefusesLinearOnlyOptionsAndUnknownVariants) {
  EXPECT_EQ(RunTool("tune --plant nonlinear --mass-kg 1.2").exit_code, 64);
  EXPECT_EQ(RunTool("tune --plant nonlinear --derivative error").exit_code, 64);
  EXPECT_EQ(RunTool("tune --plant sideways").exit_code, 64);
  EXPECT_EQ(RunTool("tune --spec x.json").exit_code, 64);
  const Result unknown = RunTool(
      "tune --plant nonlinear --spec " RIDGELINE_SOURCE_DIR "/campaigns/specs/carton_box.json --variant nope", true);
  EXPECT_EQ(unknown.exit_code, 64);
  EXPECT_NE(unknown.out.find("unknown variant \"nope\""), std::string::npos) << unknown.out;
}

TEST(TunePaperCommandsTest, PaperJsonWithoutFlightsHasTable3BesideThePaper) {
  const Result result = RunTool("paper --json --no-flights");
  ASSERT_EQ(result.exit_code, 0) << result.out;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_DOUBLE_EQ(json["table3"]["paper"]["pid"]["overshoot_percent"].get<double>(), 12.6);
  EXPECT_NEAR(json["table3"]["ridgeline"]["pid_derivative_on_measurement"]["step"]["overshoot_percent"].get<double>(),
              12.5, 0.1);
}

// Table 3 recomputed here, independently of gnc/transfer_function and
// gnc/height_loop_analysis: the closed loops are written out by hand from the
// paper's plant and published gains, their step responses summed from partial
// fractions over the poles, and the metrics read off a 0.1 ms grid.
//
// Plant (paper eqs. 24-29, K 1542 N, m 1.2 kg, Tm 0.153 s): with b = K / (m Tm)
// and c = 1 / Tm, G_v = b / (s (s + c)), G_h = b / (s^2 (s + c)).
// PID Kp (1 + 1 / (Ti s) + Td s) = Q(s) / (Ti s), Q = Kp (Ti Td s^2 + Ti s + 1);
// with the derivative on the measurement the forward path keeps only
// Kp (Ti s + 1) / (Ti s) and the loop's denominator is unchanged.
//   Single loop:  h/r = b Q / (Ti s^3 (s + c) + b Q)       (D on the error),
//                       b Kp (Ti s + 1) / (same)           (D on the measurement).
//   Cascade inner: T = N1 / D1, D1 = Ti1 s^2 (s + c) + b Q1, N1 = b Q1 or b Kp1 (Ti1 s + 1);
//   outer on T / s: h/r = Q2 N1 / (Ti2 s^2 D1 + Q2 N1) (D on the error; Q2 -> Kp2 (Ti2 s + 1)
//   in the numerator on the measurement).
// Unit step, distinct poles p_i of H = N / D:
//   y(t) = H(0) + Re sum_i N(p_i) / (p_i D'(p_i)) exp(p_i t).
// Metrics as MATLAB stepinfo: overshoot 100 (max y - y_f) / y_f; rise 10-90 %
// and 0-100 % by linear interpolation between samples; peak time of the
// maximum; settling = last exit from the 2 % / 5 % band.
using Polynomial = std::vector<double>;  // ascending powers of s

Polynomial Multiply(const Polynomial& a, const Polynomial& b) {
  Polynomial product(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) product[i + j] += a[i] * b[j];
  }
  return product;
}

Polynomial Add(Polynomial a, const Polynomial& b) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) a[i] += b[i];
  return a;
}

std::complex<double> Evaluate(const Polynomial& p, std::complex<double> s) {
  std::complex<double> value = 0.0;
  for (std::size_t i = p.size(); i-- > 0;) value = value * s + p[i];
  return value;
}

std::vector<std::complex<double>> Roots(const Polynomial& p) {
  const auto n = static_cast<Eigen::Index>(p.size() - 1);
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) companion(i, n - 1) = -p[static_cast<std::size_t>(i)] / p.back();
  const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(companion).eigenvalues();
  return {eigenvalues.data(), eigenvalues.data() + eigenvalues.size()};
}

struct ClosedLoop {
  Polynomial numerator, denominator;
};

struct Table3Cells {
  double overshoot_percent, peak_time_s, rise_10_90_s, rise_0_100_s, settling_2_s, settling_5_s;
};

Table3Cells StepCells(const ClosedLoop& loop) {
  Polynomial derivative;
  derivative.reserve(loop.denominator.size());
  for (std::size_t i = 1; i < loop.denominator.size(); ++i)
    derivative.push_back(static_cast<double>(i) * loop.denominator[i]);
  const std::vector<std::complex<double>> poles = Roots(loop.denominator);
  std::vector<std::complex<double>> residues;
  residues.reserve(poles.size());
  for (const auto& pole : poles) {
    residues.push_back(Evaluate(loop.numerator, pole) / (pole * Evaluate(derivative, pole)));
  }
  const double final_value = loop.numerator[0] / loop.denominator[0];
  const double dt = 1e-4, duration = 100.0;
  const auto samples = static_cast<std::size_t>(duration / dt);
  std::vector<double> y(samples + 1);
  for (std::size_t k = 0; k <= samples; ++k) {
    std::complex<double> sum = final_value;
    for (std::size_t i = 0; i < poles.size(); ++i)
      sum += residues[i] * std::exp(poles[i] * (static_cast<double>(k) * dt));
    y[k] = sum.real() / final_value;
  }
  const auto crossing = [&](double level) {
    for (std::size_t k = 1; k < y.size(); ++k) {
      if (y[k] >= level && y[k - 1] < level)
        return (static_cast<double>(k - 1) + (level - y[k - 1]) / (y[k] - y[k - 1])) * dt;
    }
    return std::nan("");
  };
  const auto settling = [&](double band) {
    std::size_t k = y.size() - 1;
    while (k > 0 && std::abs(y[k] - 1.0) <= band) --k;
    const double e0 = std::abs(y[k] - 1.0), e1 = std::abs(y[k + 1] - 1.0);
    return (static_cast<double>(k) + (e0 - band) / (e0 - e1)) * dt;
  };
  const auto peak = std::max_element(y.begin(), y.end());
  return {100.0 * (*peak - 1.0),
          static_cast<double>(peak - y.begin()) * dt,
          crossing(0.9) - crossing(0.1),
          crossing(1.0),
          settling(0.02),
          settling(0.05)};
}

struct Gains {
  double kp, ti, td;
};

/// Q = Kp (Ti Td s^2 + Ti s + 1) with the derivative, Kp (Ti s + 1) without.
Polynomial ForwardZeros(const Gains& g, bool with_derivative) {
  return with_derivative ? Polynomial{g.kp, g.kp * g.ti, g.kp * g.ti * g.td} : Polynomial{g.kp, g.kp * g.ti};
}

constexpr double kPlantB = 1542.0 / (1.2 * 0.153), kPlantC = 1.0 / 0.153;
constexpr Gains kSingle{0.009267, 12.5, 2.7398}, kInner{0.037975, 0.117, 0.039}, kOuter{3.8235, 5.1282, 0.04875};

ClosedLoop SingleLoop(bool derivative_on_error) {
  const Polynomial loop = Multiply({kPlantB}, ForwardZeros(kSingle, true));
  const Polynomial den = Add(Multiply({0.0, 0.0, 0.0, kSingle.ti}, {kPlantC, 1.0}), loop);
  return {Multiply({kPlantB}, ForwardZeros(kSingle, derivative_on_error)), den};
}

ClosedLoop Cascade(bool derivative_on_error) {
  const Polynomial inner_den =
      Add(Multiply({0.0, 0.0, kInner.ti}, {kPlantC, 1.0}), Multiply({kPlantB}, ForwardZeros(kInner, true)));
  const Polynomial inner_num = Multiply({kPlantB}, ForwardZeros(kInner, derivative_on_error));
  const Polynomial den =
      Add(Multiply({0.0, 0.0, kOuter.ti}, inner_den), Multiply(ForwardZeros(kOuter, true), inner_num));
  return {Multiply(ForwardZeros(kOuter, derivative_on_error), inner_num), den};
}

// Catches a wrong cell in `ridgeline paper`: a metric definition changed (a
// 5 % band read as 2 %, the first entry into the band instead of the last
// exit, a 0-100 % rise from the wrong level), a column built from the wrong
// loop or gains, or a coarse or unsettled step response. Tolerances: 2 ms on
// times (the command samples at 1 ms and interpolates), 0.01 points of
// overshoot. The poles are those listed in docs/paper-reproduction.md.
TEST(TunePaperCommandsTest, PaperTable3EveryCellMatchesAnIndependentPartialFractionStepResponse) {
  const Result result = RunTool("paper --json --no-flights");
  ASSERT_EQ(result.exit_code, 0) << result.out;
  const nlohmann::json table = nlohmann::json::parse(result.out)["table3"]["ridgeline"];
  const std::vector<std::pair<std::string, ClosedLoop>> columns = {
      {"pid_derivative_on_error", SingleLoop(true)},
      {"pid_derivative_on_measurement", SingleLoop(false)},
      {"cascade_derivative_on_error", Cascade(true)},
      {"cascade_derivative_on_measurement", Cascade(false)}};
  for (const auto& [name, loop] : columns) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(table.contains(name));
    const nlohmann::json& step = table[name]["step"];
    const Table3Cells expected = StepCells(loop);
    EXPECT_NEAR(step["overshoot_percent"].get<double>(), expected.overshoot_percent, 0.01);
    EXPECT_NEAR(step["peak_time_s"].get<double>(), expected.peak_time_s, 2e-3);
    EXPECT_NEAR(step["rise_time_10_90_s"].get<double>(), expected.rise_10_90_s, 2e-3);
    EXPECT_NEAR(step["rise_time_0_100_s"].get<double>(), expected.rise_0_100_s, 2e-3);
    EXPECT_NEAR(step["settling_time_2_percent_s"].get<double>(), expected.settling_2_s, 2e-3);
    EXPECT_NEAR(step["settling_time_5_percent_s"].get<double>(), expected.settling_5_s, 2e-3);
    EXPECT_NEAR(step["final_value"].get<double>(), 1.0, 1e-9);
    std::vector<std::complex<double>> poles = Roots(loop.denominator);
    ASSERT_EQ(table[name]["poles"].size(), poles.size());
    for (const auto& listed : table[name]["poles"]) {
      const std::complex<double> pole(listed[0].get<double>(), listed[1].get<double>());
      const double nearest = std::abs(*std::min_element(poles.begin(), poles.end(), [&](auto a, auto b) {
        return std::abs(a - pole) < std::abs(b - pole);
      }) - pole);
      EXPECT_LT(nearest, 1e-6 * std::max(1.0, std::abs(pole))) << pole;
    }
  }
  // The poles of docs/paper-reproduction.md, to their printed precision.
  const auto has_pole = [](const ClosedLoop& loop, std::complex<double> pole, double tolerance) {
    const std::vector<std::complex<double>> poles = Roots(loop.denominator);
    return std::any_of(poles.begin(), poles.end(), [&](auto p) { return std::abs(p - pole) < tolerance; });
  };
  for (const std::complex<double> pole : {std::complex<double>(-0.118, 0.0), {-0.250, 0.0}, {-3.08, 14.19}}) {
    EXPECT_TRUE(has_pole(SingleLoop(true), pole, 0.006)) << pole;
  }
  for (const std::complex<double> pole :
       {std::complex<double>(-0.209, 0.0), {-2.97, 0.0}, {-3.41, 16.71}, {-11.29, 0.0}}) {
    EXPECT_TRUE(has_pole(Cascade(true), pole, 0.006)) << pole;
  }
  for (const std::complex<double> pole :
       {std::complex<double>(-0.209, 0.0), {-1.89, 16.73}, {-2.83, 0.0}, {-12.15, 0.0}}) {
    EXPECT_TRUE(has_pole(Cascade(false), pole, 0.006)) << pole;
  }
}

}  // namespace
