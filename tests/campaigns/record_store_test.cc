#include "campaigns/record_store.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "results/flight_record.h"
#include "results/record_checksum.h"

namespace ridgeline::campaigns {
namespace {

TEST(RecordStoreTest, GivenASealedRecordThenItParsesBackEqual) {
  const nlohmann::json sealed = SealRecord({{"variant", "pid"}, {"flight", 3}, {"result", {{"outcome", "completed"}}}});
  EXPECT_EQ(ParseRecord(RecordFileText(sealed), "r.json"), sealed);
}

// Found by tests/fuzz/record_fuzzer.cc: a number too large for a double made
// nlohmann throw out_of_range, which ParseRecord did not catch, so a corrupt
// record ended the program instead of being reported (and re-flown on resume).
TEST(RecordStoreTest, GivenANumberThatOverflowsADoubleThenRefusedAsARecordErrorNamingTheFile) {
  const std::string text = R"({"flight": 1.4e8643, "record_checksum": "fnv1a64:0000000000000000"})";
  try {
    ParseRecord(text, "flights/pid/000001.json");
    ADD_FAILURE() << "accepted";
  } catch (const RecordError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind("flights/pid/000001.json: not valid JSON: ", 0), 0u) << message;
    EXPECT_NE(message.find("number overflow"), std::string::npos) << message;
  }
}

// Found by tests/fuzz/manifest_fuzzer.cc: get<int>() of 1e30 is undefined
// behaviour (a float-to-int cast out of range); it is now refused.
TEST(RecordStoreTest, GivenAManifestFlightCountThatIsNotAnIntThenRefusedNamingTheField) {
  const std::filesystem::path directory = std::filesystem::path(::testing::TempDir()) / "ridgeline_store_overflow";
  std::filesystem::create_directories(directory);
  // Sealed, so the checksum passes and the integer check is what refuses it.
  std::ofstream(directory / "manifest.json")
      << results::Seal(nlohmann::json::parse(R"({"variants": ["pid"], "flights_per_variant": 1e30})"),
                       results::kManifestChecksumKey)
             .dump();
  try {
    const RecordStore store(directory);
    ADD_FAILURE() << "accepted";
  } catch (const RecordError& error) {
    EXPECT_NE(std::string(error.what()).find("manifest.json: /flights_per_variant: expected an integer, found 1e+30"),
              std::string::npos)
        << error.what();
  }
  std::filesystem::remove_all(directory);
}

TEST(RecordStoreTest, GivenOneChangedByteThenTheChecksumMismatchIsReported) {
  std::string text = RecordFileText(SealRecord({{"variant", "pid"}, {"flight", 3}}));
  text[text.find('3')] = '4';
  try {
    ParseRecord(text, "r.json");
    ADD_FAILURE() << "accepted";
  } catch (const RecordError& error) {
    EXPECT_NE(std::string(error.what()).find("r.json: flight record refused: checksum mismatch"), std::string::npos)
        << error.what();
  }
}

/// A campaign directory of `flights` completed flights of variant "pid", sealed as `run` writes them.
std::filesystem::path WriteDirectory(const std::string& name, int flights) {
  std::filesystem::path directory = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory / "flights" / "pid");
  std::ofstream(directory / "manifest.json")
      << SealManifest({{"variants", {"pid"}}, {"flights_per_variant", flights}}).dump(2) + "\n";
  for (int flight = 0; flight < flights; ++flight) {
    std::ofstream(results::RecordPath(directory, "pid", flight)) << RecordFileText(
        SealRecord({{"variant", "pid"}, {"flight", flight}, {"seed", 7}, {"result", {{"outcome", "completed"}}}}));
  }
  return directory;
}

std::string ReadRefusal(const RecordStore& store, const std::string& variant, int flight) {
  try {
    store.Read(variant, flight);
  } catch (const RecordError& error) {
    return error.what();
  }
  return "";
}

TEST(RecordStoreTest, GivenARecordCopiedUnderAnotherIndexThenReadRefusesItNamingTheFileAndFlight) {
  const std::filesystem::path directory = WriteDirectory("ridgeline_store_copied", 2);
  std::filesystem::copy_file(results::RecordPath(directory, "pid", 0), results::RecordPath(directory, "pid", 1),
                             std::filesystem::copy_options::overwrite_existing);
  const RecordStore store(directory);
  EXPECT_EQ(ReadRefusal(store, "pid", 0), "");
  EXPECT_EQ(store.Read("pid", 0)->flight, 0);
  EXPECT_EQ(ReadRefusal(store, "pid", 1),
            results::RecordPath(directory, "pid", 1).string() +
                ": /flight: 0 in a file not named 000001.json (a copied or renamed record)");
  std::filesystem::remove_all(directory);
}

TEST(RecordStoreTest, GivenASealedRecordWithAnUnknownOutcomeThenReadRefusesItNamingTheJsonPath) {
  const std::filesystem::path directory = WriteDirectory("ridgeline_store_outcome", 1);
  std::ofstream(results::RecordPath(directory, "pid", 0)) << RecordFileText(
      SealRecord({{"variant", "pid"}, {"flight", 0}, {"seed", 7}, {"result", {{"outcome", "landed"}}}}));
  const RecordStore store(directory);
  const std::string message = ReadRefusal(store, "pid", 0);
  EXPECT_EQ(message.rfind(results::RecordPath(directory, "pid", 0).string() + ": /result/outcome: expected one of ", 0),
            0u)
      << message;
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace ridgeline::campaigns
