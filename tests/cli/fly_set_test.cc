// `ridgeline fly --set PATH=VALUE`: the value is flown, the output carries
// margins and log-density, and a value outside its law's support, a path
// that is no dispersion or a malformed argument is refused with exit 65.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support/campaign_test_support.h"

namespace ridgeline {
namespace {

const std::string& Small() { return test::SmallCampaign(); }

TEST(FlySetTest, GivenASetSpeedThenTheFlightFliesItAndPrintsItsMarginsAndLogDensity) {
  const test::CommandResult drawn = test::Ridgeline("fly " + Small() + " --variant cascade --flight 1 --json");
  const test::CommandResult set = test::Ridgeline("fly " + Small() +
                                                  " --variant cascade --flight 1 --set mission.speed_m_s=1.25 "
                                                  "--set world.boxes.0.size_m.2=0.5 --json");
  ASSERT_EQ(drawn.exit_code, 0) << drawn.output;
  ASSERT_EQ(set.exit_code, 0) << set.output;
  const nlohmann::json a = nlohmann::json::parse(drawn.output);
  const nlohmann::json b = nlohmann::json::parse(set.output);
  EXPECT_EQ(b["parameters"]["mission.speed_m_s"], 1.25);
  EXPECT_EQ(b["parameters"]["world.boxes.0.size_m.2"], 0.5);
  EXPECT_EQ(b["parameters"]["vehicle.mass_kg"], a["parameters"]["vehicle.mass_kg"]);  // the rest as drawn
  EXPECT_EQ(b["set"], nlohmann::json({"mission.speed_m_s", "world.boxes.0.size_m.2"}));
  EXPECT_NE(b["max_tracking_error_m"], a["max_tracking_error_m"]);
  ASSERT_TRUE(b["margins"].is_object());
  EXPECT_DOUBLE_EQ(b["margins"]["floor_breach"].get<double>(), b["min_clearance_m"].get<double>() - 1.0);
  EXPECT_GT(b["margins"]["crash"].get<double>(), 0.0);
  // The box height 0.5 has weight 1 of 4 against the drawn one's: the
  // log-densities differ by ln(weight ratio) and nothing else moved law.
  const double drawn_box = a["parameters"]["world.boxes.0.size_m.2"].get<double>();
  const double drawn_weight = drawn_box == 0.4 ? 2.0 : 1.0;
  EXPECT_NEAR(b["log_density"].get<double>() - a["log_density"].get<double>(), std::log(1.0 / drawn_weight), 1e-9);
}

TEST(FlySetTest, GivenAValueOutsideItsSupportOrNoDispersionOrAMalformedSetThenItIsRefusedWithExit65) {
  const test::CommandResult outside =
      test::Ridgeline("fly " + Small() + " --variant cascade --set mission.speed_m_s=2.5 --json");
  EXPECT_EQ(outside.exit_code, 65) << outside.output;
  EXPECT_NE(outside.output.find("/dispersions/mission.speed_m_s: expected a number in [1.2, 1.8] (uniform)"),
            std::string::npos)
      << outside.output;
  const test::CommandResult choice =
      test::Ridgeline("fly " + Small() + " --variant cascade --set world.boxes.0.size_m.2=0.45");
  EXPECT_EQ(choice.exit_code, 65) << choice.output;
  EXPECT_NE(choice.output.find("expected one of 0.3, 0.4, 0.5 (choice)"), std::string::npos) << choice.output;
  const test::CommandResult unknown = test::Ridgeline("fly " + Small() + " --variant cascade --set vehicle.arm_m=0.2");
  EXPECT_EQ(unknown.exit_code, 65) << unknown.output;
  EXPECT_NE(unknown.output.find("/dispersions/vehicle.arm_m: expected a dispersion of the spec"), std::string::npos)
      << unknown.output;
  const test::CommandResult malformed =
      test::Ridgeline("fly " + Small() + " --variant cascade --set mission.speed_m_s");
  EXPECT_EQ(malformed.exit_code, 65) << malformed.output;
  EXPECT_NE(malformed.output.find("--set mission.speed_m_s: expected PATH=VALUE"), std::string::npos)
      << malformed.output;
}

}  // namespace
}  // namespace ridgeline
