// Replay across record formats: a directory written by another format is
// neither resumed nor taken for a reproducible record of this build's physics.
#include "campaigns/flight_replay.h"

#include <gtest/gtest.h>

#include <string>

#include "campaigns/atomic_file.h"
#include "campaigns/campaign_runner.h"
#include "campaigns/record_store.h"
#include "results/flight_record.h"
#include "test_support/campaign_test_support.h"

namespace ridgeline::campaigns {
namespace {

TEST(FlightReplayTest, GivenARunThenItsManifestCarriesThisBuildsRecordFormatAndItsFlightReplaysIdentically) {
  const test::TempPath directory("replay_format_current");
  const auto run = test::Ridgeline("run " + test::SmallCampaign() + " --out " + directory.str() + " --flights 1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const ReplayResult replay = ReplayFlight(directory.str(), "cascade", 0);
  EXPECT_EQ(replay.recorded_format, kRecordFormat);
  EXPECT_TRUE(replay.identical);
}

TEST(FlightReplayTest, GivenARecordOfTheFormerFormatThenReplayNamesBothFormatsAndResumeRefuses) {
  // Given: a directory as format 4 wrote it (its manifest's format, and a
  // record whose minimum clearance the former motor-lag integration left
  // 2e-8 m away).
  const test::TempPath directory("replay_format_former");
  const auto run = test::Ridgeline("run " + test::SmallCampaign() + " --out " + directory.str() + " --flights 1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string manifest_path = (directory.path() / "manifest.json").string();
  nlohmann::json manifest = ParseManifest(ReadWholeFile(manifest_path), manifest_path);
  manifest.erase("manifest_checksum");
  manifest["format"] = "ridgeline-campaign-4";
  WriteFileAtomically(manifest_path, SealManifest(manifest).dump(2) + "\n");
  const std::string record_path = results::RecordPath(directory.path(), "cascade", 0).string();
  nlohmann::json record = ParseRecord(ReadWholeFile(record_path), record_path);
  record.erase("record_checksum");
  record["result"]["min_clearance_m"] = record["result"]["min_clearance_m"].get<double>() + 2e-8;
  WriteFileAtomically(record_path, RecordFileText(SealRecord(record)));

  // When / then: replay says it differs and why; resume refuses the directory.
  const auto replay = test::Ridgeline("replay " + directory.str() + " --variant cascade --flight 0");
  EXPECT_EQ(replay.exit_code, 1) << replay.output;
  EXPECT_NE(replay.output.find("DIFFERS from the record at: /record_checksum /result/min_clearance_m\n"),
            std::string::npos)
      << replay.output;
  EXPECT_NE(replay.output.find("the record is of format ridgeline-campaign-4; this build flies " +
                               std::string(kRecordFormat)),
            std::string::npos)
      << replay.output;
  const auto resume =
      test::Ridgeline("run " + test::SmallCampaign() + " --out " + directory.str() + " --flights 1 --resume");
  EXPECT_EQ(resume.exit_code, 73) << resume.output;
  EXPECT_NE(resume.output.find("differs from this run's in: format"), std::string::npos) << resume.output;
}

}  // namespace
}  // namespace ridgeline::campaigns
