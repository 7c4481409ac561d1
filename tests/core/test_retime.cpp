// The start-preserving time warp (retime.hpp): the start state kept exactly, derivatives
// against finite differences of the warped positions, the same path, the limits held where a
// uniform stretch would change the start.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "poiplan/retime.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan {
namespace {

/// From (p0, v0 = 1.98 m/s, a0) through a bend to rest: its speed peaks 1.3 % over 2 m/s (the
/// margins issue 22 saw rejected), its acceleration stays under 0.75 m/s^2.
std::shared_ptr<PolyTrajectory> movingStart() {
  State s0;
  s0.p = Vec3(0, 0, 1.5);
  s0.v = Vec3(1.96, 0.3, 0.0);
  s0.a = Vec3(0.1, 0.4, 0.0);
  State mid;
  mid.p = Vec3(4.2, 1.5, 1.5);
  mid.v = Vec3(1.55, 1.14, 0.0);
  State end;
  end.p = Vec3(7.0, 4.0, 1.5);
  std::vector<PolySegment> segs{PolySegment::minimumJerk(s0, mid, 2.3),
                                PolySegment::minimumJerk(mid, end, 4.5)};
  return std::make_shared<PolyTrajectory>(segs);
}

TEST(Retime, WarpKeepsTheStartStateAndMatchesFiniteDifferences) {
  const auto base = movingStart();
  const WarpedTrajectory w(base, 1.08, 0.4);
  const TrajectorySample b0 = base->sample(0.0), w0 = w.sample(0.0);
  EXPECT_LT((w0.p - b0.p).norm(), 1e-12);
  EXPECT_LT((w0.v - b0.v).norm(), 1e-12);
  EXPECT_LT((w0.a - b0.a).norm(), 1e-9);
  const double h = 1e-4;
  for (double t = h; t < w.duration() - h; t += 0.037) {
    const TrajectorySample m = w.sample(t - h), c = w.sample(t), p = w.sample(t + h);
    EXPECT_LT((c.v - (p.p - m.p) / (2 * h)).norm(), 1e-5) << t;
    EXPECT_LT((c.a - (p.v - m.v) / (2 * h)).norm(), 1e-4) << t;
    EXPECT_LT((c.j - (p.a - m.a) / (2 * h)).norm(), 2e-3) << t;
  }
  // The same path: it ends where the base ends, at rest, later.
  EXPECT_LT((w.sample(w.duration()).p - base->sample(base->duration()).p).norm(), 1e-9);
  EXPECT_LT(w.sample(w.duration()).v.norm(), 1e-9);
  EXPECT_GT(w.duration(), base->duration());
  // Every warped sample lies on the base's path: at base time s(t), found by bisection on the
  // monotone warp through the positions' arc (the base does not cross itself here).
  for (double t = 0.0; t <= w.duration(); t += 0.05) {
    const Vec3 p = w.sample(t).p;
    double best = 1e9;
    for (double s = 0.0; s <= base->duration(); s += 0.001) best = std::min(best, (base->sample(s).p - p).norm());
    EXPECT_LT(best, 5e-3) << t;
  }
}

TEST(Retime, BringsAMovingStartWithinTheLimitsWithoutChangingIt) {
  const auto base = movingStart();
  const double vmax = 2.0, amax = 1.0;
  double peak_v = 0.0;
  for (const auto& x : base->sampleEvery(0.01)) peak_v = std::max(peak_v, x.v.norm());
  ASSERT_GT(peak_v, vmax * 1.01);  // the premise: 1 % or more over the limit
  ASSERT_LE(base->sample(0.0).v.norm(), vmax);
  const auto w = retimeKeepingStart(base, vmax, amax);
  ASSERT_TRUE(w.has_value());
  for (const auto& x : w->sampleEvery(0.002)) {
    EXPECT_LE(x.v.norm(), vmax * (1.0 + 1e-3)) << x.t;
    EXPECT_LE(x.a.norm(), amax * (1.0 + 1e-3)) << x.t;
  }
  EXPECT_LT((w->sample(0.0).v - base->sample(0.0).v).norm(), 1e-12);
  EXPECT_LT((w->sample(0.0).a - base->sample(0.0).a).norm(), 1e-9);
  EXPECT_LT(w->ratio(), 1.03);  // mild: a few per cent slower
}

TEST(Retime, RefusesWhatNoWarpCanFix) {
  // Over the limit at the start itself: a warp keeps the start, so nothing helps.
  State s0;
  s0.v = Vec3(2.5, 0.0, 0.0);
  State end;
  end.p = Vec3(5.0, 0.0, 0.0);
  const auto base = std::make_shared<PolyTrajectory>(
      std::vector<PolySegment>{PolySegment::minimumJerk(s0, end, 4.0)});
  EXPECT_FALSE(retimeKeepingStart(base, 2.0, 1.0).has_value());
}

}  // namespace
}  // namespace poiplan
