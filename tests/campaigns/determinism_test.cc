// The determinism suite (ctest -L determinism, docs/reliability.md): with the
// thread-count, shard-split and resume tests of campaign_engine_test.cc and
// ridgeline_cli_test.cc and the kill/resume script, labelled by
// determinism_labels.cmake. This file adds what they do not cover: repeated
// runs and a 2-way shard split, compared through one printed results hash
// (over every file of the campaign directory: records, manifest, summary).

#include <gtest/gtest.h>

#include <cstdio>
#include <iostream>

#include "campaigns/campaign_spec.h"
#include "results/record_checksum.h"
#include "sim/flight_simulation.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline {
namespace {

using test::Ridgeline;
using test::SmallCampaign;
using test::TempPath;

/// ContentHash over "<relative path>\n<content>\n" of every file, in path order.
std::string ResultsHash(const std::filesystem::path& directory) {
  std::string all;
  for (const auto& [path, content] : test::TreeContents(directory)) all += path + "\n" + content + "\n";
  return results::ContentHash(all);
}

std::string RunRidgeline(const std::string& arguments) {
  const auto result = Ridgeline(arguments);
  return result.exit_code == 0 ? "" : "exit " + std::to_string(result.exit_code) + ": " + result.output;
}

TEST(DeterminismTest, RepeatedRunsAndATwoShardSplitGiveOneResultsHash) {
  const TempPath first("determinism_first"), second("determinism_second"), shard0("determinism_shard0"),
      shard1("determinism_shard1"), merged("determinism_merged");
  const std::string run = "run " + SmallCampaign() + " --no-progress --threads 2 --out ";
  ASSERT_EQ(RunRidgeline(run + first.str()), "");
  ASSERT_EQ(RunRidgeline(run + second.str()), "");
  ASSERT_EQ(RunRidgeline(run + shard0.str() + " --shard 0/2"), "");
  ASSERT_EQ(RunRidgeline(run + shard1.str() + " --shard 1/2"), "");
  ASSERT_EQ(RunRidgeline("merge " + shard0.str() + " " + shard1.str() + " --out " + merged.str()), "");
  const std::string hash = ResultsHash(first.path());
  std::cout << "results hash of the small campaign: " << hash << "\n";
  EXPECT_EQ(test::TreeContents(first.path()).size(), 2u + 14u);  // manifest, summary, 2 x 7 records
  EXPECT_EQ(ResultsHash(second.path()), hash);
  EXPECT_EQ(ResultsHash(merged.path()), hash);
}

// The pinned physics of one flight, so that a change across builds,
// compilers or platforms is seen (the tests above compare runs of one
// binary). The hash covers what the vehicle did, not what the metrics make
// of it: time, position, attitude and rotor speeds of every 1 kHz sample of
// the small campaign's cascade variant, flight 0 (no dispersions), each
// printed with %.17g. Metrics, records and reports can change without
// moving it.
//
// kPinnedPhysicsHash changes only when the flight itself changes: the
// vehicle model, the integrator, a sensor or its noise stream, the estimator
// or the controller. If such a change is intended, replace the constant with
// the hash this test prints and say why in the commit; if not, the flight
// differs from the one pinned here (e.g. a math library or compiler that
// rounds differently) and the change is to be understood before it is
// accepted.
constexpr const char* kPinnedPhysicsHash = "fnv1a64:d287894c9df8beb6";

TEST(DeterminismTest, GivenOneSeededFlightThenItsPhysicsTraceHashIsThePinnedOne) {
  const campaigns::CampaignSpec spec = campaigns::LoadCampaignSpec(SmallCampaign());
  const campaigns::VariantSpec* cascade = spec.FindVariant("cascade");
  ASSERT_NE(cascade, nullptr);
  results::FlightTrace trace;
  const sim::FlightSummary summary = sim::FlyFlight(cascade->scenario, sim::FlightSeed{spec.seed, 0}, &trace);
  EXPECT_EQ(summary.outcome, results::FlightOutcome::kCompleted);
  ASSERT_GT(trace.size(), 1000u);
  std::string text;
  char line[512];
  for (const results::TraceSample& sample : trace) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  sample.time_s, sample.position_m[0], sample.position_m[1], sample.position_m[2], sample.euler_rad[0],
                  sample.euler_rad[1], sample.euler_rad[2], sample.motor_speed_rad_s[0], sample.motor_speed_rad_s[1],
                  sample.motor_speed_rad_s[2], sample.motor_speed_rad_s[3]);
    text += line;
  }
  const std::string hash = results::ContentHash(text);
  std::cout << "physics hash of the small campaign's cascade flight 0: " << hash << "\n";
  EXPECT_EQ(hash, kPinnedPhysicsHash);
}

}  // namespace
}  // namespace ridgeline
