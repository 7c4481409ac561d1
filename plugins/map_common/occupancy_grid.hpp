// Log-odds occupancy on a dense voxel grid, shared by the three map plugins.
//
// Each voxel holds a 16-bit quantised log-odds value and one byte of flags,
// packed together: 3 bytes per voxel, and one cache line per voxel a ray visits. A voxel is unknown
// until it is first updated; then it is occupied while its log-odds exceeds logit(p_occupied), free
// otherwise. Beside the cells, half a byte per voxel of bit words (FrameBits) holds the current
// frame's per-voxel state and whether a voxel sits at the lower clamp, so that a ray's step
// through settled free space reads one word of that small array and no cell.
//
// insertFrame() raycasts every point of a frame from the sensor origin
// (raycast.hpp) with at most one update per voxel per frame: all hits are
// applied first, then the free space along the rays, skipping voxels already
// updated in this frame, so a voxel that any ray ends in is never cleared by
// another ray of the same frame. One ray is cast per distinct end voxel (the
// first point that lands in it; for a ray from beyond the grid, the voxel where
// it enters): points of a depth image crowd into the same far voxels, and their
// rays differ by less than a voxel there. A ray walked from its end toward the
// sensor stops after OccupancyConfig::merge_run voxels in a row that earlier rays
// of the frame traversed (it has merged into their path; OccupancyConfig::raycast =
// kMerge, the default), or walks on to the sensor (kExact). Stopping at the first
// such voxel (Fast-Planner's shortcut) leaves most of a wall standing behind a dense
// fan of parallel rays (docs/maps.md has the measurements).
//
// Every insert reports the voxels whose occupied state flipped
// (OccupancyChanges): that is all the distance layers need to update.
//
// Thread safety: const methods may run concurrently; inserts need exclusive access.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "poiplan/map.hpp"
#include "storage.hpp"
#include "voxel_grid.hpp"

namespace poiplan::map_common {

struct ClippedSegment;  // raycast.hpp

/// Sensor model and grid settings, in probabilities (as OctoMap's API; defaults as Fast-Planner's).
struct OccupancyConfig {
  double resolution = 0.1;  ///< [m] voxel edge
  double p_hit = 0.7;       ///< probability of occupancy after a hit, from 0.5
  double p_miss = 0.35;     ///< probability after a miss, from 0.5
  double clamp_min = 0.12;  ///< lower clamp: four hits turn a long-free voxel occupied again
  double clamp_max = 0.97;  ///< upper clamp: four misses clear a long-occupied voxel
  double p_occupied = 0.8;  ///< occupied above this: two hits from unknown
  double max_range = 10.0;  ///< [m] cap on a frame's own max_range
  /// How far insertFrame walks each ray of free space (docs/maps.md, "Raycasting").
  enum class Raycast {
    /// Every ray to the sensor: the union of the rays' Amanatides-Woo walks (the reference).
    kExact,
    /// A ray, walked from its end toward the sensor, stops after merge_run voxels in a row
    /// that earlier rays of the same frame traversed: it has joined their path, which goes on
    /// to the same sensor. Every voxel it updates gets the update the exact walk gives it; the
    /// voxels it leaves out are the price (measured in docs/maps.md).
    kMerge,
  };
  Raycast raycast = Raycast::kMerge;
  /// kMerge: the run of traversed voxels that ends a walk. 1 is the shortcut of Fast-Planner's
  /// and EGO-Planner's grid maps, which leaves walls standing behind a dense fan of nearly
  /// parallel rays (they touch an earlier ray's path and part again); a longer run asks that
  /// the ray has really merged.
  int merge_run = 8;
  /// The run that ends a walk: merge_run, or 0 (never) for kExact.
  int stopAfterTraversed() const { return raycast == Raycast::kExact ? 0 : merge_run; }
  /// A rolling map keeps a window of voxels centred on the sensor instead of the whole box
  /// given at reset (OccupancyMap: "Rolling window").
  bool rolling = false;
  double window_xy = 24.0;  ///< [m] the window's x and y extent when rolling
  double window_z = 0.0;    ///< [m] its z extent when rolling; 0: the whole box's height
  /// [m] the window re-centres on the sensor once the sensor is this far from its centre
  /// along an axis (at least one brick of 8 voxels is moved)
  double window_recentre = 2.0;

  /// @throw ConfigError naming the values that do not fit together and how to fix them.
  void validate() const;
};

/// Voxels whose occupied state flipped during inserts (each listed once per insert).
struct OccupancyChanges {
  std::vector<std::uint32_t> occupied;  ///< turned occupied
  std::vector<std::uint32_t> freed;     ///< were occupied, are not any more
  bool empty() const { return occupied.empty() && freed.empty(); }
  void clear() {
    occupied.clear();
    freed.clear();
  }
};

class OccupancyGrid {
 public:
  static constexpr std::size_t kBytesPerVoxel = 3;
  /// Log-odds are stored as round(l * kLogOddsScale) in 16 bits.
  static constexpr double kLogOddsScale = 1024.0;

  /// @throw ConfigError when the configuration is invalid.
  explicit OccupancyGrid(const OccupancyConfig& config);

  /// Allocates the grid over `bounds_W`, every voxel unknown.
  /// @throw ConfigError for an empty or too large box.
  void reset(const Box3& bounds_W);

  /// Raycasts one frame (see the file comment); appends flipped voxels to `changes`.
  void insertFrame(const SensorFrame& frame, OccupancyChanges* changes);
  /// Sets the voxels containing `points_W` to the upper clamp (a known scene); points
  /// outside the grid or not finite are skipped.
  void insertObstacles(const PointList& points_W, OccupancyChanges* changes);
  /// First half of moving the window by `shift` voxels: every voxel that leaves becomes
  /// unknown. The grid itself is unchanged (the layers clear their own storage of the same
  /// voxels). Returns how many of them were occupied.
  std::size_t clearLeaving(const Vec3i& shift);
  /// Second half: the window moves (VoxelGrid::shifted); staying voxels keep their state.
  void moveWindow(const Vec3i& shift) { grid_ = grid_.shifted(shift); }

  const VoxelGrid& grid() const { return grid_; }
  const OccupancyConfig& config() const { return config_; }
  Occupancy occupancy(const Vec3& p_W) const;
  Occupancy occupancyAt(std::uint32_t index) const;
  bool isOccupied(std::uint32_t index) const { return (cells_[index].flags & kOccupied) != 0; }
  /// Log-odds of a voxel (0 while unknown).
  double logOdds(std::uint32_t index) const { return cells_[index].log_odds / kLogOddsScale; }
  std::size_t occupiedCount() const { return occupied_count_; }
  /// What the last insertFrame did: rays cast, voxel steps walked, voxels given a miss.
  struct FrameStats {
    std::size_t rays = 0, steps = 0, misses = 0;
  };
  const FrameStats& lastFrame() const { return last_frame_; }
  std::size_t memoryBytes() const;

 private:
  enum Flag : std::uint8_t {
    kObserved = 1,
    kOccupied = 2,
  };
  /// Per-voxel state of 64 consecutive voxel indices, one bit per voxel in each word, kept out
  /// of the cells (half a byte per voxel): a step of the walk reads one word of this small
  /// array, and reads a cell of the large one only when the voxel's log-odds change.
  struct FrameBits {
    std::uint64_t miss = 0;  ///< updated as a miss in the current frame
    std::uint64_t hit = 0;   ///< updated as a hit in the current frame
    std::uint64_t ray = 0;   ///< a ray ending in this voxel was cast in the current frame
    /// The voxel's log-odds are at the lower clamp (it is observed and free), so a miss leaves
    /// it as it is. Kept across frames (the three above are cleared at the frame's end);
    /// every write of a cell's log-odds keeps it (setState, castFreeSpace, clearLeaving).
    std::uint64_t at_min = 0;
    bool any() const { return (miss | hit | ray) != 0; }
  };
  static std::uint64_t frameBit(std::uint32_t index) { return std::uint64_t(1) << (index & 63); }
  /// The frame word of `index`, listed for clearing when it is about to get its first bit.
  FrameBits& frameWord(std::uint32_t index) {
    FrameBits& w = frame_[index >> 6];
    if (!w.any()) frame_words_.push_back(index >> 6);
    return w;
  }
  void update(std::uint32_t index, int delta, OccupancyChanges* changes);
  /// Walks one ray of free space of insertFrame (from its end to the sensor).
  template <bool kWraps>
  void castFreeSpace(const ClippedSegment& s, FrameStats* stats, OccupancyChanges* changes);
  void setState(std::uint32_t index, int log_odds, OccupancyChanges* changes);
  void setAtMin(std::uint32_t index, bool at_min) {
    std::uint64_t& w = frame_[index >> 6].at_min;
    w = at_min ? (w | frameBit(index)) : (w & ~frameBit(index));
  }

  OccupancyConfig config_;
  VoxelGrid grid_;
  int hit_ = 0, miss_ = 0, min_ = 0, max_ = 0, occupied_above_ = 0;  ///< quantised log-odds
  struct __attribute__((packed)) Cell {
    std::int16_t log_odds = 0;  ///< quantised, kLogOddsScale per unit
    std::uint8_t flags = 0;
  };
  static_assert(sizeof(Cell) == kBytesPerVoxel);
  VoxelVector<Cell> cells_;
  std::size_t occupied_count_ = 0;
  VoxelVector<FrameBits> frame_;  ///< one per 64 voxel indices; only at_min is set between frames
  std::vector<std::uint32_t> frame_words_;  ///< entries of frame_ with a bit set, to clear them
  FrameStats last_frame_;
  /// insertFrame(): per point, its end voxel and whether it is a hit (endVoxels() in the .cpp)
  std::vector<std::uint32_t> end_codes_;
  PointList ray_ends_;      ///< the frame's rays, one per end voxel (kept for the allocation)
  PointList outside_ends_;  ///< the frame's rays from beyond the grid, the sensor outside it
  /// With the sensor inside the grid: the points that end beyond it (their end codes hold
  /// the voxel where they enter), then one ray per entry voxel.
  std::vector<std::uint32_t> entry_points_;
  PointList entry_ends_;
};

}  // namespace poiplan::map_common
