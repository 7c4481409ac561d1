// Map kernels (issue #4; results in docs/performance.md "Maps").
//
// Scene: the medium forest of the paper (40 x 40 x 5 m, 80 cylinders and 60
// rings, solid, 0.1 m; poiplan/sim/scene.hpp, seed 7). Sensor frames are cast
// against the scene's voxels: a 320 x 240 depth camera (5 m) and a 32 x 938-ray
// LiDAR (10 m) flying along x at 1.5 m height, 0.1 m between frames; rays that
// hit nothing are reported beyond the range (free space to the range).
//
// Run: poiplan_benchmarks --benchmark_filter=Map --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <memory>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "distance_band.hpp"
#include "esdf_map.hpp"
#include "heuristic_map.hpp"
#include "occupancy_grid.hpp"
#include "poi_set.hpp"
#include "occupancy_map.hpp"
#include "point_map.hpp"
#include "poiplan/sim/scene.hpp"
#include "poiplan/sim/sensors.hpp"

namespace {

using namespace poiplan;
using namespace poiplan::sim;

constexpr double kRes = 0.1;

/// A medium-density forest of `size` at 0.1 m.
Scene mediumForest(const Vec3& size, std::uint64_t seed) {
  SceneOptions o;
  o.generator = "forest";
  o.density = Density::kMedium;
  o.size = size;
  o.seed = seed;
  o.resolution = kRes;
  return generateScene(o);
}

const Scene& forest() {
  static const Scene scene = mediumForest(Vec3(40, 40, 5), 7);
  return scene;
}

/// The scene's occupied voxels as a flat lookup, to cast synthetic sensor rays.
class SceneVoxels {
 public:
  explicit SceneVoxels(const Scene& s) : grid_(s.bounds, kRes), occupied_(grid_.size(), 0) {
    for (const Vec3& p : s.points) {
      const std::uint32_t i = grid_.indexOf(p);
      if (i != map_common::kNoVoxel) occupied_[i] = 1;
    }
  }
  /// First point along the ray inside an occupied voxel, marching in 2 cm steps.
  bool cast(const Vec3& o, const Vec3& dir, double range, Vec3* hit) const {
    for (double t = 0.0; t <= range; t += 0.02) {
      const std::uint32_t i = grid_.indexOf(o + t * dir);
      if (i == map_common::kNoVoxel) return false;
      if (occupied_[i]) {
        *hit = o + t * dir;
        return true;
      }
    }
    return false;
  }
  bool free(const Vec3& p) const {
    const std::uint32_t i = grid_.indexOf(p);
    return i != map_common::kNoVoxel && !occupied_[i];
  }

 private:
  map_common::VoxelGrid grid_;
  std::vector<std::uint8_t> occupied_;
};

const SceneVoxels& sceneVoxels() {
  static const SceneVoxels v(forest());
  return v;
}

/// Sensor positions along x at 1.5 m, 0.1 m apart, clear of obstacles by 0.4 m.
std::vector<Vec3> flightPath(int frames) {
  std::vector<Vec3> path;
  double y = 0.0;
  for (double x = -8.0; int(path.size()) < frames; x += 0.1) {
    while (forest().primitiveDistance(Vec3(x, y, 1.5)) < 0.4) y += 0.1;
    path.emplace_back(x, y, 1.5);
  }
  return path;
}

SensorFrame depthFrame(const Vec3& origin) {
  constexpr int kW = 320, kH = 240;
  constexpr double kF = 200.0;  // 77 x 62 degree field of view
  constexpr double kRange = 5.0;
  SensorFrame f;
  f.T_W_S.translation() = origin;
  f.max_range = kRange;
  f.points_W.reserve(kW * kH);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      // Camera looks along +x, image u along -y, v along -z.
      const Vec3 dir = Vec3(kF, -(u - kW / 2 + 0.5), -(v - kH / 2 + 0.5)).normalized();
      Vec3 hit;
      f.points_W.push_back(
          sceneVoxels().cast(origin, dir, kRange, &hit) ? hit : origin + 1.5 * kRange * dir);
    }
  return f;
}

SensorFrame lidarScan(const Vec3& origin) {
  constexpr int kBeams = 32, kAzimuths = 938;  // 30,016 rays
  constexpr double kRange = 10.0;
  SensorFrame f;
  f.T_W_S.translation() = origin;
  f.max_range = kRange;
  f.points_W.reserve(kBeams * kAzimuths);
  for (int b = 0; b < kBeams; ++b) {
    const double el = (-15.0 + 30.0 * b / (kBeams - 1)) * M_PI / 180.0;
    for (int a = 0; a < kAzimuths; ++a) {
      const double az = 2.0 * M_PI * a / kAzimuths;
      const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      Vec3 hit;
      f.points_W.push_back(
          sceneVoxels().cast(origin, dir, kRange, &hit) ? hit : origin + 1.5 * kRange * dir);
    }
  }
  return f;
}

constexpr int kFlightFrames = 20;
const std::vector<SensorFrame>& depthFlight() {
  static const std::vector<SensorFrame> frames = [] {
    std::vector<SensorFrame> f;
    for (const Vec3& p : flightPath(kFlightFrames)) f.push_back(depthFrame(p));
    return f;
  }();
  return frames;
}
const std::vector<SensorFrame>& lidarFlight() {
  static const std::vector<SensorFrame> frames = [] {
    std::vector<SensorFrame> f;
    for (const Vec3& p : flightPath(kFlightFrames)) f.push_back(lidarScan(p));
    return f;
  }();
  return frames;
}

/// Frames as `poiplan fly configs/fly/forest_40m.yaml --set fly.camera_width=320 --set
/// fly.camera_height=240` sees them: the simulator's depth camera (87 x 58 degrees, 320 x 240,
/// 5 m, range noise 0.005 r^2) in the same forest, flown level at 1.5 m along the flight's
/// diagonal at 2 m/s and 15 Hz (0.133 m between frames), looking ahead, stepping aside from
/// the trunks as flightPath() does. No planner: the same frames in every run.
const std::vector<SensorFrame>& simDepthFlight() {
  static const std::vector<SensorFrame> frames = [] {
    sim::DepthCameraConfig camera;
    camera.width = 320;
    camera.height = 240;
    camera.max_range = 5.0;
    camera.noise.quadratic = 0.005;
    sim::SimulatedSensor sensor = sim::SimulatedSensor::depthCamera(camera, 1);
    const sim::RaycastWorld world(forest());
    const Vec3 dir = Vec3(1, 1, 0).normalized(), side(-dir.y(), dir.x(), 0.0);
    const double yaw = std::atan2(dir.y(), dir.x());
    std::vector<SensorFrame> f;
    Vec3 p(-14.14, -14.14, 1.5);
    for (int k = 0; k < 60; ++k, p += dir * (2.0 / 15.0)) {
      while (forest().primitiveDistance(p) < 0.4) p += 0.1 * side;
      f.push_back(sensor.capture(world, sim::sensorPose(p, yaw)).frame);
    }
    return f;
  }();
  return frames;
}

/// 0: raycast exact; n > 0: raycast merge with merge_run n.
void setStopRule(map_common::OccupancyConfig* c, int stop_after) {
  c->raycast = stop_after == 0 ? map_common::OccupancyConfig::Raycast::kExact
                               : map_common::OccupancyConfig::Raycast::kMerge;
  c->merge_run = std::max(stop_after, 1);
}

/// The raycaster alone (map_common::OccupancyGrid, no distance layer) over a flight, with a
/// stop rule (OccupancyConfig::merge_run, or 0: raycast exact, every ray to the sensor). The
/// counters: rays, voxel steps and misses per frame, and `lost`, the share of the voxels the
/// full walk leaves free after the flight that this rule does not (the price of stopping).
void raycastFlight(benchmark::State& state, const std::vector<SensorFrame>& frames,
                   bool reset_each_flight = true) {
  map_common::OccupancyConfig config;
  config.resolution = kRes;
  config.max_range = 20.0;
  double rays_per_frame = 0;
  // Per frame, the voxels each rule gave a miss (the hits are the same under every rule).
  const auto fly = [&](int stop_after, double* steps, std::vector<double>* misses) {
    map_common::OccupancyConfig c = config;
    setStopRule(&c, stop_after);
    auto grid = std::make_unique<map_common::OccupancyGrid>(c);
    grid->reset(forest().bounds);
    map_common::OccupancyChanges changes;
    for (const auto& f : frames) {
      grid->insertFrame(f, &changes);
      *steps += double(grid->lastFrame().steps) / double(frames.size());
      misses->push_back(double(grid->lastFrame().misses));
      rays_per_frame = double(grid->lastFrame().rays);
    }
    return grid;
  };
  const int stop_after = int(state.range(0));
  double ref_steps = 0, steps = 0;
  std::vector<double> ref_misses, misses;
  const auto reference = fly(0, &ref_steps, &ref_misses);
  const auto candidate = fly(stop_after, &steps, &misses);
  std::size_t free_ref = 0, lost = 0;
  for (std::uint32_t i = 0; i < reference->grid().size(); ++i) {
    if (reference->occupancyAt(i) != Occupancy::kFree) continue;
    ++free_ref;
    if (candidate->occupancyAt(i) != Occupancy::kFree) ++lost;
  }
  // A frame's update under a merge rule is a subset of the exact walk's (the voxels it gives
  // a miss, the exact walk gives one too; OccupancyGridRaycasting.MergeUpdatesASubsetOfTheExactWalk),
  // whatever the map's state: the share it leaves out is the exact misses it lacks.
  double diff_sum = 0.0, diff_max = 0.0, mean_misses = 0.0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double d = ref_misses[k] > 0 ? 1.0 - misses[k] / ref_misses[k] : 0.0;
    diff_sum += d;
    diff_max = std::max(diff_max, d);
    mean_misses += misses[k] / double(frames.size());
  }
  map_common::OccupancyConfig c = config;
  setStopRule(&c, stop_after);
  map_common::OccupancyGrid grid(c);
  map_common::OccupancyChanges changes;
  std::size_t k = 0;
  if (!reset_each_flight) grid.reset(forest().bounds);
  for (auto _ : state) {
    if (k % frames.size() == 0 && (reset_each_flight || k == 0)) {
      state.PauseTiming();
      grid.reset(forest().bounds);
      state.ResumeTiming();
    }
    changes.clear();
    grid.insertFrame(frames[k++ % frames.size()], &changes);
  }
  state.counters["rays"] = rays_per_frame;
  state.counters["steps"] = steps;
  state.counters["misses"] = mean_misses;
  state.counters["lost_pct"] = 100.0 * double(lost) / double(std::max<std::size_t>(1, free_ref));
  state.counters["frame_diff_pct"] = 100.0 * diff_sum / double(frames.size());
  state.counters["frame_diff_max_pct"] = 100.0 * diff_max;
  state.SetLabel(stop_after == 0 ? "exact" : "merge after " + std::to_string(stop_after));
}
void BM_RaycastDepthFrame(benchmark::State& state) { raycastFlight(state, depthFlight()); }
void BM_RaycastLidarScan(benchmark::State& state) { raycastFlight(state, lidarFlight()); }
BENCHMARK(BM_RaycastDepthFrame)->DenseRange(0, 4)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RaycastLidarScan)->DenseRange(0, 4)->Arg(8)->Unit(benchmark::kMillisecond);
/// The simulator's frames (simDepthFlight), the map kept over the whole 60-frame flight and
/// its repeats, as in `poiplan fly` (free space settles at the lower clamp).
void BM_RaycastSimDepth(benchmark::State& state) { raycastFlight(state, simDepthFlight(), false); }
BENCHMARK(BM_RaycastSimDepth)->Arg(0)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

/// The plain reference raycaster of issue 23 (benchmark only): a dense array of log-odds over
/// the same grid, the sensor model of OccupancyConfig's defaults, and for every point of the
/// frame one ray walked from the sensor to the point with a branch-free 3-D DDA (Amanatides
/// and Woo 1987): a miss in every voxel before the end, a hit in the end voxel when the point
/// is within range (a miss there too when it is not, the ray then being cut at the range). No
/// distance field, no end-voxel binning, no per-frame bookkeeping: a voxel that several rays
/// cross gets a miss from each. `T` is float (log-odds in natural units) or std::int8_t
/// (quantised to 1/16, as compact as a grid can be).
template <class T>
class ReferenceRaycaster {
 public:
  explicit ReferenceRaycaster(const Box3& bounds) : grid_(bounds, kRes), cells_(grid_.size(), T(0)) {
    const auto q = [](double l) { return std::is_integral_v<T> ? T(std::lround(l * 16.0)) : T(l); };
    hit_ = q(std::log(0.7 / 0.3));
    miss_ = q(std::log(0.35 / 0.65));
    min_ = q(std::log(0.12 / 0.88));
    max_ = q(std::log(0.97 / 0.03));
  }
  void reset() { std::fill(cells_.begin(), cells_.end(), T(0)); }
  void insertFrame(const SensorFrame& f, double max_range) {
    const Vec3 o = f.T_W_S.translation();
    const double range = std::min(f.max_range, max_range);
    for (const Vec3& p : f.points_W) {
      const Vec3 ray = p - o;
      const double length = ray.norm();
      if (!(length > 0.0)) continue;
      const bool hit = length <= range;
      castRay(o, hit ? p : Vec3(o + ray * (range / length)), hit);
    }
  }
  std::size_t steps() const { return steps_; }
  /// Voxels whose log-odds are below 0 (free) and above 0 (occupied or leaning so).
  std::size_t count(bool free) const {
    std::size_t n = 0;
    for (const T v : cells_) n += free ? v < 0 : v > 0;
    return n;
  }

 private:
  void add(std::uint32_t i, T delta) {
    cells_[i] = std::clamp(T(cells_[i] + delta), min_, max_);
  }
  void castRay(const Vec3& from_W, const Vec3& to_W, bool hit) {
    // Clip to the grid (slabs), in voxel units.
    Vec3 a = grid_.toVoxelUnits(from_W), b = grid_.toVoxelUnits(to_W);
    const Vec3 d = b - a;
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 3; ++k) {
      const double n = grid_.dims()[k];
      if (d[k] == 0.0) {
        if (a[k] < 0.0 || a[k] >= n) return;
        continue;
      }
      double ta = -a[k] / d[k], tb = (n - a[k]) / d[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return;
    const bool end_inside = t1 >= 1.0;
    b = a + t1 * d;
    a = a + t0 * d;
    int first[3], remaining[3];
    std::ptrdiff_t step[3];
    double t_max[3], t_delta[3];
    const std::ptrdiff_t stride[3] = {1, grid_.strideY(), grid_.strideZ()};
    for (int k = 0; k < 3; ++k) {
      const int hi = grid_.dims()[k] - 1;
      first[k] = std::clamp(int(std::floor(a[k])), 0, hi);
      const int last = std::clamp(int(std::floor(b[k])), 0, hi);
      remaining[k] = std::abs(last - first[k]);
      const bool up = last > first[k];
      step[k] = up ? stride[k] : -stride[k];
      t_delta[k] = remaining[k] > 0 ? 1.0 / std::abs(d[k]) : 0.0;
      t_max[k] = remaining[k] > 0
                     ? (up ? first[k] + 1.0 - a[k] : a[k] - first[k]) * t_delta[k]
                     : std::numeric_limits<double>::infinity();
    }
    std::ptrdiff_t idx = first[0] + first[1] * stride[1] + first[2] * stride[2];
    double tx = t_max[0], ty = t_max[1], tz = t_max[2];
    int rx = remaining[0], ry = remaining[1], rz = remaining[2];
    const int total = rx + ry + rz;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (int i = 0; i < total; ++i) {
      add(std::uint32_t(idx), miss_);
      const bool x = tx <= ty && tx <= tz;
      const bool y = !x && ty <= tz;
      const bool z = !x && !y;
      idx += (x ? step[0] : 0) + (y ? step[1] : 0) + (z ? step[2] : 0);
      rx -= x;
      ry -= y;
      rz -= z;
      tx = x ? (rx > 0 ? tx + t_delta[0] : kInf) : tx;
      ty = y ? (ry > 0 ? ty + t_delta[1] : kInf) : ty;
      tz = z ? (rz > 0 ? tz + t_delta[2] : kInf) : tz;
    }
    steps_ += std::size_t(total) + 1;
    add(std::uint32_t(idx), hit && end_inside ? hit_ : miss_);
  }

  map_common::VoxelGrid grid_;
  std::vector<T> cells_;
  T hit_{}, miss_{}, min_{}, max_{};
  std::size_t steps_ = 0;
};

/// CPU time of the calling thread [ms].
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

/// The reference alone over the same 20-frame flights as BM_RaycastDepthFrame and
/// BM_RaycastLidarScan. Arguments: 0 depth / 1 LiDAR, 0 float / 1 int8.
void BM_RaycastReference(benchmark::State& state) {
  const auto& frames = state.range(0) == 0 ? depthFlight() : lidarFlight();
  const auto run = [&](auto& ref) {
    std::size_t k = 0;
    for (auto _ : state) {
      if (k % frames.size() == 0) {
        state.PauseTiming();
        ref.reset();
        state.ResumeTiming();
      }
      ref.insertFrame(frames[k++ % frames.size()], 20.0);
    }
    state.counters["steps"] = double(ref.steps()) / double(std::max<std::size_t>(k, 1));
  };
  if (state.range(1) == 0) {
    ReferenceRaycaster<float> ref(forest().bounds);
    run(ref);
  } else {
    ReferenceRaycaster<std::int8_t> ref(forest().bounds);
    run(ref);
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "depth 320 x 240" : "LiDAR 30k rays") +
                 (state.range(1) == 0 ? ", float" : ", int8"));
}
BENCHMARK(BM_RaycastReference)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

/// The ratio of issue 23 in one run: each frame of the flight goes into poiplan's map (the
/// raycaster alone, OccupancyGrid, or the whole heuristic map with its band) and into the
/// reference (int8, the faster of the two), alternately, each timed in thread CPU time.
/// Counters: poiplan_ms and reference_ms per frame (mean over the run) and their ratio.
/// Arguments: 0 depth / 1 LiDAR, 0 raycaster alone / 1 heuristic map (d_map 0.5).
void BM_RaycastVsReference(benchmark::State& state) {
  const auto& frames = state.range(0) == 0 ? depthFlight() : lidarFlight();
  const bool whole_map = state.range(1) != 0;
  map_common::OccupancyConfig config;
  config.resolution = kRes;
  config.max_range = 20.0;
  map_common::OccupancyGrid grid(config);
  map_common::OccupancyChanges changes;
  heuristic_map::HeuristicMapConfig hc;
  hc.occupancy = config;
  heuristic_map::HeuristicMap map(hc);
  ReferenceRaycaster<std::int8_t> ref(forest().bounds);
  double ours = 0.0, theirs = 0.0;
  std::size_t k = 0;
  for (auto _ : state) {
    if (k % frames.size() == 0) {
      state.PauseTiming();
      if (whole_map) {
        map.reset(forest().bounds);
      } else {
        grid.reset(forest().bounds);
      }
      ref.reset();
      state.ResumeTiming();
    }
    const SensorFrame& f = frames[k++ % frames.size()];
    const double t0 = threadCpuMs();
    if (whole_map) {
      map.insertFrame(f);
    } else {
      changes.clear();
      grid.insertFrame(f, &changes);
    }
    const double t1 = threadCpuMs();
    ref.insertFrame(f, config.max_range);
    theirs += threadCpuMs() - t1;
    ours += t1 - t0;
  }
  const double n = double(std::max<std::size_t>(k, 1));
  state.counters["poiplan_ms"] = ours / n;
  state.counters["reference_ms"] = theirs / n;
  state.counters["ratio"] = theirs > 0.0 ? ours / theirs : 0.0;
  state.SetLabel(std::string(state.range(0) == 0 ? "depth 320 x 240" : "LiDAR 30k rays") +
                 (whole_map ? ", heuristic map" : ", raycaster"));
}
BENCHMARK(BM_RaycastVsReference)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

/// The heuristic map chooses how to update its band (kHeuristic); the two others force one way.
enum Kind { kHeuristic, kEsdf, kPoint, kHeuristicWavefront, kHeuristicRebuild };
const char* kindName(int k) {
  switch (k) {
    case kHeuristic:
      return "heuristic";
    case kEsdf:
      return "esdf";
    case kPoint:
      return "point";
    case kHeuristicWavefront:
      return "heuristic, wavefronts";
    default:
      return "heuristic, box rebuild";
  }
}

std::unique_ptr<Map> makeMap(int kind, double d_map) {
  if (kind == kHeuristic || kind == kHeuristicWavefront || kind == kHeuristicRebuild) {
    heuristic_map::HeuristicMapConfig c;
    c.d_map = d_map;
    auto m = std::make_unique<heuristic_map::HeuristicMap>(c);
    if (kind != kHeuristic)
      m->setBandMethod(kind == kHeuristicWavefront ? heuristic_map::DistanceBand::Method::kWavefront
                                                   : heuristic_map::DistanceBand::Method::kRebuild);
    return m;
  }
  if (kind == kEsdf) {
    esdf_map::EsdfMapConfig c;
    c.d_map = d_map;
    return std::make_unique<esdf_map::EsdfMap>(c);
  }
  return std::make_unique<point_map::PointMap>(point_map::PointMapConfig{});
}

/// A rolling map's window moving along a mapped forest strip (the long flight's scene,
/// configs/fly/forest_strip_200m.yaml: 210 x 20 x 5 m, medium density): a window of
/// `window` metres, moved along x by `bricks` bricks of 8 voxels at a time; after each move
/// (untimed) the known obstacles of the voxels that entered are inserted, so that every move
/// has a full band to forget and to recompute. Arguments: map kind, bricks per move, window
/// [m]. The counter ms_per_m is the figure (target 0.5 ms per metre at 0.1 m), in
/// thread CPU time so that other processes' load does not count (wall_ms_per_m: wall clock).
void BM_RollingWindowMove(benchmark::State& state) {
  static const Scene strip = mediumForest(Vec3(210, 20, 5), 11);
  const int kind = int(state.range(0));
  const int bricks = int(state.range(1));
  const double window = double(state.range(2));
  const int columns_in_window = int(std::lround(window / kRes));
  std::unique_ptr<map_common::OccupancyMap> map;
  if (kind == kEsdf) {
    esdf_map::EsdfMapConfig c;
    c.d_map = 0.5;
    c.occupancy.rolling = true;
    c.occupancy.window_xy = window;
    map = std::make_unique<esdf_map::EsdfMap>(c);
  } else if (kind == kPoint) {
    point_map::PointMapConfig c;
    c.occupancy.rolling = true;
    c.occupancy.window_xy = window;
    map = std::make_unique<point_map::PointMap>(c);
  } else {
    heuristic_map::HeuristicMapConfig c;
    c.occupancy.rolling = true;
    c.occupancy.window_xy = window;
    map = std::make_unique<heuristic_map::HeuristicMap>(c);
  }
  // The strip's points by voxel column along x.
  const int columns = int(std::lround(210.0 / kRes));
  std::vector<PointList> by_x(std::size_t(columns) + 1);
  for (const Vec3& p : strip.points) {
    const int x = std::clamp(int((p.x() - strip.bounds.min().x()) / kRes), 0, columns);
    by_x[std::size_t(x)].push_back(p);
  }
  const auto insertColumns = [&](int x0, int x1) {
    PointList pts;
    for (int x = std::max(x0, 0); x <= std::min(x1, columns); ++x)
      pts.insert(pts.end(), by_x[std::size_t(x)].begin(), by_x[std::size_t(x)].end());
    map->insertObstacles(pts);
  };
  const auto start = [&] {
    map->reset(strip.bounds);
    map->recentre(Vec3(strip.bounds.min().x() + 8.0, 0.0, 2.5));  // to the strip's start
    map->moveWindow(Vec3i(-map->occupancyGrid().grid().offset().x(), 0, 0));
    insertColumns(0, columns_in_window);
  };
  start();
  double metres = 0.0, move_ms = 0.0, move_cpu_ms = 0.0;
  const int step = bricks * 8;
  for (auto _ : state) {
    const int at = map->occupancyGrid().grid().offset().x();
    if (at + step + columns_in_window > columns) {
      state.PauseTiming();
      start();
      state.ResumeTiming();
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = threadCpuMs();
    map->moveWindow(Vec3i(step, 0, 0));
    move_cpu_ms += threadCpuMs() - c0;
    move_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                   .count();
    state.PauseTiming();
    insertColumns(at + columns_in_window, at + step + columns_in_window);
    metres += step * kRes;
    state.ResumeTiming();
  }
  state.counters["voxels"] = double(map->stats().voxels);
  state.counters["metres"] = metres;
  state.counters["ms_per_m"] = metres > 0.0 ? move_cpu_ms / metres : 0.0;
  state.counters["wall_ms_per_m"] = metres > 0.0 ? move_ms / metres : 0.0;
  state.SetLabel(kindName(kind));
}
BENCHMARK(BM_RollingWindowMove)
    ->ArgsProduct({{kHeuristic, kEsdf, kPoint}, {1, 2, 4}, {16}})
    ->ArgsProduct({{kHeuristic}, {9}, {24}})
    ->Unit(benchmark::kMillisecond);

/// Arguments: map kind, d_map in cm.
void BM_MapForestInsert(benchmark::State& state) {
  const Scene& s = forest();
  const auto map = makeMap(int(state.range(0)), state.range(1) / 100.0);
  for (auto _ : state) {
    state.PauseTiming();
    map->reset(s.bounds);
    state.ResumeTiming();
    map->insertObstacles(s.points);
  }
  const MapStats st = map->stats();
  state.counters["voxels"] = double(st.voxels);
  state.counters["occupied"] = double(st.occupied_voxels);
  state.counters["bytes_per_voxel"] = double(st.memory_bytes) / double(st.voxels);
  state.SetLabel(kindName(int(state.range(0))));
}
BENCHMARK(BM_MapForestInsert)
    ->Args({kHeuristic, 50})
    ->Args({kHeuristicWavefront, 50})
    ->Args({kHeuristic, 100})
    ->Args({kEsdf, 50})
    ->Args({kEsdf, 100})
    ->Args({kPoint, 0})
    ->Unit(benchmark::kMillisecond);

void BM_MapReset(benchmark::State& state) {
  const auto map = makeMap(int(state.range(0)), 0.5);
  for (auto _ : state) map->reset(forest().bounds);
  state.SetLabel(kindName(int(state.range(0))));
}
BENCHMARK(BM_MapReset)->Arg(kHeuristic)->Arg(kEsdf)->Unit(benchmark::kMillisecond);

/// One frame of a 20-frame flight into unknown space; the map is reset (untimed) when the
/// flight starts over. Arguments: map kind, d_map in cm.
void flight(benchmark::State& state, const std::vector<SensorFrame>& frames) {
  const auto map = makeMap(int(state.range(0)), state.range(1) / 100.0);
  std::size_t k = 0;
  for (auto _ : state) {
    if (k % frames.size() == 0) {
      state.PauseTiming();
      map->reset(forest().bounds);
      state.ResumeTiming();
    }
    map->insertFrame(frames[k++ % frames.size()]);
  }
  state.counters["rays"] = double(frames[0].points_W.size());
  state.SetLabel(kindName(int(state.range(0))));
}
void BM_MapDepthFrame(benchmark::State& state) {
  flight(state, depthFlight());
}
void BM_MapLidarScan(benchmark::State& state) {
  flight(state, lidarFlight());
}
BENCHMARK(BM_MapDepthFrame)
    ->Args({kHeuristic, 50})
    ->Args({kHeuristicWavefront, 50})
    ->Args({kHeuristicRebuild, 50})
    ->Args({kHeuristic, 100})
    ->Args({kHeuristicWavefront, 100})
    ->Args({kHeuristicRebuild, 100})
    ->Args({kEsdf, 50})
    ->Args({kEsdf, 100})
    ->Args({kPoint, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MapLidarScan)
    ->Args({kHeuristic, 50})
    ->Args({kHeuristicWavefront, 50})
    ->Args({kHeuristicRebuild, 50})
    ->Args({kHeuristic, 100})
    ->Args({kHeuristicWavefront, 100})
    ->Args({kHeuristicRebuild, 100})
    ->Args({kEsdf, 50})
    ->Args({kEsdf, 100})
    ->Args({kPoint, 0})
    ->Unit(benchmark::kMillisecond);

/// Band update alone for a 22 x 22 (484-voxel) wall patch added to, then removed from, the
/// forest's band (d_map 0.5), as in Lau et al.'s dynamicEDT3D figure.
void BM_MapBandPatch(benchmark::State& state) {
  using Method = heuristic_map::DistanceBand::Method;
  const bool remove = state.range(0) != 0;
  const Method method = Method(state.range(1));
  const map_common::VoxelGrid g(forest().bounds, kRes);
  heuristic_map::DistanceBand band;
  band.reset(g, 0.5);
  for (const Vec3& p : forest().points) band.setObstacle(g.indexOf(p));
  band.update();
  band.setMethod(method);
  // The patch: a vertical 2.2 x 2.2 m square at x = 0.05 m across free space.
  Vec3 corner(0.05, -1.05, 1.0);
  while (!sceneVoxels().free(corner)) corner.y() += 0.1;
  std::vector<std::uint32_t> patch;
  for (int a = 0; a < 22; ++a)
    for (int b = 0; b < 22; ++b) patch.push_back(g.indexOf(corner + Vec3(0, a * kRes, b * kRes)));
  std::size_t processed = 0;
  for (auto _ : state) {
    if (remove) {
      state.PauseTiming();
      for (const auto i : patch) band.setObstacle(i);
      band.update();
      state.ResumeTiming();
      for (const auto i : patch) band.removeObstacle(i);
      processed = band.update();
    } else {
      for (const auto i : patch) band.setObstacle(i);
      processed = band.update();
      state.PauseTiming();
      for (const auto i : patch) band.removeObstacle(i);
      band.update();
      state.ResumeTiming();
    }
  }
  state.counters["voxels_processed"] = double(processed);
  state.SetLabel(std::string(remove ? "remove" : "add") + (method == Method::kAuto ? ", auto"
                                                           : method == Method::kWavefront
                                                               ? ", wavefronts"
                                                               : ", box rebuild"));
}
BENCHMARK(BM_MapBandPatch)
    ->ArgsProduct({{0, 1},
                   {int(heuristic_map::DistanceBand::Method::kAuto),
                    int(heuristic_map::DistanceBand::Method::kWavefront),
                    int(heuristic_map::DistanceBand::Method::kRebuild)}})
    ->Unit(benchmark::kMicrosecond);

/// Query points inside the band of the forest: either along short paths (2 cm steps, as an
/// optimizer samples a trajectory) or scattered over the whole map.
const PointList& bandQueries(bool along_paths) {
  static PointList paths, scattered;
  if (paths.empty()) {
    heuristic_map::HeuristicMap map{heuristic_map::HeuristicMapConfig{}};
    map.reset(forest().bounds);
    map.insertObstacles(forest().points);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> ux(-19.5, 19.5), uz(0.2, 4.8), dir(-1.0, 1.0);
    while (scattered.size() < 4096) {
      const Vec3 p(ux(rng), ux(rng), uz(rng));
      if (map.longTermDistance(p).valid && map.occupancy(p) != Occupancy::kOccupied)
        scattered.push_back(p);
    }
    for (std::size_t k = 0; paths.size() < 4096; ++k) {
      const Vec3 step = Vec3(dir(rng), dir(rng), 0.2 * dir(rng)).normalized() * 0.02;
      Vec3 p = scattered[k];
      for (int s = 0; s < 64 && map.longTermDistance(p).valid; ++s, p += step) paths.push_back(p);
    }
  }
  return along_paths ? paths : scattered;
}

void BM_MapDistanceQuery(benchmark::State& state) {
  const auto map = makeMap(int(state.range(0)), 0.5);
  map->reset(forest().bounds);
  map->insertObstacles(forest().points);
  const PointList& q = bandQueries(state.range(1) != 0);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(map->distance(q[k]));
    k = (k + 1) & 4095;
  }
  state.SetLabel(std::string(kindName(int(state.range(0)))) +
                 (state.range(1) ? " along paths" : " scattered"));
}
BENCHMARK(BM_MapDistanceQuery)
    ->Args({kHeuristic, 1})
    ->Args({kHeuristic, 0})
    ->Args({kEsdf, 1})
    ->Args({kEsdf, 0})
    ->Args({kPoint, 1})
    ->Args({kPoint, 0});

/// Inflated occupancy of a 20 x 20 x 4 m block of the medium forest (200 x 200 x 40 voxels,
/// 1.6 M), as a searcher's field reads it: range(1) = 1 through one
/// MapQueries::inflatedOccupancyBlock call per layer of 2 voxels, 0 through one
/// isInflatedOccupied call per voxel (the interface's default). Counter per_voxel [s].
void BM_MapInflatedBlock(benchmark::State& state) {
  const auto map = makeMap(int(state.range(0)), 0.5);
  map->reset(forest().bounds);
  map->insertObstacles(forest().points);
  const MapQueries& q = *map;
  const Vec3i size(200, 200, 2);
  const Vec3 first = q.voxelCenter(Vec3(-10.0, -10.0, 0.0));
  const double r = q.resolution();
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size.prod()));
  std::size_t occupied = 0;
  for (auto _ : state)
    for (int layer = 0; layer < 20; ++layer) {
      const Vec3 f = first + Vec3(0.0, 0.0, 2.0 * layer * r);
      if (state.range(1)) {
        q.inflatedOccupancyBlock(f, size, out.data());
      } else {
        std::size_t n = 0;
        for (int k = 0; k < size.z(); ++k)
          for (int j = 0; j < size.y(); ++j)
            for (int i = 0; i < size.x(); ++i)
              out[n++] = q.isInflatedOccupied(f + r * Vec3(i, j, k)) ? 1 : 0;
      }
      benchmark::DoNotOptimize(out.data());
      occupied += out[static_cast<std::size_t>(layer) * 997 % out.size()];
    }
  benchmark::DoNotOptimize(occupied);
  // Voxels per second, inverted: the time per voxel.
  const double voxels = 20.0 * static_cast<double>(size.prod());
  state.counters["per_voxel"] = benchmark::Counter(
      voxels, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(kindName(int(state.range(0)))) +
                 (state.range(1) ? ", block" : ", point calls"));
}
BENCHMARK(BM_MapInflatedBlock)
    ->ArgsProduct({{kHeuristic, kEsdf}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

/// The closest occupied voxel within r (the planner's POIs out to d_opt, issue 12), at points
/// along random straight lines at flight height, as the planner samples trajectories.
/// Arguments: r [cm], 1 = only points outside the 0.5 m band (where the bricks are needed).
void BM_MapClosestWithin(benchmark::State& state) {
  static const auto map = [] {
    auto m = makeMap(kHeuristic, 0.5);
    m->reset(forest().bounds);
    m->insertObstacles(forest().points);
    return m;
  }();
  const double r = double(state.range(0)) / 100.0;
  const bool outside_only = state.range(1) != 0;
  static const PointList all = [] {
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-18.0, 18.0), uz(1.0, 2.0), dir(-1.0, 1.0);
    PointList pts;
    while (pts.size() < 8192) {
      const Vec3 start(u(rng), u(rng), uz(rng));
      const Vec3 step = Vec3(dir(rng), dir(rng), 0.0).normalized() * kRes;
      Vec3 p = start;
      for (int s = 0; s < 100; ++s, p += step) {
        const Occupancy o = map->occupancy(p);  // a known scene leaves free space unknown
        if (o != Occupancy::kOccupied && o != Occupancy::kOutOfBounds) pts.push_back(p);
      }
    }
    return pts;
  }();
  PointList q;
  for (const Vec3& p : all)
    if (!outside_only || !map->longTermDistance(p).valid) q.push_back(p);
  std::size_t k = 0, found = 0;
  for (auto _ : state) {
    const auto c = map->closestObstacleWithin(q[k], r);
    found += c ? 1 : 0;
    benchmark::DoNotOptimize(c);
    k = (k + 1) % q.size();
  }
  state.counters["found"] = double(found) / double(state.iterations());
  state.SetLabel(outside_only ? "outside the band" : "along lines");
}
BENCHMARK(BM_MapClosestWithin)->ArgsProduct({{100, 150}, {0, 1}});

/// Nearest POI among n POIs (occupied voxels of a 10 x 10 m patch of the forest).
/// Arguments: n, method (0 scan, 1 k-d tree).
void BM_MapPoiQuery(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0));
  const bool tree = state.range(1) != 0;
  PointList candidates;
  for (const Vec3& p : forest().points)
    if (std::abs(p.x()) < 5 && std::abs(p.y()) < 5) candidates.push_back(p);
  std::mt19937 rng(5);
  std::shuffle(candidates.begin(), candidates.end(), rng);
  heuristic_map::PoiSet pois(tree ? 0 : n, forest().bounds.min());
  for (std::uint32_t i = 0; pois.size() < n && i < candidates.size(); ++i)
    pois.insert(i, candidates[i]);
  pois.commit();
  std::uniform_real_distribution<double> u(-5.0, 5.0), uz(0.5, 4.5);
  PointList q;
  for (int i = 0; i < 1024; ++i) q.emplace_back(u(rng), u(rng), uz(rng));
  heuristic_map::PoiSet::Nearest out;
  std::size_t k = 0;
  for (auto _ : state) {
    pois.nearest(q[k], &out);
    benchmark::DoNotOptimize(out);
    k = (k + 1) & 1023;
  }
  state.SetLabel(tree ? "kd-tree" : "scan");
}
BENCHMARK(BM_MapPoiQuery)->ArgsProduct({{30, 100, 300, 1000, 3000}, {0, 1}});

}  // namespace
