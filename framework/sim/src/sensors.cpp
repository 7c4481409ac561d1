#include "poiplan/sim/sensors.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "poiplan/deadline.hpp"
#include "poiplan/error.hpp"

namespace poiplan::sim {


namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegToRad = kPi / 180.0;
constexpr double kTinyDirection = 1e-15;  // a direction component below this is parallel
constexpr int kMaxRingSteps = 1000;       // sphere-tracing steps before a ray counts as a miss
constexpr double kMaxVoxelCells = 2147483647.0;

/// Narrows [lo, hi] to where o + t d lies in [mn, mx] along one axis; false when empty.
bool slab(double o, double d, double mn, double mx, double* lo, double* hi) {
  if (std::fabs(d) < kTinyDirection) return o >= mn && o <= mx;
  double t0 = (mn - o) / d, t1 = (mx - o) / d;
  if (t0 > t1) std::swap(t0, t1);
  *lo = std::max(*lo, t0);
  *hi = std::min(*hi, t1);
  return *lo <= *hi;
}

/// Entry parameter t >= 0 of the ray into the solid, when it enters it at all.
std::optional<double> enter(double lo, double hi) {
  if (lo > hi || hi < 0.0) return std::nullopt;
  return std::max(lo, 0.0);
}

std::optional<double> hitCylinder(const Cylinder& c, const Vec3& o, const Vec3& d) {
  double lo = -kInf, hi = kInf;
  const double ox = o.x() - c.axis.x(), oy = o.y() - c.axis.y();
  const double a = d.x() * d.x() + d.y() * d.y();
  const double cc = ox * ox + oy * oy - c.radius * c.radius;
  if (a < kTinyDirection) {
    if (cc > 0.0) return std::nullopt;  // vertical ray outside the circle
  } else {
    const double half_b = ox * d.x() + oy * d.y();
    const double disc = half_b * half_b - a * cc;
    if (disc < 0.0) return std::nullopt;
    const double s = std::sqrt(disc);
    lo = (-half_b - s) / a;
    hi = (-half_b + s) / a;
  }
  if (!slab(o.z(), d.z(), c.z_min, c.z_max, &lo, &hi)) return std::nullopt;
  return enter(lo, hi);
}

/// A wall as an oriented box: its frame's axes and half extents.
struct WallBox {
  Vec3 centre{Vec3::Zero()};  ///< of the box (base raised by half the height)
  Vec3 u{Vec3::UnitX()}, n{Vec3::UnitY()};
  Vec3 half{Vec3::Zero()};
  explicit WallBox(const Wall& w)
      : centre(w.base + Vec3(0, 0, 0.5 * w.height)),
        u(std::cos(w.yaw), std::sin(w.yaw), 0.0),
        n(-std::sin(w.yaw), std::cos(w.yaw), 0.0),
        half(0.5 * w.length, 0.5 * w.thickness, 0.5 * w.height) {}
};

std::optional<double> hitWall(const WallBox& w, const Vec3& o, const Vec3& d) {
  const Vec3 q = o - w.centre;
  const Vec3 ol(q.dot(w.u), q.dot(w.n), q.z()), dl(d.dot(w.u), d.dot(w.n), d.z());
  double lo = -kInf, hi = kInf;
  for (int k = 0; k < 3; ++k)
    if (!slab(ol[k], dl[k], -w.half[k], w.half[k], &lo, &hi)) return std::nullopt;
  return enter(lo, hi);
}

/// Where o + t d (d a unit vector) is within `radius` of `c`: t in [lo, hi]; false if nowhere.
bool sphereSpan(const Vec3& c, double radius, const Vec3& o, const Vec3& d, double* lo,
                double* hi) {
  const Vec3 oc = o - c;
  const double b = oc.dot(d);
  const double disc = b * b - (oc.squaredNorm() - radius * radius);
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  *lo = -b - s;
  *hi = -b + s;
  return true;
}

/// A capsule is the union of two balls and the cylinder between them, each convex:
/// the ray enters the union where it first enters one of them.
std::optional<double> hitCapsule(const Capsule& c, const Vec3& o, const Vec3& d) {
  std::optional<double> best;
  const auto keep = [&best](std::optional<double> t) {
    if (t && (!best || *t < *best)) best = t;
  };
  for (const Vec3& end : {c.a, c.b}) {
    double lo, hi;
    if (sphereSpan(end, c.radius, o, d, &lo, &hi)) keep(enter(lo, hi));
  }
  const Vec3 axis = c.b - c.a;
  const double length = axis.norm();
  if (length <= 0.0) return best;
  const Vec3 w = axis / length;
  const Vec3 q = o - c.a;
  // The ray and its start across the axis: a quadratic for the side, a slab along the axis.
  const Vec3 q_perp = q - q.dot(w) * w, d_perp = d - d.dot(w) * w;
  double lo = -kInf, hi = kInf;
  const double a = d_perp.squaredNorm();
  const double cc = q_perp.squaredNorm() - c.radius * c.radius;
  if (a < kTinyDirection) {
    if (cc > 0.0) return best;  // parallel to the axis, outside the side
  } else {
    const double half_b = q_perp.dot(d_perp);
    const double disc = half_b * half_b - a * cc;
    if (disc < 0.0) return best;
    const double s = std::sqrt(disc);
    lo = (-half_b - s) / a;
    hi = (-half_b + s) / a;
  }
  if (slab(q.dot(w), d.dot(w), 0.0, length, &lo, &hi)) keep(enter(lo, hi));
  return best;
}

/// In the ellipsoid's frame scaled by its radii the solid is the unit ball; t is unchanged.
std::optional<double> hitEllipsoid(const Ellipsoid& e, const Vec3& o, const Vec3& d) {
  const double c = std::cos(e.yaw), s = std::sin(e.yaw);
  const auto local = [&](const Vec3& v) {
    Vec3 l;
    l.x() = (c * v.x() + s * v.y()) / e.radii.x();
    l.y() = (-s * v.x() + c * v.y()) / e.radii.y();
    l.z() = v.z() / e.radii.z();
    return l;
  };
  const Vec3 q = local(o - e.centre), v = local(d);
  const double a = v.squaredNorm(), half_b = q.dot(v), cc = q.squaredNorm() - 1.0;
  const double disc = half_b * half_b - a * cc;
  if (disc < 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  return enter((-half_b - root) / a, (-half_b + root) / a);
}

std::optional<double> hitPlate(const Plate& p, const Vec3& o, const Vec3& d) {
  const Vec3 ol = p.R_W_P.transpose() * (o - p.centre), dl = p.R_W_P.transpose() * d;
  double lo = -kInf, hi = kInf;
  for (int k = 0; k < 3; ++k)
    if (!slab(ol[k], dl[k], -p.half[k], p.half[k], &lo, &hi)) return std::nullopt;
  return enter(lo, hi);
}

/// Sphere tracing inside the ring's bounding sphere; Ring::distance is the exact
/// Euclidean distance to the solid torus, so no step passes through its surface.
std::optional<double> hitRing(const Ring& r, const Vec3& o, const Vec3& d, double t_max) {
  const Vec3 oc = o - r.centre;
  const double R = r.radius + r.tube;
  const double b = oc.dot(d);
  const double disc = b * b - (oc.squaredNorm() - R * R);
  if (disc < 0.0) return std::nullopt;
  const double s = std::sqrt(disc);
  const double exit = std::min(-b + s, t_max);
  double t = std::max(-b - s, 0.0);
  for (int i = 0; i < kMaxRingSteps && t <= exit; ++i) {
    const double dist = r.distance(o + t * d);
    if (dist <= kRingHitTolerance) return t;
    t += dist;
  }
  return std::nullopt;
}

}  // namespace

// ------------------------------------------------------------ RaycastWorld ---

struct RaycastWorld::Impl {
  bool primitives = false;
  std::vector<Cylinder> cylinders;
  std::vector<Ring> rings;
  std::vector<WallBox> walls;
  std::vector<Wall> wall_shapes;  ///< for culling by exact distance
  std::vector<Capsule> capsules;
  std::vector<Ellipsoid> ellipsoids;
  std::vector<Plate> plates;  ///< the scene's plates and its ground
  // Voxelised points.
  Vec3 origin{Vec3::Zero()};
  double res = 0.1;
  long long n[3] = {0, 0, 0};
  std::vector<std::uint8_t> solid;

  bool occupied(long long i, long long j, long long k) const {
    return solid[static_cast<std::size_t>((k * n[1] + j) * n[0] + i)] != 0;
  }

  /// The primitives with a point within `range` of `o` (no others can be hit).
  struct Nearby {
    std::vector<const Cylinder*> cylinders;
    std::vector<const Ring*> rings;
    std::vector<const WallBox*> walls;
    std::vector<const Capsule*> capsules;
    std::vector<const Ellipsoid*> ellipsoids;
    std::vector<const Plate*> plates;
    bool empty() const {
      return cylinders.empty() && rings.empty() && walls.empty() && capsules.empty() &&
             ellipsoids.empty() && plates.empty();
    }
  };
  Nearby nearby(const Vec3& o, double range) const {
    Nearby out;
    for (const auto& c : capsules)
      if (c.distance(o) <= range) out.capsules.push_back(&c);
    for (const auto& e : ellipsoids)
      if (e.distance(o) <= range) out.ellipsoids.push_back(&e);
    for (const auto& p : plates)
      if (p.distance(o) <= range) out.plates.push_back(&p);
    for (const auto& c : cylinders)
      if (c.distance(o) <= range) out.cylinders.push_back(&c);
    for (const auto& r : rings)
      if (r.distance(o) <= range) out.rings.push_back(&r);
    for (std::size_t i = 0; i < walls.size(); ++i)
      if (wall_shapes[i].distance(o) <= range) out.walls.push_back(&walls[i]);
    return out;
  }

  double castPrimitives(const Nearby& near, const Vec3& o, const Vec3& d, double max_range) const {
    double best = kInf;
    for (const Cylinder* c : near.cylinders)
      if (auto t = hitCylinder(*c, o, d); t && *t < best) best = *t;
    for (const WallBox* w : near.walls)
      if (auto t = hitWall(*w, o, d); t && *t < best) best = *t;
    for (const Capsule* c : near.capsules)
      if (auto t = hitCapsule(*c, o, d); t && *t < best) best = *t;
    for (const Ellipsoid* e : near.ellipsoids)
      if (auto t = hitEllipsoid(*e, o, d); t && *t < best) best = *t;
    for (const Plate* p : near.plates)
      if (auto t = hitPlate(*p, o, d); t && *t < best) best = *t;
    for (const Ring* r : near.rings)
      if (auto t = hitRing(*r, o, d, std::min(best, max_range)); t && *t < best) best = *t;
    return best <= max_range ? best : kInf;
  }

  /// Amanatides-Woo traversal of the voxel cubes; the entry parameter of the first solid one.
  double castVoxels(const Vec3& o, const Vec3& d, double max_range) const {
    double t0 = 0.0, t1 = max_range;
    for (int k = 0; k < 3; ++k)
      if (!slab(o[k], d[k], origin[k], origin[k] + n[k] * res, &t0, &t1)) return kInf;
    const Vec3 p = o + t0 * d;
    long long idx[3];
    int step[3];
    double t_next[3], t_delta[3];
    for (int k = 0; k < 3; ++k) {
      // p is on or inside the grid's box (clipped above), so the cell index is in range.
      const double cell =
          std::clamp(std::floor((p[k] - origin[k]) / res), 0.0, static_cast<double>(n[k] - 1));
      idx[k] = static_cast<long long>(cell);
      if (std::fabs(d[k]) < kTinyDirection) {
        step[k] = 0;
        t_next[k] = t_delta[k] = kInf;
        continue;
      }
      step[k] = d[k] > 0.0 ? 1 : -1;
      // From the origin itself rather than the entry point: no accumulated rounding.
      const double boundary = origin[k] + static_cast<double>(idx[k] + (d[k] > 0.0 ? 1 : 0)) * res;
      t_next[k] = (boundary - o[k]) / d[k];
      t_delta[k] = res / std::fabs(d[k]);
    }
    double t = t0;
    for (;;) {
      if (occupied(idx[0], idx[1], idx[2])) return t;
      const int k = t_next[0] <= t_next[1] ? (t_next[0] <= t_next[2] ? 0 : 2)
                                           : (t_next[1] <= t_next[2] ? 1 : 2);
      t = std::max(t, t_next[k]);
      if (t > t1) return kInf;
      idx[k] += step[k];
      if (idx[k] < 0 || idx[k] >= n[k]) return kInf;
      t_next[k] += t_delta[k];
    }
  }
};

RaycastWorld::RaycastWorld(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.primitives = scene.hasPrimitives();
  if (m.primitives) {
    m.cylinders = scene.cylinders;
    m.rings = scene.rings;
    m.wall_shapes = scene.walls;
    for (const auto& w : scene.walls) m.walls.emplace_back(w);
    m.capsules = scene.capsules;
    m.ellipsoids = scene.ellipsoids;
    m.plates = scene.plates;
    if (scene.ground) m.plates.push_back(*scene.ground);
    return;
  }
  if (!(scene.resolution > 0.0))
    throw ConfigError(fmt::format("sensor raycasting: the scene's resolution {:g} m must be > 0",
                                  scene.resolution));
  m.res = scene.resolution;
  m.origin = scene.bounds.isEmpty() ? Vec3::Zero() : scene.bounds.min();
  double cells = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double extent = scene.bounds.isEmpty() ? 0.0 : scene.bounds.max()[k] - m.origin[k];
    m.n[k] = std::max(1LL, static_cast<long long>(std::ceil(extent / m.res - 1e-9)));
    cells *= static_cast<double>(m.n[k]);
  }
  if (cells > kMaxVoxelCells)
    throw ConfigError(fmt::format(
        "sensor raycasting: voxelising the scene at {:g} m needs {:.3g} cells (limit {:.3g}); "
        "raise scene.resolution",
        m.res, cells, kMaxVoxelCells));
  m.solid.assign(static_cast<std::size_t>(cells), 0);
  for (const Vec3& p : scene.points) {
    if (!p.allFinite()) continue;
    long long idx[3];
    bool inside = true;
    for (int k = 0; k < 3 && inside; ++k) {
      // Range-checked as a double first: converting a far-away point would overflow.
      const double cell = std::floor((p[k] - m.origin[k]) / m.res);
      inside = cell >= 0.0 && cell < static_cast<double>(m.n[k]);
      idx[k] = inside ? static_cast<long long>(cell) : 0;
    }
    if (inside) m.solid[static_cast<std::size_t>((idx[2] * m.n[1] + idx[1]) * m.n[0] + idx[0])] = 1;
  }
}

RaycastWorld::~RaycastWorld() = default;
RaycastWorld::RaycastWorld(RaycastWorld&&) noexcept = default;
RaycastWorld& RaycastWorld::operator=(RaycastWorld&&) noexcept = default;

bool RaycastWorld::usesPrimitives() const {
  return impl_->primitives;
}

std::optional<double> RaycastWorld::cast(const Vec3& origin_W, const Vec3& dir_W,
                                         double max_range) const {
  std::vector<double> ranges;
  castAll(origin_W, PointList{dir_W}, max_range, &ranges);
  if (!std::isfinite(ranges[0])) return std::nullopt;
  return ranges[0];
}

void RaycastWorld::castAll(const Vec3& origin_W, const PointList& dirs_W, double max_range,
                           std::vector<double>* ranges) const {
  const Impl& m = *impl_;
  ranges->assign(dirs_W.size(), kInf);
  if (!origin_W.allFinite() || !(max_range > 0.0)) return;
  if (m.primitives) {
    const Impl::Nearby near = m.nearby(origin_W, max_range);
    if (near.empty()) return;
    for (std::size_t i = 0; i < dirs_W.size(); ++i)
      (*ranges)[i] = m.castPrimitives(near, origin_W, dirs_W[i], max_range);
  } else {
    for (std::size_t i = 0; i < dirs_W.size(); ++i)
      (*ranges)[i] = m.castVoxels(origin_W, dirs_W[i], max_range);
  }
}

// --------------------------------------------------------- SimulatedSensor ---

const char* toString(SensorKind kind) {
  switch (kind) {
    case SensorKind::kDepthCamera:
      return "depth";
    case SensorKind::kLidar:
      return "lidar";
  }
  return "?";
}

namespace {

void checkNoise(const RangeNoise& noise, const char* who) {
  if (!(noise.stddev >= 0.0) || !(noise.quadratic >= 0.0) || !std::isfinite(noise.stddev) ||
      !std::isfinite(noise.quadratic))
    throw ConfigError(
        fmt::format("{}: range noise stddev = {:g} m and quadratic = {:g} 1/m must "
                    "be finite and >= 0",
                    who, noise.stddev, noise.quadratic));
}

void checkRange(double range, const char* who) {
  if (!(range > 0.0) || !std::isfinite(range))
    throw ConfigError(fmt::format("{}: range = {:g} m must be finite and > 0", who, range));
}

/// Uniform in (0, 1] from the engine's top 53 bits (the standard distributions are not portable).
double unitOpen(std::mt19937_64& engine) {
  return (static_cast<double>(engine() >> 11) + 1.0) * 0x1.0p-53;
}

double gaussian(std::mt19937_64& engine) {
  const double u1 = unitOpen(engine), u2 = unitOpen(engine);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

/// The fractional part of a low-discrepancy sequence (additive recurrence).
double shiftFraction(std::size_t index, double alpha) {
  const double x = 0.5 + static_cast<double>(index) * alpha;
  return x - std::floor(x);
}

}  // namespace

SimulatedSensor SimulatedSensor::depthCamera(const DepthCameraConfig& c, std::uint64_t seed) {
  const char* who = "depth camera";
  if (!(c.fov_horizontal_deg > 0.0 && c.fov_horizontal_deg < 180.0) ||
      !(c.fov_vertical_deg > 0.0 && c.fov_vertical_deg < 180.0))
    throw ConfigError(
        fmt::format("{}: field of view {:g} x {:g} deg must be in (0, 180) on both "
                    "axes (a pinhole camera)",
                    who, c.fov_horizontal_deg, c.fov_vertical_deg));
  if (c.width < 1 || c.height < 1)
    throw ConfigError(fmt::format("{}: {} x {} px must be at least 1 x 1", who, c.width, c.height));
  checkRange(c.max_range, who);
  checkNoise(c.noise, who);
  SimulatedSensor s;
  s.kind_ = SensorKind::kDepthCamera;
  s.max_range_ = c.max_range;
  s.noise_ = c.noise;
  s.engine_.seed(seed);
  const double tx = std::tan(0.5 * c.fov_horizontal_deg * kDegToRad);
  const double ty = std::tan(0.5 * c.fov_vertical_deg * kDegToRad);
  s.directions_S_.reserve(static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height));
  // Row by row from the top; pixel centres. Image right is -y in S, image down is -z.
  for (int v = 0; v < c.height; ++v) {
    const double y_img = ((v + 0.5) / c.height * 2.0 - 1.0) * ty;
    for (int u = 0; u < c.width; ++u) {
      const double x_img = ((u + 0.5) / c.width * 2.0 - 1.0) * tx;
      s.directions_S_.push_back(Vec3(1.0, -x_img, -y_img).normalized());
    }
  }
  s.description_ =
      fmt::format("depth camera {:g} x {:g} deg, {} x {} px, {:g} m", c.fov_horizontal_deg,
                  c.fov_vertical_deg, c.width, c.height, c.max_range);
  if (c.noise.enabled())
    s.description_ += fmt::format(", noise {:g} m + {:g} r^2", c.noise.stddev, c.noise.quadratic);
  return s;
}

SimulatedSensor SimulatedSensor::lidar(const LidarConfig& c, std::uint64_t seed) {
  const char* who = "lidar";
  if (!(c.fov_horizontal_deg > 0.0 && c.fov_horizontal_deg <= 360.0))
    throw ConfigError(fmt::format("{}: horizontal field of view {:g} deg must be in (0, 360]", who,
                                  c.fov_horizontal_deg));
  if (!(c.elevation_min_deg >= -90.0 && c.elevation_max_deg <= 90.0 &&
        c.elevation_min_deg < c.elevation_max_deg))
    throw ConfigError(
        fmt::format("{}: elevations {:g} to {:g} deg must satisfy -90 <= min < max "
                    "<= 90",
                    who, c.elevation_min_deg, c.elevation_max_deg));
  if (c.rays_horizontal < 1 || c.rays_vertical < 1)
    throw ConfigError(fmt::format("{}: {} x {} rays must be at least 1 x 1", who, c.rays_horizontal,
                                  c.rays_vertical));
  checkRange(c.max_range, who);
  checkNoise(c.noise, who);
  SimulatedSensor s;
  s.kind_ = SensorKind::kLidar;
  s.max_range_ = c.max_range;
  s.noise_ = c.noise;
  s.engine_.seed(seed);
  s.shift_ = c.shift_pattern;
  s.rays_h_ = c.rays_horizontal;
  s.rays_v_ = c.rays_vertical;
  s.azimuth_step_ = c.fov_horizontal_deg * kDegToRad / c.rays_horizontal;
  s.azimuth0_ = -0.5 * c.fov_horizontal_deg * kDegToRad;
  s.elevation_step_ = (c.elevation_max_deg - c.elevation_min_deg) * kDegToRad / c.rays_vertical;
  s.elevation0_ = c.elevation_min_deg * kDegToRad;
  s.directions_S_ = s.directionsS(0);
  s.description_ = fmt::format("lidar {:g} deg x [{:g}, {:g}] deg, {} x {} rays, {:g} m",
                               c.fov_horizontal_deg, c.elevation_min_deg, c.elevation_max_deg,
                               c.rays_horizontal, c.rays_vertical, c.max_range);
  if (c.noise.enabled())
    s.description_ += fmt::format(", noise {:g} m + {:g} r^2", c.noise.stddev, c.noise.quadratic);
  return s;
}

PointList SimulatedSensor::directionsS(std::size_t index) const {
  if (kind_ == SensorKind::kDepthCamera || (!shift_ && !directions_S_.empty()))
    return directions_S_;
  // Offsets in units of the grid spacing: 0.5 (cell centres) for capture 0.
  const double fa = shift_ ? shiftFraction(index, 0.6180339887498949) : 0.5;
  const double fe = shift_ ? shiftFraction(index, 0.7548776662466927) : 0.5;
  PointList dirs;
  dirs.reserve(static_cast<std::size_t>(rays_h_) * static_cast<std::size_t>(rays_v_));
  for (int j = 0; j < rays_v_; ++j) {
    const double e = elevation0_ + (j + fe) * elevation_step_;
    const double ce = std::cos(e), se = std::sin(e);
    for (int i = 0; i < rays_h_; ++i) {
      const double a = azimuth0_ + (i + fa) * azimuth_step_;
      dirs.emplace_back(ce * std::cos(a), ce * std::sin(a), se);
    }
  }
  return dirs;
}

SensorScan SimulatedSensor::capture(const RaycastWorld& world, const Eigen::Isometry3d& T_W_S) {
  const Stopwatch watch;
  SensorScan scan;
  const Vec3 origin = T_W_S.translation();
  const Eigen::Matrix3d R = T_W_S.linear();
  // The camera's and an unshifted LiDAR's rays are fixed: no copy per frame.
  PointList shifted;
  if (kind_ == SensorKind::kLidar && shift_) shifted = directionsS(captures_);
  const PointList& dirs_S = shifted.empty() ? directions_S_ : shifted;
  ++captures_;
  scan.directions_W.reserve(dirs_S.size());
  for (const Vec3& d : dirs_S) scan.directions_W.push_back((R * d).normalized());
  world.castAll(origin, scan.directions_W, max_range_, &scan.ranges);
  scan.frame.T_W_S = T_W_S;
  scan.frame.max_range = max_range_;
  scan.frame.points_W.reserve(dirs_S.size());
  const double miss = kMissRangeFactor * max_range_;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    double& r = scan.ranges[i];
    if (std::isfinite(r) && noise_.enabled()) {
      r += (noise_.stddev + noise_.quadratic * r * r) * gaussian(engine_);
      r = std::max(r, 0.0);
      if (r > max_range_) r = kInf;  // pushed out of range: the sensor reports nothing
    }
    const bool hit = std::isfinite(r);
    scan.hits += hit ? 1 : 0;
    scan.frame.points_W.push_back(origin + scan.directions_W[i] * (hit ? r : miss));
  }
  scan.cast_ms = watch.elapsedMs();
  return scan;
}

Eigen::Isometry3d sensorPose(const Vec3& p_W, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = p_W;
  return T;
}

}  // namespace poiplan::sim
