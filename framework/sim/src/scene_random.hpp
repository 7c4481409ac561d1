// Deterministic random draws for scene generation. std::mt19937_64's output
// sequence is fixed by the standard; the standard distributions are not, so
// uniform doubles are made here from the top 53 bits. Private to the framework.
#pragma once

#include <cstdint>
#include <random>

namespace poiplan::detail {

class SceneRandom {
 public:
  explicit SceneRandom(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi) (lo when hi <= lo).
  double uniform(double lo, double hi) { return hi > lo ? lo + (hi - lo) * unit() : lo; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace poiplan::detail
