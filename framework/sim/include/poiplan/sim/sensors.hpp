// Simulated range sensors for closed-loop flight (issue #8, the paper's §4.2):
// a pinhole depth camera (RealSense D455-like) and a 360-degree LiDAR (Livox
// MID-360-like), raycast against the ground-truth scene.
//
// RaycastWorld casts exact rays into a Scene:
//  - a scene with analytic primitives (every generated scene) is cast against
//    the solids themselves: cylinders in closed form (a quadratic for the side,
//    two planes for the caps), walls, plates and the ground as oriented boxes
//    (slabs), capsules as two balls and a cylinder (quadratics), ellipsoids as
//    the unit ball in their scaled frame, rings (solid tori) by sphere tracing
//    their exact Euclidean distance inside their bounding sphere, to within
//    kRingHitTolerance;
//  - a scene without primitives (a point-cloud file) is voxelised: every cell
//    of spacing scene.resolution, anchored at scene.bounds.min() (the layout of
//    Map::voxelCenter), that holds a point is a solid cube, and a 3-D DDA
//    (Amanatides and Woo 1987) finds the first cube the ray enters; the hit is
//    the entry point on its face.
//
// Sensor frame S (both sensors): x forward, y left, z up. A sensor's pose
// T_W_S maps S into the world.
//
// A SensorFrame holds one end point per ray: the hit for a ray that hits
// within the range, and for a ray that does not, the point at
// kMissRangeFactor * max_range along it. The maps treat a point farther than
// the frame's max_range as a miss at max_range (map.hpp), so those rays clear
// the space up to the range and mark nothing occupied. (A point exactly at
// max_range would count as a hit.)
//
// Thread safety: a RaycastWorld is immutable after construction (concurrent
// casts are fine); a SimulatedSensor is used by one thread at a time (noise
// and scan pattern advance with each capture).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "poiplan/map.hpp"
#include "poiplan/sim/scene.hpp"
#include "poiplan/types.hpp"

namespace poiplan::sim {

/// A ray that hits nothing ends this far beyond the range, as a fraction of it.
inline constexpr double kMissRangeFactor = 1.01;
/// Sphere tracing of a ring stops this close to its surface [m].
inline constexpr double kRingHitTolerance = 1e-6;

/// Exact ray casting into a scene (see the file comment for the two ways).
class RaycastWorld {
 public:
  /// Copies the primitives, or voxelises the points when the scene has none.
  /// @throw ConfigError when the scene's resolution is not positive or the voxel set
  /// would exceed 2^31 cells.
  explicit RaycastWorld(const Scene& scene);
  ~RaycastWorld();
  RaycastWorld(RaycastWorld&&) noexcept;
  RaycastWorld& operator=(RaycastWorld&&) noexcept;
  RaycastWorld(const RaycastWorld&) = delete;
  RaycastWorld& operator=(const RaycastWorld&) = delete;

  /// True when the rays meet the analytic primitives, false when the voxelised points.
  bool usesPrimitives() const;
  /// Range along the unit direction `dir_W` from `origin_W` to the first surface, when it
  /// is at most `max_range`; a ray starting inside a solid hits at 0.
  std::optional<double> cast(const Vec3& origin_W, const Vec3& dir_W, double max_range) const;
  /// cast() for many unit directions from one origin; ranges[i] is infinity for no hit.
  /// Primitives out of reach of the origin are culled once for all rays.
  void castAll(const Vec3& origin_W, const PointList& dirs_W, double max_range,
               std::vector<double>* ranges) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

enum class SensorKind { kDepthCamera, kLidar };
const char* toString(SensorKind kind);

/// Range noise, added along the ray: standard deviation stddev + quadratic * range^2
/// (constant for a LiDAR; growing with the square of the range for a stereo camera).
struct RangeNoise {
  double stddev = 0.0;     ///< [m]
  double quadratic = 0.0;  ///< [1/m]
  bool enabled() const { return stddev > 0.0 || quadratic > 0.0; }
};

/// A pinhole depth camera; defaults of an Intel RealSense D455 at a low resolution.
struct DepthCameraConfig {
  double fov_horizontal_deg = 87.0;
  double fov_vertical_deg = 58.0;
  int width = 160;   ///< [px]
  int height = 120;  ///< [px]
  /// [m] Euclidean range along each pixel's ray (the maps' max_range model), not z-depth.
  double max_range = 5.0;
  RangeNoise noise;
};

/// A LiDAR scanning a grid of azimuths and elevations; defaults of a Livox MID-360
/// (360 degrees around, -7 to 52 degrees up).
struct LidarConfig {
  double fov_horizontal_deg = 360.0;
  double elevation_min_deg = -7.0;
  double elevation_max_deg = 52.0;
  int rays_horizontal = 360;
  int rays_vertical = 32;
  double max_range = 10.0;  ///< [m]
  RangeNoise noise;
  /// Shift the grid by a fraction of its spacing each frame (a low-discrepancy
  /// sequence), so that successive frames fill the gaps as the MID-360's
  /// non-repetitive scan does.
  bool shift_pattern = true;
};

/// One capture.
struct SensorScan {
  SensorFrame frame;           ///< what Map::insertFrame takes (see the file comment)
  PointList directions_W;      ///< unit ray directions, one per frame point
  std::vector<double> ranges;  ///< measured range per ray; infinity where nothing was hit
  std::size_t hits = 0;        ///< rays with a hit
  double cast_ms = 0.0;        ///< wall-clock time of the raycasting
};

/// A simulated sensor: fixed ray directions in S, a range, a noise model.
class SimulatedSensor {
 public:
  /// @throw ConfigError naming the bad value (field of view, ray counts, range, noise).
  static SimulatedSensor depthCamera(const DepthCameraConfig& config, std::uint64_t seed = 1);
  static SimulatedSensor lidar(const LidarConfig& config, std::uint64_t seed = 1);

  SensorKind kind() const { return kind_; }
  double maxRange() const { return max_range_; }
  std::size_t rayCount() const { return directions_S_.size(); }
  /// The ray directions in S of capture number `index` (0-based): the LiDAR's shift, if any.
  PointList directionsS(std::size_t index) const;
  /// One line for logs and titles: "depth camera 87 x 58 deg, 160 x 120 px, 5 m".
  const std::string& description() const { return description_; }

  /// Casts every ray from the pose into `world`; the next capture uses the next
  /// pattern shift and noise draws.
  SensorScan capture(const RaycastWorld& world, const Eigen::Isometry3d& T_W_S);
  /// Captures taken so far.
  std::size_t captures() const { return captures_; }

 private:
  SimulatedSensor() = default;
  SensorKind kind_ = SensorKind::kDepthCamera;
  PointList directions_S_;
  double max_range_ = 5.0;
  RangeNoise noise_;
  // LiDAR grid, for the per-frame shift (radians).
  bool shift_ = false;
  double azimuth0_ = 0.0, azimuth_step_ = 0.0, elevation0_ = 0.0, elevation_step_ = 0.0;
  int rays_h_ = 0, rays_v_ = 0;
  std::string description_;
  std::mt19937_64 engine_;
  std::size_t captures_ = 0;
};

/// The sensor pose of a vehicle at p_W with heading `yaw` (about z, from x), level.
Eigen::Isometry3d sensorPose(const Vec3& p_W, double yaw);

}  // namespace poiplan::sim
