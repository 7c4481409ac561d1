// A wall-clock budget handed to searchers and optimizers (OMPL's
// termination-condition idea, without its threads): cheap to poll.
#pragma once

#include <chrono>
#include <limits>

namespace poiplan {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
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
  bool expired() const { return end_ != Clock::time_point::max() && Clock::now() >= end_; }
  bool unlimited() const { return end_ == Clock::time_point::max(); }
  /// Milliseconds left (infinity when unlimited, 0 when expired).
  double remainingMs() const {
    if (unlimited()) return std::numeric_limits<double>::infinity();
    const auto left = std::chrono::duration<double, std::milli>(end_ - Clock::now()).count();
    return left > 0.0 ? left : 0.0;
  }
  /// The earlier of this deadline and one `budget_ms` from now.
  Deadline tighten(double budget_ms) const {
    Deadline other = inMs(budget_ms);
    return other.end_ < end_ ? other : *this;
  }

 private:
  Clock::time_point end_;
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
