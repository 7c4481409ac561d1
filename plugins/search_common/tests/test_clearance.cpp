// The clearance check's segment tests against brute force: every sample read in order.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "poiplan/search_common/clearance.hpp"
#include "poiplan/search_common/poi_recorder.hpp"
#include "reference_map.hpp"

namespace poiplan::search {
namespace {

using test::ReferenceMap;

/// A map that forwards to another and counts the distance reads.
class CountingMap final : public MapQueries {
 public:
  explicit CountingMap(const MapQueries& inner) : inner_(inner) {}
  Occupancy occupancy(const Vec3& p) const override { return inner_.occupancy(p); }
  bool isInflatedOccupied(const Vec3& p) const override { return inner_.isInflatedOccupied(p); }
  DistanceResult distance(const Vec3& p) const override {
    ++reads;
    return inner_.distance(p);
  }
  std::optional<Vec3> closestObstacle(const Vec3& p) const override {
    return inner_.closestObstacle(p);
  }
  double resolution() const override { return inner_.resolution(); }
  Box3 bounds() const override { return inner_.bounds(); }
  double bandWidth() const override { return inner_.bandWidth(); }
  mutable long reads = 0;

 private:
  const MapQueries& inner_;
};

/// The verdicts of certified blocks (premise M, clearance.hpp) equal those of reading every
/// sample, over maps with and without inflation, several clearances (0 turns the distance test
/// off) and obstacles from sparse to a wall; and the certificate does save reads. Without the
/// slack of premise M (a certificate rho = dhat - d_sear) it fails 56 checks.
struct CertCase {
  double resolution, d_map, inflation, d_sear;
  int obstacles;
  double max_read_fraction;  ///< of a free straight segment's samples (what the scene allows)
};
class ClearanceCertificate : public ::testing::TestWithParam<CertCase> {};

TEST_P(ClearanceCertificate, SegmentVerdictsEqualReadingEverySampleInOrder) {
  const CertCase c = GetParam();
  ReferenceMap ref({c.resolution, c.d_map, c.inflation});
  ref.reset(Box3(Vec3(0, 0, 0), Vec3(4, 4, 2)));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointList obstacles;
  for (int i = 0; i < c.obstacles; ++i) obstacles.emplace_back(4 * u(rng), 4 * u(rng), 2 * u(rng));
  ref.insertObstacles(obstacles);
  ref.insertBox(Box3(Vec3(1.9, 0.5, 0.0), Vec3(2.1, 3.5, 2.0)));  // a wall most segments cross
  const CountingMap map(ref);
  const ClearanceChecker checker(map, c.d_sear);
  const double h = checker.spacing();
  int blocked = 0, free = 0;
  long samples_of_free = 0, reads_of_free = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 a(4 * u(rng), 4 * u(rng), 2 * u(rng));
    const Vec3 b = a + Vec3(u(rng) - 0.5, u(rng) - 0.5, 0.5 * (u(rng) - 0.5)) * 3.0;
    // Straight: the samples (b - a) i / n, i = 0..n, n = ceil(|b - a| / spacing).
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / h)));
    bool want = true;
    for (int i = 0; i <= n && want; ++i) want = checker.isFree(a + (static_cast<double>(i) / n) * (b - a));
    const long before = map.reads;
    EXPECT_EQ(checker.isSegmentFree(a, b), want) << a.transpose() << " -> " << b.transpose();
    if (want) {
      samples_of_free += n + 1;
      reads_of_free += map.reads - before;
    }
    // Polynomial: a constant-jerk piece from a moving state, samples uniform in time.
    const State s{a, Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 3.0, Vec3::Zero()};
    const PolySegment seg =
        PolySegment::constantJerk(s, Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 4.0, 0.8);
    const double vmax = 4.0;  // above |v| on the piece (it only sets the number of samples)
    const int m = std::max(1, static_cast<int>(std::ceil(vmax * seg.duration / h)));
    bool want_seg = true;
    for (int i = 0; i <= m && want_seg; ++i)
      want_seg = checker.isFree(seg.sample(seg.duration * static_cast<double>(i) / m).p);
    EXPECT_EQ(checker.isSegmentFree(seg, vmax), want_seg);
    // With a recorder the order is start to end: the same verdict.
    PoiRecorder rec(map);
    EXPECT_EQ(checker.isSegmentFree(seg, vmax, &rec), want_seg);
    (want ? free : blocked) += 1;
  }
  // Segments towards the wall's face (x = 1.9) that stop near d_sear from it: where a
  // certificate a little too generous would pass a sample that reads below d_sear.
  for (int k = 0; k < 4000; ++k) {
    const Vec3 b(1.9 - c.d_sear - c.resolution * (3 * u(rng) - 1), 0.8 + 2.4 * u(rng), 2 * u(rng));
    const Vec3 a = b - Vec3(0.3 + 1.5 * u(rng), u(rng) - 0.5, u(rng) - 0.5);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / h)));
    bool want = true;
    for (int i = 0; i <= n && want; ++i) want = checker.isFree(a + (static_cast<double>(i) / n) * (b - a));
    EXPECT_EQ(checker.isSegmentFree(a, b), want) << a.transpose() << " -> " << b.transpose();
    EXPECT_EQ(checker.isSegmentFree(b, a), want) << b.transpose() << " -> " << a.transpose();
  }
  EXPECT_GT(blocked, 300);  // both verdicts are exercised
  EXPECT_GT(free, 150);
  // Free straight segments are read at fewer samples than they have.
  EXPECT_LE(static_cast<double>(reads_of_free), c.max_read_fraction * samples_of_free)
      << reads_of_free << " of " << samples_of_free;
}

INSTANTIATE_TEST_SUITE_P(
    Maps, ClearanceCertificate,
    ::testing::Values(CertCase{0.1, 0.5, 0.2, 0.2, 40, 0.5},   // inflated as far as d_sear
                      CertCase{0.1, 0.5, 0.0, 0.2, 400, 0.97},  // dense: little to certify
                      CertCase{0.1, 0.5, 0.1, 0.0, 40, 0.0},    // no distance test, no reads
                      CertCase{0.1, 0.8, 0.1, 0.3, 40, 0.6},    // wider band
                      CertCase{0.05, 0.3, 0.05, 0.1, 80, 0.5},  // finer voxels
                      CertCase{0.1, 0.5, 0.1, 0.2, 4, 0.4}));   // mostly open

}  // namespace
}  // namespace poiplan::search
