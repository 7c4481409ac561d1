#include "point_kdtree.hpp"

#include <nanoflann.hpp>

namespace poiplan::map_common {

namespace {
/// The dataset concept nanoflann's adaptor needs, over a PointList.
struct PointListAdaptor {
  const PointList* points = nullptr;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::uint32_t i, std::size_t dim) const { return (*points)[i][int(dim)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointListAdaptor>,
                                        PointListAdaptor, 3, std::uint32_t>;
constexpr std::size_t kLeafSize = 10;
}  // namespace

struct PointKdTree::Tree {
  explicit Tree(const PointList* points)
      : adaptor{points}, index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {}
  PointListAdaptor adaptor;
  KdTree index;
};

PointKdTree::PointKdTree() = default;
PointKdTree::~PointKdTree() = default;

void PointKdTree::build(PointList points_W) {
  tree_.reset();
  points_ = std::move(points_W);
  if (!points_.empty()) tree_ = std::make_unique<Tree>(&points_);
}

void PointKdTree::clear() {
  tree_.reset();
  points_.clear();
}

bool PointKdTree::nearest(const Vec3& p_W, std::uint32_t* index, double* sq_distance) const {
  if (!tree_) return false;
  nanoflann::KNNResultSet<double, std::uint32_t> result(1);
  result.init(index, sq_distance);
  tree_->index.findNeighbors(result, p_W.data(), nanoflann::SearchParams());
  return result.size() == 1;
}

std::size_t PointKdTree::memoryBytes() const {
  // The tree's nodes and index permutation: about one node per leaf plus 4 bytes a point.
  const std::size_t n = points_.size();
  return points_.capacity() * sizeof(Vec3) + n * sizeof(std::uint32_t) +
         (n / kLeafSize + 1) * 2 * 64;
}

}  // namespace poiplan::map_common
