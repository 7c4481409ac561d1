// The voxel grid the A* and JPS searchers walk: cells of the map's resolution over the map's
// bounds, each blocked when its centre is not free for search::ClearanceChecker
// (inflated-occupied, or closer than d_sear), with the answers cached for one search in the
// shared grid A*'s cell table (search::GridCells, grid_astar.hpp: a state byte and a node slot
// per cell, forgotten by a generation count).
#pragma once

#include <cstdint>
#include <vector>

#include "poiplan/search_common/clearance.hpp"
#include "poiplan/search_common/grid_astar.hpp"

namespace poiplan::grid_search {

using Directions = search::GridDirections;

/// Thread safety: none; one search at a time.
class SearchGrid {
 public:
  static constexpr std::uint8_t kBlocked = search::GridCells::kBlocked,
                                kInBand = search::GridCells::kInBand;

  /// Sizes `cells` to the map and starts a new generation in it; this grid answers through it
  /// until the next reset.
  void reset(const search::ClearanceChecker& checker, search::GridCells& cells);

  bool inside(const Vec3i& c) const { return cells_->inside(c); }
  std::int64_t linear(const Vec3i& c) const { return cells_->linear(c); }
  Vec3i cellOf(const Vec3& p) const;
  Vec3 centre(const Vec3i& c) const {
    return origin_ + (c.cast<double>() + Vec3::Constant(0.5)) * resolution_;
  }
  double resolution() const { return resolution_; }
  const Vec3i& dims() const { return cells_->dims(); }
  /// Not on the grid's outer layer: all 26 neighbours are inside.
  bool interior(const Vec3i& c) const { return cells_->interior(c); }

  /// The flags (kBlocked | kInBand) of cell c: what the cell table stores for it.
  std::uint8_t evaluate(const Vec3i& c) const;
  /// The current state of inside cell c (linear index `lin`), evaluated if stale.
  std::uint8_t stateOf(std::int64_t lin, const Vec3i& c) {
    return cells_->stateOf(lin, c, [this](const Vec3i& x) { return evaluate(x); });
  }
  /// Outside the grid, or the centre is not free. Cached.
  bool blocked(const Vec3i& c) {
    if (!inside(c)) return true;
    return (stateOf(linear(c), c) & kBlocked) != 0;
  }
  /// blocked() of the neighbour d of an interior cell c with linear index `lin`.
  bool neighbourBlocked(std::int64_t lin, const Vec3i& c, int d) {
    return (stateOf(lin + cells_->delta(d), c + Directions::get().offset[d]) & kBlocked) != 0;
  }
  /// surelyOpen(c) for an inside cell c whose current state is s.
  bool surelyOpenState(const Vec3i& c, std::uint8_t s) const {
    return open_test_ && interior(c) && (s & (kInBand | kBlocked)) == 0;
  }
  /// The centre lies inside the map's distance band (its closest obstacle is a POI candidate).
  /// Known exactly for cells that are not blocked by the bounds or the inflated occupancy
  /// (those are blocked without a distance read) and for the cells passed to evaluateFully().
  bool inBand(const Vec3i& c) { return inside(c) && (stateOf(linear(c), c) & kInBand) != 0; }
  /// True only when all 26 neighbours of c are certainly free: c is not next to the grid's
  /// border and lies beyond the band, so every neighbour centre is farther than
  /// d_map - sqrt(3) r >= d_sear from obstacles (distance is 1-Lipschitz), assuming the map's
  /// inflation radius is below that too. Lets JPS skip its forced-neighbour test in open space.
  bool surelyOpen(const Vec3i& c) {
    if (!open_test_ || !interior(c)) return false;
    return (stateOf(linear(c), c) & (kInBand | kBlocked)) == 0;
  }
  /// Evaluates cell c now with its band membership even when it is inflated-occupied (the start
  /// and goal cells, which may be expanded although blocked).
  void evaluateFully(const Vec3i& c);

 private:
  const search::ClearanceChecker* checker_ = nullptr;
  search::GridCells* cells_ = nullptr;
  Vec3 origin_{Vec3::Zero()};
  double resolution_ = 0.1;
  double band_ = 0.0;    ///< the map's band width (isFree's in-band test)
  double d_sear_ = 0.0;  ///< the checker's (clamped) clearance
  bool open_test_ = false;  ///< surelyOpen() may answer true
};

}  // namespace poiplan::grid_search
