// Scenes to plan in (paper §4.1, Fig. 3): generated forests and buildings
// (and, to measure generalisation, tilted poles and boulders with wires and
// plates, and 3-D structure: a hall of walls with windows between a floor and a
// ceiling, a canopy of trunks with horizontal branches), or a point-cloud file,
// and random start/goal queries in them.
//
// A generated scene is a deterministic function of its options: the same
// seed gives the same cloud on every platform (std::mt19937_64, whose output
// the standard fixes, and our own uniform draws; the standard distributions
// are implementation-defined). Extents are centred on the origin in x and y,
// z from 0 to size.z.
//
// Sampling (docs/scenes.md): obstacles are *solid*. The scene's points are
// the centres of the cells of a lattice of spacing `resolution` anchored at
// the scene's lower corner (centres at bounds.min + (i + 0.5) * resolution,
// the layout of Map::voxelCenter) that lie inside an obstacle. So a map at the same resolution over the same bounds marks
// exactly these voxels occupied, and the ground-truth distance to the points
// is the paper's d_O, the distance to the centres of occupied voxels (Eq. 4).
//
// Shapes: see Cylinder, Ring, Wall, Capsule, Ellipsoid, Plate. Counts: obstacleCounts().
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "poiplan/params.hpp"
#include "poiplan/types.hpp"

namespace poiplan::sim {

class GroundTruth;

enum class Density { kLow, kMedium, kHigh };
const char* toString(Density density);
/// @throw ConfigError unless `text` is low, medium or high.
Density parseDensity(const std::string& text);

/// A vertical solid cylinder from z_min to z_max around the axis through (x, y).
struct Cylinder {
  Vec3 axis{Vec3::Zero()};  ///< a point on the axis; only x and y are used
  double radius = 0.3;      ///< [m]
  double z_min = 0.0, z_max = 5.0;
  /// Distance from p to the solid [m]; 0 inside.
  double distance(const Vec3& p) const;
};

/// A solid torus standing vertically: the circle of `radius` around `centre`
/// in the vertical plane through the horizontal direction (cos yaw, sin yaw, 0),
/// thickened by `tube` (the tube's radius).
struct Ring {
  Vec3 centre{Vec3::Zero()};
  double yaw = 0.0;     ///< [rad]
  double radius = 0.8;  ///< [m] major radius
  double tube = 0.1;    ///< [m] minor radius
  double distance(const Vec3& p) const;
};

/// A solid wall: a box standing on z = base.z, `length` along (cos yaw, sin yaw, 0),
/// `thickness` across it, `height` up.
struct Wall {
  Vec3 base{Vec3::Zero()};  ///< centre of the wall's footprint
  double yaw = 0.0;         ///< [rad]
  double length = 5.0, thickness = 0.3, height = 4.0;  ///< [m]
  double distance(const Vec3& p) const;
};

/// A solid capsule: the points within `radius` of the segment from a to b
/// (a tilted pole, or one piece of a hanging wire).
struct Capsule {
  Vec3 a{Vec3::Zero()}, b{Vec3::UnitZ()};  ///< the segment's ends
  double radius = 0.2;                     ///< [m]
  double distance(const Vec3& p) const;
};

/// A solid ellipsoid (a boulder): semi-axes radii.x() along (cos yaw, sin yaw, 0),
/// radii.y() across it, radii.z() up.
struct Ellipsoid {
  Vec3 centre{Vec3::Zero()};
  double yaw = 0.0;                 ///< [rad]
  Vec3 radii{Vec3::Constant(1.0)};  ///< [m], all > 0
  /// Exactly the test distance(p) == 0 makes, without solving for the distance.
  bool contains(const Vec3& p) const;
  /// Euclidean distance to the solid; outside, Newton's method on the (convex)
  /// equation of the nearest surface point, converged to rounding.
  double distance(const Vec3& p) const;
};

/// A solid box of any orientation: a plate, an overhang, the ground slab.
struct Plate {
  Vec3 centre{Vec3::Zero()};
  Eigen::Matrix3d R_W_P{Eigen::Matrix3d::Identity()};  ///< rotation; columns: the box's axes in W
  Vec3 half{0.5, 0.5, 0.05};                           ///< [m] half extents along those axes
  double distance(const Vec3& p) const;
};

/// How many obstacles of each kind a generator places. A wire is one span: two
/// posts (cylinders) and the capsules of its sagging line.
struct ObstacleCounts {
  std::size_t cylinders = 0, rings = 0, walls = 0;
  std::size_t poles = 0, boulders = 0, wires = 0, plates = 0;
  /// hall: walls from floor to ceiling across the hall, each with windows (made of plates);
  /// canopy: trunks that carry horizontal branches (the scene lists them as cylinders, their
  /// branches as capsules).
  std::size_t hall_walls = 0, branched_trunks = 0;
};
/// Forest: 40/30, 80/60, 120/90 cylinders/rings per 40 m x 40 m (paper §4.1);
/// buildings: 20, 40, 60 walls; trees: 80, 160, 240 cylinders; poles: 60, 120,
/// 180 poles; boulders: 20/8/10, 40/16/20, 60/24/30 boulders/wires/plates; all
/// per 40 m x 40 m, scaled with the footprint area size.x * size.y / 1600 m^2
/// and rounded; pillars: 9 cylinders; empty: none. hall: 3, 5, 7 walls per 40 m of
/// size.x (scaled with size.x / 40 m, at least 1); canopy: 15, 30, 45 branched trunks per
/// 40 m x 40 m.
/// @throw ConfigError for an unknown generator.
ObstacleCounts obstacleCounts(const std::string& generator, Density density, const Vec3& size);

/// What to generate.
struct SceneOptions {
  /// forest, buildings, pillars, trees, poles, boulders, hall, canopy, empty
  std::string generator = "forest";
  Density density = Density::kMedium;
  Vec3 size{40.0, 40.0, 5.0};        ///< [m]
  std::uint64_t seed = 7;
  double resolution = 0.1;           ///< [m] lattice spacing of the points
  /// No obstacle comes closer than keep_out_radius to any of these points
  /// (an obstacle that would is drawn again). makeScene() puts the configured
  /// start and goal here so the default query is never blocked.
  PointList keep_out;
  double keep_out_radius = 1.0;      ///< [m]
};

/// A scene: its points, extent, and (for generated scenes) the obstacles it was sampled from.
struct Scene {
  std::string description;  ///< one line, for logs and picture titles
  Box3 bounds;              ///< where to build the map
  double resolution = 0.1;  ///< [m] spacing of the points (generated) or the configured one (file)
  PointList points;         ///< obstacle points in the world frame
  std::vector<Cylinder> cylinders;
  std::vector<Ring> rings;
  std::vector<Wall> walls;
  std::vector<Capsule> capsules;      ///< poles; or wire segments, eight per wire in order
  std::vector<Ellipsoid> ellipsoids;  ///< boulders
  std::vector<Plate> plates;
  std::optional<Plate> ground;        ///< the ground slab over the footprint (poles, boulders, hall, canopy)
  /// Free boxes through an obstacle (a hall's windows): no obstacle reaches into them.
  std::vector<Plate> openings;
  /// Obstacles the generator could not place clear of the keep-out points (warned).
  std::size_t unplaced = 0;

  /// Distance to the nearest obstacle solid [m] (infinity without primitives).
  double primitiveDistance(const Vec3& p) const;
  bool hasPrimitives() const {
    return !cylinders.empty() || !rings.empty() || !walls.empty() || !capsules.empty() ||
           !ellipsoids.empty() || !plates.empty() || ground.has_value();
  }
};

/// Generates a scene. @throw ConfigError for bad options (unknown generator,
/// non-positive size or resolution, a lattice too large to sample).
Scene generateScene(const SceneOptions& options);

/// Loads a point-cloud file as a scene: bounds = `bounds` when given, else the points'
/// bounding box grown by `margin` (points outside the bounds stay in the scene; the map
/// ignores them). @throw FileError (see pointcloud_io.hpp), also when no finite point remains.
Scene loadSceneFile(const std::string& path, double resolution, double margin,
                    const std::optional<Box3>& bounds = std::nullopt);
/// The explicit bounds of a file scene (scene.bounds_min, scene.bounds_max), or nothing when
/// both are [0, 0, 0] (the default: the cloud's box grown by scene.margin).
/// @throw ConfigError "= ... " naming the axis where bounds_max is not above bounds_min.
std::optional<Box3> sceneFileBounds(const ParamSet& scene);

/// The configuration's `scene` section: a generated scene (`generate`) or a point-cloud file.
/// Its schema (sceneSchema()) is a ParamTable over these members: each key's name, range, unit
/// and meaning are stated once, its default is the member's.
struct SceneSection {
  SceneOptions generate;  ///< generator, density, size, seed, resolution (keep_out: the query's)
  std::string file;       ///< a point cloud instead of a generated scene ("" : generate)
  double margin = 1.0;    ///< [m] file scenes: the map is the cloud's box grown by this
  /// [m] File scenes: the map's corners; both zero: the cloud's box grown by margin.
  Vec3 bounds_min{Vec3::Zero()}, bounds_max{Vec3::Zero()};

  /// @throw ConfigError (as sceneFileBounds) for corners that do not make a box.
  static SceneSection fromParams(const ParamSet& scene);
  /// The explicit bounds of a file scene, or nothing when both corners are zero.
  /// @throw ConfigError "= ... " naming the axis where bounds_max is not above bounds_min.
  std::optional<Box3> fileBounds() const;
};

/// The configuration's `scene` section (registered by the experiments library).
const ParamSchema& sceneSchema();
/// The configuration's `query` section.
const ParamSchema& querySchema();

/// Options from the configuration's `scene` section; keep-out points are the
/// `query` start and goal unless query.random_pairs > 0.
SceneOptions sceneOptions(const ParamSet& scene, const ParamSet& query);
/// The configured scene: loads scene.file when it is set, generates otherwise.
/// @throw FileError, ConfigError.
Scene makeScene(const ParamSet& scene, const ParamSet& query);
/// The box makeScene() would give, without generating the scene: a generated scene's is its
/// size (centred on the origin in x and y, z from 0); a file scene's its corners, or the cloud's
/// box grown by margin (the cloud is read for that). For a host that maps from its own sensor
/// (the ROS node). @throw FileError, ConfigError.
Box3 sceneBounds(const ParamSet& scene);

/// A start and goal position (both at rest).
struct QueryPair {
  Vec3 start{Vec3::Zero()};
  Vec3 goal{Vec3::Zero()};
};

/// How random query pairs are drawn.
struct QueryOptions {
  std::size_t count = 1;
  double distance = 10.0;       ///< [m] exact Euclidean separation of start and goal
  double min_clearance = 0.5;   ///< [m] least true clearance of start and goal
  std::uint64_t seed = 1;
  /// Heights [m] above the scene's bottom (bounds.min.z) where starts and goals
  /// are drawn, uniformly; clipped into the bounds.
  double height_min = 1.0, height_max = 2.0;
  std::size_t max_attempts = 200000;  ///< draws per pair before giving up
};
/// Options from the configuration's `query` section (random_pairs, distance, min_clearance, seed).
QueryOptions queryOptions(const ParamSet& query);

/// The configuration's `query` section: one start and goal, or random pairs (`pairs`).
struct QuerySection {
  Vec3 start{-18.0, 0.0, 1.5};  ///< [m] at rest
  Vec3 goal{18.0, 0.0, 1.5};    ///< [m] at rest
  std::int64_t random_pairs = 0;  ///< > 0: this many random pairs instead of start and goal
  QueryOptions pairs;             ///< distance, min_clearance, seed (count from random_pairs)

  static QuerySection fromParams(const ParamSet& query);
  bool randomPairs() const { return random_pairs > 0; }
};

/// Draws `count` pairs: start uniform in the bounds (x, y at least min_clearance
/// inside them, z in the height band), goal at exactly `distance` from it in a
/// uniform direction, both with clearance >= min_clearance against `truth`
/// (and against the primitives of a generated scene). Deterministic in the seed.
/// @throw InputError when a pair cannot be found within max_attempts draws.
std::vector<QueryPair> sampleQueryPairs(const Scene& scene, const GroundTruth& truth,
                                        const QueryOptions& options);

}  // namespace poiplan::sim
