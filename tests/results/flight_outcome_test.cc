#include "results/flight_outcome.h"

#include <gtest/gtest.h>

namespace ridgeline::results {
namespace {

TEST(FlightOutcomeTest, EveryOutcomeRoundTripsByNameAndOnlyFlownOnesAreEvidence) {
  const struct {
    FlightOutcome outcome;
    const char* name;
    bool evidence;
  } kCases[] = {{FlightOutcome::kCompleted, "completed", true},
                {FlightOutcome::kCrashed, "crashed", true},
                {FlightOutcome::kDiverged, "diverged", true},
                {FlightOutcome::kInfrastructureError, "infrastructure_error", false},
                {FlightOutcome::kLeftWorld, "left_world", false}};
  for (const auto& expected : kCases) {
    EXPECT_STREQ(OutcomeName(expected.outcome), expected.name);
    ASSERT_EQ(ParseFlightOutcome(expected.name), expected.outcome) << expected.name;
    EXPECT_EQ(IsEvidence(expected.outcome), expected.evidence) << expected.name;
  }
}

TEST(FlightOutcomeTest, AnUnknownOutcomeNameIsNotParsed) {
  EXPECT_FALSE(ParseFlightOutcome("Completed").has_value());
  EXPECT_FALSE(ParseFlightOutcome("").has_value());
  EXPECT_FALSE(ParseFlightOutcome("passed").has_value());
}

}  // namespace
}  // namespace ridgeline::results
