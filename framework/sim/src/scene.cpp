#include "poiplan/sim/scene.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "poiplan/error.hpp"
#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/param_table.hpp"
#include "poiplan/params.hpp"
#include "poiplan/io/pointcloud_io.hpp"
#include "scene_random.hpp"

namespace poiplan::sim {

using namespace poiplan::io;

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
// Shapes unlike the paper's, to measure generalisation (docs/scenes.md "Poles and boulders").
constexpr double kDegToRad = kPi / 180.0;
constexpr double kGroundThickness = 0.2;  // at least one lattice layer: max(this, resolution)
constexpr double kPoleRadiusMin = 0.1, kPoleRadiusMax = 0.3;
constexpr double kPoleTiltMax = 35.0 * kDegToRad;
constexpr double kBoulderRadiusMin = 0.5, kBoulderRadiusMax = 1.5;  // horizontal semi-axes
constexpr double kBoulderFlatMin = 0.5, kBoulderFlatMax = 1.0;      // vertical / smaller horizontal
constexpr double kWireSpanMin = 3.0, kWireSpanMax = 8.0;            // between the posts
constexpr double kWireLow = 0.8, kWireHigh = 3.0;                   // the band the wire stays in
constexpr double kWireEndMin = 1.5;                                 // lowest post top
constexpr double kWireSagMin = 0.2, kWireSagMax = 0.6;
constexpr int kWireSegments = 8;
constexpr double kWireRadius = 0.05;
// A capsule at least this many cells thick (half a cell diagonal, sqrt(3)/2, plus rounding room)
// holds the cell of every point of its segment, so its cells form an unbroken 26-connected line.
constexpr double kWireRadiusPerCell = 0.88;
constexpr double kPostRadius = 0.1;
constexpr double kPlateLengthMin = 1.5, kPlateLengthMax = 3.0;
constexpr double kPlateWidthMin = 0.8, kPlateWidthMax = 1.5;
constexpr double kPlateThicknessMin = 0.1, kPlateThicknessMax = 0.2;
constexpr double kPlateTiltMin = -15.0 * kDegToRad, kPlateTiltMax = 45.0 * kDegToRad;  // < 0: flat
constexpr double kPlateHeightMin = 1.0, kPlateHeightMax = 3.0;
constexpr double kCapsulePiece = 0.5;  // [m] a capsule is filled piece by piece (tight boxes)
// 3-D structure (docs/scenes.md "Halls and canopies"): the way on is up and down, not around.
constexpr double kHallWallThicknessMin = 0.2, kHallWallThicknessMax = 0.4;
constexpr double kHallWallYawMax = 12.0 * kDegToRad;         // off square to the hall's axis
constexpr double kHallJitter = 0.3;                          // of a wall's slot, either way
constexpr int kWindowsMin = 3, kWindowsMax = 5;              // per wall
constexpr double kWindowSizeMin = 1.0, kWindowSizeMax = 1.6;  // [m] width and height, each
constexpr double kWindowLow = 0.9, kWindowHigh = 3.1;        // [m] above the floor's top
constexpr double kCanopyTrunksPerLevel = 15.0;               // per 40 m x 40 m
constexpr double kTrunkRadiusMin = 0.15, kTrunkRadiusMax = 0.35;
constexpr int kBranchesMin = 2, kBranchesMax = 4;            // per trunk
constexpr double kBranchLengthMin = 1.5, kBranchLengthMax = 4.0;
constexpr double kBranchRadiusMin = 0.09, kBranchRadiusMax = 0.15;  // >= kWireRadiusPerCell cells
constexpr double kBranchLow = 0.8, kBranchHigh = 3.0;        // [m] where a branch leaves its trunk
constexpr double kBranchPitchMax = 10.0 * kDegToRad;         // up or down from horizontal

template <class Shape>
bool inside(const Shape& shape, const Vec3& p) {
  return shape.distance(p) <= 0.0;
}
// An ellipsoid's distance solves for a root; whether a point is inside needs none.
bool inside(const Ellipsoid& e, const Vec3& p) {
  return e.contains(p);
}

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

  /// Adds every cell of `box` whose centre is inside the shape (shape.distance(centre) <= 0).
  template <class Shape>
  void fill(const Box3& box, const Shape& shape) {
    const auto [x0, x1] = range(box, 0);
    const auto [y0, y1] = range(box, 1);
    const auto [z0, z1] = range(box, 2);
    for (long long i = x0; i <= x1; ++i)
      for (long long j = y0; j <= y1; ++j)
        for (long long k = z0; k <= z1; ++k)
          if (inside(shape, centre(i, j, k))) keys_.push_back(key(i, j, k));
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

Box3 boundingBox(const Ellipsoid& e) {
  const double c = std::cos(e.yaw), s = std::sin(e.yaw);
  const Vec3 h(std::hypot(c * e.radii.x(), s * e.radii.y()),
               std::hypot(s * e.radii.x(), c * e.radii.y()), e.radii.z());
  return Box3(e.centre - h, e.centre + h);
}
/// Half extents along the world axes of a box with the given rotation and half extents.
Vec3 worldHalfExtents(const Eigen::Matrix3d& R, const Vec3& half) {
  return R.cwiseAbs() * half;
}
Box3 boundingBox(const Plate& p) {
  const Vec3 h = worldHalfExtents(p.R_W_P, p.half);
  return Box3(p.centre - h, p.centre + h);
}

/// Boxes whose union holds the shape: one for most; a long slanted capsule in
/// pieces, whose boxes are far smaller than the whole one's.
template <class Shape>
std::vector<Box3> coverBoxes(const Shape& shape) {
  return {boundingBox(shape)};
}
std::vector<Box3> coverBoxes(const Capsule& c) {
  const int pieces = std::max(1, static_cast<int>(std::ceil((c.b - c.a).norm() / kCapsulePiece)));
  std::vector<Box3> boxes;
  for (int n = 0; n < pieces; ++n) {
    const Vec3 p = c.a + (c.b - c.a) * (static_cast<double>(n) / pieces);
    const Vec3 q = c.a + (c.b - c.a) * (static_cast<double>(n + 1) / pieces);
    const Vec3 r = Vec3::Constant(c.radius);
    boxes.emplace_back(p.cwiseMin(q) - r, p.cwiseMax(q) + r);
  }
  return boxes;
}

/// A turned plate is covered piece by piece along its longest axis (a long wall turned by a
/// few degrees has a bounding box many times its volume); an axis-aligned one by its box.
std::vector<Box3> coverBoxes(const Plate& p) {
  if (p.R_W_P.isIdentity(0.0)) return {boundingBox(p)};
  int axis = 0;
  p.half.maxCoeff(&axis);
  const int pieces = std::max(1, static_cast<int>(std::ceil(2.0 * p.half[axis] / kCapsulePiece)));
  std::vector<Box3> boxes;
  for (int n = 0; n < pieces; ++n) {
    Plate piece = p;
    piece.half[axis] = p.half[axis] / pieces;
    const double offset = -p.half[axis] + (2.0 * n + 1.0) * piece.half[axis];
    piece.centre = p.centre + p.R_W_P.col(axis) * offset;
    Box3 box = boundingBox(piece);
    box.extend(box.min() - Vec3::Constant(1e-9)).extend(box.max() + Vec3::Constant(1e-9));
    boxes.push_back(box);
  }
  return boxes;
}

/// A wire: two posts and the capsules of the line sagging between their tops;
/// placed (and kept out) as one obstacle.
struct WireSpan {
  Cylinder post_a, post_b;
  std::vector<Capsule> segments;
  double distance(const Vec3& p) const {
    double d = std::min(post_a.distance(p), post_b.distance(p));
    for (const auto& s : segments) d = std::min(d, s.distance(p));
    return d;
  }
};

/// A hall's wall: the plates of a wall from floor to ceiling with rectangular windows cut
/// out; placed (and kept out) as one obstacle.
struct HallWall {
  std::vector<Plate> plates;
  std::vector<Plate> windows;  ///< the free boxes, as thick as the wall
  double distance(const Vec3& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& q : plates) d = std::min(d, q.distance(p));
    return d;
  }
};

/// A trunk with its branches; placed (and kept out) as one obstacle.
struct BranchedTree {
  Cylinder trunk;
  std::vector<Capsule> branches;
  double distance(const Vec3& p) const {
    double d = trunk.distance(p);
    for (const auto& b : branches) d = std::min(d, b.distance(p));
    return d;
  }
};

/// A box of `half` extents along the wall's axes (u along the wall, v across, z up) centred at
/// (u, 0, z) in the wall's frame, which sits at `origin` turned by `yaw`.
Plate wallPiece(const Vec3& origin, double yaw, double u0, double u1, double z0, double z1,
                double thickness) {
  Plate p;
  p.R_W_P = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  p.centre = origin + p.R_W_P * Vec3(0.5 * (u0 + u1), 0.0, 0.5 * (z0 + z1));
  p.half = Vec3(0.5 * (u1 - u0), 0.5 * thickness, 0.5 * (z1 - z0));
  return p;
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

double Capsule::distance(const Vec3& p) const {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return std::max(0.0, (p - (a + s * ab)).norm() - radius);
}

namespace {
/// p in the ellipsoid's frame: x along its yaw, z up.
Vec3 ellipsoidLocal(const Ellipsoid& e, const Vec3& p) {
  const Vec3 q = p - e.centre;
  const double c = std::cos(e.yaw), s = std::sin(e.yaw);
  return Vec3(c * q.x() + s * q.y(), -s * q.x() + c * q.y(), q.z());
}
}  // namespace

bool Ellipsoid::contains(const Vec3& p) const {
  return ellipsoidLocal(*this, p).cwiseQuotient(radii).squaredNorm() <= 1.0;
}

double Ellipsoid::distance(const Vec3& p) const {
  const Vec3 q = ellipsoidLocal(*this, p);
  if (q.cwiseQuotient(radii).squaredNorm() <= 1.0) return 0.0;
  // The nearest surface point of y (first octant, by symmetry) is x_i = e_i^2 y_i / (t + e_i^2)
  // for the root t > 0 of F(t) = sum (e_i y_i / (t + e_i^2))^2 - 1. F is convex and decreasing
  // there, so Newton's iterates from a point left of the root climb to it without overshooting.
  const Vec3 y = q.cwiseAbs(), e = radii;
  const Vec3 e2 = e.cwiseProduct(e), ey = e.cwiseProduct(y);
  // F(t0) >= 0: each t0 + e_i^2 <= e_min |y|, so each term is at least (y_i / |y|)^2.
  double t = std::max(0.0, e.minCoeff() * y.norm() - e2.maxCoeff());
  for (int iteration = 0; iteration < 100; ++iteration) {
    double f = -1.0, df = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double ratio = ey[i] / (t + e2[i]);
      f += ratio * ratio;
      df -= 2.0 * ratio * ratio / (t + e2[i]);
    }
    if (!(f > 0.0) || !(df < 0.0)) break;
    const double next = t - f / df;
    if (!(next > t)) break;  // converged to rounding
    t = next;
  }
  Vec3 x;
  for (int i = 0; i < 3; ++i) x[i] = e2[i] * y[i] / (t + e2[i]);
  return (x - y).norm();
}

double Plate::distance(const Vec3& p) const {
  const Vec3 q = R_W_P.transpose() * (p - centre);
  return (q.cwiseAbs() - half).cwiseMax(0.0).norm();
}

double Scene::primitiveDistance(const Vec3& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& c : cylinders) d = std::min(d, c.distance(p));
  for (const auto& r : rings) d = std::min(d, r.distance(p));
  for (const auto& w : walls) d = std::min(d, w.distance(p));
  for (const auto& c : capsules) d = std::min(d, c.distance(p));
  for (const auto& e : ellipsoids) d = std::min(d, e.distance(p));
  for (const auto& b : plates) d = std::min(d, b.distance(p));
  if (ground) d = std::min(d, ground->distance(p));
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
  } else if (generator == "poles") {
    c.poles = scaled(60.0 * level);
  } else if (generator == "boulders") {
    c.boulders = scaled(20.0 * level);
    c.wires = scaled(8.0 * level);
    c.plates = scaled(10.0 * level);
  } else if (generator == "hall") {
    c.hall_walls = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::llround((2.0 * level + 1.0) * size.x() / 40.0)));
  } else if (generator == "canopy") {
    c.branched_trunks = scaled(kCanopyTrunksPerLevel * level);
  } else if (generator != "empty") {
    throw ConfigError("scene.generator: '" + generator +
                      "' is not a generator; use boulders, buildings, canopy, empty, forest, "
                      "hall, pillars, poles or trees");
  }
  return c;
}

namespace {
/// A generated scene's box: its size, centred on the origin in x and y, z from 0.
Box3 generatedBounds(const Vec3& size) {
  const Vec3 half(0.5 * size.x(), 0.5 * size.y(), 0.0);
  return Box3(-half, Vec3(half.x(), half.y(), size.z()));
}

}  // namespace

Scene generateScene(const SceneOptions& o) {
  const ObstacleCounts counts = obstacleCounts(o.generator, o.density, o.size);
  if (!(o.size.minCoeff() > 0.0) || !o.size.allFinite())
    throw ConfigError("scene.size: every extent must be > 0 m, got [" +
                      fmt::format("{:g}, {:g}, {:g}", o.size.x(), o.size.y(), o.size.z()) + "]");
  if (!(o.resolution > 0.0))
    throw ConfigError("scene.resolution: must be > 0 m, got " + fmt::format("{:g}", o.resolution));

  Scene scene;
  scene.resolution = o.resolution;
  scene.bounds = generatedBounds(o.size);
  const double sx = o.size.x(), sy = o.size.y(), sz = o.size.z();
  // A centre coordinate with `extent` of the shape kept inside [-s/2, s/2] where it fits.
  const auto inside = [](detail::SceneRandom& rng, double s, double extent) {
    const double lim = 0.5 * s - extent;
    return lim > 0.0 ? rng.uniform(-lim, lim) : 0.0;
  };

  // One engine for the whole scene, draws in a fixed order: all cylinders, then rings, then
  // walls, then the kinds of poles and boulders below.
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

  // Poles and boulders stand on a ground slab, at least one lattice layer thick.
  const bool poles = o.generator == "poles", boulders = o.generator == "boulders";
  const bool hall = o.generator == "hall", canopy = o.generator == "canopy";
  const double ground_top = std::max(kGroundThickness, o.resolution);
  if (poles || boulders || hall || canopy) {
    Plate g;
    g.centre = Vec3(0.0, 0.0, 0.5 * ground_top);
    g.half = Vec3(0.5 * sx, 0.5 * sy, 0.5 * ground_top);
    scene.ground = g;
  }
  // Then the draws in order: all poles; or all boulders, then wires, then plates.
  place<Capsule>(counts.poles, o, rng, [&](detail::SceneRandom& g) {
    Capsule c;
    c.radius = g.uniform(kPoleRadiusMin, kPoleRadiusMax);
    const double tilt = g.uniform(0.0, kPoleTiltMax);
    const double azimuth = g.uniform(0.0, 2.0 * kPi);
    // Foot at z = 0 (in the ground), top at the scene's top, like the forest's cylinders.
    const double lean = sz * std::tan(tilt);
    const Vec3 rise(lean * std::cos(azimuth), lean * std::sin(azimuth), sz);
    const double x = inside(g, sx, 0.5 * std::fabs(rise.x()) + c.radius);
    const double y = inside(g, sy, 0.5 * std::fabs(rise.y()) + c.radius);
    c.a = Vec3(x, y, 0.0) - 0.5 * Vec3(rise.x(), rise.y(), 0.0);
    c.b = c.a + rise;
    return c;
  }, &scene.capsules, &scene.unplaced);
  place<Ellipsoid>(counts.boulders, o, rng, [&](detail::SceneRandom& g) {
    Ellipsoid e;
    e.radii.x() = g.uniform(kBoulderRadiusMin, kBoulderRadiusMax);
    e.radii.y() = g.uniform(kBoulderRadiusMin, kBoulderRadiusMax);
    e.radii.z() = g.uniform(kBoulderFlatMin, kBoulderFlatMax) * e.radii.head<2>().minCoeff();
    e.yaw = g.uniform(0.0, kPi);
    const double x = inside(g, sx, e.radii.head<2>().maxCoeff());
    const double y = inside(g, sy, e.radii.head<2>().maxCoeff());
    // From half sunk (centre at the ground's top) to resting on it.
    const double z = ground_top + g.uniform(0.0, 1.0) * e.radii.z();
    e.centre = Vec3(x, y, z);
    return e;
  }, &scene.ellipsoids, &scene.unplaced);
  const double wire_radius = std::max(kWireRadius, kWireRadiusPerCell * o.resolution);
  const double wire_high = std::min(kWireHigh, sz), wire_end_min = std::min(kWireEndMin, wire_high);
  std::vector<WireSpan> wires;
  place<WireSpan>(counts.wires, o, rng, [&](detail::SceneRandom& g) {
    const double span = g.uniform(kWireSpanMin, kWireSpanMax);
    const double heading = g.uniform(0.0, kPi);
    const double h_a = g.uniform(wire_end_min, wire_high);
    const double h_b = g.uniform(wire_end_min, wire_high);
    // The lowest point of the line stays at kWireLow or above.
    const double sag = std::min(g.uniform(kWireSagMin, kWireSagMax),
                                std::max(0.0, std::min(h_a, h_b) - kWireLow));
    const Vec3 along(span * std::cos(heading), span * std::sin(heading), 0.0);
    const double x = inside(g, sx, 0.5 * std::fabs(along.x()) + kPostRadius);
    const double y = inside(g, sy, 0.5 * std::fabs(along.y()) + kPostRadius);
    const Vec3 foot_a = Vec3(x, y, 0.0) - 0.5 * along, foot_b = foot_a + along;
    WireSpan w;
    w.post_a = Cylinder{foot_a, kPostRadius, 0.0, h_a};
    w.post_b = Cylinder{foot_b, kPostRadius, 0.0, h_b};
    // A parabola through the post tops, `sag` below their chord at the middle (a shallow
    // catenary), as a polyline of capsules joined end to end.
    const Vec3 top_a(foot_a.x(), foot_a.y(), h_a), top_b(foot_b.x(), foot_b.y(), h_b);
    const auto line = [&](double u) {
      Vec3 p = top_a + u * (top_b - top_a);
      p.z() -= 4.0 * sag * u * (1.0 - u);
      return p;
    };
    for (int k = 0; k < kWireSegments; ++k)
      w.segments.push_back(Capsule{line(static_cast<double>(k) / kWireSegments),
                                   line(static_cast<double>(k + 1) / kWireSegments), wire_radius});
    return w;
  }, &wires, &scene.unplaced);
  for (const auto& w : wires) {
    scene.cylinders.push_back(w.post_a);
    scene.cylinders.push_back(w.post_b);
    scene.capsules.insert(scene.capsules.end(), w.segments.begin(), w.segments.end());
  }
  place<Plate>(counts.plates, o, rng, [&](detail::SceneRandom& g) {
    Plate p;
    p.half.x() = 0.5 * g.uniform(kPlateLengthMin, kPlateLengthMax);
    p.half.y() = 0.5 * g.uniform(kPlateWidthMin, kPlateWidthMax);
    p.half.z() = 0.5 * g.uniform(kPlateThicknessMin, kPlateThicknessMax);
    const double yaw = g.uniform(0.0, kPi);
    // A quarter lie flat; the others slant across their length by up to kPlateTiltMax.
    const double tilt = std::max(0.0, g.uniform(kPlateTiltMin, kPlateTiltMax));
    p.R_W_P = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(tilt, Vec3::UnitX()))
                  .toRotationMatrix();
    const Vec3 h = worldHalfExtents(p.R_W_P, p.half);
    const double x = inside(g, sx, h.x());
    const double y = inside(g, sy, h.y());
    // Centre 1 to 3 m up, moved so the plate stays between the ground's top and the scene's.
    const double zlo = std::max(kPlateHeightMin, ground_top + h.z());
    const double zhi = std::min(kPlateHeightMax, sz - h.z());
    const double z = zlo <= zhi ? g.uniform(zlo, zhi) : 0.5 * sz;
    p.centre = Vec3(x, y, z);
    return p;
  }, &scene.plates, &scene.unplaced);
  // A hall: a ceiling one lattice layer thick, and walls across x in equal slots, each from the
  // floor through the ceiling and across the whole width, with windows the only way on.
  std::vector<HallWall> hall_walls;
  if (hall) {
    const double ceiling = o.resolution;
    Plate c;
    c.centre = Vec3(0.0, 0.0, sz - 0.5 * ceiling);
    c.half = Vec3(0.5 * sx, 0.5 * sy, 0.5 * ceiling);
    scene.plates.push_back(c);
    const double slot = sx / static_cast<double>(counts.hall_walls);
    for (std::size_t k = 0; k < counts.hall_walls; ++k)
      place<HallWall>(1, o, rng, [&](detail::SceneRandom& g) {
        HallWall w;
        const double yaw = g.uniform(-kHallWallYawMax, kHallWallYawMax);
        const double thickness = g.uniform(kHallWallThicknessMin, kHallWallThicknessMax);
        const double x =
            -0.5 * sx + (static_cast<double>(k) + 0.5 + g.uniform(-kHallJitter, kHallJitter)) * slot;
        const Vec3 origin(x, 0.0, 0.0);
        const double turn = 0.5 * kPi + yaw;  // the wall's u axis runs across the hall (y)
        // Past the bounds on both sides (corners included), so nothing goes round the wall.
        const double reach = 0.5 * sy / std::cos(yaw) + thickness;
        // Windows one per equal sector of the part inside the bounds, 0.2 m from its ends.
        const double inner = 0.5 * sy / std::cos(yaw) - 0.5;
        const int windows = kWindowsMin + static_cast<int>(std::min<double>(
                                              kWindowsMax - kWindowsMin,
                                              std::floor(g.uniform(0.0, kWindowsMax - kWindowsMin + 1.0))));
        const double sector = 2.0 * inner / windows;
        double u = -reach;  // where the solid part of the wall resumes
        for (int n = 0; n < windows; ++n) {
          const double width = std::min(g.uniform(kWindowSizeMin, kWindowSizeMax), sector - 0.4);
          const double height = g.uniform(kWindowSizeMin, kWindowSizeMax);
          const double u0 = -inner + n * sector + 0.2 + g.uniform(0.0, 1.0) * (sector - 0.4 - width);
          const double z0 = ground_top + g.uniform(kWindowLow, kWindowHigh - height);
          const double u1 = u0 + width, z1 = std::min(z0 + height, sz);
          w.plates.push_back(wallPiece(origin, turn, u, u0, 0.0, sz, thickness));
          w.plates.push_back(wallPiece(origin, turn, u0, u1, 0.0, z0, thickness));
          if (z1 < sz) w.plates.push_back(wallPiece(origin, turn, u0, u1, z1, sz, thickness));
          w.windows.push_back(wallPiece(origin, turn, u0, u1, z0, z1, thickness));
          u = u1;
        }
        w.plates.push_back(wallPiece(origin, turn, u, reach, 0.0, sz, thickness));
        return w;
      }, &hall_walls, &scene.unplaced);
    for (const auto& w : hall_walls) {
      scene.plates.insert(scene.plates.end(), w.plates.begin(), w.plates.end());
      scene.openings.insert(scene.openings.end(), w.windows.begin(), w.windows.end());
    }
  }
  // A canopy: trunks from the ground to the top, each carrying branches that leave it at 0.8 to
  // 3 m and reach out nearly level, across the heights where the vehicle flies.
  std::vector<BranchedTree> trees_with_branches;
  place<BranchedTree>(counts.branched_trunks, o, rng, [&](detail::SceneRandom& g) {
    BranchedTree t;
    t.trunk.radius = g.uniform(kTrunkRadiusMin, kTrunkRadiusMax);
    t.trunk.axis = Vec3(inside(g, sx, t.trunk.radius), inside(g, sy, t.trunk.radius), 0.0);
    t.trunk.z_min = 0.0;
    t.trunk.z_max = sz;
    const int branches = kBranchesMin + static_cast<int>(std::min<double>(
                                            kBranchesMax - kBranchesMin,
                                            std::floor(g.uniform(0.0, kBranchesMax - kBranchesMin + 1.0))));
    for (int n = 0; n < branches; ++n) {
      Capsule b;
      b.radius = g.uniform(kBranchRadiusMin, kBranchRadiusMax);
      const double z = std::min(g.uniform(kBranchLow, kBranchHigh), sz - b.radius);
      const double heading = g.uniform(0.0, 2.0 * kPi);
      const double pitch = g.uniform(-kBranchPitchMax, kBranchPitchMax);
      const double length = g.uniform(kBranchLengthMin, kBranchLengthMax);
      b.a = Vec3(t.trunk.axis.x(), t.trunk.axis.y(), z);
      b.b = b.a + length * Vec3(std::cos(pitch) * std::cos(heading),
                                std::cos(pitch) * std::sin(heading), std::sin(pitch));
      t.branches.push_back(b);
    }
    return t;
  }, &trees_with_branches, &scene.unplaced);
  for (const auto& t : trees_with_branches) {
    scene.cylinders.push_back(t.trunk);
    scene.capsules.insert(scene.capsules.end(), t.branches.begin(), t.branches.end());
  }
  if (scene.unplaced > 0)
    spdlog::warn("scene: {} obstacle(s) could not be placed at least {:g} m from the keep-out "
                 "points in {} draws each; the scene has fewer obstacles",
                 scene.unplaced, o.keep_out_radius, kPlacementAttempts);

  Lattice lattice(scene.bounds, o.resolution);
  double cells = 0.0;
  const auto count = [&](const auto& shapes) {
    for (const auto& shape : shapes)
      for (const Box3& box : coverBoxes(shape)) cells += lattice.cellsIn(box);
  };
  const auto fill = [&](const auto& shapes) {
    for (const auto& shape : shapes)
      for (const Box3& box : coverBoxes(shape)) lattice.fill(box, shape);
  };
  std::vector<Plate> ground;
  if (scene.ground) ground.push_back(*scene.ground);
  count(scene.cylinders);
  count(scene.rings);
  count(scene.walls);
  count(scene.capsules);
  count(scene.ellipsoids);
  count(scene.plates);
  count(ground);
  if (cells > kMaxSampledVoxels)
    throw ConfigError(fmt::format(
        "scene: sampling {} at resolution {:g} m would visit {:.3g} lattice cells (limit {:.3g}); "
        "raise scene.resolution or shrink scene.size",
        formatSize(o.size), o.resolution, cells, kMaxSampledVoxels));
  fill(scene.cylinders);
  fill(scene.rings);
  fill(scene.walls);
  fill(scene.capsules);
  fill(scene.ellipsoids);
  fill(scene.plates);
  fill(ground);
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
  else if (poles)
    what = fmt::format("poles ({}): {} tilted poles on the ground", toString(o.density),
                       scene.capsules.size());
  else if (boulders)
    what = fmt::format("boulders ({}): {} boulders, {} wires, {} plates, ground",
                       toString(o.density), scene.ellipsoids.size(), wires.size(),
                       scene.plates.size());
  else if (hall)
    what = fmt::format("hall ({}): {} walls with {} windows, floor and ceiling", toString(o.density),
                       hall_walls.size(), scene.openings.size());
  else if (canopy)
    what = fmt::format("canopy ({}): {} trunks with {} branches, ground", toString(o.density),
                       trees_with_branches.size(), scene.capsules.size());
  else
    what = "empty scene";
  scene.description = fmt::format("{}; {}, seed {}; {} points at {:g} m", what, formatSize(o.size),
                                  o.seed, scene.points.size(), o.resolution);
  return scene;
}

Scene loadSceneFile(const std::string& path, double resolution, double margin,
                    const std::optional<Box3>& bounds) {
  Scene scene;
  scene.points = loadPointCloud(path);
  scene.resolution = resolution;
  Box3 box;
  for (const auto& p : scene.points) box.extend(p);
  scene.bounds = bounds ? *bounds
                        : Box3(box.min() - Vec3::Constant(margin), box.max() + Vec3::Constant(margin));
  scene.description = fmt::format("{} ({} points)", path, scene.points.size());
  return scene;
}

// ------------------------------------------------------------- sections ---

namespace {

const ParamTable<SceneOptions>& generateTable() {
  static const ParamTable<SceneOptions> table = [] {
    ParamTable<SceneOptions> t;
    t.text("generator", &SceneOptions::generator,
           {"forest", "buildings", "empty", "pillars", "trees", "poles", "boulders", "hall",
            "canopy"},
           "scene generator; ignored when `file` is given")
        .choice("density", &SceneOptions::density,
                {{toString(Density::kLow), Density::kLow},
                 {toString(Density::kMedium), Density::kMedium},
                 {toString(Density::kHigh), Density::kHigh}},
                "obstacle density; the counts per generator are in docs/scenes.md")
        .vec3("size", &SceneOptions::size, 0.5, 1000.0, "m",
              "extent of a generated scene, centred on the origin in x and y, z from 0")
        .integer("seed", &SceneOptions::seed, 0, std::nullopt, "", "seed of the scene generator")
        .number("resolution", &SceneOptions::resolution, 0.01, 2.0, "m",
                "spacing of the generated point cloud");
    return t;
  }();
  return table;
}

const ParamTable<SceneSection>& sceneTable() {
  static const ParamTable<SceneSection> table = [] {
    ParamTable<SceneSection> t;
    t.include(&SceneSection::generate, generateTable())
        .text("file", &SceneSection::file, {},
              "point cloud (.pcd or .ply) to plan in instead of a generated scene; relative "
              "paths are relative to the configuration file")
        .number("margin", &SceneSection::margin, 0.0, 100.0, "m",
                "map bounds = the cloud's bounding box grown by this, for file scenes")
        .vec3("bounds_min", &SceneSection::bounds_min, std::nullopt, std::nullopt, "m",
              "file scenes: the map's lower corner (a floor at its z), with bounds_max; both "
              "[0, 0, 0]: the cloud's box grown by margin")
        .vec3("bounds_max", &SceneSection::bounds_max, std::nullopt, std::nullopt, "m",
              "file scenes: the map's upper corner (a ceiling at its z), with bounds_min");
    return t;
  }();
  return table;
}

const ParamTable<QueryOptions>& pairsTable() {
  static const ParamTable<QueryOptions> table = [] {
    ParamTable<QueryOptions> t;
    t.number("distance", &QueryOptions::distance, 0.1, 10000.0, "m", "separation of random pairs")
        .number("min_clearance", &QueryOptions::min_clearance, 0.0, 10.0, "m",
                "least true clearance of a random start or goal")
        .integer("seed", &QueryOptions::seed, 0, std::nullopt, "", "seed of the random pairs");
    return t;
  }();
  return table;
}

const ParamTable<QuerySection>& queryTable() {
  static const ParamTable<QuerySection> table = [] {
    ParamTable<QuerySection> t;
    t.vec3("start", &QuerySection::start, std::nullopt, std::nullopt, "m",
           "start position (at rest)")
        .vec3("goal", &QuerySection::goal, std::nullopt, std::nullopt, "m",
              "goal position (at rest)")
        .integer("random_pairs", &QuerySection::random_pairs, 0, 100000, "",
                 "when > 0: this many random start/goal pairs instead of start and goal")
        .include(&QuerySection::pairs, pairsTable());
    return t;
  }();
  return table;
}

}  // namespace

// ------------------------------------------------------------- sections ---

SceneSection SceneSection::fromParams(const ParamSet& scene) {
  SceneSection s = sceneTable().read(scene);
  (void)s.fileBounds();
  return s;
}

std::optional<Box3> SceneSection::fileBounds() const {
  const Vec3& lo = bounds_min;
  const Vec3& hi = bounds_max;
  if (lo.isZero(0.0) && hi.isZero(0.0)) return std::nullopt;
  for (int k = 0; k < 3; ++k)
    if (!(hi[k] > lo[k]))
      throw ConfigError(fmt::format("= {} is not above scene.bounds_min = {} in {}; give the "
                                    "map's upper corner, or [0, 0, 0] for both",
                                    formatValue(ParamValue(hi)), formatValue(ParamValue(lo)),
                                    "xyz"[k]));
  return Box3(lo, hi);
}

QuerySection QuerySection::fromParams(const ParamSet& query) {
  QuerySection q = queryTable().read(query);
  q.pairs.count = static_cast<std::size_t>(std::max<std::int64_t>(1, q.random_pairs));
  return q;
}

const ParamSchema& sceneSchema() {
  static const ParamSchema schema = sceneTable().schema();
  return schema;
}

const ParamSchema& querySchema() {
  static const ParamSchema schema = queryTable().schema();
  return schema;
}

namespace {
/// What to generate: the scene section's options, kept clear of the fixed query's endpoints.
SceneOptions generationOf(const SceneSection& scene, const ParamSet& query) {
  SceneOptions o = scene.generate;
  const QuerySection q = QuerySection::fromParams(query);
  if (!q.randomPairs()) o.keep_out = {q.start, q.goal};
  return o;
}
}  // namespace

SceneOptions sceneOptions(const ParamSet& scene, const ParamSet& query) {
  return generationOf(SceneSection::fromParams(scene), query);
}

std::optional<Box3> sceneFileBounds(const ParamSet& scene) {
  return SceneSection::fromParams(scene).fileBounds();
}

Scene makeScene(const ParamSet& scene, const ParamSet& query) {
  const SceneSection s = SceneSection::fromParams(scene);
  if (!s.file.empty()) return loadSceneFile(s.file, s.generate.resolution, s.margin, s.fileBounds());
  return generateScene(generationOf(s, query));
}

Box3 sceneBounds(const ParamSet& scene) {
  const SceneSection s = SceneSection::fromParams(scene);
  if (s.file.empty()) return generatedBounds(s.generate.size);
  if (auto box = s.fileBounds()) return *box;
  return loadSceneFile(s.file, s.generate.resolution, s.margin).bounds;
}

// -------------------------------------------------------------- queries ---

QueryOptions queryOptions(const ParamSet& query) { return QuerySection::fromParams(query).pairs; }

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

}  // namespace poiplan::sim
