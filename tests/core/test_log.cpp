#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "poiplan/log.hpp"

namespace poiplan::log {
namespace {

struct Captured {
  Level level;
  std::string source, text;
};

/// Puts the previous sink back after a test.
class LogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    previous_ = setSink([this](Level l, const std::string& s, const std::string& t) {
      got_.push_back({l, s, t});
    });
  }
  void TearDown() override { setSink(previous_); }
  std::vector<Captured> got_;

 private:
  Sink previous_;
};

TEST_F(LogTest, MessagesAtOrAboveTheThresholdReachTheSinkWithTheirSource) {
  debug("searcher 'x'", "dropped");
  info("searcher 'x'", "kept");
  warn("map 'y'", "also kept");
  error("optimizer 'z'", "and this");
  ASSERT_EQ(got_.size(), 3u);
  EXPECT_EQ(got_[0].level, Level::kInfo);
  EXPECT_EQ(got_[0].source, "searcher 'x'");
  EXPECT_EQ(got_[0].text, "kept");
  EXPECT_EQ(got_[1].level, Level::kWarn);
  EXPECT_EQ(got_[2].source, "optimizer 'z'");
  EXPECT_FALSE(enabled(Level::kDebug));
  setThreshold(Level::kDebug);
  EXPECT_TRUE(enabled(Level::kDebug));
  debug("searcher 'x'", "now kept");
  ASSERT_EQ(got_.size(), 4u);
  EXPECT_EQ(got_.back().text, "now kept");
  setThreshold(Level::kError);
  warn("map 'y'", "dropped");
  EXPECT_EQ(got_.size(), 4u);
}

TEST_F(LogTest, WritersOnSeveralThreadsAreSerialised) {
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([] {
      for (int i = 0; i < 250; ++i) info("test", "line");
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(got_.size(), 1000u);  // the sink's vector was never written concurrently
}

TEST(Log, LevelNames) {
  EXPECT_STREQ(toString(Level::kDebug), "debug");
  EXPECT_STREQ(toString(Level::kWarn), "warning");
}

}  // namespace
}  // namespace poiplan::log
