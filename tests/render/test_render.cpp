#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <queue>

#include "poiplan/error.hpp"
#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/map.hpp"
#include "poiplan/render/charts.hpp"
#include "poiplan/render/render.hpp"
#include "poiplan/sim/scene.hpp"
#include "png_summary.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::sim;
using namespace poiplan::render;
namespace fs = std::filesystem;

namespace {

class Render : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("poiplan_render_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

/// Exact distance to the truth's points inside a band, invalid outside: the
/// shape of a bounded distance field, for pictures with every colour in them.
class BandedMap final : public Map {
 public:
  BandedMap(const GroundTruth& truth, const Box3& bounds, double band)
      : truth_(truth), bounds_(bounds), band_(band) {}
  void reset(const Box3& b) override { bounds_ = b; }
  void insertFrame(const SensorFrame&) override {}
  void insertObstacles(const PointList&) override {}
  Occupancy occupancy(const Vec3&) const override { return Occupancy::kUnknown; }
  bool isInflatedOccupied(const Vec3&) const override { return false; }
  DistanceResult distance(const Vec3& p) const override {
    const NearestObstacle n = truth_.nearest(p);
    DistanceResult r;
    if (n.distance > band_) return r;
    r = {n.distance, n.gradient, true, DistanceSource::kLongTerm};
    return r;
  }
  std::optional<Vec3> closestObstacle(const Vec3&) const override { return std::nullopt; }
  double resolution() const override { return 0.1; }
  Box3 bounds() const override { return bounds_; }
  double bandWidth() const override { return band_; }
  MapStats stats() const override { return {}; }

 private:
  const GroundTruth& truth_;
  Box3 bounds_;
  double band_;
};

double colourDistance(const Rgb& a, const Rgb& b) {
  return std::max({std::fabs(a.r - b.r), std::fabs(a.g - b.g), std::fabs(a.b - b.b)});
}

const Box3 kBounds(Vec3(-4, -3, 0), Vec3(4, 3, 3));

}  // namespace

TEST(RenderRamp, EndpointsAndClamping) {
  const Rgb near = rampColour(ColourRamp::kDistance, 0.0), far = rampColour(ColourRamp::kDistance, 1.0);
  EXPECT_GT(near.r, near.b);  // red near obstacles
  EXPECT_GT(far.b, far.r);    // blue far away
  EXPECT_LT(colourDistance(rampColour(ColourRamp::kDistance, -3.0), near), 1e-12);
  EXPECT_LT(colourDistance(rampColour(ColourRamp::kDistance, 7.0), far), 1e-12);
  EXPECT_GT(rampColour(ColourRamp::kError, 0.0).g, rampColour(ColourRamp::kError, 1.0).g);
}

TEST_F(Render, DistanceSliceShowsTheMapsDistancesAndGreyWhereInvalid) {
  // Registry-built test map (brute force over voxel centres): one obstacle voxel.
  auto registry = test::testRegistry();
  const auto& info = registry->find(PluginKind::kMap, "test_map");
  auto map = registry->makeMap("test_map", ParamSet::defaults(info.descriptor.schema, "m"), {});
  map->reset(kBounds);
  map->insertObstacles({Vec3(0.05, 0.05, 1.05)});
  TopView view(kBounds, "test", 20.0);
  view.drawDistanceSlice(*map, 1.05, 2.0);
  // The cell centred at (1.05, 0.05) is 1 m from the voxel: the ramp's middle.
  const auto mid = view.plotColour(Vec3(1.05, 0.05, 0));
  ASSERT_TRUE(mid.has_value());
  EXPECT_LT(colourDistance(*mid, rampColour(ColourRamp::kDistance, 0.5)), 1.5 / 255);
  const auto sat = view.plotColour(Vec3(3.95, 2.95, 0));  // beyond 2 m: saturated
  EXPECT_LT(colourDistance(*sat, rampColour(ColourRamp::kDistance, 1.0)), 1.5 / 255);
  EXPECT_FALSE(view.plotColour(Vec3(10, 0, 0)).has_value());

  // A banded map: grey outside its band.
  const GroundTruth truth(PointList{Vec3(0.05, 0.05, 1.05)});
  const BandedMap banded(truth, kBounds, 0.5);
  TopView v2(kBounds, "banded", 20.0);
  v2.drawDistanceSlice(banded, 1.05, 1.0);
  EXPECT_LT(colourDistance(*v2.plotColour(Vec3(2.05, 0.05, 0)), kInvalidGrey), 1.5 / 255);
  EXPECT_LT(colourDistance(*v2.plotColour(Vec3(0.35, 0.05, 0)), rampColour(ColourRamp::kDistance, 0.3)),
            1.5 / 255);
  v2.save(path("slice.png"));
  const test::PngSummary png = test::summarizePng(path("slice.png"));
  EXPECT_EQ(png.width, v2.width());
  EXPECT_EQ(png.height, v2.height());
  EXPECT_GT(png.width, 160 + 100);  // the plot (8 m at 20 px/m) and the chrome
  EXPECT_GT(png.distinct_colours, 30u);
}

TEST_F(Render, ObstaclesOfTheSliceAreBlackAndPathsAreDrawn) {
  TopView view(kBounds, "layers", 20.0);
  view.drawObstacles({Vec3(1.05, 1.05, 1.55), Vec3(-2.05, 1.05, 2.55)}, 1.5, 0.0, 0.1);
  const auto on = view.plotColour(Vec3(1.05, 1.05, 0));
  EXPECT_LT(colourDistance(*on, Rgb{0, 0, 0}), 1e-9);
  // The second point is a metre above the slice: not drawn.
  EXPECT_LT(colourDistance(*view.plotColour(Vec3(-2.05, 1.05, 0)), Rgb{1, 1, 1}), 1e-9);
  view.drawFootprint({Vec3(-2.05, 1.05, 2.55)}, 0.1);  // but the footprint shows it
  EXPECT_GT(colourDistance(*view.plotColour(Vec3(-2.05, 1.05, 0)), Rgb{1, 1, 1}), 0.1);

  view.drawSearchPath({Vec3(-3, -2, 1), Vec3(3, -2, 1)});
  view.drawTrajectory({Vec3(-3, -1, 1), Vec3(0, 0, 1), Vec3(3, -1, 1)});
  view.drawPois({Vec3(1.05, 1.05, 1.5)});
  view.drawStartGoal(Vec3(-3, -2, 1), Vec3(3, -2, 1));
  const Rgb orange = *view.plotColour(Vec3(0, -2, 0));
  EXPECT_GT(orange.r, 0.9);
  EXPECT_LT(orange.b, 0.2);
  const Rgb green = *view.plotColour(Vec3(-1.5, -0.5, 0));
  EXPECT_GT(green.g, 0.6);
  EXPECT_LT(green.r, 0.3);
  view.save(path("layers.png"));
  EXPECT_GT(test::summarizePng(path("layers.png")).distinct_colours, 20u);
}

TEST_F(Render, FootprintCanLeaveOutTheGround) {
  // A ground cell (its centre below the slab's top at 0.2 m) and a boulder's cell above it.
  TopView view(kBounds, "ground", 20.0);
  view.drawFootprint({Vec3(1.05, 1.05, 0.15), Vec3(-2.05, 1.05, 0.25)}, 0.1, 0.2);
  EXPECT_LT(colourDistance(*view.plotColour(Vec3(1.05, 1.05, 0)), Rgb{1, 1, 1}), 1e-9);
  EXPECT_GT(colourDistance(*view.plotColour(Vec3(-2.05, 1.05, 0)), Rgb{1, 1, 1}), 0.1);
}

TEST_F(Render, ErrorHeatMapsAndBarChartHaveContent) {
  SceneOptions o;
  o.size = Vec3(8, 6, 3);
  o.density = Density::kHigh;
  o.seed = 4;
  const Scene scene = generateScene(o);
  const GroundTruth truth(scene.points);
  const BandedMap map(truth, scene.bounds, 0.5);
  TopView ed(scene.bounds, "e_d", 20.0), eg(scene.bounds, "e_g", 20.0);
  const double z = 1.55;  // a layer of lattice centres
  ed.drawDistanceError([&](const Vec3& p) { return sim::fieldError(map, truth, p).e_d; },
                       map.resolution(), z);
  eg.drawGradientError([&](const Vec3& p) { return sim::fieldError(map, truth, p).e_g; },
                       map.resolution(), z);
  // An exact map inside its band: no distance error on an obstacle cell (the ramp's light
  // end), and grey where the band ends.
  std::size_t checked = 0;
  for (const auto& p : scene.points) {
    if (std::fabs(p.z() - z) > 1e-6) continue;
    EXPECT_LT(colourDistance(*ed.plotColour(p), rampColour(ColourRamp::kError, 0.0)), 1.5 / 255);
    ++checked;
  }
  EXPECT_GT(checked, 10u);
  for (const Vec3& q : {Vec3(-3.95, -2.95, z), Vec3(3.95, 2.95, z), Vec3(0.05, 0.05, z)})
    if (truth.distance(q) > 0.5) {
      EXPECT_LT(colourDistance(*ed.plotColour(q), kInvalidGrey), 1.5 / 255);
      EXPECT_LT(colourDistance(*eg.plotColour(q), kInvalidGrey), 1.5 / 255);
    }
  ed.drawObstacles(scene.points, z);
  ed.save(path("ed.png"));
  eg.save(path("eg.png"));
  for (const char* f : {"ed.png", "eg.png"}) {
    const auto s = test::summarizePng(path(f));
    EXPECT_GT(s.width, 160);
    EXPECT_GT(s.distinct_colours, 20u) << f;
  }

  BarChart chart;
  chart.title = "loops";
  chart.x_label = "loops";
  chart.y_label = "trials [%]";
  chart.categories = {"1", "2", "3", "4"};
  chart.series = {{"low", {80, 19.7, 0.3, 0}}, {"high", {60, 33.9, 5.7, 0.4}}};
  chart.value_suffix = "%";
  saveBarChart(chart, path("bars.png"));
  const auto s = test::summarizePng(path("bars.png"));
  EXPECT_EQ(s.width, 800);
  EXPECT_EQ(s.height, 500);
  EXPECT_GT(s.distinct_colours, 20u);
  chart.series[0].values.pop_back();
  EXPECT_THROW(saveBarChart(chart, path("bad.png")), std::invalid_argument);
}

TEST_F(Render, SaveErrorsAreFileErrors) {
  TopView view(kBounds);
  EXPECT_THROW(view.save(path("no/such/dir/x.png")), FileError);
  EXPECT_THROW(test::summarizePng(path("missing.png")), std::runtime_error);
  EXPECT_THROW(TopView(Box3(Vec3(0, 0, 0), Vec3(0, 1, 1))), std::invalid_argument);
}

// ------------------------------------------------------------------------
// The pictures of docs/scenes.md. Skipped unless POIPLAN_DOC_IMAGES_DIR names
// a folder:
//   POIPLAN_DOC_IMAGES_DIR=$PWD/docs/images build-scenes/bin/render_tests --gtest_filter='DocImages.*'
// The plan pictures use a stand-in for the heuristic map (exact distance inside
// d_map, the POI proxy of Eq. 1-2 outside) and a toy planner (grid A* plus an
// elastic band), so that every layer has something real to show.

namespace {

/// Eq. (2) without blending: exact d_L inside the band, POI distance d_S outside.
class PoiBandMap final : public Map {
 public:
  PoiBandMap(const GroundTruth& truth, const GroundTruth& pois, const Box3& bounds, double d_map)
      : truth_(truth), pois_(pois), bounds_(bounds), d_map_(d_map) {}
  void reset(const Box3& b) override { bounds_ = b; }
  void insertFrame(const SensorFrame&) override {}
  void insertObstacles(const PointList&) override {}
  Occupancy occupancy(const Vec3&) const override { return Occupancy::kUnknown; }
  bool isInflatedOccupied(const Vec3&) const override { return false; }
  DistanceResult distance(const Vec3& p) const override {
    const NearestObstacle l = truth_.nearest(p);
    if (l.distance <= d_map_) return {l.distance, l.gradient, true, DistanceSource::kLongTerm};
    if (pois_.size() == 0) return {};
    const NearestObstacle s = pois_.nearest(p);
    return {s.distance, s.gradient, true, DistanceSource::kShortTerm};
  }
  std::optional<Vec3> closestObstacle(const Vec3&) const override { return std::nullopt; }
  double resolution() const override { return 0.1; }
  Box3 bounds() const override { return bounds_; }
  double bandWidth() const override { return d_map_; }
  MapStats stats() const override { return {}; }

 private:
  const GroundTruth& truth_;
  const GroundTruth& pois_;
  Box3 bounds_;
  double d_map_;
};

/// 8-connected grid A* at height z over cells with clearance >= `clearance`.
PointList gridAStar(const GroundTruth& truth, const Box3& box, double z, double cell,
                    double clearance, const Vec3& start, const Vec3& goal) {
  const int nx = static_cast<int>((box.max().x() - box.min().x()) / cell);
  const int ny = static_cast<int>((box.max().y() - box.min().y()) / cell);
  const auto centre = [&](int i, int j) {
    return Vec3(box.min().x() + (i + 0.5) * cell, box.min().y() + (j + 0.5) * cell, z);
  };
  const auto index = [&](const Vec3& p) {
    return std::make_pair(static_cast<int>((p.x() - box.min().x()) / cell),
                          static_cast<int>((p.y() - box.min().y()) / cell));
  };
  std::vector<char> free(static_cast<std::size_t>(nx * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) free[j * nx + i] = truth.distance(centre(i, j)) >= clearance;
  std::vector<double> g(free.size(), 1e18);
  std::vector<int> parent(free.size(), -1);
  const auto [si, sj] = index(start);
  const auto [gi, gj] = index(goal);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  g[sj * nx + si] = 0;
  open.push({0, sj * nx + si});
  const auto h = [&](int k) { return std::hypot(k % nx - gi, k / nx - gj); };
  while (!open.empty()) {
    const int k = open.top().second;
    open.pop();
    if (k == gj * nx + gi) break;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int i = k % nx + di, j = k / nx + dj;
        if ((!di && !dj) || i < 0 || j < 0 || i >= nx || j >= ny || !free[j * nx + i]) continue;
        const double cost = g[k] + std::hypot(di, dj);
        if (cost < g[j * nx + i]) {
          g[j * nx + i] = cost;
          parent[j * nx + i] = k;
          open.push({cost + h(j * nx + i), j * nx + i});
        }
      }
  }
  PointList path;
  for (int k = gj * nx + gi; k >= 0; k = parent[k]) path.push_back(centre(k % nx, k / nx));
  std::reverse(path.begin(), path.end());
  return path;
}

/// Smoothness plus the penalty (d_opt - d)^2 on the map's distance, by gradient descent.
PointList elasticBand(PointList path, const MapQueries& map, double d_opt) {
  for (int iter = 0; iter < 400; ++iter) {
    PointList next = path;
    for (std::size_t i = 1; i + 1 < path.size(); ++i) {
      Vec3 step = 0.4 * (path[i - 1] + path[i + 1] - 2.0 * path[i]);
      const DistanceResult d = map.distance(path[i]);
      if (d.valid && d.distance < d_opt) step += 0.05 * (d_opt - d.distance) * d.gradient;
      step.z() = 0.0;
      next[i] += step;
    }
    path = next;
  }
  return path;
}

}  // namespace

TEST(DocImages, Write) {
  const char* dir_env = std::getenv("POIPLAN_DOC_IMAGES_DIR");
  if (!dir_env) GTEST_SKIP() << "set POIPLAN_DOC_IMAGES_DIR to write the pictures of docs/scenes.md";
  const fs::path dir = dir_env;
  const Vec3 start(-18, 0, 1.5), goal(18, 0, 1.5);

  // Fig. 3: the generated scenes, top views at flight height.
  for (const auto& [generator, density] : {std::pair<const char*, Density>{"forest", Density::kLow},
                                           {"forest", Density::kMedium},
                                           {"forest", Density::kHigh},
                                           {"buildings", Density::kMedium},
                                           {"poles", Density::kMedium},
                                           {"boulders", Density::kMedium}}) {
    SceneOptions o;
    o.generator = generator;
    o.density = density;
    o.keep_out = {start, goal};
    const Scene s = generateScene(o);
    TopView view(s.bounds, s.description, 16.0);
    view.drawFootprint(s.points, s.resolution,
                       s.ground ? s.ground->centre.z() + s.ground->half.z()
                                : -std::numeric_limits<double>::infinity());
    view.drawObstacles(s.points, 1.55, 0.0, s.resolution);
    view.drawStartGoal(start, goal);
    const std::string name = std::string("scene_") + generator +
                             (o.generator == "forest" ? std::string("_") + toString(density) : "");
    view.save((dir / (name + ".png")).string());
  }

  // Figs. 4 to 6: a plan's top view and the error heat maps, on a strip of the medium forest.
  SceneOptions o;
  o.keep_out = {start, goal};
  const Scene s = generateScene(o);
  const GroundTruth truth(s.points);
  const Box3 strip(Vec3(-20, -8, 0), Vec3(20, 8, 5));
  const double z = 1.55;
  const PointList search = gridAStar(truth, strip, z, 0.1, 0.35, start, goal);
  PointList pois;  // closest obstacle points where the search came within 1 m of them
  for (const auto& p : search) {
    const NearestObstacle n = truth.nearest(p);
    if (n.distance < 1.0) pois.push_back(n.point);
  }
  std::sort(pois.begin(), pois.end(), [](const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  pois.erase(std::unique(pois.begin(), pois.end()), pois.end());
  const GroundTruth poi_tree(pois);
  const PoiBandMap map(truth, poi_tree, s.bounds, 0.5);
  const PointList trajectory = elasticBand(search, map, 1.0);

  TopView plan(strip, "plan.png: distance slice (d_map = 0.5 m, then POIs), paths, POIs", 25.0);
  plan.drawDistanceSlice(map, z, 2.0);
  plan.drawObstacles(s.points, z, 0.0, s.resolution);
  plan.drawPois(pois);
  plan.drawSearchPath(search);
  plan.drawTrajectory(trajectory);
  plan.drawStartGoal(start, goal);
  plan.save((dir / "plan_topview.png").string());

  TopView ed(strip, "distance error e_d (Eq. 14) of the same map", 25.0);
  ed.drawDistanceError([&](const Vec3& p) { return sim::fieldError(map, truth, p).e_d; },
                       map.resolution(), z, 5.0);
  ed.drawObstacles(s.points, z, 0.0, s.resolution);
  ed.drawSearchPath(search);
  ed.drawTrajectory(trajectory);
  ed.save((dir / "error_distance.png").string());
  TopView eg(strip, "gradient error e_g (Eq. 15) of the same map", 25.0);
  eg.drawGradientError([&](const Vec3& p) { return sim::fieldError(map, truth, p).e_g; },
                       map.resolution(), z);
  eg.drawObstacles(s.points, z, 0.0, s.resolution);
  eg.drawSearchPath(search);
  eg.drawTrajectory(trajectory);
  eg.save((dir / "error_gradient.png").string());

  // Fig. 7b: the histogram chart, with example numbers (not measured).
  BarChart chart;
  chart.title = "Refinement loops per trial (example numbers, not a measurement)";
  chart.x_label = "optimisation loops";
  chart.y_label = "share of trials [%]";
  chart.categories = {"1", "2", "3", "4"};
  chart.series = {{"low", {78.2, 21.5, 0.3, 0.0}},
                  {"medium", {61.0, 34.7, 4.1, 0.2}},
                  {"high", {52.3, 41.6, 5.7, 0.4}}};
  chart.value_suffix = "%";
  saveBarChart(chart, (dir / "histogram_loops.png").string());
}

TEST(Charts, LineChartsAndTilesAreDrawn) {
  const fs::path dir = fs::temp_directory_path() / ("poiplan_bench_charts_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  LineChart c;
  c.title = "t";
  c.x_label = "d_opt [m]";
  c.y_label = "ms";
  c.series = {{"a", {0.5, 1.0, 1.5}, {1, 2, 4}, {0.1, 0.2, 0.3}}, {"b", {0.5, 1.0}, {3, 1}, {}}};
  saveLineChart(c, (dir / "line.png").string());
  const test::PngSummary s = test::summarizePng((dir / "line.png").string());
  EXPECT_EQ(s.width, c.width);
  EXPECT_GT(s.distinct_colours, 8u);
  saveLineChartGrid({c, c, c}, 2, "grid", (dir / "grid.png").string());
  EXPECT_EQ(test::summarizePng((dir / "grid.png").string()).width, 2 * c.width);
  tilePngs({{(dir / "line.png").string(), (dir / "nope.png").string()}}, {"row"}, {"x", "y"}, "tiles",
           (dir / "tiles.png").string(), 200);
  const int tiled = test::summarizePng((dir / "tiles.png").string()).width;
  EXPECT_GT(tiled, 2 * 200 + 20);  // two cells and a label column as wide as "row"
  EXPECT_LT(tiled, 2 * 200 + 80);
  LineChart bad = c;
  bad.series[0].y.pop_back();
  EXPECT_THROW(saveLineChart(bad, (dir / "bad.png").string()), std::invalid_argument);
  fs::remove_all(dir);
}
