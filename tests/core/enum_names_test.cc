#include "core/enum_names.h"

#include <gtest/gtest.h>

#include <array>
#include <string_view>
#include <utility>

namespace ridgeline {
namespace {

enum class Colour { kRed, kGreen, kBlue, kUnnamed };

constexpr std::array<std::pair<Colour, std::string_view>, 3> EnumNames(Colour /*unused*/) {
  return {{{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}}};
}

TEST(EnumNamesTest, GivenEveryEnumeratorThenItsNameParsesBackToIt) {
  for (const Colour colour : {Colour::kRed, Colour::kGreen, Colour::kBlue}) {
    EXPECT_EQ(ParseEnum<Colour>(EnumName(colour)), colour);
  }
  EXPECT_EQ(EnumName(Colour::kGreen), "green");
}

TEST(EnumNamesTest, GivenANameNotInTheTableThenNothingParses) {
  EXPECT_FALSE(ParseEnum<Colour>("Red").has_value());
  EXPECT_FALSE(ParseEnum<Colour>("").has_value());
  EXPECT_FALSE(ParseEnum<Colour>("red ").has_value());
}

TEST(EnumNamesTest, GivenAnEnumeratorWithoutANameThenNamingItThrows) {
  EXPECT_THROW(EnumName(Colour::kUnnamed), std::logic_error);
}

TEST(EnumNamesTest, GivenTheTableThenTheListQuotesEveryNameInOrder) {
  EXPECT_EQ(EnumNameList<Colour>(), "\"red\", \"green\", \"blue\"");
}

}  // namespace
}  // namespace ridgeline
