#include <benchmark/benchmark.h>

#include <random>

#include "poiplan/trajectory.hpp"

using namespace poiplan;

static void BM_BSplineSample(benchmark::State& state) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-5, 5);
  PointList q;
  for (int i = 0; i < 64; ++i) q.emplace_back(u(rng), u(rng), u(rng));
  const BSplineTrajectory b(q, 0.2);
  double t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(b.sample(t));
    t += 0.0137;
    if (t > b.duration()) t = 0;
  }
}
BENCHMARK(BM_BSplineSample);
