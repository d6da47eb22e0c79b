#include "results/number_format.h"

#include <gtest/gtest.h>

#include <limits>

namespace ridgeline::results {
namespace {

TEST(NumberFormatTest, GivenBinaryFractionsThenTheHumanTextIsRoundedToTheMeasurement) {
  EXPECT_EQ(FormatDecimals(0.6219999999999999), "0.622");
  EXPECT_EQ(FormatDecimals(10.282000000000002), "10.282");
  EXPECT_EQ(FormatDecimals(1.9), "1.900");
  EXPECT_EQ(FormatDecimals(-0.0001), "0.000");  // no negative zero
  EXPECT_EQ(FormatDecimals(-0.25), "-0.250");
  EXPECT_EQ(FormatDecimals(std::numeric_limits<double>::quiet_NaN()), "-");
  EXPECT_EQ(FormatDecimals(std::numeric_limits<double>::infinity()), "+inf");
  EXPECT_EQ(FormatNumber(0.6219999999999999), "0.622");
  EXPECT_EQ(FormatNumber(1.9), "1.9");
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(123456.7), "123457");
  EXPECT_EQ(FormatNumber(2.5e-5), "2.5e-05");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN()), "-");
}

}  // namespace
}  // namespace ridgeline::results
