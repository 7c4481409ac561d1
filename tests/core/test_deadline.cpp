// Deadline: the termination condition handed to every searcher and optimizer. Only the
// cases that need no clock are asserted; inMs() is checked for its limits, not its timing.
#include <gtest/gtest.h>

#include <cmath>

#include "poiplan/deadline.hpp"

using namespace poiplan;

TEST(Deadline, DefaultIsUnlimited) {
  const Deadline d;
  EXPECT_TRUE(d.unlimited());
  EXPECT_FALSE(d.hasEndTime());
  EXPECT_FALSE(d.expired());
  EXPECT_TRUE(std::isinf(d.remainingMs()));
  EXPECT_TRUE(Deadline::inMs(0.0).unlimited());
  EXPECT_TRUE(Deadline::inMs(-5.0).unlimited());
  EXPECT_TRUE(Deadline::when(nullptr).unlimited());
}

TEST(Deadline, ExpiredNowIsExpiredWithNothingLeft) {
  const Deadline d = Deadline::expiredNow();
  EXPECT_TRUE(d.expired());
  EXPECT_TRUE(d.hasEndTime());
  EXPECT_EQ(d.remainingMs(), 0.0);
  // Tightening cannot make it later.
  EXPECT_TRUE(d.tighten(1e6).expired());
}

TEST(Deadline, AnHourAheadIsNotExpired) {
  const Deadline d = Deadline::inMs(3.6e6);
  EXPECT_TRUE(d.hasEndTime());
  EXPECT_FALSE(d.expired());
  EXPECT_GT(d.remainingMs(), 0.0);
  EXPECT_LE(d.remainingMs(), 3.6e6);
  // The earlier end wins; a non-positive budget changes nothing.
  EXPECT_TRUE(d.tighten(3.6e6 * 2).remainingMs() <= 3.6e6);
  EXPECT_TRUE(Deadline().tighten(3.6e6).hasEndTime());
  EXPECT_TRUE(Deadline().tighten(0.0).unlimited());
}

TEST(Deadline, AfterChecksCountsPollsOverAllCopies) {
  const Deadline d = Deadline::afterChecks(3);
  EXPECT_FALSE(d.unlimited());
  EXPECT_FALSE(d.hasEndTime());
  EXPECT_TRUE(std::isinf(d.remainingMs()));
  const Deadline copy = d;  // shares the count
  EXPECT_FALSE(d.expired());
  EXPECT_FALSE(copy.expired());
  EXPECT_FALSE(d.expired());
  EXPECT_TRUE(copy.expired());
  EXPECT_TRUE(d.expired());
  EXPECT_TRUE(Deadline::afterChecks(0).expired());
}

TEST(Deadline, TighteningKeepsTheStopCondition) {
  bool stop = false;
  const Deadline d = Deadline::when([&] { return stop; }).tighten(3.6e6);
  EXPECT_TRUE(d.hasEndTime());
  EXPECT_FALSE(d.expired());
  stop = true;  // e.g. a cancel request from another thread
  EXPECT_TRUE(d.expired());
}
