// Rare-event runs on flights: the estimate covers a failure probability known
// in closed form, the run does not depend on threads or a resume, every
// flight is a record that replays bit for bit, shards sharing a directory
// write what one process writes, and bad requests are refused
// before anything is written.
#include "campaigns/rare_event_run.h"

#include <gtest/gtest.h>

#include <atomic>
#include <boost/math/distributions/normal.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "campaigns/campaign_runner.h"
#include "campaigns/directory_lock.h"
#include "campaigns/flight_replay.h"
#include "campaigns/record_store.h"
#include "results/flight_margins.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline::campaigns {
namespace {

namespace fs = std::filesystem;

const std::string& RareFlat() {
  static const std::string path = test::SourcePath("tests/campaigns/data/rare_flat.json");
  return path;
}

RareEventRunOptions Options(RareEventMethod method, const std::string& directory, long budget, long batch) {
  RareEventRunOptions options;
  options.method = method;
  options.variant = "cascade";
  options.requirement = results::kFloorBreachRequirement;
  options.output_directory = directory;
  options.budget = budget;
  options.batch = batch;
  options.threads = 1;
  return options;
}

/// P(floor_breach <= 0) of rare_flat.json from its definition: over flat
/// ground min clearance = c - dip with the dip the same at every clearance
/// (measured here at two), c ~ N(2, 0.3) and the floor 1 m, so
/// P = Phi((1 + dip - 2) / 0.3).
double FlatTruth(const CampaignSpec& spec) {
  const VariantSpec& variant = *spec.FindVariant("cascade");
  double dips[2];
  const double clearances[2] = {1.2, 2.4};
  for (int k = 0; k < 2; ++k) {
    nlohmann::json parameters = DrawParameters(spec, 0);
    parameters["mission.set_clearance_m"] = clearances[k];
    parameters["vehicle.mass_kg"] = 1.12;
    const results::FlightRecord record = FlyRecordAt(spec, variant, 0, parameters, {});
    dips[k] = clearances[k] - 1.0 - record.margins->at(results::kFloorBreachRequirement);
  }
  EXPECT_NEAR(dips[0], dips[1], 2e-3) << "the dip is not constant: the closed form does not hold";
  const double dip = 0.5 * (dips[0] + dips[1]);
  return boost::math::cdf(boost::math::normal_distribution<double>(0.0, 1.0), (1.0 + dip - 2.0) / 0.3);
}

TEST(RareEventRunTest, GivenImportanceSamplingThenTheIntervalCoversTheClosedFormTailWithFewerFlightsThanPlainSampling) {
  const CampaignSpec spec = LoadCampaignSpec(RareFlat());
  const double truth = FlatTruth(spec);
  ASSERT_GT(truth, 1e-4);
  ASSERT_LT(truth, 1e-3);
  const test::TempPath directory("rare_importance");
  RareEventRunOptions options = Options(RareEventMethod::kImportance, directory.str(), 4000, 200);
  options.target_cov = 0.2;
  const RareEventRunSummary run = RunRareEvent(spec, options);
  EXPECT_EQ(run.estimate.outcome, results::RareEventOutcome::kConverged);
  EXPECT_LE(run.estimate.lower, truth);
  EXPECT_GE(run.estimate.upper, truth);
  EXPECT_LE(run.estimate.cov, 0.2);
  // Plain sampling needs (1 - p) / (p CoV^2) ~ 5e4 flights for CoV 0.2.
  EXPECT_GT(run.estimate.variance_reduction, 10.0);
  EXPECT_EQ(run.flights, run.estimate.evaluations);
  EXPECT_EQ(run.not_evidence, 0);
  // Every flight is a record; the most likely failure is near the design
  // point z = Phi^-1(truth) (|z| about 3.3) and replays bit for bit.
  EXPECT_EQ(static_cast<long>(std::distance(fs::directory_iterator(directory.path() / "flights" / "cascade"),
                                            fs::directory_iterator{})),
            run.flights);
  ASSERT_TRUE(run.most_likely_failure);
  const double design = -boost::math::quantile(boost::math::normal_distribution<double>(0.0, 1.0), truth);
  EXPECT_GE(run.most_likely_failure->reliability_index, design - 0.05);
  EXPECT_LE(run.most_likely_failure->reliability_index, design + 0.5);
  const ReplayResult replay =
      ReplayFlight(directory.str(), "cascade", static_cast<int>(run.most_likely_failure->flight));
  EXPECT_TRUE(replay.identical) << replay.replayed.dump();
  // The finished manifest declares the flights taken, so the directory has no missing record.
  const RecordStore store(directory.str());
  EXPECT_EQ(store.flights_per_variant(), run.flights);
  EXPECT_TRUE(store.Missing().empty());
  const nlohmann::json result = ReadRareEventResult(directory.str());
  EXPECT_EQ(result["estimate"]["probability"].get<double>(), run.estimate.probability);
}

TEST(RareEventRunTest, GivenSubsetSimulationThenTheIntervalCoversTheClosedFormTail) {
  const CampaignSpec spec = LoadCampaignSpec(RareFlat());
  const double truth = FlatTruth(spec);
  const test::TempPath directory("rare_subset");
  RareEventRunOptions options = Options(RareEventMethod::kSubset, directory.str(), 2000, 400);
  options.target_cov = 0.0;  // one run
  const RareEventRunSummary run = RunRareEvent(spec, options);
  EXPECT_LE(run.estimate.lower, truth);
  EXPECT_GE(run.estimate.upper, truth);
  // Au and Beck's fully correlated bound: about 4 levels of
  // delta_j = sqrt(0.9 / 40 (1 + gamma_j)), 0.15-0.25 each, at N = 400.
  EXPECT_LT(run.estimate.cov, 1.0);
  EXPECT_GT(run.estimate.failures, 0);
}

TEST(RareEventRunTest, GivenOneOrTwoThreadsOrAKillAndResumeThenTheRunIsByteIdentical) {
  const CampaignSpec spec = LoadCampaignSpec(RareFlat());
  const test::TempPath one("rare_threads_1");
  const test::TempPath two("rare_threads_2");
  const test::TempPath resumed("rare_resumed");
  RareEventRunOptions options = Options(RareEventMethod::kImportance, one.str(), 400, 100);
  options.target_cov = 0.0;
  const RareEventRunSummary reference = RunRareEvent(spec, options);
  ASSERT_FALSE(reference.interrupted);
  options.output_directory = two.str();
  options.threads = 2;
  RunRareEvent(spec, options);
  EXPECT_EQ(test::TreeDifference(one.path(), two.path()), "");

  // Stopped part-way (after at least one batch), then resumed.
  options.output_directory = resumed.str();
  options.threads = 1;
  std::atomic<bool> stop{false};
  options.stop = &stop;
  std::thread runner([&] { RunRareEvent(spec, options); });
  const fs::path flights = resumed.path() / "flights" / "cascade";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code error;
    long count = 0;
    if (fs::exists(flights, error)) count = std::distance(fs::directory_iterator(flights, error), {});
    if (count >= 150) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  stop.store(true);
  runner.join();
  // A corrupt record is flown again.
  const fs::path first = results::RecordPath(resumed.path(), "cascade", 3);
  if (fs::exists(first)) {
    std::string text = test::ReadFile(first);
    text[text.size() / 2] = text[text.size() / 2] == '1' ? '2' : '1';
    std::ofstream(first, std::ios::binary) << text;
  }
  options.stop = nullptr;
  options.resume = true;
  const RareEventRunSummary finished = RunRareEvent(spec, options);
  EXPECT_FALSE(finished.interrupted);
  EXPECT_EQ(finished.flights, reference.flights);
  EXPECT_EQ(test::TreeDifference(one.path(), resumed.path()), "");
  // Resuming a finished run flies nothing and changes nothing.
  const RareEventRunSummary again = RunRareEvent(spec, options);
  EXPECT_EQ(again.flights_flown, 0);
  EXPECT_EQ(again.flights_resumed, reference.flights);
  EXPECT_EQ(test::TreeDifference(one.path(), resumed.path()), "");
}

TEST(RareEventRunTest, GivenTwoShardsSharingADirectoryOrALoneShardThenTheRunIsByteIdenticalToOneProcess) {
  const CampaignSpec spec = LoadCampaignSpec(RareFlat());
  const test::TempPath whole("rare_unsharded");
  const test::TempPath shared("rare_two_shards");
  const test::TempPath lone("rare_lone_shard");
  RareEventRunOptions options = Options(RareEventMethod::kImportance, whole.str(), 300, 100);
  options.target_cov = 0.0;
  const RareEventRunSummary reference = RunRareEvent(spec, options);
  ASSERT_EQ(reference.flights, 300);

  // Two shards at once: each flies the flights k = I (mod 2) of every batch and reads the other's.
  options.output_directory = shared.str();
  RareEventRunSummary runs[2];
  {
    std::vector<std::thread> shards;
    shards.reserve(2);
    for (int index = 0; index < 2; ++index) {
      shards.emplace_back([&, index] {
        RareEventRunOptions shard = options;
        shard.shard = ShardSpec{index, 2};
        runs[index] = RunRareEvent(spec, shard);
      });
    }
    for (std::thread& shard : shards) shard.join();
  }
  EXPECT_EQ(test::TreeDifference(whole.path(), shared.path()), "");
  for (int index = 0; index < 2; ++index) {
    EXPECT_FALSE(runs[index].interrupted);
    EXPECT_EQ(runs[index].flights, 300);
    EXPECT_EQ(runs[index].flights_flown, 150) << "shard " << index;
    EXPECT_EQ(runs[index].flights_from_shards, 150) << "shard " << index;
    EXPECT_EQ(runs[index].result, reference.result);
  }

  // A shard alone: after the wait it flies the missing flights itself.
  options.output_directory = lone.str();
  options.shard = ShardSpec{1, 3};
  options.shard_wait_s = 0.05;
  const RareEventRunSummary alone = RunRareEvent(spec, options);
  EXPECT_EQ(alone.flights_flown, 300);
  EXPECT_EQ(alone.flights_from_shards, 0);
  EXPECT_EQ(test::TreeDifference(whole.path(), lone.path()), "");

  // The same shard twice is refused by its lock; --force with a shard, and a
  // shard of another plan, are refused.
  {
    const DirectoryLock held(lone.path(), std::string(kLockFileName) + ".shard-1");
    EXPECT_THROW(RunRareEvent(spec, options), DirectoryInUse);
  }
  RareEventRunOptions forced = options;
  forced.force = true;
  EXPECT_THROW(RunRareEvent(spec, forced), std::invalid_argument);
  RareEventRunOptions other = options;
  other.budget = 400;
  EXPECT_THROW(RunRareEvent(spec, other), std::runtime_error);
  // Rejoining the finished run flies nothing.
  const RareEventRunSummary rejoined = RunRareEvent(spec, options);
  EXPECT_EQ(rejoined.flights_flown, 0);
  EXPECT_EQ(test::TreeDifference(whole.path(), lone.path()), "");
}

TEST(RareEventRunTest, GivenACrossEntropySearchThenItFindsAFailureFarSoonerThanPlainSamplingWould) {
  const CampaignSpec spec = LoadCampaignSpec(RareFlat());
  const double truth = FlatTruth(spec);
  const test::TempPath directory("rare_search");
  const RareEventRunSummary run = RunRareEvent(spec, Options(RareEventMethod::kCrossEntropy, directory.str(), 300, 0));
  ASSERT_TRUE(run.first_failure);
  // Plain sampling takes 1 / truth (about 2300) flights to the first failure on average.
  EXPECT_LT(static_cast<double>(*run.first_failure + 1), 0.25 / truth);
  ASSERT_FALSE(run.lowest.empty());
  // The search keeps lowering the margin past the failure boundary: -0.02 m
  // is a clearance of 0.98 m, z = -3.4, 3e-4 per plain flight.
  EXPECT_LT(run.lowest.front().margin, -0.02);
  ASSERT_TRUE(run.most_likely_failure);
  EXPECT_LE(run.most_likely_failure->margin, 0.0);
  const ReplayResult replay = ReplayFlight(directory.str(), "cascade", static_cast<int>(run.lowest.front().flight));
  EXPECT_TRUE(replay.identical);
}

TEST(RareEventRunTest, GivenACmaEsSearchThenItFindsAFailureAndRecordsItsPlan) {
  const CampaignSpec spec = LoadCampaignSpec(RareFlat());
  const double truth = FlatTruth(spec);
  const test::TempPath directory("rare_cma_es");
  const RareEventRunSummary run = RunRareEvent(spec, Options(RareEventMethod::kCmaEs, directory.str(), 400, 0));
  ASSERT_TRUE(run.first_failure);
  EXPECT_LT(static_cast<double>(*run.first_failure + 1), 0.25 / truth);
  // d = 2: lambda = 4 + floor(3 ln 2) = 6, whole generations only (66 of them).
  const nlohmann::json result = ReadRareEventResult(directory.str());
  EXPECT_EQ(result["plan"]["method"], "cma-es");
  EXPECT_EQ(result["plan"]["batch"], 6);
  EXPECT_EQ(run.flights, 396);
  const ReplayResult replay = ReplayFlight(directory.str(), "cascade", static_cast<int>(*run.first_failure));
  EXPECT_TRUE(replay.identical);
}

TEST(RareEventRunTest, GivenBadRequestsThenTheyAreRefusedBeforeAnyFileIsWritten) {
  const CampaignSpec spec = LoadCampaignSpec(RareFlat());
  const test::TempPath directory("rare_refused");
  RareEventRunOptions options = Options(RareEventMethod::kImportance, directory.str(), 400, 200);
  options.requirement = "min clearance";
  try {
    RunRareEvent(spec, options);
    ADD_FAILURE() << "an unknown requirement was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("\"floor breach rate\""), std::string::npos) << error.what();
  }
  options.requirement = "clearance p5";
  options.variant = "pid";
  EXPECT_THROW(RunRareEvent(spec, options), std::invalid_argument);
  options.variant = "cascade";
  options.batch = 5;  // below the estimator's minimum stage
  EXPECT_THROW(RunRareEvent(spec, options), std::invalid_argument);
  options.batch = 200;
  options.target_cov = -1.0;
  EXPECT_THROW(RunRareEvent(spec, options), std::invalid_argument);
  EXPECT_FALSE(fs::exists(directory.path()));

  nlohmann::json document = nlohmann::json::parse(test::ReadFile(RareFlat()));
  document.erase("dispersions");
  const CampaignSpec fixed = ParseCampaignSpec(document, RareFlat());
  options.target_cov = 0.2;
  EXPECT_THROW(RunRareEvent(fixed, options), std::invalid_argument);
  EXPECT_FALSE(fs::exists(directory.path()));

  // A directory holding another run is refused, and a resume of another plan.
  options.budget = 200;
  options.target_cov = 0.0;
  RunRareEvent(spec, options);
  EXPECT_THROW(RunRareEvent(spec, options), std::runtime_error);
  options.resume = true;
  options.budget = 400;
  EXPECT_THROW(RunRareEvent(spec, options), std::runtime_error);
}

}  // namespace
}  // namespace ridgeline::campaigns
