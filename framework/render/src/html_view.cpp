// The browser views (html_view.hpp): data -> JSON -> one HTML page with the scripts inlined.
#include "poiplan/render/html_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "poiplan/error.hpp"
#include "view_page.hpp"

namespace poiplan::render {

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// A minimal JSON writer: what the pages need, numbers with 6 significant digits (NaN and
/// infinities as null), strings with '<' escaped so that no "</script>" can end the block.
class Json {
 public:
  Json& raw(const std::string& s) {
    out_ += s;
    return *this;
  }
  Json& key(const std::string& k) {
    comma();
    string(k);
    out_ += ':';
    fresh_ = true;
    return *this;
  }
  /// `digits` significant digits: 6 (1 mm at 100 m) for what is drawn, 12 for the origin
  /// and scale that every packed point is decoded with.
  Json& number(double x, int digits = 6) {
    comma();
    if (!std::isfinite(x)) {
      out_ += "null";
    } else {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.*g", digits, x);
      out_ += buf;
    }
    return *this;
  }
  Json& boolean(bool b) {
    comma();
    out_ += b ? "true" : "false";
    return *this;
  }
  Json& text(const std::string& s) {
    comma();
    string(s);
    return *this;
  }
  Json& vec(const Vec3& p) {
    begin('[');
    for (int i = 0; i < 3; ++i) number(p[i]);
    return end(']');
  }
  Json& begin(char c) {
    comma();
    out_ += c;
    fresh_ = true;
    return *this;
  }
  Json& end(char c) {
    out_ += c;
    fresh_ = false;
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  void comma() {
    if (!fresh_) out_ += ',';
    fresh_ = false;
  }
  void string(const std::string& s) {
    out_ += '"';
    for (unsigned char c : s) {
      switch (c) {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\t': out_ += "\\t"; break;
        case '\r': out_ += "\\r"; break;
        case '<': out_ += "\\u003c"; break;
        default:
          if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out_ += buf;
          } else {
            out_ += static_cast<char>(c);
          }
      }
    }
    out_ += '"';
  }
  std::string out_;
  bool fresh_ = true;
};

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static const char* kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i];
    const std::uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

/// Points as {"n", "origin", "scale", "b64"}: little-endian uint16 triples, p = origin + q * scale.
/// 1 cm steps up to a 655 m extent, coarser beyond; 6 bytes a point instead of ~25 in text.
void packedPoints(Json& j, const PointList& points) {
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
  if (!points.empty()) {
    lo = hi = points.front();
    for (const auto& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const double extent = (hi - lo).maxCoeff();
  const double scale = std::max(0.01, extent / 65535.0);
  std::vector<std::uint8_t> bytes;
  bytes.reserve(points.size() * 6);
  for (const auto& p : points) {
    for (int i = 0; i < 3; ++i) {
      const double q = std::round((p[i] - lo[i]) / scale);
      const auto u = static_cast<std::uint16_t>(std::clamp(q, 0.0, 65535.0));
      bytes.push_back(static_cast<std::uint8_t>(u & 0xff));
      bytes.push_back(static_cast<std::uint8_t>(u >> 8));
    }
  }
  j.begin('{');
  j.key("n").number(static_cast<double>(points.size()));
  j.key("origin").begin('[');
  for (int i = 0; i < 3; ++i) j.number(lo[i], 12);
  j.end(']');
  j.key("scale").number(scale, 12);
  j.key("b64").text(base64(bytes));
  j.end('}');
}

void polyline(Json& j, const PointList& points) {
  j.begin('[');
  for (const auto& p : points) j.vec(p);
  j.end(']');
}

void facts(Json& j, const Facts& f) {
  j.begin('[');
  for (const auto& [label, value] : f) {
    j.begin('[');
    j.text(label).text(value);
    j.end(']');
  }
  j.end(']');
}

void box(Json& j, const Box3& b) {
  j.begin('{');
  j.key("min").vec(b.min());
  j.key("max").vec(b.max());
  j.end('}');
}

void checkBounds(const Box3& b, const char* page) {
  if (!(b.max().array() > b.min().array()).all())
    throw std::invalid_argument(std::string(page) + ": the bounds box is empty");
}

/// The page: the template with the title, the scripts and the data put in.
std::string assemble(const std::string& title, const std::string& data_json,
                     const ThreeJsSources* three, const std::string& page_script) {
  std::string html = view_page::kShell;
  const auto put = [&html](const std::string& mark, const std::string& with) {
    const std::size_t at = html.find(mark);
    if (at == std::string::npos) throw std::logic_error("view template has no " + mark);
    html.replace(at, mark.size(), with);
  };
  std::string escaped;
  for (char c : title) {
    if (c == '<') escaped += "&lt;";
    else if (c == '&') escaped += "&amp;";
    else escaped += c;
  }
  // Order matters: a later mark must not be found inside what an earlier one inserted, so
  // the large inserts (scripts, data) go last and each mark is replaced once.
  put("@TITLE@", escaped);
  std::string libs;
  if (three) {
    libs = "<script>\n" + three->three + "\n</script>\n<script>\n" + three->orbit_controls +
           "\n</script>\n";
  }
  const std::string body = "<script id=\"poiplan-data\" type=\"application/json\">" + data_json +
                           "</script>\n" + libs + "<script>\n" + view_page::kCommon + "\n" +
                           page_script + "\n</script>\n";
  put("@BODY@", body);
  return html;
}

}  // namespace

ThreeJsSources loadThreeJs() {
  ThreeJsSources s;
  const char* env = std::getenv("POIPLAN_THREE_JS_DIR");
  s.dir = env && *env ? env : kThreeJsDir;
  const std::string three = s.dir + "/three.min.js";
  const std::string orbit = s.dir + "/examples/js/controls/OrbitControls.js";
  s.three = readText(three);
  s.orbit_controls = readText(orbit);
  if (s.three.empty() || s.orbit_controls.empty()) {
    throw FileError("cannot read three.js for the 3-D view ('" + (s.three.empty() ? three : orbit) +
                    "'): install Debian's libjs-three (apt-get install libjs-three, or run "
                    "scripts/setup.sh), or set POIPLAN_THREE_JS_DIR to a folder holding "
                    "three.min.js and examples/js/controls/OrbitControls.js");
  }
  // REVISION="111" (minified) or REVISION = "111": the digits after the first quote.
  const std::size_t at = s.three.find("REVISION");
  if (at != std::string::npos) {
    const std::size_t q = s.three.find('"', at);
    const std::size_t e = q == std::string::npos ? q : s.three.find('"', q + 1);
    if (e != std::string::npos && e - q < 16) s.revision = s.three.substr(q + 1, e - q - 1);
  }
  return s;
}

PointList subsample(const PointList& points, std::size_t budget) {
  if (budget == 0) return {};
  if (points.size() <= budget) return points;
  const std::size_t k = (points.size() + budget - 1) / budget;
  PointList out;
  out.reserve(points.size() / k + 1);
  for (std::size_t i = 0; i < points.size(); i += k) out.push_back(points[i]);
  return out;
}

namespace {

/// Squared distance from p to the segment ab.
double segmentDistance2(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).squaredNorm();
}

struct CellHash {
  std::size_t operator()(const Eigen::Vector3i& c) const {
    return static_cast<std::size_t>(c.x()) * 73856093u ^ static_cast<std::size_t>(c.y()) * 19349663u ^
           static_cast<std::size_t>(c.z()) * 83492791u;
  }
};

}  // namespace

PointList occupiedVoxelsNear(const MapQueries& map, const PointList& points_W, const PointList& path_W,
                             double radius) {
  const double res = map.resolution();
  // Segments of the path bucketed on a grid of `radius` cells: a voxel near the path has its
  // segment in its own cell or a neighbour.
  const double cell = std::max(radius, res);
  std::unordered_map<Eigen::Vector3i, std::vector<std::size_t>, CellHash> buckets;
  const auto cellOf = [cell](const Vec3& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / cell)),
                           static_cast<int>(std::floor(p.y() / cell)),
                           static_cast<int>(std::floor(p.z() / cell)));
  };
  for (std::size_t i = 0; i + 1 < path_W.size(); ++i) {
    // Every cell the segment's box touches (segments are short against the cell).
    const Eigen::Vector3i a = cellOf(path_W[i].cwiseMin(path_W[i + 1]));
    const Eigen::Vector3i b = cellOf(path_W[i].cwiseMax(path_W[i + 1]));
    for (int x = a.x(); x <= b.x(); ++x)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int z = a.z(); z <= b.z(); ++z) buckets[{x, y, z}].push_back(i);
  }
  const bool everywhere = path_W.size() < 2;
  const double r2 = radius * radius;
  std::unordered_set<Eigen::Vector3i, CellHash> seen;
  PointList out;
  for (const auto& p : points_W) {
    const Vec3 c = map.voxelCenter(p);
    // A centre is (k + 0.5) * res: floor gives k (rounding would send k + 0.5 - eps and
    // k + 0.5 + eps of two neighbours to one key).
    const Eigen::Vector3i key(static_cast<int>(std::floor(c.x() / res)),
                              static_cast<int>(std::floor(c.y() / res)),
                              static_cast<int>(std::floor(c.z() / res)));
    if (seen.count(key)) continue;
    seen.insert(key);
    if (!everywhere) {
      bool near = false;
      const Eigen::Vector3i k = cellOf(c);
      for (int dx = -1; dx <= 1 && !near; ++dx)
        for (int dy = -1; dy <= 1 && !near; ++dy)
          for (int dz = -1; dz <= 1 && !near; ++dz) {
            const auto it = buckets.find(k + Eigen::Vector3i(dx, dy, dz));
            if (it == buckets.end()) continue;
            for (std::size_t i : it->second)
              if (segmentDistance2(c, path_W[i], path_W[i + 1]) <= r2) {
                near = true;
                break;
              }
          }
      if (!near) continue;
    }
    if (map.occupancy(c) == Occupancy::kOccupied) out.push_back(c);
  }
  return out;
}

DistanceSlice distanceSlice(const MapQueries& map, double z, double cell, double max_distance) {
  const Box3 b = map.bounds();
  DistanceSlice s;
  s.z = z;
  s.cell = cell;
  s.min_x = b.min().x();
  s.min_y = b.min().y();
  s.nx = std::max(1, static_cast<int>(std::ceil((b.max().x() - b.min().x()) / cell)));
  s.ny = std::max(1, static_cast<int>(std::ceil((b.max().y() - b.min().y()) / cell)));
  s.max_distance = max_distance;
  s.values.resize(static_cast<std::size_t>(s.nx) * s.ny);
  for (int iy = 0; iy < s.ny; ++iy)
    for (int ix = 0; ix < s.nx; ++ix) {
      const Vec3 p(s.min_x + (ix + 0.5) * cell, s.min_y + (iy + 0.5) * cell, z);
      const DistanceResult d = map.distance(p);
      s.values[static_cast<std::size_t>(iy) * s.nx + ix] =
          d.valid ? static_cast<float>(d.distance) : std::numeric_limits<float>::quiet_NaN();
    }
  return s;
}

namespace {
/// The fields every 3-D page starts with: its kind, title, three.js revision and bounds.
void sceneHeader(Json& j, const char* kind, const std::string& title, const ThreeJsSources& three,
                 const Box3& bounds) {
  j.key("kind").text(kind);
  j.key("title").text(title);
  j.key("three").text(three.revision);
  j.key("bounds");
  box(j, bounds);
}
}  // namespace

std::string planViewHtml(const PlanViewData& d, const ThreeJsSources& three) {
  checkBounds(d.bounds, "plan view");
  if (d.poi_beyond_band.size() != d.pois.size())
    throw std::invalid_argument("plan view: " + std::to_string(d.poi_beyond_band.size()) +
                                " band flags for " + std::to_string(d.pois.size()) + " POIs");
  Json j;
  j.begin('{');
  sceneHeader(j, "plan", d.title, three, d.bounds);
  j.key("points");
  packedPoints(j, d.scene_points);
  j.key("points_total").number(static_cast<double>(d.scene_points_total));
  j.key("voxels");
  packedPoints(j, d.occupied_voxels);
  j.key("voxel_size").number(d.voxel_size);
  j.key("voxel_radius").number(d.voxel_radius);
  j.key("pois").begin('[');
  for (std::size_t i = 0; i < d.pois.size(); ++i) {
    j.begin('[');
    for (int k = 0; k < 3; ++k) j.number(d.pois[i][k]);
    j.number(d.poi_beyond_band[i] ? 1 : 0);
    j.end(']');
  }
  j.end(']');
  j.key("search");
  polyline(j, d.search_path);
  // Samples as flat rows: t, x, y, z, vx, vy, vz, ax, ay, az, clearance.
  j.key("samples").begin('[');
  for (const auto& s : d.samples) {
    j.begin('[');
    j.number(s.t);
    for (const Vec3* v : {&s.p, &s.v, &s.a})
      for (int k = 0; k < 3; ++k) j.number((*v)[k]);
    j.number(s.clearance);
    j.end(']');
  }
  j.end(']');
  j.key("start").vec(d.start);
  j.key("goal").vec(d.goal);
  if (d.slice) {
    const DistanceSlice& s = *d.slice;
    // One byte a cell: 0..254 over [0, max_distance], 255 where the map has no value.
    std::vector<std::uint8_t> bytes(s.values.size());
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const float v = s.values[i];
      bytes[i] = std::isfinite(v) ? static_cast<std::uint8_t>(std::lround(
                                        254.0 * std::clamp(v / s.max_distance, 0.0, 1.0)))
                                  : 255;
    }
    j.key("slice").begin('{');
    j.key("z").number(s.z);
    j.key("cell").number(s.cell);
    j.key("min_x").number(s.min_x);
    j.key("min_y").number(s.min_y);
    j.key("nx").number(s.nx);
    j.key("ny").number(s.ny);
    j.key("max_distance").number(s.max_distance);
    j.key("b64").text(base64(bytes));
    j.end('}');
  }
  j.key("facts");
  facts(j, d.facts);
  j.end('}');
  return assemble(d.title, j.str(), &three, view_page::kPlan);
}

std::string flightViewHtml(const FlightViewData& d, const ThreeJsSources& three) {
  checkBounds(d.bounds, "flight view");
  Json j;
  j.begin('{');
  sceneHeader(j, "fly", d.title, three, d.bounds);
  j.key("voxels");
  packedPoints(j, d.map_voxels);
  j.key("voxels_total").number(static_cast<double>(d.map_voxels_total));
  j.key("voxel_size").number(d.voxel_size);
  j.key("points");
  packedPoints(j, d.scene_points);
  j.key("points_total").number(static_cast<double>(d.scene_points_total));
  // Samples as flat rows: t, x, y, z, vx, vy, vz, ref x, y, z, yaw, clearance.
  j.key("samples").begin('[');
  for (const auto& s : d.samples) {
    j.begin('[');
    j.number(s.t);
    for (const Vec3* v : {&s.p, &s.v, &s.reference})
      for (int k = 0; k < 3; ++k) j.number((*v)[k]);
    j.number(s.yaw).number(s.clearance);
    j.end(']');
  }
  j.end(']');
  j.key("replans").begin('[');
  for (const auto& r : d.replans) {
    j.begin('{');
    j.key("t").number(r.t);
    j.key("p").vec(r.p);
    j.key("ok").boolean(r.success);
    j.key("event").text(r.event);
    j.key("message").text(r.message);
    j.end('}');
  }
  j.end(']');
  j.key("start").vec(d.start);
  j.key("goal").vec(d.goal);
  j.key("cone").begin('{');
  j.key("lidar").boolean(d.cone.lidar);
  j.key("fov_h").number(d.cone.fov_horizontal_deg);
  j.key("el_min").number(d.cone.elevation_min_deg);
  j.key("el_max").number(d.cone.elevation_max_deg);
  j.key("range").number(d.cone.range);
  j.end('}');
  j.key("facts");
  facts(j, d.facts);
  j.end('}');
  return assemble(d.title, j.str(), &three, view_page::kFlight);
}

std::string benchViewHtml(const BenchViewData& d) {
  Json j;
  j.begin('{');
  j.key("kind").text("bench");
  j.key("title").text(d.title);
  j.key("csv").text(d.trials_csv);
  j.key("facts");
  facts(j, d.facts);
  j.end('}');
  return assemble(d.title, j.str(), nullptr, view_page::kBench);
}

}  // namespace poiplan::render
