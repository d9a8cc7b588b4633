// The progress estimate of a run ended by fix halt (HaltEstimate): synthetic attribute values
// against wall time. A linear approach gives the time left within a few percent, even with
// noise; a stalled or receding attribute gives no time left; a value beyond the target is 100%.
#include "run/Progress.h"

#include <gtest/gtest.h>

#include <random>

namespace granula {
namespace {

TEST(HaltEstimate, LinearApproachGivesTheTimeLeft) {
    HaltEstimate e;
    e.reset(0.0, 0.1); // eps1 from 0 to 10% at 1e-3 per second: the target at t = 100 s
    for (double t = 0.5; t <= 40.0; t += 0.5) e.add(t, 1e-3 * t);
    EXPECT_NEAR(e.fraction(), 0.4, 1e-9);
    ASSERT_TRUE(e.seconds_left());
    EXPECT_NEAR(*e.seconds_left(), 60.0, 0.6);
}

TEST(HaltEstimate, NoisyLinearApproachWithinAFewPercent) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 1e-3); // 1% of the range on each sample
    HaltEstimate e;
    e.reset(0.0, 0.1);
    for (double t = 0.5; t <= 60.0; t += 0.5) e.add(t, 1e-3 * t + noise(rng));
    ASSERT_TRUE(e.seconds_left());
    EXPECT_NEAR(*e.seconds_left(), 40.0, 0.05 * 40.0);
}

TEST(HaltEstimate, DecreasingTowardATargetBelow) {
    HaltEstimate e;
    e.reset(10.0, 2.0); // ke < 2, from 10, at -0.1 per second: 30 s left at t = 50
    for (double t = 1.0; t <= 50.0; t += 1.0) e.add(t, 10.0 - 0.1 * t);
    EXPECT_NEAR(e.fraction(), 5.0 / 8.0, 1e-9);
    ASSERT_TRUE(e.seconds_left());
    EXPECT_NEAR(*e.seconds_left(), 30.0, 0.3);
}

TEST(HaltEstimate, UsesTheRecentRateWhenTheApproachSlowsDown) {
    HaltEstimate e;
    e.reset(0.0, 1.0);
    // 0.004/s for 100 s (to 0.4), then 0.001/s until t = 300 (0.6): 400 s left at that rate.
    for (double t = 1.0; t <= 300.0; t += 1.0)
        e.add(t, t <= 100 ? 0.004 * t : 0.4 + 1e-3 * (t - 100));
    ASSERT_TRUE(e.seconds_left());
    EXPECT_NEAR(*e.seconds_left(), 400.0, 0.05 * 400.0);
}

TEST(HaltEstimate, StalledAttributeGivesUnknown) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 1e-3);
    HaltEstimate e;
    e.reset(0.0, 0.1);
    for (double t = 0.5; t <= 20.0; t += 0.5) e.add(t, 1e-3 * t);            // approached 0.02 ...
    for (double t = 20.5; t <= 200.0; t += 0.5) e.add(t, 0.02 + noise(rng)); // ... then stalls
    EXPECT_FALSE(e.seconds_left());
    HaltEstimate flat;
    flat.reset(0.0, 1.0);
    for (double t = 1.0; t <= 30.0; t += 1.0) flat.add(t, 0.5);
    EXPECT_FALSE(flat.seconds_left());
    EXPECT_NEAR(flat.fraction(), 0.5, 1e-12);
}

TEST(HaltEstimate, MovingAwayGivesUnknown) {
    HaltEstimate e;
    e.reset(0.0, 0.1);
    for (double t = 1.0; t <= 30.0; t += 1.0) e.add(t, -1e-3 * t);
    EXPECT_FALSE(e.seconds_left());
    EXPECT_EQ(e.fraction(), 0.0);
}

TEST(HaltEstimate, BeyondTheTargetIsAHundredPercent) {
    HaltEstimate e;
    e.reset(0.0, 0.1);
    for (double t = 1.0; t <= 10.0; t += 1.0) e.add(t, 0.012 * t);
    EXPECT_EQ(e.fraction(), 1.0);
    ASSERT_TRUE(e.seconds_left());
    EXPECT_EQ(*e.seconds_left(), 0.0);
    HaltEstimate at_start; // a target equal to the start value: already there
    at_start.reset(0.5, 0.5);
    at_start.add(1.0, 0.5);
    EXPECT_EQ(at_start.fraction(), 1.0);
}

TEST(HaltEstimate, TooFewSamplesGiveUnknown) {
    HaltEstimate e;
    e.reset(0.0, 1.0);
    EXPECT_FALSE(e.seconds_left());
    e.add(1.0, 0.1);
    e.add(2.0, 0.2);
    e.add(3.0, 0.3);
    EXPECT_FALSE(e.seconds_left());
    e.add(4.0, 0.4);
    ASSERT_TRUE(e.seconds_left());
    EXPECT_NEAR(*e.seconds_left(), 6.0, 1e-9);
}

TEST(FormatDuration, HoursMinutesSeconds) {
    EXPECT_EQ(format_duration(3725.2), "1:02:05");
    EXPECT_EQ(format_duration(-1.0), "--:--:--");
}

} // namespace
} // namespace granula
