// The voxel grid the A* and JPS searchers walk: cells of the map's resolution
// over the map's bounds, each blocked when its centre is not free for
// search::ClearanceChecker (inflated-occupied, or closer than d_sear), with
// the answers cached for the duration of one search, and the search's node table (one index
// per cell, flat, forgotten by the same generation count).
#pragma once

#include <cstdint>
#include <vector>

#include "poiplan/search_common/clearance.hpp"

namespace poiplan::grid_search {

/// Offsets of the 26 neighbours, indexed 0..25 (dx, dy, dz in {-1, 0, 1}, not all 0).
struct Directions {
  Vec3i offset[26];
  double length[26];  ///< in cells: 1, sqrt 2 or sqrt 3
  int nonzero[26];    ///< how many components are non-zero
  /// The index of an offset, or -1 for (0, 0, 0) or out of range.
  static int indexOf(const Vec3i& d);
  static const Directions& get();
};

/// Thread safety: none; one search at a time.
class SearchGrid {
 public:
  /// Sizes the grid to the map and forgets every cached answer (cheaply, by a generation count).
  void reset(const search::ClearanceChecker& checker);

  bool inside(const Vec3i& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < dims_.x() && c.y() < dims_.y() &&
           c.z() < dims_.z();
  }
  std::int64_t linear(const Vec3i& c) const {
    return (static_cast<std::int64_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  }
  Vec3i cellOf(const Vec3& p) const;
  Vec3 centre(const Vec3i& c) const {
    return origin_ + (c.cast<double>() + Vec3::Constant(0.5)) * resolution_;
  }
  double resolution() const { return resolution_; }
  const Vec3i& dims() const { return dims_; }

  /// Outside the grid, or the centre is not free. Cached.
  bool blocked(const Vec3i& c) {
    if (!inside(c)) return true;
    return (lookup(c) & kBlocked) != 0;
  }
  /// Not on the grid's outer layer: all 26 neighbours are inside.
  bool interior(const Vec3i& c) const {
    return c.x() > 0 && c.y() > 0 && c.z() > 0 && c.x() < dims_.x() - 1 &&
           c.y() < dims_.y() - 1 && c.z() < dims_.z() - 1;
  }
  /// linear(c + Directions::get().offset[d]) - linear(c).
  std::int64_t delta(int d) const { return delta_[d]; }
  /// blocked(c) for an inside cell c whose linear index is `lin`.
  bool blockedAt(std::int64_t lin, const Vec3i& c) {
    return (lookupAt(lin, c) & kBlocked) != 0;
  }
  /// The search node of inside cell c (linear index `lin`) this search: a flat table over the
  /// grid, forgotten with the rest at reset(). `inserted` tells whether it was new (then -1).
  std::int32_t& nodeAt(std::int64_t lin, const Vec3i& c, bool* inserted) {
    std::uint8_t& s = lookupAt(lin, c);
    *inserted = (s & kHasNode) == 0;
    if (*inserted) {
      s |= kHasNode;
      node_[static_cast<std::size_t>(lin)] = -1;
    }
    return node_[static_cast<std::size_t>(lin)];
  }

  /// The state byte of inside cell `lin` as stored, perhaps stale (see current()).
  std::uint8_t rawState(std::int64_t lin) const { return state_[static_cast<std::size_t>(lin)]; }
  /// The stored state is this search's.
  bool current(std::uint8_t s) const { return (s >> kGenerationShift) == generation_; }
  /// Evaluates inside cell c (linear index `lin`), stores and returns its state.
  std::uint8_t evaluateAt(std::int64_t lin, const Vec3i& c) {
    return state_[static_cast<std::size_t>(lin)] = evaluate(c);
  }
  /// The current state of inside cell c (linear index `lin`), evaluated if stale.
  std::uint8_t stateOf(std::int64_t lin, const Vec3i& c) {
    const std::uint8_t s = rawState(lin);
    return current(s) ? s : evaluateAt(lin, c);
  }
  /// blocked() of the neighbour d of an interior cell c with linear index `lin`.
  bool neighbourBlocked(std::int64_t lin, const Vec3i& c, int d) {
    const std::int64_t n = lin + delta_[d];
    const std::uint8_t s = rawState(n);
    if (current(s)) return (s & kBlocked) != 0;
    return (evaluateAt(n, c + Directions::get().offset[d]) & kBlocked) != 0;
  }
  /// surelyOpen(c) for an inside cell c whose current state is s.
  bool surelyOpenState(const Vec3i& c, std::uint8_t s) const {
    return open_test_ && interior(c) && (s & (kInBand | kBlocked)) == 0;
  }
  /// The node slot of inside cell `lin`, whose current state has kHasNode.
  std::int32_t slotOf(std::int64_t lin) const { return node_[static_cast<std::size_t>(lin)]; }
  /// Gives inside cell `lin` (current state, no node yet) the node `slot`.
  void addNode(std::int64_t lin, std::int32_t slot) {
    state_[static_cast<std::size_t>(lin)] |= kHasNode;
    node_[static_cast<std::size_t>(lin)] = slot;
  }
  /// Marks inside cell `lin` (which has a node) closed, so that its state tells it.
  void close(std::int64_t lin) { state_[static_cast<std::size_t>(lin)] |= kClosed; }
  static constexpr std::uint8_t kBlocked = 1, kInBand = 2, kHasNode = 4, kClosed = 8;

  /// The centre lies inside the map's distance band (its closest obstacle is a POI candidate).
  /// Known exactly for cells that are not blocked by the bounds or the inflated occupancy
  /// (those are blocked without a distance read) and for the cells passed to evaluateFully().
  bool inBand(const Vec3i& c) { return inside(c) && (lookup(c) & kInBand) != 0; }
  /// True only when all 26 neighbours of c are certainly free: c is not next to the grid's
  /// border and lies beyond the band, so every neighbour centre is farther than
  /// d_map - sqrt(3) r >= d_sear from obstacles (distance is 1-Lipschitz), assuming the map's
  /// inflation radius is below that too. Lets JPS skip its forced-neighbour test in open space.
  bool surelyOpen(const Vec3i& c) {
    if (!open_test_ || c.x() < 1 || c.y() < 1 || c.z() < 1 || c.x() >= dims_.x() - 1 ||
        c.y() >= dims_.y() - 1 || c.z() >= dims_.z() - 1)
      return false;
    return (lookup(c) & (kInBand | kBlocked)) == 0;
  }

 private:
  static constexpr int kGenerationShift = 4;
  static constexpr std::uint8_t kGenerations = 15;  ///< 1..15 in the top four bits
  std::uint8_t& lookupAt(std::int64_t lin, const Vec3i& c) {
    std::uint8_t& s = state_[static_cast<std::size_t>(lin)];
    if ((s >> kGenerationShift) != generation_) s = evaluate(c);
    return s;
  }
  std::uint8_t lookup(const Vec3i& c) { return lookupAt(linear(c), c); }
  std::uint8_t evaluate(const Vec3i& c) const;

 public:
  /// Evaluates cell c now with its band membership even when it is inflated-occupied (the start
  /// and goal cells, which may be expanded although blocked).
  void evaluateFully(const Vec3i& c);

 private:

  const search::ClearanceChecker* checker_ = nullptr;
  Vec3 origin_{Vec3::Zero()};
  double resolution_ = 0.1;
  double band_ = 0.0;    ///< the map's band width (isFree's in-band test)
  double d_sear_ = 0.0;  ///< the checker's (clamped) clearance
  Vec3i dims_{Vec3i::Zero()};
  std::vector<std::uint8_t> state_;  ///< generation << 4 | kClosed | kHasNode | kInBand | kBlocked
  std::vector<std::int32_t> node_;   ///< valid where the state has kHasNode
  std::int64_t delta_[26] = {};
  std::uint8_t generation_ = 0;      ///< 1..kGenerations
  bool open_test_ = false;           ///< surelyOpen() may answer true
};

}  // namespace poiplan::grid_search
