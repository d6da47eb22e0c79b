// The stated limits of core/spec_limits.h and campaigns/campaign_limits.h: each one refused with its JSON
// path, the value and the limit, and (where the boundary is cheap to build)
// a spec exactly at the limit accepted.

#include "core/spec_limits.h"
#include "campaigns/campaign_limits.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "campaigns/campaign_spec.h"
#include "campaigns/spec_json.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline::campaigns {
namespace {

nlohmann::json MinimalSpec() {
  return nlohmann::json::parse(R"({
    "name": "limits", "seed": 1, "flights": 2,
    "scenario": {
      "world": {"x_range_m": [-2, 12], "y_range_m": [-3, 3], "ceiling_m": 6},
      "mission": {"start_xy_m": [0, 0], "heading_deg": 0, "speed_m_s": 0.5, "set_clearance_m": 1.5, "duration_s": 4}
    }
  })");
}

/// Every problem ParseCampaignSpec reports for `document` (empty when accepted).
std::vector<std::string> Problems(const nlohmann::json& document) {
  try {
    ParseCampaignSpec(document, "limits.json");
  } catch (const SpecError& error) {
    return error.messages();
  }
  return {};
}

/// The one problem at `path` (prefixed by the file), or "" if none is.
std::string ProblemAt(const std::vector<std::string>& problems, const std::string& path) {
  for (const std::string& problem : problems) {
    if (problem.rfind("limits.json: " + path + ": ", 0) == 0) return problem;
  }
  return "";
}

struct LimitCase {
  const char* name;
  std::function<void(nlohmann::json&)> exceed;  ///< Edits MinimalSpec() beyond the limit.
  // cppcheck-suppress unusedStructMember ; read through GetParam()
  const char* path;  ///< JSON path of the refusal.
  // cppcheck-suppress unusedStructMember ; read through GetParam()
  const char* expected;  ///< Text the message must hold (the limit, its name).
};

void PrintTo(const LimitCase& limit_case, std::ostream* out) { *out << limit_case.name; }

class SpecLimitTest : public ::testing::TestWithParam<LimitCase> {};

TEST_P(SpecLimitTest, GivenASpecBeyondTheLimitThenItIsRefusedWithPathAndLimit) {
  nlohmann::json document = MinimalSpec();
  GetParam().exceed(document);
  const std::vector<std::string> problems = Problems(document);
  const std::string problem = ProblemAt(problems, GetParam().path);
  ASSERT_FALSE(problem.empty()) << "no problem at " << GetParam().path << "; got "
                                << (problems.empty() ? std::string("none") : problems[0]);
  EXPECT_NE(problem.find(GetParam().expected), std::string::npos) << problem;
}

nlohmann::json Repeated(const nlohmann::json& item, int count) {
  nlohmann::json list = nlohmann::json::array();
  for (int i = 0; i < count; ++i) list.push_back(item);
  return list;
}

INSTANTIATE_TEST_SUITE_P(
    EveryLimit, SpecLimitTest,
    ::testing::Values(
        LimitCase{"flights", [](nlohmann::json& d) { d["flights"] = limits::kMaxFlights + 1; }, "/flights",
                  "[1, 10000000]"},
        LimitCase{"variants",
                  [](nlohmann::json& d) {
                    for (int i = 0; i <= limits::kMaxVariants; ++i)
                      d["variants"]["v" + std::to_string(i)] = nlohmann::json::object();
                  },
                  "/variants", "257 variants; the limit is 256 (limits::kMaxVariants"},
        LimitCase{"duration", [](nlohmann::json& d) { d["scenario"]["mission"]["duration_s"] = 3601; },
                  "/scenario/mission/duration_s", "[0.01, 3600]"},
        LimitCase{"steps_per_flight",
                  [](nlohmann::json& d) {
                    d["scenario"]["mission"]["duration_s"] = 3600;
                    d["scenario"]["vehicle"] = {{"integration_rate_hz", 20000}};
                  },
                  "/scenario/mission/duration_s",
                  "gives physics steps: 72000000; the limit is 36000000 (limits::kMaxStepsPerFlight"},
        LimitCase{"integration_rate",
                  [](nlohmann::json& d) {
                    d["scenario"]["vehicle"] = {{"integration_rate_hz", 200000}};
                  },
                  "/scenario/vehicle/integration_rate_hz", "[50, 1e+05]"},
        LimitCase{"world_extent",
                  [](nlohmann::json& d) {
                    d["scenario"]["world"]["x_range_m"] = {-2, 20000};
                  },
                  "/scenario/world/x_range_m",
                  "gives an extent [m]: 20002; the limit is 20000 (limits::kMaxWorldExtentM"},
        LimitCase{"voxel_columns",
                  [](nlohmann::json& d) {
                    // 300 m x 6 m at 5 mm voxels: 7.2e7 columns.
                    d["scenario"]["world"]["x_range_m"] = {-150, 150};
                    d["scenario"]["world"]["octomap_resolution_m"] = 0.005;
                  },
                  "/scenario/world/octomap_resolution_m",
                  "0.005 over the corridor gives voxel columns (coarsen the map or shrink the extent): 72000000; "
                  "the limit is 40000000 (limits::kMaxVoxelColumns"},
        LimitCase{"terrain_nodes",
                  [](nlohmann::json& d) {
                    d["scenario"]["world"]["x_range_m"] = {-2, 1000};
                    d["scenario"]["world"]["y_range_m"] = {-50, 50};
                    d["scenario"]["world"]["octomap_resolution_m"] = 1.0;
                    d["scenario"]["world"]["terrain"] = {{"resolution_m", 0.01}};
                  },
                  // (1002 / 0.01 + 2) (100 / 0.01 + 2) = 100202 * 10002 nodes
                  "/scenario/world/terrain/resolution_m",
                  "nodes (coarsen or shrink): 1002220404; the limit is 16000000 (limits::kMaxTerrainNodes"},
        LimitCase{"terrain_layers",
                  [](nlohmann::json& d) {
                    d["scenario"]["world"]["terrain"] = {
                        {"sinusoids",
                         Repeated({{"amplitude_m", 0.1}, {"wavelength_m", 5.0}}, limits::kMaxTerrainLayers + 1)}};
                  },
                  "/scenario/world/terrain/sinusoids", "give layers: 65; the limit is 64 (limits::kMaxTerrainLayers"},
        LimitCase{"noise_octaves",
                  [](nlohmann::json& d) {
                    d["scenario"]["world"]["terrain"] = {
                        {"fbm", {{{"amplitude_m", 0.1}, {"base_wavelength_m", 5.0}, {"octaves", 17}}}}};
                  },
                  "/scenario/world/terrain/fbm/0/octaves", "[1, 16]"},
        LimitCase{"listed_obstacles",
                  [](nlohmann::json& d) {
                    d["scenario"]["world"]["boxes"] = Repeated(
                        {{"center_xy_m", {5.0, 0.0}}, {"size_m", {0.2, 0.2, 0.2}}}, limits::kMaxListedObstacles + 1);
                  },
                  "/scenario/world/boxes", "obstacles: 10001; the limit is 10000 (limits::kMaxListedObstacles"},
        LimitCase{"random_obstacle_sets",
                  [](nlohmann::json& d) {
                    d["scenario"]["world"]["random_obstacles"] =
                        Repeated({{"kind", "box"}, {"per_100m", 1.0}}, limits::kMaxRandomObstacleSets + 1);
                  },
                  "/scenario/world/random_obstacles",
                  "gives sets: 65; the limit is 64 (limits::kMaxRandomObstacleSets"},
        LimitCase{"random_obstacles",
                  [](nlohmann::json& d) {
                    d["scenario"]["world"]["x_range_m"] = {-2, 19998};
                    d["scenario"]["world"]["octomap_resolution_m"] = 1.0;
                    d["scenario"]["world"]["terrain"] = {{"resolution_m", 10.0}};
                    d["scenario"]["world"]["random_obstacles"] = {{{"kind", "box"}, {"per_100m", 600.0}}};
                  },
                  "/scenario/world/random_obstacles",
                  "expected obstacles: 120000; the limit is 100000 (limits::kMaxRandomObstacles"},
        LimitCase{"rays_per_sample",
                  [](nlohmann::json& d) {
                    d["scenario"]["sensors"] = {{"rangefinder", {{"beam_ring_rays", 17}}}};
                  },
                  "/scenario/sensors/rangefinder/beam_ring_rays",
                  "rays per sample on the cone: 17; the limit is 16 (limits::kMaxRingRays"},
        LimitCase{"gusts",
                  [](nlohmann::json& d) {
                    d["scenario"]["wind"] = {{"gusts", Repeated(nlohmann::json::object(), limits::kMaxGusts + 1)}};
                  },
                  "/scenario/wind/gusts", "gives gusts: 1001; the limit is 1000 (limits::kMaxGusts"},
        LimitCase{"fault_windows",
                  [](nlohmann::json& d) {
                    d["scenario"]["sensors"] = {
                        {"rangefinder",
                         {{"dropout", {{"windows_s", Repeated({1.0, 2.0}, limits::kMaxFaultWindows + 1)}}}}}};
                  },
                  "/scenario/sensors/rangefinder/dropout/windows_s",
                  "gives windows: 1001; the limit is 1000 (limits::kMaxFaultWindows"},
        LimitCase{"choice_values",
                  [](nlohmann::json& d) {
                    d["dispersions"] = {
                        {"mission.speed_m_s",
                         {{"kind", "choice"},
                          {"values", Repeated(0.5, static_cast<int>(limits::kMaxDispersionValues) + 1)}}}};
                  },
                  "/dispersions/mission.speed_m_s/values",
                  "1000001 values; the limit is 1000000 (limits::kMaxDispersionValues"}),
    [](const ::testing::TestParamInfo<LimitCase>& case_info) { return std::string(case_info.param.name); });

TEST(SpecLimitTest, GivenAWorldExactlyAtTheExtentAndColumnLimitsThenItIsAccepted) {
  // 20000 m x 2 m at 1 m voxels: 4e4 columns; extent exactly kMaxWorldExtentM.
  nlohmann::json document = MinimalSpec();
  document["scenario"]["world"]["x_range_m"] = {-2, 19998};
  document["scenario"]["world"]["y_range_m"] = {-1, 1};
  document["scenario"]["world"]["octomap_resolution_m"] = 1.0;
  document["scenario"]["world"]["terrain"] = {{"resolution_m", 10.0}};
  EXPECT_EQ(Problems(document), std::vector<std::string>{});
  // 16 ring rays (the limit) are accepted.
  document["scenario"]["sensors"] = {{"rangefinder", {{"beam_ring_rays", limits::kMaxRingRays}}}};
  EXPECT_EQ(Problems(document), std::vector<std::string>{});
}

class SpecFileLimitTest : public ::testing::Test {
 protected:
  test::TempPath directory_{"spec_limits"};
  void SetUp() override { std::filesystem::create_directories(directory_.path()); }
};

TEST_F(SpecFileLimitTest, GivenASpecFileLargerThanTheLimitThenItIsRefusedBeforeParsing) {
  const std::filesystem::path path = directory_.path() / "huge.json";
  {
    std::ofstream file(path);
    file << MinimalSpec().dump();
    file << std::string(static_cast<std::size_t>(limits::kMaxSpecFileBytes), ' ');
  }
  try {
    LoadCampaignSpec(path.string());
    FAIL() << "expected SpecError";
  } catch (const SpecError& error) {
    const std::string message = error.messages().at(0);
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("the limit is 16777216 (limits::kMaxSpecFileBytes"), std::string::npos) << message;
  }
}

TEST_F(SpecFileLimitTest, GivenADispersionCsvWithMoreRowsThanTheLimitThenItIsRefusedAtItsPath) {
  {
    std::ofstream csv(directory_.path() / "speeds.csv");
    csv << "speed\n";
    for (long long row = 0; row <= limits::kMaxDispersionValues; ++row) csv << "0.5\n";
  }
  nlohmann::json document = MinimalSpec();
  document["dispersions"] = {{"mission.speed_m_s", {{"kind", "csv"}, {"file", "speeds.csv"}, {"column", "speed"}}}};
  try {
    ParseCampaignSpec(document, (directory_.path() / "spec.json").string());
    FAIL() << "expected SpecError";
  } catch (const SpecError& error) {
    const std::string message = error.messages().at(0);
    EXPECT_NE(message.find("/dispersions/mission.speed_m_s/file"), std::string::npos) << message;
    EXPECT_NE(message.find("the limit is 1000000 (limits::kMaxDispersionValues"), std::string::npos) << message;
  }
}

TEST_F(SpecFileLimitTest, GivenADispersionCsvLargerThanTheLimitThenItIsRefusedUnread) {
  {
    std::ofstream csv(directory_.path() / "big.csv");
    csv << "speed\n0.5\n";
    // A long comment-like cell pads the file past the byte limit in one row.
    csv << std::string(static_cast<std::size_t>(limits::kMaxDispersionCsvBytes), 'x') << "\n";
  }
  nlohmann::json document = MinimalSpec();
  document["dispersions"] = {{"mission.speed_m_s", {{"kind", "csv"}, {"file", "big.csv"}, {"column", "speed"}}}};
  try {
    ParseCampaignSpec(document, (directory_.path() / "spec.json").string());
    FAIL() << "expected SpecError";
  } catch (const SpecError& error) {
    const std::string message = error.messages().at(0);
    EXPECT_NE(message.find("/dispersions/mission.speed_m_s/file"), std::string::npos) << message;
    EXPECT_NE(message.find("the limit is 67108864 (limits::kMaxDispersionCsvBytes"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace ridgeline::campaigns
