#include <gtest/gtest.h>

#include <random>

#include "poiplan/trajectory.hpp"

using namespace poiplan;

namespace {
// Central finite difference of f at t.
template <class F>
Vec3 derivative(F f, double t, double h = 1e-5) {
  return (f(t + h) - f(t - h)) / (2 * h);
}
}  // namespace

TEST(PolySegment, ConstantJerkMatchesEquation7) {
  const State s0{Vec3(1, 2, 3), Vec3(0.5, -1, 0), Vec3(0.2, 0, -0.3)};
  const Vec3 j(1, -2, 0.5);
  const double T = 0.8;
  const auto seg = PolySegment::constantJerk(s0, j, T);
  const auto e = seg.sample(T);
  EXPECT_TRUE(e.p.isApprox(s0.p + s0.v * T + 0.5 * s0.a * T * T + j * T * T * T / 6.0));
  EXPECT_TRUE(e.v.isApprox(s0.v + s0.a * T + 0.5 * j * T * T));
  EXPECT_TRUE(e.a.isApprox(s0.a + j * T));
  EXPECT_TRUE(e.j.isApprox(j));
}

TEST(PolySegment, MinimumJerkHitsBothBoundaryStates) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 20; ++trial) {
    const State a{Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng))};
    const State b{Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng))};
    const double T = 0.5 + std::abs(u(rng));
    const auto seg = PolySegment::minimumJerk(a, b, T);
    const auto s0 = seg.sample(0), s1 = seg.sample(T);
    EXPECT_LT((s0.p - a.p).norm(), 1e-9);
    EXPECT_LT((s0.v - a.v).norm(), 1e-9);
    EXPECT_LT((s0.a - a.a).norm(), 1e-9);
    EXPECT_LT((s1.p - b.p).norm(), 1e-8);
    EXPECT_LT((s1.v - b.v).norm(), 1e-8);
    EXPECT_LT((s1.a - b.a).norm(), 1e-8);
  }
}

TEST(PolyTrajectory, ChainsSegmentsContinuously) {
  const State s0{Vec3::Zero(), Vec3(1, 0, 0), Vec3::Zero()};
  PolyTrajectory traj;
  auto seg1 = PolySegment::constantJerk(s0, Vec3(0, 1, 0), 1.0);
  traj.append(seg1);
  const State mid = seg1.sample(1.0).state();
  traj.append(PolySegment::constantJerk(mid, Vec3(0, -1, 0), 0.5));
  EXPECT_DOUBLE_EQ(traj.duration(), 1.5);
  EXPECT_LT((traj.sample(1.0 - 1e-9).p - traj.sample(1.0 + 1e-9).p).norm(), 1e-6);
  EXPECT_LT((traj.sample(1.0 - 1e-9).v - traj.sample(1.0 + 1e-9).v).norm(), 1e-6);
  EXPECT_TRUE(traj.sample(-1).p.isApprox(s0.p));       // clamped
  EXPECT_TRUE(traj.sample(10).p.isApprox(traj.sample(1.5).p));
}

TEST(BSplineTrajectory, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3, 3);
  PointList q;
  for (int i = 0; i < 9; ++i) q.emplace_back(u(rng), u(rng), u(rng));
  const BSplineTrajectory b(q, 0.4);
  EXPECT_DOUBLE_EQ(b.duration(), 6 * 0.4);
  for (double t : {0.13, 0.9, 1.55, 2.2}) {
    const auto s = b.sample(t);
    EXPECT_LT((s.v - derivative([&](double x) { return b.sample(x).p; }, t)).norm(), 1e-6);
    EXPECT_LT((s.a - derivative([&](double x) { return b.sample(x).v; }, t)).norm(), 1e-5);
    EXPECT_LT((s.j - derivative([&](double x) { return b.sample(x).a; }, t)).norm(), 1e-4);
  }
}

TEST(BSplineTrajectory, DerivativeControlPointsBoundTheCurve) {
  // Convex hull property: |v(t)| <= max |V_i| for the velocity control points.
  PointList q{{0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {3, 3, 0}, {4, 3, 1}, {5, 2, 1}};
  const BSplineTrajectory b(q, 0.5);
  const auto V = b.velocityControlPoints();
  ASSERT_EQ(V.size(), q.size() - 1);
  EXPECT_TRUE(V[0].isApprox((q[1] - q[0]) / 0.5));
  double vmax = 0;
  for (const auto& v : V) vmax = std::max(vmax, v.norm());
  for (const auto& s : b.sampleEvery(0.01)) EXPECT_LE(s.v.norm(), vmax + 1e-9);
  EXPECT_EQ(b.jerkControlPoints().size(), q.size() - 3);
}

TEST(BSplineTrajectory, StartStateAndSampling) {
  PointList q{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const BSplineTrajectory b(q, 1.0);
  EXPECT_TRUE(b.startState().p.isApprox(Vec3::Zero()));
  EXPECT_LT(b.startState().v.norm(), 1e-12);
  const auto samples = b.sampleEvery(0.3);
  EXPECT_DOUBLE_EQ(samples.back().t, b.duration());
  EXPECT_NEAR(samples[1].t, 0.3, 1e-12);
  EXPECT_THROW(BSplineTrajectory({{0, 0, 0}}, 1.0), std::invalid_argument);
}

TEST(Trajectory, ArcLengthSamplingSpacing) {
  PolyTrajectory line;
  line.append(PolySegment::minimumJerk(State{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()},
                                       State{Vec3(10, 0, 0), Vec3::Zero(), Vec3::Zero()}, 5.0));
  const auto pts = line.samplePositionsByArcLength(0.1);
  EXPECT_NEAR(static_cast<double>(pts.size()), 101.0, 2.0);
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) EXPECT_NEAR((pts[i] - pts[i - 1]).norm(), 0.1, 0.01);
  EXPECT_TRUE(pts.back().isApprox(Vec3(10, 0, 0)));
}

TEST(Trajectory, ArcLengthSamplesOfACurveLieOnItAtTheirArcLength) {
  // A tight turn at speed (radius about 1 m) and a slow end: against a brute-force arc length
  // at 0.1 ms steps, every sample is on the curve (within 1 mm of its nearest dense point) and
  // ds of arc from the previous one (within 1 %).
  State a, b, c;
  a.v = Vec3(2.0, 0.0, 0.0);
  b.p = Vec3(2.0, 1.0, 0.3);
  b.v = Vec3(-0.5, 1.9, 0.0);
  c.p = Vec3(0.5, 2.5, 0.5);
  PolyTrajectory curve({PolySegment::minimumJerk(a, b, 1.6), PolySegment::minimumJerk(b, c, 2.5)});
  std::vector<double> arc{0.0};
  std::vector<Vec3> dense{curve.sample(0.0).p};
  for (double t = 1e-4; t <= curve.duration(); t += 1e-4) {
    dense.push_back(curve.sample(t).p);
    arc.push_back(arc.back() + (dense.back() - dense[dense.size() - 2]).norm());
  }
  for (const double ds : {0.05, 0.2, 0.5}) {
    const PointList pts = curve.samplePositionsByArcLength(ds);
    ASSERT_GE(pts.size(), 3u);
    std::size_t j = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      // Nearest dense point at or after the last one (the samples run forward).
      std::size_t best = j;
      for (std::size_t k = j; k < dense.size() && k < j + 200000; ++k)
        if ((dense[k] - pts[i]).norm() < (dense[best] - pts[i]).norm()) best = k;
      EXPECT_LT((dense[best] - pts[i]).norm(), 1e-3) << "ds " << ds << " sample " << i;
      if (i > 0 && i + 1 < pts.size())
        EXPECT_NEAR(arc[best] - arc[j], ds, 0.01 * ds + 2e-4) << "ds " << ds << " sample " << i;
      j = best;
    }
    EXPECT_NEAR(arc.back() / ds, static_cast<double>(pts.size() - 1), 1.0) << "ds " << ds;
  }
}

namespace {
/// A trajectory of no kind samplePositionsByArcLength() knows: it samples through sample().
class Forwarding final : public Trajectory {
 public:
  explicit Forwarding(const Trajectory& inner) : inner_(inner) {}
  double duration() const override { return inner_.duration(); }
  TrajectorySample sample(double t) const override { return inner_.sample(t); }

 private:
  const Trajectory& inner_;
};

void expectSameArcLengthSamples(const Trajectory& t, double ds) {
  const PointList fast = t.samplePositionsByArcLength(ds);
  const PointList plain = Forwarding(t).samplePositionsByArcLength(ds);
  ASSERT_EQ(fast.size(), plain.size()) << "ds " << ds;
  for (std::size_t i = 0; i < fast.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(fast[i][k], plain[i][k]) << "ds " << ds << " sample " << i;
    }
  }
}
}  // namespace

TEST(Trajectory, ArcLengthSamplesOfTheKnownKindsAreThoseOfSampleBitForBit) {
  // The position-only paths of PolyTrajectory and BSplineTrajectory against sample(t).p.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0), dur(0.2, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    PolyTrajectory poly;
    State s;
    for (int k = 0; k < 6; ++k) {
      State e;
      e.p = s.p + Vec3(u(rng), u(rng), 0.3 * u(rng));
      e.v = Vec3(u(rng), u(rng), 0.0);
      // Zero-length segments inside and at the end, which sample() skips back over.
      const double T = (k == 2 || (trial % 2 == 0 && k == 5)) ? 0.0 : dur(rng);
      poly.append(k % 2 ? PolySegment::minimumJerk(s, e, T)
                        : PolySegment::constantJerk(s, Vec3(u(rng), u(rng), u(rng)), T));
      s = poly.segments().back().sample(T).state();
    }
    PointList q;
    for (int k = 0; k < 9; ++k) q.push_back(Vec3(u(rng) + k, u(rng), u(rng)));
    const BSplineTrajectory spline(q, dur(rng));
    for (const double ds : {0.02, 0.05, 0.3}) {
      expectSameArcLengthSamples(poly, ds);
      expectSameArcLengthSamples(spline, ds);
    }
    // chordLength: the same sum over sample(t).p, bit for bit.
    for (const double max_dt : {0.01, 0.07, 10.0}) {
      for (const Trajectory* t : {static_cast<const Trajectory*>(&poly),
                                  static_cast<const Trajectory*>(&spline)}) {
        const double T = t->duration();
        const int n = std::max(1, static_cast<int>(std::ceil(T / max_dt)));
        double plain = 0.0;
        for (int k = 1; k <= n; ++k)
          plain += (t->sample(T * k / n).p - t->sample(T * (k - 1) / n).p).norm();
        EXPECT_EQ(t->chordLength(max_dt), plain) << "trial " << trial << " max_dt " << max_dt;
      }
    }
  }
}
