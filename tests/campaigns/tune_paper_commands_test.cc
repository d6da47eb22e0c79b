// Smoke tests of `ridgeline tune` and `ridgeline paper` (the analysis they
// print is tested against analytic values in tests/gnc/height_loop_analysis_test.cc).

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

namespace {

struct Result {
  int exit_code = -1;
  std::string out;
};

Result RunTool(const std::string& arguments, bool with_stderr = false) {
  const std::string command = std::string(RIDGELINE_BINARY) + " " + arguments + (with_stderr ? " 2>&1" : " 2>/dev/null");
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
  const Result unknown = RunTool("tune --plant nonlinear --spec " RIDGELINE_SOURCE_DIR
                                 "/campaigns/specs/carton_box.json --variant nope", true);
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

}  // namespace
