#include "poiplan/scene.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "poiplan/error.hpp"
#include "poiplan/ground_truth.hpp"
#include "poiplan/params.hpp"
#include "poiplan/pointcloud_io.hpp"
#include "scene_random.hpp"

namespace poiplan {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kReferenceArea = 40.0 * 40.0;  // the paper's counts are per 40 m x 40 m
constexpr int kPlacementAttempts = 1000;        // draws per obstacle before giving up on it
constexpr double kMaxSampledVoxels = 5e7;       // bound on lattice cells visited (memory, time)

// Shape ranges (docs/scenes.md "Shapes").
constexpr double kCylinderRadiusMin = 0.1, kCylinderRadiusMax = 0.5;
constexpr double kRingRadiusMin = 0.5, kRingRadiusMax = 1.2;
constexpr double kRingTube = 0.1;
constexpr double kRingHeightMin = 1.0, kRingHeightMax = 3.0;
constexpr double kWallLengthMin = 2.0, kWallLengthMax = 10.0;
constexpr double kWallThicknessMin = 0.1, kWallThicknessMax = 0.6;
constexpr double kWallHeightMin = 3.0, kWallHeightMax = 5.0;
// The paper's onboard scenes (§4.2; docs/flight.md): nine thin pillars, and trees.
constexpr int kPillarRows = 3;                // pillars: a jittered 3 x 3 grid
constexpr double kPillarRadius = 0.1;         // 0.2 m in diameter
constexpr double kPillarJitter = 0.25;        // of the grid spacing, either way
constexpr double kTreeRadiusMin = 0.1, kTreeRadiusMax = 0.25;

/// Centres o + (i + 0.5) r of a lattice anchored at the scene's lower corner o
/// (where a Map's voxels start, Map::voxelCenter); collects the cells inside
/// obstacles as sorted, unique keys.
class Lattice {
 public:
  Lattice(const Box3& bounds, double r) : origin_(bounds.min()), r_(r) {
    for (int k = 0; k < 3; ++k) {
      const double extent = (bounds.max()[k] - origin_[k]) / r;
      n_[k] = std::max<long long>(0, static_cast<long long>(std::floor(extent - 0.5 + 1e-9)) + 1);
    }
  }

  /// Upper bound of the cells a box covers (for the size guard).
  double cellsIn(const Box3& box) const {
    double cells = 1.0;
    for (int k = 0; k < 3; ++k) {
      const auto [a, b] = range(box, k);
      cells *= static_cast<double>(std::max<long long>(0, b - a + 1));
    }
    return cells;
  }

  /// Adds every cell of `box` whose centre satisfies shape.distance(centre) <= 0.
  template <class Shape>
  void fill(const Box3& box, const Shape& shape) {
    const auto [x0, x1] = range(box, 0);
    const auto [y0, y1] = range(box, 1);
    const auto [z0, z1] = range(box, 2);
    for (long long i = x0; i <= x1; ++i)
      for (long long j = y0; j <= y1; ++j)
        for (long long k = z0; k <= z1; ++k)
          if (shape.distance(centre(i, j, k)) <= 0.0) keys_.push_back(key(i, j, k));
  }

  PointList points() {
    std::sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    PointList out;
    out.reserve(keys_.size());
    const auto ny = static_cast<std::uint64_t>(n_[1]), nz = static_cast<std::uint64_t>(n_[2]);
    for (const auto key : keys_)
      out.push_back(centre(static_cast<long long>(key / nz / ny),
                           static_cast<long long>(key / nz % ny), static_cast<long long>(key % nz)));
    return out;
  }

 private:
  /// Indices of the cells whose centres lie in box's extent along axis k (clipped to the lattice).
  std::pair<long long, long long> range(const Box3& box, int k) const {
    const auto a = static_cast<long long>(std::ceil((box.min()[k] - origin_[k]) / r_ - 0.5 - 1e-9));
    const auto b = static_cast<long long>(std::floor((box.max()[k] - origin_[k]) / r_ - 0.5 + 1e-9));
    return {std::max(a, 0LL), std::min(b, n_[k] - 1)};
  }
  Vec3 centre(long long i, long long j, long long k) const {
    return origin_ + Vec3(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5,
                          static_cast<double>(k) + 0.5) * r_;
  }
  std::uint64_t key(long long i, long long j, long long k) const {
    return (static_cast<std::uint64_t>(i) * static_cast<std::uint64_t>(n_[1]) +
            static_cast<std::uint64_t>(j)) * static_cast<std::uint64_t>(n_[2]) +
           static_cast<std::uint64_t>(k);
  }

  Vec3 origin_;
  double r_;
  long long n_[3];
  std::vector<std::uint64_t> keys_;
};

Box3 boundingBox(const Cylinder& c) {
  return Box3(Vec3(c.axis.x() - c.radius, c.axis.y() - c.radius, c.z_min),
              Vec3(c.axis.x() + c.radius, c.axis.y() + c.radius, c.z_max));
}
Box3 boundingBox(const Ring& r) {
  const double e = r.radius + r.tube;
  return Box3(r.centre - Vec3::Constant(e), r.centre + Vec3::Constant(e));
}
Box3 boundingBox(const Wall& w) {
  const double c = std::fabs(std::cos(w.yaw)), s = std::fabs(std::sin(w.yaw));
  const double hx = 0.5 * (c * w.length + s * w.thickness);
  const double hy = 0.5 * (s * w.length + c * w.thickness);
  return Box3(Vec3(w.base.x() - hx, w.base.y() - hy, w.base.z()),
              Vec3(w.base.x() + hx, w.base.y() + hy, w.base.z() + w.height));
}

template <class Shape>
bool clearOf(const Shape& shape, const SceneOptions& o) {
  for (const auto& k : o.keep_out)
    if (shape.distance(k) < o.keep_out_radius) return false;
  return true;
}

/// Draws `count` shapes with `draw`, each redrawn until clear of the keep-out points.
template <class Shape, class Draw>
void place(std::size_t count, const SceneOptions& o, detail::SceneRandom& rng, Draw draw,
           std::vector<Shape>* out, std::size_t* unplaced) {
  for (std::size_t n = 0; n < count; ++n) {
    bool placed = false;
    for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt) {
      const Shape s = draw(rng);
      if (clearOf(s, o)) {
        out->push_back(s);
        placed = true;
      }
    }
    if (!placed) ++*unplaced;
  }
}

std::string formatSize(const Vec3& size) {
  return fmt::format("{:g} x {:g} x {:g} m", size.x(), size.y(), size.z());
}

}  // namespace

// ------------------------------------------------------------- shapes ---

const char* toString(Density density) {
  switch (density) {
    case Density::kLow: return "low";
    case Density::kMedium: return "medium";
    case Density::kHigh: return "high";
  }
  return "?";
}

Density parseDensity(const std::string& text) {
  if (text == "low") return Density::kLow;
  if (text == "medium") return Density::kMedium;
  if (text == "high") return Density::kHigh;
  throw ConfigError("scene.density: '" + text + "' is not a density; use low, medium or high");
}

double Cylinder::distance(const Vec3& p) const {
  const double radial = std::max(0.0, std::hypot(p.x() - axis.x(), p.y() - axis.y()) - radius);
  const double vertical = std::max({0.0, z_min - p.z(), p.z() - z_max});
  return std::hypot(radial, vertical);
}

double Ring::distance(const Vec3& p) const {
  const Vec3 q = p - centre;
  const Vec3 u(std::cos(yaw), std::sin(yaw), 0.0);  // in the ring's plane, horizontal
  const Vec3 n(-u.y(), u.x(), 0.0);                 // the plane's normal
  const double a = q.dot(u), b = q.z(), h = q.dot(n);
  const double to_circle = std::hypot(std::hypot(a, b) - radius, h);
  return std::max(0.0, to_circle - tube);
}

double Wall::distance(const Vec3& p) const {
  const Vec3 q = p - base;
  const Vec3 u(std::cos(yaw), std::sin(yaw), 0.0);
  const Vec3 n(-u.y(), u.x(), 0.0);
  const double da = std::max(0.0, std::fabs(q.dot(u)) - 0.5 * length);
  const double db = std::max(0.0, std::fabs(q.dot(n)) - 0.5 * thickness);
  const double dz = std::max({0.0, -q.z(), q.z() - height});
  return std::sqrt(da * da + db * db + dz * dz);
}

double Scene::primitiveDistance(const Vec3& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& c : cylinders) d = std::min(d, c.distance(p));
  for (const auto& r : rings) d = std::min(d, r.distance(p));
  for (const auto& w : walls) d = std::min(d, w.distance(p));
  return d;
}

// ---------------------------------------------------------- generation ---

ObstacleCounts obstacleCounts(const std::string& generator, Density density, const Vec3& size) {
  const double scale = std::max(0.0, size.x() * size.y()) / kReferenceArea;
  const auto scaled = [scale](double per_reference) {
    return static_cast<std::size_t>(std::llround(per_reference * scale));
  };
  const int level = density == Density::kLow ? 1 : density == Density::kMedium ? 2 : 3;
  ObstacleCounts c;
  if (generator == "forest") {
    c.cylinders = scaled(40.0 * level);
    c.rings = scaled(30.0 * level);
  } else if (generator == "buildings") {
    c.walls = scaled(20.0 * level);
  } else if (generator == "pillars") {
    c.cylinders = kPillarRows * kPillarRows;  // whatever the density and size
  } else if (generator == "trees") {
    c.cylinders = scaled(80.0 * level);
  } else if (generator != "empty") {
    throw ConfigError("scene.generator: '" + generator +
                      "' is not a generator; use forest, buildings, empty, pillars or trees");
  }
  return c;
}

Scene generateScene(const SceneOptions& o) {
  const ObstacleCounts counts = obstacleCounts(o.generator, o.density, o.size);
  if (!(o.size.minCoeff() > 0.0) || !o.size.allFinite())
    throw ConfigError("scene.size: every extent must be > 0 m, got [" +
                      fmt::format("{:g}, {:g}, {:g}", o.size.x(), o.size.y(), o.size.z()) + "]");
  if (!(o.resolution > 0.0))
    throw ConfigError("scene.resolution: must be > 0 m, got " + fmt::format("{:g}", o.resolution));

  Scene scene;
  scene.resolution = o.resolution;
  const Vec3 half(0.5 * o.size.x(), 0.5 * o.size.y(), 0.0);
  scene.bounds = Box3(-half, Vec3(half.x(), half.y(), o.size.z()));
  const double sx = o.size.x(), sy = o.size.y(), sz = o.size.z();
  // A centre coordinate with `extent` of the shape kept inside [-s/2, s/2] where it fits.
  const auto inside = [](detail::SceneRandom& rng, double s, double extent) {
    const double lim = 0.5 * s - extent;
    return lim > 0.0 ? rng.uniform(-lim, lim) : 0.0;
  };

  // One engine for the whole scene, draws in a fixed order: all cylinders, then rings, then walls.
  detail::SceneRandom rng(o.seed);
  if (o.generator == "pillars") {
    // Grid spacing a quarter of the extent: the middle pillar at the centre.
    const double gx = 0.25 * sx, gy = 0.25 * sy;
    for (int n = 0; n < kPillarRows * kPillarRows; ++n) {
      const double cx = (n % kPillarRows - 1) * gx, cy = (n / kPillarRows - 1) * gy;
      place<Cylinder>(1, o, rng, [&](detail::SceneRandom& g) {
        Cylinder c;
        c.radius = kPillarRadius;
        const double x = cx + g.uniform(-kPillarJitter, kPillarJitter) * gx;
        const double y = cy + g.uniform(-kPillarJitter, kPillarJitter) * gy;
        c.axis = Vec3(x, y, 0.0);
        c.z_min = 0.0;
        c.z_max = sz;
        return c;
      }, &scene.cylinders, &scene.unplaced);
    }
  }
  const bool trees = o.generator == "trees";
  place<Cylinder>(o.generator == "pillars" ? 0 : counts.cylinders, o, rng, [&](detail::SceneRandom& g) {
    Cylinder c;
    c.radius = trees ? g.uniform(kTreeRadiusMin, kTreeRadiusMax)
                     : g.uniform(kCylinderRadiusMin, kCylinderRadiusMax);
    const double x = inside(g, sx, c.radius);
    const double y = inside(g, sy, c.radius);
    c.axis = Vec3(x, y, 0.0);
    c.z_min = 0.0;
    c.z_max = sz;
    return c;
  }, &scene.cylinders, &scene.unplaced);
  place<Ring>(counts.rings, o, rng, [&](detail::SceneRandom& g) {
    Ring r;
    r.radius = g.uniform(kRingRadiusMin, kRingRadiusMax);
    r.tube = kRingTube;
    const double extent = r.radius + r.tube;
    const double x = inside(g, sx, extent);
    const double y = inside(g, sy, extent);
    // Centre 1 to 3 m up, lowered or raised so the ring stays between ground and top.
    const double zlo = std::max(kRingHeightMin, extent), zhi = std::min(kRingHeightMax, sz - extent);
    const double z = zlo <= zhi ? g.uniform(zlo, zhi) : 0.5 * sz;
    r.centre = Vec3(x, y, z);
    r.yaw = g.uniform(0.0, kPi);
    return r;
  }, &scene.rings, &scene.unplaced);
  place<Wall>(counts.walls, o, rng, [&](detail::SceneRandom& g) {
    Wall w;
    w.length = g.uniform(kWallLengthMin, kWallLengthMax);
    w.thickness = g.uniform(kWallThicknessMin, kWallThicknessMax);
    w.height = std::min(sz, g.uniform(kWallHeightMin, kWallHeightMax));
    w.yaw = g.uniform(0.0, kPi);
    const double c = std::fabs(std::cos(w.yaw)), s = std::fabs(std::sin(w.yaw));
    const double x = inside(g, sx, 0.5 * (c * w.length + s * w.thickness));
    const double y = inside(g, sy, 0.5 * (s * w.length + c * w.thickness));
    w.base = Vec3(x, y, 0.0);
    return w;
  }, &scene.walls, &scene.unplaced);
  if (scene.unplaced > 0)
    spdlog::warn("scene: {} obstacle(s) could not be placed at least {:g} m from the keep-out "
                 "points in {} draws each; the scene has fewer obstacles",
                 scene.unplaced, o.keep_out_radius, kPlacementAttempts);

  Lattice lattice(scene.bounds, o.resolution);
  double cells = 0.0;
  for (const auto& c : scene.cylinders) cells += lattice.cellsIn(boundingBox(c));
  for (const auto& r : scene.rings) cells += lattice.cellsIn(boundingBox(r));
  for (const auto& w : scene.walls) cells += lattice.cellsIn(boundingBox(w));
  if (cells > kMaxSampledVoxels)
    throw ConfigError(fmt::format(
        "scene: sampling {} at resolution {:g} m would visit {:.3g} lattice cells (limit {:.3g}); "
        "raise scene.resolution or shrink scene.size",
        formatSize(o.size), o.resolution, cells, kMaxSampledVoxels));
  for (const auto& c : scene.cylinders) lattice.fill(boundingBox(c), c);
  for (const auto& r : scene.rings) lattice.fill(boundingBox(r), r);
  for (const auto& w : scene.walls) lattice.fill(boundingBox(w), w);
  scene.points = lattice.points();

  std::string what;
  if (o.generator == "forest")
    what = fmt::format("forest ({}): {} cylinders, {} rings", toString(o.density),
                       scene.cylinders.size(), scene.rings.size());
  else if (o.generator == "buildings")
    what = fmt::format("buildings ({}): {} walls", toString(o.density), scene.walls.size());
  else if (o.generator == "pillars")
    what = fmt::format("pillars: {} cylinders of {:g} m diameter", scene.cylinders.size(),
                       2.0 * kPillarRadius);
  else if (o.generator == "trees")
    what = fmt::format("trees ({}): {} trunks", toString(o.density), scene.cylinders.size());
  else
    what = "empty scene";
  scene.description = fmt::format("{}; {}, seed {}; {} points at {:g} m", what, formatSize(o.size),
                                  o.seed, scene.points.size(), o.resolution);
  return scene;
}

Scene loadSceneFile(const std::string& path, double resolution, double margin) {
  Scene scene;
  scene.points = loadPointCloud(path);
  scene.resolution = resolution;
  Box3 box;
  for (const auto& p : scene.points) box.extend(p);
  scene.bounds = Box3(box.min() - Vec3::Constant(margin), box.max() + Vec3::Constant(margin));
  scene.description = fmt::format("{} ({} points)", path, scene.points.size());
  return scene;
}

SceneOptions sceneOptions(const ParamSet& scene, const ParamSet& query) {
  SceneOptions o;
  o.generator = scene.getString("generator");
  o.density = parseDensity(scene.getString("density"));
  o.size = scene.getVec3("size");
  o.seed = static_cast<std::uint64_t>(scene.getInt("seed"));
  o.resolution = scene.getDouble("resolution");
  if (query.getInt("random_pairs") == 0) o.keep_out = {query.getVec3("start"), query.getVec3("goal")};
  return o;
}

Scene makeScene(const ParamSet& scene, const ParamSet& query) {
  const std::string& file = scene.getString("file");
  if (!file.empty())
    return loadSceneFile(file, scene.getDouble("resolution"), scene.getDouble("margin"));
  return generateScene(sceneOptions(scene, query));
}

// -------------------------------------------------------------- queries ---

QueryOptions queryOptions(const ParamSet& query) {
  QueryOptions o;
  o.count = static_cast<std::size_t>(std::max<std::int64_t>(1, query.getInt("random_pairs")));
  o.distance = query.getDouble("distance");
  o.min_clearance = query.getDouble("min_clearance");
  o.seed = static_cast<std::uint64_t>(query.getInt("seed"));
  return o;
}

std::vector<QueryPair> sampleQueryPairs(const Scene& scene, const GroundTruth& truth,
                                        const QueryOptions& o) {
  const Box3& b = scene.bounds;
  const double c = o.min_clearance;
  const double x0 = b.min().x() + c, x1 = b.max().x() - c;
  const double y0 = b.min().y() + c, y1 = b.max().y() - c;
  const double z0 = std::max(b.min().z(), b.min().z() + o.height_min);
  const double z1 = std::min(b.max().z(), b.min().z() + o.height_max);
  const auto fail = [&](const std::string& why) {
    throw InputError(fmt::format("random query pairs in {}: {}", scene.description, why));
  };
  if (x0 > x1 || y0 > y1 || z0 > z1)
    fail(fmt::format("the scene leaves no room for a point {:g} m inside its bounds at heights "
                     "{:g} to {:g} m; lower query.min_clearance or use a larger scene",
                     c, o.height_min, o.height_max));
  const auto clear = [&](const Vec3& p) {
    return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1 && truth.distance(p) >= c &&
           scene.primitiveDistance(p) >= c;
  };
  detail::SceneRandom rng(o.seed);
  std::vector<QueryPair> pairs;
  pairs.reserve(o.count);
  for (std::size_t n = 0; n < o.count; ++n) {
    bool found = false;
    for (std::size_t attempt = 0; attempt < o.max_attempts && !found; ++attempt) {
      // One draw per statement: the order of evaluation of function arguments is unspecified.
      Vec3 start;
      start.x() = rng.uniform(x0, x1);
      start.y() = rng.uniform(y0, y1);
      start.z() = rng.uniform(z0, z1);
      const double goal_z = rng.uniform(z0, z1);
      const double heading = rng.uniform(0.0, 2.0 * kPi);
      const double dz = goal_z - start.z();
      if (std::fabs(dz) > o.distance || !clear(start)) continue;
      const double horizontal = std::sqrt(o.distance * o.distance - dz * dz);
      const Vec3 goal = start + Vec3(horizontal * std::cos(heading), horizontal * std::sin(heading), dz);
      if (!clear(goal)) continue;
      pairs.push_back({start, goal});
      found = true;
    }
    if (!found)
      fail(fmt::format("no start and goal {:g} m apart with clearance >= {:g} m found in {} draws "
                       "(pair {} of {}); lower query.min_clearance or query.distance",
                       o.distance, c, o.max_attempts, n + 1, o.count));
  }
  return pairs;
}

}  // namespace poiplan
