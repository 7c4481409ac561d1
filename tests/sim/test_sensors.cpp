// Simulated sensors against brute-force ray marching, and their frames in a real map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <unordered_set>

#include "poiplan/error.hpp"
#include "poiplan/sim/sensors.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::sim;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A small scene of every primitive kind around the origin.
Scene primitiveScene() {
  Scene s;
  s.bounds = Box3(Vec3(-6, -6, 0), Vec3(6, 6, 4));
  s.resolution = 0.1;
  Cylinder c;
  c.axis = Vec3(2.0, 0.3, 0);
  c.radius = 0.25;
  c.z_min = 0.0;
  c.z_max = 2.0;  // its top cap is in view
  s.cylinders.push_back(c);
  c.axis = Vec3(1.5, -1.2, 0);
  c.radius = 0.1;
  c.z_max = 4.0;
  s.cylinders.push_back(c);
  Ring r;
  r.centre = Vec3(3.0, 1.5, 1.5);
  r.yaw = 0.4;
  r.radius = 0.8;
  r.tube = 0.1;
  s.rings.push_back(r);
  r.centre = Vec3(-2.5, 0.5, 1.2);
  r.yaw = 1.7;
  s.rings.push_back(r);
  Wall w;
  w.base = Vec3(4.0, -1.0, 0.0);
  w.yaw = 0.9;
  w.length = 3.0;
  w.thickness = 0.2;
  w.height = 2.5;
  s.walls.push_back(w);
  w.base = Vec3(0.0, 3.5, 0.0);
  w.yaw = 0.1;
  s.walls.push_back(w);
  return s;
}

/// The first parameter t (to ~1e-7 m) at which o + t d is inside a solid, by marching
/// in steps of `step` and bisecting the crossing; infinity when no sample is inside.
template <class Inside>
double marchToFirstInside(const Inside& inside, const Vec3& o, const Vec3& d, double max_range,
                          double step) {
  if (inside(o)) return 0.0;
  double lo = 0.0;
  for (double t = step; t <= max_range + 1e-12; t += step) {
    if (!inside(o + t * d)) {
      lo = t;
      continue;
    }
    double hi = t;
    while (hi - lo > 1e-7) {
      const double mid = 0.5 * (lo + hi);
      (inside(o + mid * d) ? hi : lo) = mid;
    }
    return hi;
  }
  return std::numeric_limits<double>::infinity();
}

/// Compares a scan's ranges with brute force; a cast hit that brute force stepped over must
/// lie on a surface (`on_surface`) and be rare (grazing rays whose chord is below the step).
template <class Inside, class OnSurface>
void expectMatchesBruteForce(const SensorScan& scan, const Inside& inside,
                             const OnSurface& on_surface, double max_range, double step,
                             double tolerance) {
  const Vec3 o = scan.frame.T_W_S.translation();
  std::size_t grazing = 0, hits = 0;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const Vec3& d = scan.directions_W[i];
    const double brute = marchToFirstInside(inside, o, d, max_range, step);
    const double cast = scan.ranges[i];
    hits += std::isfinite(brute) ? 1 : 0;
    // Brute force found a point inside: the ray enters a solid no later than that.
    if (std::isfinite(brute)) {
      ASSERT_LE(cast, brute + tolerance) << "ray " << i;
    }
    if (std::isfinite(cast) && !(cast >= brute - tolerance)) {
      // A chord shorter than the step: marching finely from just before the hit finds it.
      ++grazing;
      const Vec3 before = o + (cast - 1e-4) * d;
      const double fine = marchToFirstInside(inside, before, d, 3.0 * step, 1e-6);
      EXPECT_NEAR(cast - 1e-4 + fine, cast, tolerance + 2e-6)
          << "ray " << i << " hit at " << cast << " m; brute force: " << brute;
      EXPECT_TRUE(on_surface(o + cast * d)) << "ray " << i;
    }
    // The frame's point: the hit, or beyond the range for a miss.
    const Vec3 expected = o + d * (std::isfinite(cast) ? cast : kMissRangeFactor * max_range);
    EXPECT_LT((scan.frame.points_W[i] - expected).norm(), 1e-9);
  }
  EXPECT_EQ(scan.hits,
            static_cast<std::size_t>(std::count_if(scan.ranges.begin(), scan.ranges.end(),
                                                   [](double r) { return std::isfinite(r); })));
  EXPECT_GT(hits, scan.ranges.size() / 10) << "the test should see obstacles";
  EXPECT_LE(grazing, scan.ranges.size() / 30 + 1);
}

}  // namespace

TEST(RaycastWorld, PrimitivesMatchBruteForceMarching) {
  const Scene scene = primitiveScene();
  const RaycastWorld world(scene);
  ASSERT_TRUE(world.usesPrimitives());
  const auto inside = [&](const Vec3& p) { return scene.primitiveDistance(p) <= 0.0; };
  const auto on_surface = [&](const Vec3& p) { return scene.primitiveDistance(p) < 1e-5; };

  DepthCameraConfig cam;
  cam.width = 24;
  cam.height = 18;
  cam.max_range = 4.0;
  SimulatedSensor camera = SimulatedSensor::depthCamera(cam);
  for (const double yaw : {0.0, 0.5, -0.6}) {
    const SensorScan scan = camera.capture(world, sensorPose(Vec3(0.2, -0.1, 1.6), yaw));
    expectMatchesBruteForce(scan, inside, on_surface, cam.max_range, 2e-3, 1e-5);
  }
  LidarConfig lc;
  lc.rays_horizontal = 48;
  lc.rays_vertical = 6;
  lc.max_range = 4.5;
  SimulatedSensor lidar = SimulatedSensor::lidar(lc);
  const SensorScan scan = lidar.capture(world, sensorPose(Vec3(0.5, 0.5, 1.0), 0.3));
  expectMatchesBruteForce(scan, inside, on_surface, lc.max_range, 2e-3, 1e-5);
}

TEST(RaycastWorld, NewGeneratorPrimitivesMatchBruteForceMarching) {
  // Poles, boulders, wires, plates and the ground of generated scenes, each looked at.
  for (const char* generator : {"poles", "boulders"}) {
    SCOPED_TRACE(generator);
    SceneOptions o;
    o.generator = generator;
    o.density = Density::kHigh;
    o.size = Vec3(12, 12, 4);
    o.seed = 3;
    const Scene scene = generateScene(o);
    const RaycastWorld world(scene);
    ASSERT_TRUE(world.usesPrimitives());
    // primitiveDistance(p) <= 0, without solving for the ellipsoids' distances.
    const auto inside = [&](const Vec3& p) {
      const auto in = [&p](const auto& shapes) {
        return std::any_of(shapes.begin(), shapes.end(),
                           [&p](const auto& s) { return s.distance(p) <= 0.0; });
      };
      return scene.ground->distance(p) <= 0.0 || in(scene.capsules) || in(scene.cylinders) ||
             in(scene.plates) ||
             std::any_of(scene.ellipsoids.begin(), scene.ellipsoids.end(),
                         [&p](const Ellipsoid& e) { return e.contains(p); });
    };
    const auto on_surface = [&](const Vec3& p) { return scene.primitiveDistance(p) < 1e-5; };

    // A point on one primitive of each kind; the camera 2 m from it, looking at it.
    std::vector<std::pair<std::string, Vec3>> targets;
    const auto wire = [](const Capsule& c) { return c.radius < 0.1; };
    for (const auto& c : scene.capsules) {
      const Vec3 p = wire(c) ? c.a : c.a + (c.b - c.a) * (1.5 / (c.b.z() - c.a.z()));
      targets.emplace_back(wire(c) ? "wire" : "pole", p);
      if (targets.size() == 2) break;
    }
    if (!scene.ellipsoids.empty()) targets.emplace_back("boulder", scene.ellipsoids[0].centre);
    if (!scene.plates.empty()) targets.emplace_back("plate", scene.plates[0].centre);
    std::set<std::string> kinds_hit;
    const auto kindAt = [&](const Vec3& p) -> std::string {
      for (const auto& c : scene.capsules)
        if (c.distance(p) < 1e-5) return wire(c) ? "wire" : "pole";
      for (const auto& e : scene.ellipsoids)
        if (e.distance(p) < 1e-5) return "boulder";
      for (const auto& b : scene.plates)
        if (b.distance(p) < 1e-5) return "plate";
      if (scene.ground->distance(p) < 1e-5) return "ground";
      return "other";
    };

    DepthCameraConfig cam;
    cam.width = 24;
    cam.height = 18;
    cam.max_range = 4.0;
    SimulatedSensor camera = SimulatedSensor::depthCamera(cam);
    for (const auto& [kind, target] : targets) {
      SCOPED_TRACE(kind);
      bool looked = false;
      for (int k = 0; k < 8 && !looked; ++k) {
        const double heading = k * kPi / 4;
        Vec3 eye = target + 2.0 * Vec3(std::cos(heading), std::sin(heading), 0.0);
        eye.z() = std::clamp(eye.z(), 0.8, 3.5);
        if (!scene.bounds.contains(eye) || scene.primitiveDistance(eye) < 0.3) continue;
        const Vec3 to = target - eye;
        const SensorScan scan = camera.capture(world, sensorPose(eye, std::atan2(to.y(), to.x())));
        expectMatchesBruteForce(scan, inside, on_surface, cam.max_range, 2e-3, 1e-5);
        for (std::size_t i = 0; i < scan.ranges.size(); ++i)
          if (std::isfinite(scan.ranges[i]))
            kinds_hit.insert(kindAt(eye + scan.ranges[i] * scan.directions_W[i]));
        looked = true;
      }
      EXPECT_TRUE(looked) << "no free point 2 m from the " << kind;
    }
    LidarConfig lc;
    lc.rays_horizontal = 48;
    lc.rays_vertical = 8;
    lc.elevation_min_deg = -40.0;
    lc.max_range = 4.5;
    SimulatedSensor lidar = SimulatedSensor::lidar(lc);
    const SensorScan scan = lidar.capture(world, sensorPose(Vec3(0.3, -0.2, 1.5), 0.3));
    if (scene.primitiveDistance(Vec3(0.3, -0.2, 1.5)) > 0.0)
      expectMatchesBruteForce(scan, inside, on_surface, lc.max_range, 2e-3, 1e-5);

    const std::set<std::string> want =
        o.generator == "poles" ? std::set<std::string>{"pole", "ground"}
                               : std::set<std::string>{"boulder", "wire", "plate", "ground"};
    for (const auto& kind : want) EXPECT_TRUE(kinds_hit.count(kind)) << kind << " never hit";
  }
}

TEST(RaycastWorld, CapsuleEllipsoidAndPlateHitsAreExact) {
  // Rays with hand-computed entry points, from outside and from inside.
  Scene s;
  s.bounds = Box3(Vec3(-5, -5, 0), Vec3(5, 5, 4));
  s.capsules.push_back(Capsule{Vec3(2, 0, 1), Vec3(2, 0, 3), 0.5});
  s.ellipsoids.push_back(Ellipsoid{Vec3(-2, 0, 1), kPi / 2, Vec3(1.0, 0.5, 0.25)});
  Plate plate;
  plate.centre = Vec3(0, 3, 2);
  plate.half = Vec3(1.0, 0.5, 0.1);
  s.plates.push_back(plate);
  Plate ground;
  ground.centre = Vec3(0, 0, 0.1);
  ground.half = Vec3(5, 5, 0.1);
  s.ground = ground;
  const RaycastWorld world(s);
  const Vec3 o(0, 0, 1);
  const auto cast = [&](const Vec3& from, const Vec3& d) {
    const auto t = world.cast(from, d.normalized(), 10.0);
    return t ? *t : -1.0;
  };
  EXPECT_NEAR(cast(o, Vec3::UnitX()), 1.5, 1e-12);               // the capsule's side
  EXPECT_NEAR(cast(Vec3(2, 0, 4), -Vec3::UnitZ()), 0.5, 1e-12);  // its top cap
  // Slanted onto the cap: the ball |p - (2, 0, 3)| = 0.5 from 1 m above its centre.
  const Vec3 slant = Vec3(0.3, 0, -1).normalized();
  const double b = Vec3(0, 0, 1).dot(slant);
  EXPECT_NEAR(cast(Vec3(2, 0, 4), slant), -b - std::sqrt(b * b - (1.0 - 0.25)), 1e-12);
  EXPECT_NEAR(cast(o, -Vec3::UnitX()), 2.0 - 0.5, 1e-12);  // the ellipsoid, its 0.5 m semi-axis
  EXPECT_NEAR(cast(Vec3(-2, 3, 1), -Vec3::UnitY()), 2.0, 1e-12);  // its 1 m one, along y
  EXPECT_NEAR(cast(Vec3(-2, 0, 3), -Vec3::UnitZ()), 2.0 - 0.25, 1e-12);
  EXPECT_NEAR(cast(Vec3(0, 3, 3), -Vec3::UnitZ()), 0.9, 1e-12);    // the plate's top
  EXPECT_NEAR(cast(Vec3(0, 0, 3.5), -Vec3::UnitZ()), 3.3, 1e-12);  // the ground's top
  EXPECT_EQ(cast(Vec3(2, 0, 2), Vec3::UnitY()), 0.0);              // inside the capsule
  EXPECT_EQ(cast(Vec3(-2, 0, 1), Vec3::UnitY()), 0.0);             // inside the ellipsoid
  EXPECT_LT(cast(Vec3(0, 0, 1.5), Vec3(0, -1, 0.3)), 0.0);         // up and away: a miss
}

TEST(RaycastWorld, VoxelisedPointsMatchBruteForceMarching) {
  // A generated forest without its primitives: only the points remain, as from a file.
  SceneOptions o;
  o.generator = "forest";
  o.density = Density::kHigh;
  o.size = Vec3(10, 10, 3);
  o.seed = 4;
  Scene scene = generateScene(o);
  scene.cylinders.clear();
  scene.rings.clear();
  ASSERT_FALSE(scene.points.empty());
  const RaycastWorld world(scene);
  ASSERT_FALSE(world.usesPrimitives());

  const Vec3 origin = scene.bounds.min();
  const double r = scene.resolution;
  const auto key = [&](const Vec3& p) {
    const Eigen::Array3d k = ((p - origin) / r).array().floor();
    return (static_cast<long long>(k.x()) * 1000 + static_cast<long long>(k.y())) * 1000 +
           static_cast<long long>(k.z());
  };
  std::unordered_set<long long> solid;
  for (const Vec3& p : scene.points) solid.insert(key(p));
  const auto inside = [&](const Vec3& p) {
    return scene.bounds.contains(p) && solid.count(key(p)) != 0;
  };
  // On the face of a solid voxel: a tiny step either way along some axis lands in one.
  const auto on_surface = [&](const Vec3& p) {
    for (int a = 0; a < 3; ++a)
      for (const double s : {-1e-6, 1e-6})
        if (inside(p + s * Vec3::Unit(a))) return true;
    return false;
  };
  DepthCameraConfig cam;
  cam.width = 40;
  cam.height = 30;
  cam.max_range = 4.0;
  SimulatedSensor camera = SimulatedSensor::depthCamera(cam);
  // Inside the scene, and from outside looking in (the ray is clipped to the grid first).
  for (const auto& [p, yaw] :
       {std::pair<Vec3, double>{Vec3(0.05, 0.0, 1.5), 0.2}, {Vec3(-6.0, 0.3, 1.2), 0.05}}) {
    if (inside(p)) continue;
    const SensorScan scan = camera.capture(world, sensorPose(p, yaw));
    expectMatchesBruteForce(scan, inside, on_surface, cam.max_range, 1e-3, 1e-6);
  }
}

TEST(RaycastWorld, StartingInsideASolidHitsAtZero) {
  const Scene scene = primitiveScene();
  const RaycastWorld world(scene);
  const auto t = world.cast(Vec3(2.0, 0.3, 1.0), Vec3::UnitX(), 5.0);
  ASSERT_TRUE(t);
  EXPECT_EQ(*t, 0.0);
  EXPECT_FALSE(world.cast(Vec3(-5, -5, 3.9), Vec3::UnitZ(), 5.0));  // up and out of everything
}

TEST(SimulatedSensor, CameraRaysSpanTheFieldOfView) {
  DepthCameraConfig c;
  c.width = 9;
  c.height = 7;
  const SimulatedSensor s = SimulatedSensor::depthCamera(c);
  const PointList d = s.directionsS(0);
  ASSERT_EQ(d.size(), 63u);
  // The middle pixel looks straight ahead; the corners half a pixel inside the field of view.
  EXPECT_LT((d[3 * 9 + 4] - Vec3::UnitX()).norm(), 1e-12);
  const double tx = std::tan(0.5 * c.fov_horizontal_deg * kPi / 180.0) * (1.0 - 1.0 / 9.0);
  const double ty = std::tan(0.5 * c.fov_vertical_deg * kPi / 180.0) * (1.0 - 1.0 / 7.0);
  EXPECT_NEAR(d[0].y() / d[0].x(), tx, 1e-12);  // top left: +y is left
  EXPECT_NEAR(d[0].z() / d[0].x(), ty, 1e-12);  // and up
  EXPECT_NEAR(d[62].y() / d[62].x(), -tx, 1e-12);
  for (const Vec3& v : d) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
  EXPECT_NE(s.description().find("87 x 58 deg, 9 x 7 px, 5 m"), std::string::npos);
}

TEST(SimulatedSensor, LidarCoversItsElevationsAndShiftsEachFrame) {
  LidarConfig c;
  c.rays_horizontal = 36;
  c.rays_vertical = 5;
  const SimulatedSensor s = SimulatedSensor::lidar(c);
  const PointList d0 = s.directionsS(0), d1 = s.directionsS(1);
  ASSERT_EQ(d0.size(), 180u);
  double lo = 90, hi = -90;
  for (const Vec3& v : d0) {
    const double e = std::asin(v.z()) * 180.0 / kPi;
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  const double half_step = 0.5 * (c.elevation_max_deg - c.elevation_min_deg) / 5;
  EXPECT_NEAR(lo, c.elevation_min_deg + half_step, 1e-9);
  EXPECT_NEAR(hi, c.elevation_max_deg - half_step, 1e-9);
  EXPECT_GT((d0[7] - d1[7]).norm(), 1e-3);  // the pattern moved
  LidarConfig fixed = c;
  fixed.shift_pattern = false;
  const SimulatedSensor f = SimulatedSensor::lidar(fixed);
  EXPECT_LT((f.directionsS(0)[7] - f.directionsS(3)[7]).norm(), 1e-15);
}

TEST(SimulatedSensor, PoseTurnsTheRays) {
  Scene scene;
  scene.bounds = Box3(Vec3(-5, -5, 0), Vec3(5, 5, 3));
  Wall w;  // along x at y = 2, 3 m long: out of view straight ahead
  w.base = Vec3(0, 2.0, 0);
  w.length = 3;
  w.thickness = 0.2;
  w.height = 3;
  scene.walls.push_back(w);
  const RaycastWorld world(scene);
  DepthCameraConfig c;
  c.width = 3;
  c.height = 3;
  SimulatedSensor cam = SimulatedSensor::depthCamera(c);
  const SensorScan ahead = cam.capture(world, sensorPose(Vec3(0, 0, 1.5), 0.0));
  EXPECT_EQ(ahead.hits, 0u);
  const SensorScan left = cam.capture(world, sensorPose(Vec3(0, 0, 1.5), 0.5 * kPi));
  EXPECT_EQ(left.hits, 9u);
  EXPECT_NEAR(left.ranges[4], 1.9, 1e-9);  // the centre ray meets the wall's face at y = 1.9
}

TEST(SimulatedSensor, NoiseIsSeededAndHasTheConfiguredSpread) {
  Scene scene;
  scene.bounds = Box3(Vec3(-5, -5, 0), Vec3(5, 5, 3));
  Wall w;  // across x at x = 3
  w.base = Vec3(3.1, 0, -1.0);
  w.yaw = 0.5 * kPi;
  w.length = 9;
  w.thickness = 0.2;
  w.height = 5;  // fills the whole image
  scene.walls.push_back(w);
  const RaycastWorld world(scene);
  DepthCameraConfig c;
  c.width = 40;
  c.height = 30;
  c.noise.stddev = 0.02;
  const auto pose = sensorPose(Vec3(0, 0, 1.5), 0.0);
  SimulatedSensor a = SimulatedSensor::depthCamera(c, 5), b = SimulatedSensor::depthCamera(c, 5),
                  other = SimulatedSensor::depthCamera(c, 6);
  const SensorScan sa = a.capture(world, pose), sb = b.capture(world, pose),
                   so = other.capture(world, pose);
  EXPECT_EQ(sa.ranges, sb.ranges);
  EXPECT_NE(sa.ranges, so.ranges);
  ASSERT_EQ(sa.hits, sa.ranges.size());
  double sum = 0, sq = 0;
  for (std::size_t i = 0; i < sa.ranges.size(); ++i) {
    const double exact = 3.0 / sa.directions_W[i].x();
    sum += sa.ranges[i] - exact;
    sq += (sa.ranges[i] - exact) * (sa.ranges[i] - exact);
  }
  const double n = static_cast<double>(sa.ranges.size());
  EXPECT_NEAR(sum / n, 0.0, 4 * 0.02 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sq / n), 0.02, 0.002);
  // A second capture draws new noise.
  EXPECT_NE(a.capture(world, pose).ranges, sa.ranges);
}

TEST(SimulatedSensor, RejectsBadConfigurations) {
  DepthCameraConfig c;
  c.fov_horizontal_deg = 180;
  EXPECT_THROW(SimulatedSensor::depthCamera(c), ConfigError);
  c = DepthCameraConfig{};
  c.max_range = 0;
  EXPECT_THROW(SimulatedSensor::depthCamera(c), ConfigError);
  c = DepthCameraConfig{};
  c.noise.stddev = -1;
  EXPECT_THROW(SimulatedSensor::depthCamera(c), ConfigError);
  LidarConfig l;
  l.elevation_min_deg = 10;
  l.elevation_max_deg = 10;
  EXPECT_THROW(SimulatedSensor::lidar(l), ConfigError);
  l = LidarConfig{};
  l.rays_vertical = 0;
  EXPECT_THROW(SimulatedSensor::lidar(l), ConfigError);
}

// Rays without a hit must clear space in the real maps and mark nothing occupied: their
// end points lie beyond max_range, which the maps read as a miss at max_range.
TEST(SimulatedSensor, FramesClearFreeSpaceInTheMaps) {
  auto registry = test::bundledRegistry();
  Scene scene;
  scene.bounds = Box3(Vec3(-6, -6, 0), Vec3(6, 6, 3));
  Cylinder pole;
  pole.axis = Vec3(3.0, 0.0, 0.0);
  pole.radius = 0.2;
  pole.z_max = 3.0;
  scene.cylinders.push_back(pole);
  const RaycastWorld world(scene);
  DepthCameraConfig c;
  c.width = 64;
  c.height = 48;
  SimulatedSensor cam = SimulatedSensor::depthCamera(c);
  const Vec3 p(0.0, 0.0, 1.5);
  const SensorScan scan = cam.capture(world, sensorPose(p, 0.5 * kPi));  // looking along +y
  EXPECT_EQ(scan.hits, 0u);
  const SensorScan seen = cam.capture(world, sensorPose(p, 0.0));  // the pole ahead
  EXPECT_GT(seen.hits, 0u);
  for (const char* name : {"heuristic_map", "esdf_map", "point_map"}) {
    SCOPED_TRACE(name);
    const auto params =
        ParamSet::defaults(registry->find(PluginKind::kMap, name).descriptor.schema, name);
    auto map = registry->makeMap(name, params, {});
    map->reset(scene.bounds);
    map->insertFrame(scan.frame);
    EXPECT_EQ(map->stats().occupied_voxels, 0u);
    EXPECT_EQ(map->occupancy(p + Vec3(0, 2.5, 0)), Occupancy::kFree);
    EXPECT_EQ(map->occupancy(p + Vec3(0, 4.9, 0)), Occupancy::kFree);      // up to the range
    EXPECT_EQ(map->occupancy(p + Vec3(0, -2.0, 0)), Occupancy::kUnknown);  // behind
    map->insertFrame(seen.frame);
    map->insertFrame(seen.frame);  // two hits turn a voxel occupied (p_occupied)
    EXPECT_GT(map->stats().occupied_voxels, 0u);
    EXPECT_EQ(map->occupancy(Vec3(2.85, 0.05, 1.55)), Occupancy::kOccupied);
    EXPECT_EQ(map->occupancy(Vec3(1.5, 0.0, 1.5)), Occupancy::kFree);
  }
}
