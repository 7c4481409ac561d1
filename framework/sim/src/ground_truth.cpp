#include "poiplan/sim/ground_truth.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "poiplan/map.hpp"

namespace poiplan::sim {


namespace {
/// nanoflann's dataset concept over a PointList.
struct PointListAdaptor {
  const PointList* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*points)[i][static_cast<int>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;  // let nanoflann compute it
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, PointListAdaptor, double, std::size_t>, PointListAdaptor, 3,
    std::size_t>;
}  // namespace

struct GroundTruth::Tree {
  explicit Tree(const PointList* points)
      : adaptor{points}, index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}
  PointListAdaptor adaptor;
  KdTree index;
};

GroundTruth::GroundTruth(PointList points) : points_(std::move(points)) {
  if (!points_.empty()) tree_ = std::make_unique<Tree>(&points_);
}
GroundTruth::~GroundTruth() = default;
// Moving a std::vector keeps its heap buffer, so the tree's pointer to
// points_ must follow: the Tree holds a pointer to the vector object, which
// we re-point after the move.
GroundTruth::GroundTruth(GroundTruth&& other) noexcept
    : points_(std::move(other.points_)), tree_(std::move(other.tree_)) {
  if (tree_) tree_->adaptor.points = &points_;
}
GroundTruth& GroundTruth::operator=(GroundTruth&& other) noexcept {
  points_ = std::move(other.points_);
  tree_ = std::move(other.tree_);
  if (tree_) tree_->adaptor.points = &points_;
  return *this;
}

NearestObstacle GroundTruth::nearest(const Vec3& p) const {
  NearestObstacle r;
  if (!tree_) {
    r.distance = std::numeric_limits<double>::infinity();
    return r;
  }
  std::size_t index = 0;
  double d2 = 0.0;
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &d2);
  tree_->index.findNeighbors(result, p.data(), nanoflann::SearchParams());
  r.index = index;
  r.point = points_[index];
  const Vec3 diff = p - r.point;
  r.distance = diff.norm();  // recomputed: nanoflann's squared sum may differ in the last bit
  if (r.distance > 0.0) r.gradient = diff / r.distance;
  return r;
}

double distanceError(double d_hat, double d) { return std::fabs(d_hat - d); }

std::optional<double> gradientError(const Vec3& g_hat, const Vec3& g) {
  const double n = g_hat.norm() * g.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return std::nullopt;
  // Clamp: rounding can put the cosine a hair outside [-1, 1].
  return 1.0 - std::clamp(g_hat.dot(g) / n, -1.0, 1.0);
}

FieldError fieldError(const MapQueries& map, const GroundTruth& truth, const Vec3& p) {
  FieldError e;
  const DistanceResult est = map.distance(p);
  if (!est.valid) return e;
  const NearestObstacle t = truth.nearest(p);
  e.e_d = distanceError(est.distance, t.distance);
  e.e_g = gradientError(est.gradient, t.gradient);
  return e;
}

}  // namespace poiplan::sim
