#include "vehicle/sample_delay.h"

#include <gtest/gtest.h>

#include <deque>

namespace ridgeline::vehicle {
namespace {

TEST(SampleDelayTest, GivenAFullLineWhenPushingThenTheOldestSamplesAreDroppedAndTheRestArriveInOrder) {
  // Given a line of three slots, when five samples are queued without a pop,
  SampleDelay<int> delay(3);
  for (int sample = 1; sample <= 5; ++sample) delay.Push(sample, static_cast<double>(sample));
  // then the two oldest are gone and 3, 4, 5 arrive in order, then nothing.
  EXPECT_EQ(delay.size(), 3u);
  int out = 0;
  for (int expected = 3; expected <= 5; ++expected) {
    ASSERT_TRUE(delay.Pop(10.0, &out));
    EXPECT_EQ(out, expected);
  }
  EXPECT_FALSE(delay.Pop(10.0, &out));
}

TEST(SampleDelayTest, GivenInterleavedPushesAndPopsWhenTheRingWrapsManyTimesThenDeliveryMatchesAQueue) {
  // Given a four-slot line and a reference FIFO, when samples are pushed every
  // step with a delay of 2.5 steps and popped every step for many wraps,
  SampleDelay<int> delay(4);
  std::deque<std::pair<int, double>> reference;
  int delivered = 0;
  for (int step = 0; step < 1000; ++step) {
    const double now = static_cast<double>(step);
    delay.Push(step, now + 2.5);
    reference.emplace_back(step, now + 2.5);
    int out = -1;
    // then each step delivers exactly what the reference queue has due, in order.
    while (!reference.empty() && reference.front().second <= now) {
      ASSERT_TRUE(delay.Pop(now, &out)) << "step " << step;
      EXPECT_EQ(out, reference.front().first);
      reference.pop_front();
      ++delivered;
    }
    EXPECT_FALSE(delay.Pop(now, &out)) << "step " << step;
    EXPECT_EQ(delay.size(), reference.size());
  }
  EXPECT_EQ(delivered, 997);
}

}  // namespace
}  // namespace ridgeline::vehicle
