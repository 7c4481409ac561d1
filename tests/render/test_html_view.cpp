// The browser views' data (render/html_view.hpp): what the pages carry, checked against brute
// force and decoded back from the page. The pages in a browser: tests/browser/view_test.py.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <random>
#include <set>
#include <string>

#include "poiplan/error.hpp"
#include "poiplan/render/html_view.hpp"
#include "reference_map.hpp"

using namespace poiplan;
using namespace poiplan::render;

namespace {

/// The JSON block of a page.
nlohmann::json pageData(const std::string& html) {
  const std::string open = "<script id=\"poiplan-data\" type=\"application/json\">";
  const auto a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const auto b = html.find("</script>", a);
  EXPECT_NE(b, std::string::npos);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

std::vector<std::uint8_t> fromBase64(const std::string& s) {
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    int v = c >= 'A' && c <= 'Z' ? c - 'A' : c >= 'a' && c <= 'z' ? c - 'a' + 26
            : c >= '0' && c <= '9' ? c - '0' + 52 : c == '+' ? 62 : c == '/' ? 63 : -1;
    if (v < 0) continue;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xff));
    }
  }
  return out;
}

/// Decodes packed points as the page's decodePoints does.
PointList unpack(const nlohmann::json& packed) {
  const auto bytes = fromBase64(packed["b64"]);
  const std::size_t n = packed["n"];
  EXPECT_EQ(bytes.size(), 6 * n);
  PointList out;
  const double s = packed["scale"];
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const std::size_t j = 6 * i + 2 * k;
      p[k] = packed["origin"][k].get<double>() + (bytes[j] | (bytes[j + 1] << 8)) * s;
    }
    out.push_back(p);
  }
  return out;
}

ThreeJsSources fakeThree() {
  ThreeJsSources t;
  t.three = "/* three */";
  t.orbit_controls = "/* orbit */";
  t.revision = "111";
  return t;
}

PointList randomPoints(std::size_t n, std::uint32_t seed, const Vec3& lo, const Vec3& hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointList out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo));
  return out;
}

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  // Brute force: the nearest of 2001 points along the segment (error <= |ab| / 4000).
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 2000; ++i) best = std::min(best, (a + (b - a) * (i / 2000.0) - p).norm());
  return best;
}

}  // namespace

TEST(HtmlView, SubsampleKeepsEveryKthPointWithinTheBudget) {
  PointList points;
  for (int i = 0; i < 1000; ++i) points.emplace_back(i, 0, 0);
  for (std::size_t budget : {1000u, 999u, 500u, 333u, 7u, 1u}) {
    const PointList s = subsample(points, budget);
    EXPECT_LE(s.size(), budget);
    const std::size_t k = (1000 + budget - 1) / budget;
    ASSERT_EQ(s.size(), (1000 + k - 1) / k) << budget;
    for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(s[i].x(), static_cast<double>(i * k));
  }
  EXPECT_TRUE(subsample(points, 0).empty());
}

TEST(HtmlView, OccupiedVoxelsNearThePathAgreeWithBruteForce) {
  test::ReferenceMap map({0.1, 0.5, 0.0});
  const Box3 bounds(Vec3(-3, -3, 0), Vec3(3, 3, 2));
  map.reset(bounds);
  const PointList obstacles = randomPoints(3000, 1, Vec3(-3, -3, 0), Vec3(3, 3, 2));
  map.insertObstacles(obstacles);
  // Points of which only `obstacles` are occupied; the rest are free voxels.
  PointList query = obstacles;
  for (const auto& p : randomPoints(3000, 2, Vec3(-3, -3, 0), Vec3(3, 3, 2))) query.push_back(p);
  const PointList path{{-2.5, -2.0, 1.0}, {0.0, 0.3, 1.2}, {2.4, 2.2, 0.8}};
  const double radius = 0.7;
  const PointList got = occupiedVoxelsNear(map, query, path, radius);

  std::set<std::tuple<long, long, long>> want, have;
  const auto key = [](const Vec3& c) {
    // A voxel centre is (k + 0.5) * 0.1: its index k (never rounded to a neighbour's).
    return std::make_tuple(std::lround(c.x() * 10 - 0.5), std::lround(c.y() * 10 - 0.5),
                           std::lround(c.z() * 10 - 0.5));
  };
  for (const auto& p : query) {
    const Vec3 c = map.voxelCenter(p);
    if (map.occupancy(c) != Occupancy::kOccupied) continue;
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < path.size(); ++i) d = std::min(d, segmentDistance(c, path[i], path[i + 1]));
    // Leave out the voxels the brute force's sampling cannot decide.
    if (std::abs(d - radius) < 1e-3) continue;
    if (d < radius) want.insert(key(c));
  }
  for (const auto& c : got) {
    EXPECT_TRUE(have.insert(key(c)).second) << "voxel listed twice";
    EXPECT_EQ(map.occupancy(c), Occupancy::kOccupied);
  }
  for (const auto& k : want) EXPECT_TRUE(have.count(k)) << "missing a voxel near the path";
  EXPECT_GE(have.size(), want.size());
  EXPECT_LE(have.size(), want.size() + 3);  // at most the undecided ones beside
  EXPECT_GT(want.size(), 50u);
  // Without a path: every occupied voxel of the points, once.
  std::set<std::tuple<long, long, long>> every;
  for (const auto& p : obstacles) every.insert(key(map.voxelCenter(p)));
  EXPECT_EQ(occupiedVoxelsNear(map, query, {}, 0.0).size(), every.size());
}

TEST(HtmlView, DistanceSliceIsTheMapsDistanceAtCellCentres) {
  test::ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(-2, -1, 0), Vec3(2, 1, 2)));
  map.insertObstacles(randomPoints(200, 3, Vec3(-2, -1, 0), Vec3(2, 1, 2)));
  // Cells of 0.25 m: their centres fall inside voxels of 0.1 m, never on a voxel's face.
  const DistanceSlice s = distanceSlice(map, 1.05, 0.25, 0.5);
  ASSERT_EQ(s.nx, 16);
  ASSERT_EQ(s.ny, 8);
  std::size_t valid = 0, invalid = 0;
  for (int iy = 0; iy < s.ny; ++iy)
    for (int ix = 0; ix < s.nx; ++ix) {
      const DistanceResult d = map.distance(Vec3(-2 + 0.25 * ix + 0.125, -1 + 0.25 * iy + 0.125, 1.05));
      const float v = s.values[iy * s.nx + ix];
      if (d.valid) {
        EXPECT_FLOAT_EQ(v, static_cast<float>(d.distance));
        ++valid;
      } else {
        EXPECT_TRUE(std::isnan(v));
        ++invalid;
      }
    }
  EXPECT_GT(valid, 0u);
  EXPECT_GT(invalid, 0u);
}

TEST(HtmlView, PlanPageCarriesItsDataAndDecodesBack) {
  PlanViewData d;
  d.title = "forest </script> <b>";
  d.bounds = Box3(Vec3(-20, -20, 0), Vec3(20, 20, 5));
  d.scene_points = randomPoints(5000, 4, Vec3(-20, -20, 0), Vec3(20, 20, 5));
  d.scene_points_total = 5000;
  d.occupied_voxels = {{0.05, 0.05, 1.05}, {1.05, 0.05, 1.05}};
  d.pois = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  d.poi_beyond_band = {false, true, false};
  d.search_path = {{-18, 0, 1.5}, {18, 0, 1.5}};
  ViewSample s;
  s.t = 0.5;
  s.p = Vec3(1, 2, 3);
  s.v = Vec3(3, 4, 0);
  s.clearance = 0.75;
  d.samples = {s, s};
  d.facts = {{"message", "a \"quoted\" </script> message"}};
  const std::string html = planViewHtml(d, fakeThree());
  const auto j = pageData(html);  // the block ends at its own </script>, not at the title's
  EXPECT_EQ(j["kind"], "plan");
  EXPECT_EQ(j["title"], d.title);
  EXPECT_EQ(j["facts"][0][1], d.facts[0].second);
  const PointList back = unpack(j["points"]);
  ASSERT_EQ(back.size(), d.scene_points.size());
  for (std::size_t i = 0; i < back.size(); ++i)
    EXPECT_LE((back[i] - d.scene_points[i]).cwiseAbs().maxCoeff(), 0.005 + 1e-9);
  EXPECT_EQ(unpack(j["voxels"]).size(), 2u);
  ASSERT_EQ(j["pois"].size(), 3u);
  EXPECT_EQ(j["pois"][1][3], 1);
  EXPECT_EQ(j["pois"][0][3], 0);
  ASSERT_EQ(j["samples"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["samples"][0][4].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["samples"][0][10].get<double>(), 0.75);
  EXPECT_NE(html.find("/* three */"), std::string::npos);
  EXPECT_NE(html.find("/* orbit */"), std::string::npos);
  EXPECT_NE(html.find("<title>forest &lt;/script> &lt;b></title>"), std::string::npos);
  EXPECT_NE(html.find("poiplanReady"), std::string::npos);
  d.poi_beyond_band.pop_back();
  EXPECT_THROW(planViewHtml(d, fakeThree()), std::invalid_argument);
}

TEST(HtmlView, FlightAndBenchPagesCarryTheirRows) {
  FlightViewData f;
  f.bounds = Box3(Vec3(-5, -5, 0), Vec3(5, 5, 3));
  f.samples.resize(7);
  f.replans.resize(3);
  f.replans[1].message = "search failed";
  const auto jf = pageData(flightViewHtml(f, fakeThree()));
  EXPECT_EQ(jf["samples"].size(), 7u);
  EXPECT_EQ(jf["replans"].size(), 3u);
  EXPECT_EQ(jf["replans"][1]["message"], "search failed");

  BenchViewData b;
  b.trials_csv = "config,trial,message\n\"a,b\",0,\"said \"\"no\"\" </script>\"\n";
  const std::string html = benchViewHtml(b);
  EXPECT_EQ(pageData(html)["csv"], b.trials_csv);
  EXPECT_EQ(html.find("THREE.WebGLRenderer") != std::string::npos, true);  // shared script text
  EXPECT_EQ(html.find("/* three */"), std::string::npos);                   // no library inlined
}

TEST(HtmlView, MissingThreeJsNamesThePackage) {
  ::setenv("POIPLAN_THREE_JS_DIR", "/nonexistent/three", 1);
  try {
    (void)loadThreeJs();
    ADD_FAILURE() << "expected a FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("libjs-three"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent/three/three.min.js"), std::string::npos);
  }
  ::unsetenv("POIPLAN_THREE_JS_DIR");
}
