// Nearest-neighbour queries over a set of points: a nanoflann k-d tree
// (KDTreeSingleIndexAdaptor, L2, leaf size 10) built once over the whole set.
//
// Thread safety: nearest() may run concurrently; build() needs exclusive access.
#pragma once

#include <cstdint>
#include <memory>

#include "poiplan/types.hpp"

namespace poiplan::map_common {

class PointKdTree {
 public:
  PointKdTree();
  ~PointKdTree();
  PointKdTree(const PointKdTree&) = delete;
  PointKdTree& operator=(const PointKdTree&) = delete;

  /// Replaces the points and rebuilds the tree (O(n log n)).
  void build(PointList points_W);
  void clear();
  bool empty() const { return points_.empty(); }
  std::size_t size() const { return points_.size(); }
  const PointList& points() const { return points_; }
  /// The nearest point to p: its index in points() and squared distance. False when empty.
  bool nearest(const Vec3& p_W, std::uint32_t* index, double* sq_distance) const;
  std::size_t memoryBytes() const;

 private:
  struct Tree;
  PointList points_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace poiplan::map_common
