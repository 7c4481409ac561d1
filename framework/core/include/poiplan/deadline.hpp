// When a searcher or optimizer must stop: a wall-clock expiry, a stop condition, or both
// (OMPL's PlannerTerminationCondition in small, without its threads). Cheap to poll.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <utility>

namespace poiplan {

/// Plugins poll expired() and stop working once it is true. The end time is optional, and so
/// is the stop condition: a function that the host (a cancel request from another thread) or a
/// test (Deadline::afterChecks, which makes a deadline test independent of the machine's
/// speed) supplies. Copies share the stop condition.
///
/// Thread safety: expired() may be called from several threads when the stop condition may.
class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  using StopCondition = std::function<bool()>;

  /// No limit.
  Deadline() : end_(Clock::time_point::max()) {}
  /// Expires `budget_ms` milliseconds from now; a non-positive budget means no limit.
  static Deadline inMs(double budget_ms) {
    Deadline d;
    if (budget_ms > 0.0) {
      d.end_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double, std::milli>(budget_ms));
    }
    return d;
  }
  /// Expires once `stop` returns true; no end time. `stop` must be cheap: it runs on every poll.
  static Deadline when(StopCondition stop) {
    Deadline d;
    if (stop) d.stop_ = std::make_shared<const StopCondition>(std::move(stop));
    return d;
  }
  /// Expired from the start.
  static Deadline expiredNow() {
    Deadline d;
    d.end_ = Clock::time_point::min();
    return d;
  }
  /// Not expired for the first `checks` polls of expired() (over all copies), expired from the
  /// next one on: a deadline that a test controls, independent of how fast the machine is.
  static Deadline afterChecks(std::int64_t checks) {
    auto left = std::make_shared<std::int64_t>(checks);
    return when([left] { return (*left)-- <= 0; });
  }

  bool expired() const {
    if (end_ != Clock::time_point::max() && Clock::now() >= end_) return true;
    return stop_ && (*stop_)();
  }
  /// Neither an end time nor a stop condition.
  bool unlimited() const { return !hasEndTime() && !stop_; }
  /// Whether there is an end time (a stop condition alone has none).
  bool hasEndTime() const { return end_ != Clock::time_point::max(); }
  /// Milliseconds left until the end time (infinity without one, 0 when it has passed).
  double remainingMs() const {
    if (!hasEndTime()) return std::numeric_limits<double>::infinity();
    if (end_ == Clock::time_point::min()) return 0.0;
    const auto left = std::chrono::duration<double, std::milli>(end_ - Clock::now()).count();
    return left > 0.0 ? left : 0.0;
  }
  /// The earlier of this deadline and one `budget_ms` from now (non-positive: this one); the
  /// stop condition is kept.
  Deadline tighten(double budget_ms) const {
    if (!(budget_ms > 0.0)) return *this;
    Deadline other = *this;
    const Deadline budget = inMs(budget_ms);
    if (budget.end_ < end_) other.end_ = budget.end_;
    return other;
  }

 private:
  Clock::time_point end_;
  std::shared_ptr<const StopCondition> stop_;
};

/// Milliseconds elapsed since construction.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double elapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace poiplan
