// The one JSON reader of every input file: nesting depth refused before a
// tree is built, and what it quotes into messages bounded.
#include "results/json_input.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace ridgeline::results {
namespace {

std::string NestedArrays(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']');
}

TEST(JsonInputTest, GivenArraysNestedToTheLimitThenParsedAndOneLevelMoreIsRefused) {
  const nlohmann::json at_limit = ParseJson(NestedArrays(limits::kMaxJsonDepth));
  int depth = 0;
  const nlohmann::json* node = &at_limit;
  while (node->is_array()) {
    ++depth;
    if (node->empty()) break;
    node = &node->front();
  }
  EXPECT_EQ(depth, limits::kMaxJsonDepth);
  EXPECT_THROW(ParseJson(NestedArrays(limits::kMaxJsonDepth + 1)), JsonInputError);
  EXPECT_THROW(ParseJson("{\"a\": " + NestedArrays(limits::kMaxJsonDepth) + "}"), JsonInputError);
}

TEST(JsonInputTest, GivenAHundredThousandLevelsThenRefusedNamingTheLimit) {
  std::string deep = "{\"flights\": " + NestedArrays(100'000) + "}";
  try {
    ParseJson(deep);
    FAIL() << "accepted";
  } catch (const JsonInputError& error) {
    EXPECT_NE(std::string(error.what()).find("limits::kMaxJsonDepth"), std::string::npos) << error.what();
  }
  std::istringstream stream(std::string(100'000, '{'));  // unterminated: refused at the limit, not at the end
  EXPECT_THROW(ParseJson(stream), JsonInputError);
}

TEST(JsonInputTest, GivenInvalidJsonThenNlohmannsMessageAndAnOverflowIsRefusedToo) {
  try {
    ParseJson("{\"a\": 1,}");
    FAIL() << "accepted";
  } catch (const JsonInputError& error) {
    EXPECT_NE(std::string(error.what()).find("parse error at line 1, column 9"), std::string::npos) << error.what();
  }
  EXPECT_THROW(ParseJson("[1.4e8643]"), JsonInputError);  // out_of_range, not parse_error
  EXPECT_THROW(ParseJson("{} // comment"), JsonInputError);
}

TEST(JsonInputTest, GivenAHugeUnterminatedStringThenTheMessageStaysShort) {
  const std::string text = "{\"name\": \"" + std::string(1'000'000, 'x');
  try {
    ParseJson(text);
    FAIL() << "accepted";
  } catch (const JsonInputError& error) {
    EXPECT_LE(std::string(error.what()).size(), 2u * limits::kMaxEchoBytes + 64) << std::string(error.what()).size();
  }
}

TEST(JsonInputTest, EchoKeepsShortValuesWholeAndShortensLongOnesAtCharacterBoundaries) {
  EXPECT_EQ(EchoJson(nlohmann::json{{"a", 1}}), "{\"a\":1}");
  const std::string long_text = EchoJson(nlohmann::json(std::string(100'000, 'y')));
  EXPECT_LE(long_text.size(), limits::kMaxEchoBytes + 40u);
  EXPECT_NE(long_text.find("[100002 bytes]"), std::string::npos) << long_text;  // the quotes count
  // 3-byte characters (U+20AC): every cut lands between characters.
  std::string euros;
  for (int i = 0; i < 1000; ++i) euros += "\xE2\x82\xAC";
  const std::string cut = ShortenForMessage(euros, 100);
  const std::size_t marker = cut.find(" ... [");
  ASSERT_NE(marker, std::string::npos);
  EXPECT_EQ(marker % 3, 0u);
  const std::size_t tail = cut.rfind("] ... ") + 6;
  EXPECT_EQ((cut.size() - tail) % 3, 0u);
  EXPECT_EQ(static_cast<unsigned char>(cut[tail]), 0xE2u);
}

}  // namespace
}  // namespace ridgeline::results
