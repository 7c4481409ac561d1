#include "poiplan/io/pointcloud_io.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "lzf.hpp"
#include "poiplan/error.hpp"
#include "poiplan/io/trajectory_io.hpp"

namespace poiplan::io {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw FileError("point cloud '" + path + "': " + problem);
}

std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    fail(path, "is a folder; give a .pcd or .ply file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError("cannot read point cloud '" + path + "': " + std::strerror(errno) +
                    "; check the path");
  // One read of the whole file (an istreambuf_iterator copy is several times slower).
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::string data;
  if (size > 0) {
    data.resize(static_cast<std::size_t>(size));
    in.read(data.data(), size);
    if (in.gcount() != size) fail(path, "read error: " + std::string(std::strerror(errno)));
  }
  if (data.empty()) fail(path, "the file is empty (0 bytes); re-export the point cloud");
  return data;
}

std::vector<std::string> splitWords(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream is(line);
  for (std::string w; is >> w;) words.push_back(w);
  return words;
}

/// Reads the next line starting at `pos` (without '\n' and a trailing '\r'); advances pos.
bool nextLine(const std::string& data, std::size_t* pos, std::string* line) {
  if (*pos >= data.size()) return false;
  const std::size_t end = data.find('\n', *pos);
  const std::size_t stop = end == std::string::npos ? data.size() : end;
  *line = data.substr(*pos, stop - *pos);
  if (!line->empty() && line->back() == '\r') line->pop_back();
  *pos = end == std::string::npos ? data.size() : end + 1;
  return true;
}

bool parseSize(const std::string& s, std::size_t* out) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  std::uint64_t v = 0;
  const auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e) return false;
  *out = static_cast<std::size_t>(v);
  return true;
}

/// Parses a number token; locale independent (from_chars). Accepts a leading '+'.
/// A float32 value is parsed as float, so "0.1" reads as 0.1f like the writer meant.
bool parseNumber(const char* b, const char* e, bool as_float, double* out) {
  if (b < e && *b == '+') ++b;
  if (as_float) {
    float f = 0.f;
    const auto r = std::from_chars(b, e, f);
    *out = f;
    return r.ec == std::errc() && r.ptr == e;
  }
  const auto r = std::from_chars(b, e, *out);
  return r.ec == std::errc() && r.ptr == e;
}

/// A scalar type of either format: 'F' float, 'I' signed, 'U' unsigned, and its size.
struct ScalarType {
  char kind = 'F';
  int size = 4;
};

double readScalar(const ScalarType& t, const char* p) {
  switch (t.kind) {
    case 'F':
      if (t.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
    case 'I':
      switch (t.size) {
        case 1: return static_cast<std::int8_t>(*p);
        case 2: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
        case 4: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
        default: { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      }
    default:
      switch (t.size) {
        case 1: return static_cast<std::uint8_t>(*p);
        case 2: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
        case 4: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
        default: { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      }
  }
}

void addPoint(PointCloudFile* cloud, double x, double y, double z) {
  if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z))
    cloud->points.emplace_back(x, y, z);
  else
    ++cloud->dropped_non_finite;
}

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// ------------------------------------------------------------------ PCD ---

/// Largest COUNT of a PCD field (PCL's descriptors have a few hundred).
constexpr std::size_t kMaxPcdCount = std::size_t(1) << 24;

struct PcdField {
  std::string name;
  ScalarType type;
  std::size_t count = 1;
  std::size_t bytes() const { return static_cast<std::size_t>(type.size) * count; }
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t width = 0, height = 1, points = 0;
  bool has_width = false, has_points = false;
  std::string data;
  std::size_t data_offset = 0;  ///< first byte after the DATA line
};

PcdHeader parsePcdHeader(const std::string& path, const std::string& file) {
  PcdHeader h;
  std::vector<std::string> sizes, types, counts;
  bool has_fields = false;
  std::size_t pos = 0, line_no = 0;
  std::string line;
  while (nextLine(file, &pos, &line)) {
    ++line_no;
    const auto words = splitWords(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string& key = words[0];
    const std::vector<std::string> rest(words.begin() + 1, words.end());
    const auto number = [&](std::size_t* out) {
      if (rest.size() != 1 || !parseSize(rest[0], out))
        fail(path, "line " + std::to_string(line_no) + ": " + key +
                       " needs one non-negative integer, got '" + line + "'");
    };
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      has_fields = true;
      for (const auto& n : rest) h.fields.push_back(PcdField{n, {}, 1});
    } else if (key == "SIZE") {
      sizes = rest;
    } else if (key == "TYPE") {
      types = rest;
    } else if (key == "COUNT") {
      counts = rest;
    } else if (key == "WIDTH") {
      number(&h.width);
      h.has_width = true;
    } else if (key == "HEIGHT") {
      number(&h.height);
    } else if (key == "POINTS") {
      number(&h.points);
      h.has_points = true;
    } else if (key == "DATA") {
      h.data = rest.empty() ? "" : rest[0];
      h.data_offset = pos;
      break;
    } else if (line_no == 1 || !has_fields) {
      fail(path, "not a PCD file: line " + std::to_string(line_no) + " starts with '" +
                     key.substr(0, 20) + "', not a PCD header key (VERSION, FIELDS, ...); give a "
                     ".pcd or .ply file");
    } else {
      fail(path, "line " + std::to_string(line_no) + ": unknown PCD header key '" +
                     key.substr(0, 20) + "'; expected FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, "
                     "VIEWPOINT, POINTS or DATA");
    }
  }
  if (!has_fields && h.data.empty() && h.data_offset == 0)
    fail(path, "not a PCD file: no FIELDS or DATA header line found; give a .pcd or .ply file");
  if (h.data_offset == 0)
    fail(path, "the PCD header has no DATA line; the file is truncated or not a PCD");
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    fail(path, "unknown DATA '" + h.data + "'; expected ascii, binary or binary_compressed");
  if (h.fields.empty()) fail(path, "the PCD header has no FIELDS; add e.g. 'FIELDS x y z'");
  const std::size_t n = h.fields.size();
  if (sizes.size() != n || types.size() != n || (!counts.empty() && counts.size() != n))
    fail(path, "FIELDS names " + plural(n, "field") + " but SIZE has " +
                   std::to_string(sizes.size()) + ", TYPE " + std::to_string(types.size()) +
                   (counts.empty() ? "" : ", COUNT " + std::to_string(counts.size())) +
                   " entries; they must match one to one");
  for (std::size_t i = 0; i < n; ++i) {
    PcdField& f = h.fields[i];
    std::size_t size = 0;
    if (!parseSize(sizes[i], &size) || types[i].size() != 1)
      fail(path, "field '" + f.name + "': SIZE '" + sizes[i] + "' / TYPE '" + types[i] +
                     "' are not a size and a type letter (F, I or U)");
    f.type.kind = types[i][0];
    f.type.size = static_cast<int>(size);
    const bool ok = (f.type.kind == 'F' && (size == 4 || size == 8)) ||
                    ((f.type.kind == 'I' || f.type.kind == 'U') &&
                     (size == 1 || size == 2 || size == 4 || size == 8));
    if (!ok)
      fail(path, "field '" + f.name + "' has TYPE " + types[i] + " with SIZE " + sizes[i] +
                     "; allowed are F 4/8, I or U 1/2/4/8");
    if (!counts.empty() && (!parseSize(counts[i], &f.count) || f.count == 0))
      fail(path, "field '" + f.name + "' has COUNT '" + counts[i] + "'; expected an integer >= 1");
    // Bounded so that a point's size and its number of values cannot overflow (a lying
    // COUNT once wrapped them and sent the ascii reader past the end of a row).
    if (f.count > kMaxPcdCount)
      fail(path, "field '" + f.name + "' has COUNT " + counts[i] + "; at most " +
                     std::to_string(kMaxPcdCount) + " values per field are read; fix the header");
  }
  if (!h.has_width) fail(path, "the PCD header has no WIDTH; add 'WIDTH <number of points>'");
  if (h.height != 0 && h.width > std::numeric_limits<std::size_t>::max() / h.height)
    fail(path, "WIDTH " + std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) +
                   " overflows; fix the header");
  if (!h.has_points) h.points = h.width * h.height;
  if (h.width * h.height != h.points)
    fail(path, "POINTS " + std::to_string(h.points) + " disagrees with WIDTH " +
                   std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) + " = " +
                   std::to_string(h.width * h.height) + "; fix the header");
  return h;
}

}  // namespace

PointCloudFile readPcd(const std::string& path) {
  return parsePcd(readWholeFile(path), path);
}

PointCloudFile parsePcd(const std::string& file, const std::string& path) {
  if (file.empty()) fail(path, "the file is empty (0 bytes); re-export the point cloud");
  const PcdHeader h = parsePcdHeader(path, file);

  int xyz[3] = {-1, -1, -1};
  std::vector<std::string> names;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    names.push_back(h.fields[i].name);
    for (int k = 0; k < 3; ++k)
      if (h.fields[i].name == std::string(1, char('x' + k))) xyz[k] = static_cast<int>(i);
  }
  for (int k = 0; k < 3; ++k) {
    if (xyz[k] >= 0) continue;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : " ") + n;
    fail(path, "has no field '" + std::string(1, char('x' + k)) + "' (FIELDS are: " + list +
                   "); a point cloud needs x, y and z");
  }
  for (int k = 0; k < 3; ++k)
    if (h.fields[static_cast<std::size_t>(xyz[k])].count != 1)
      fail(path, "field '" + h.fields[static_cast<std::size_t>(xyz[k])].name +
                     "' has COUNT > 1; x, y and z must be single values");

  PointCloudFile cloud;
  cloud.format = "pcd " + h.data;
  std::size_t step = 0, total_values = 0;
  std::vector<std::size_t> offset;  // byte offset of each field inside one point (binary)
  for (const auto& f : h.fields) {
    offset.push_back(step);
    step += f.bytes();
    total_values += f.count;
  }
  const std::size_t available = file.size() - h.data_offset;
  const char* data = file.data() + h.data_offset;

  if (h.data == "ascii") {
    // Value index of x, y, z inside one row.
    std::size_t value_index[3];
    for (int k = 0; k < 3; ++k) {
      std::size_t idx = 0;
      for (int i = 0; i < xyz[k]; ++i) idx += h.fields[static_cast<std::size_t>(i)].count;
      value_index[k] = idx;
    }
    std::size_t pos = h.data_offset, rows = 0;
    cloud.points.reserve(std::min(h.points, available / 6));  // a row has at least "0 0 0\n"
    std::string line;
    std::vector<std::pair<const char*, const char*>> tokens;
    while (nextLine(file, &pos, &line)) {
      tokens.clear();
      const char* c = line.c_str();
      const char* end = c + line.size();
      while (c < end) {
        while (c < end && (*c == ' ' || *c == '\t')) ++c;
        const char* b = c;
        while (c < end && *c != ' ' && *c != '\t') ++c;
        if (c > b) tokens.emplace_back(b, c);
      }
      if (tokens.empty()) continue;
      if (rows == h.points)
        fail(path, "POINTS " + std::to_string(h.points) +
                       " disagrees with the data: more ascii rows follow; fix POINTS, WIDTH and "
                       "HEIGHT");
      if (tokens.size() < total_values && pos >= file.size())
        fail(path, "truncated: the last ascii row (" + std::to_string(rows + 1) + " of " +
                       std::to_string(h.points) + ") has " + std::to_string(tokens.size()) +
                       " of " + std::to_string(total_values) + " values; the file is incomplete");
      if (tokens.size() != total_values)
        fail(path, "ascii row " + std::to_string(rows + 1) + " has " +
                       std::to_string(tokens.size()) + " values, the header declares " +
                       std::to_string(total_values) + "; the file is damaged");
      double v[3];
      for (int k = 0; k < 3; ++k) {
        const auto& t = tokens[value_index[k]];
        const ScalarType& type = h.fields[static_cast<std::size_t>(xyz[k])].type;
        if (!parseNumber(t.first, t.second, type.kind == 'F' && type.size == 4, &v[k]))
          fail(path, "ascii row " + std::to_string(rows + 1) + ": '" +
                         std::string(t.first, t.second).substr(0, 20) + "' is not a number");
      }
      addPoint(&cloud, v[0], v[1], v[2]);
      ++rows;
    }
    if (rows < h.points)
      fail(path, "truncated: POINTS says " + std::to_string(h.points) + " but only " +
                     std::to_string(rows) + " ascii rows follow; the file is incomplete");
  } else if (h.data == "binary") {
    // Compare by division: POINTS * step may overflow for a corrupt header.
    if (h.points > available / step)
      fail(path, "truncated: the header announces " + plural(h.points, "point") + " of " +
                     std::to_string(step) + " bytes but only " + std::to_string(available) +
                     " bytes (" + std::to_string(available / step) +
                     " points) follow; the file is incomplete");
    const std::size_t need = h.points * step;
    cloud.points.reserve(h.points);
    if (step > 0 && available - need >= step)
      fail(path, "POINTS " + std::to_string(h.points) + " disagrees with the data: " +
                     std::to_string(available / step) + " points' worth of bytes follow; fix "
                     "POINTS, WIDTH and HEIGHT");
    for (std::size_t i = 0; i < h.points; ++i) {
      const char* p = data + i * step;
      double v[3];
      for (int k = 0; k < 3; ++k) {
        const auto f = static_cast<std::size_t>(xyz[k]);
        v[k] = readScalar(h.fields[f].type, p + offset[f]);
      }
      addPoint(&cloud, v[0], v[1], v[2]);
    }
  } else {  // binary_compressed: uint32 compressed size, uint32 raw size, LZF stream
    if (available < 8)
      fail(path, "truncated: binary_compressed data needs an 8-byte size header, only " +
                     std::to_string(available) + " bytes follow");
    std::uint32_t compressed = 0, raw = 0;
    std::memcpy(&compressed, data, 4);
    std::memcpy(&raw, data + 4, 4);
    if (compressed > available - 8)
      fail(path, "truncated: the compressed block announces " + std::to_string(compressed) +
                     " bytes but only " + std::to_string(available - 8) +
                     " follow; the file is incomplete");
    if (raw % step != 0 || raw / step != h.points)
      fail(path, "POINTS " + std::to_string(h.points) + " disagrees with the data: the " +
                     "compressed block holds " + std::to_string(raw) + " bytes, that is " +
                     std::to_string(raw / step) + " points of " + std::to_string(step) +
                     " bytes; fix POINTS, WIDTH and HEIGHT");
    // Allocate only what the stream can produce: an LZF back reference of 3 bytes yields at
    // most 264, so a raw size beyond kLzfMaxRatio x the compressed size is a lie.
    if (raw > std::uint64_t{compressed} * detail::kLzfMaxRatio)
      fail(path, "corrupt binary_compressed data: " + std::to_string(compressed) +
                     " compressed bytes cannot hold the " + std::to_string(raw) +
                     " the header announces; the file is damaged");
    const std::size_t need = raw;
    cloud.points.reserve(h.points);
    std::vector<std::uint8_t> buf(need);
    if (need > 0) {
      const std::string problem = detail::lzfDecompress(
          reinterpret_cast<const std::uint8_t*>(data + 8), compressed, buf.data(), need);
      if (!problem.empty()) fail(path, "corrupt binary_compressed data: " + problem);
    }
    // Stored column-wise: all values of field 0, then all of field 1, ...
    std::vector<std::size_t> column(h.fields.size(), 0);
    for (std::size_t f = 1; f < h.fields.size(); ++f)
      column[f] = column[f - 1] + h.points * h.fields[f - 1].bytes();
    const auto* b = reinterpret_cast<const char*>(buf.data());
    for (std::size_t i = 0; i < h.points; ++i) {
      double v[3];
      for (int k = 0; k < 3; ++k) {
        const auto f = static_cast<std::size_t>(xyz[k]);
        v[k] = readScalar(h.fields[f].type, b + column[f] + i * h.fields[f].bytes());
      }
      addPoint(&cloud, v[0], v[1], v[2]);
    }
  }
  return cloud;
}

// ------------------------------------------------------------------ PLY ---

namespace {

struct PlyProperty {
  std::string name;
  ScalarType type;
  bool is_list = false;
  ScalarType count_type;  ///< of a list
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

bool plyType(const std::string& s, ScalarType* t) {
  static const std::pair<const char*, ScalarType> kTypes[] = {
      {"char", {'I', 1}},  {"int8", {'I', 1}},    {"uchar", {'U', 1}},   {"uint8", {'U', 1}},
      {"short", {'I', 2}}, {"int16", {'I', 2}},   {"ushort", {'U', 2}},  {"uint16", {'U', 2}},
      {"int", {'I', 4}},   {"int32", {'I', 4}},   {"uint", {'U', 4}},    {"uint32", {'U', 4}},
      {"float", {'F', 4}}, {"float32", {'F', 4}}, {"double", {'F', 8}}, {"float64", {'F', 8}}};
  for (const auto& [name, type] : kTypes)
    if (s == name) return *t = type, true;
  return false;
}

}  // namespace

PointCloudFile readPly(const std::string& path) {
  return parsePly(readWholeFile(path), path);
}

PointCloudFile parsePly(const std::string& file, const std::string& path) {
  if (file.empty()) fail(path, "the file is empty (0 bytes); re-export the point cloud");
  std::size_t pos = 0, line_no = 0;
  std::string line;
  nextLine(file, &pos, &line);
  ++line_no;
  if (line != "ply") fail(path, "not a PLY file: the first line is not 'ply'; give a .ply or .pcd file");
  std::string format;
  std::vector<PlyElement> elements;
  bool ended = false;
  while (nextLine(file, &pos, &line)) {
    ++line_no;
    const auto w = splitWords(line);
    if (w.empty()) continue;
    const std::string where = "line " + std::to_string(line_no) + ": ";
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
      break;
    }
    if (w[0] == "format") {
      format = w.size() > 1 ? w[1] : "";
      if (format == "binary_big_endian")
        fail(path, "PLY format binary_big_endian is not supported; convert the file to "
                   "binary_little_endian or ascii");
      if (format != "ascii" && format != "binary_little_endian")
        fail(path, where + "unknown PLY format '" + format +
                       "'; expected ascii or binary_little_endian");
    } else if (w[0] == "element") {
      PlyElement e;
      if (w.size() != 3 || !parseSize(w[2], &e.count))
        fail(path, where + "expected 'element NAME COUNT', got '" + line + "'");
      e.name = w[1];
      elements.push_back(e);
    } else if (w[0] == "property") {
      if (elements.empty()) fail(path, where + "a property before any element");
      PlyProperty p;
      bool ok = false;
      if (w.size() == 5 && w[1] == "list") {
        p.is_list = true;
        p.name = w[4];
        ok = plyType(w[2], &p.count_type) && p.count_type.kind != 'F' && plyType(w[3], &p.type);
      } else if (w.size() == 3) {
        p.name = w[2];
        ok = plyType(w[1], &p.type);
      }
      if (!ok) fail(path, where + "unknown PLY property '" + line + "'");
      elements.back().properties.push_back(p);
    } else {
      fail(path, where + "unknown PLY header line '" + line.substr(0, 40) + "'");
    }
  }
  if (!ended) fail(path, "the PLY header has no end_header line; the file is truncated");
  if (format.empty()) fail(path, "the PLY header has no 'format' line");
  const bool ascii = format == "ascii";

  PointCloudFile cloud;
  cloud.format = "ply " + format;
  const PlyElement* vertex = nullptr;
  for (const auto& e : elements)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) fail(path, "has no 'vertex' element; a point cloud needs vertices with x, y, z");
  int xyz[3] = {-1, -1, -1};
  for (std::size_t i = 0; i < vertex->properties.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (vertex->properties[i].name == std::string(1, char('x' + k)) &&
          !vertex->properties[i].is_list)
        xyz[k] = static_cast<int>(i);
  for (int k = 0; k < 3; ++k)
    if (xyz[k] < 0)
      fail(path, "the vertex element has no property '" + std::string(1, char('x' + k)) +
                     "'; a point cloud needs x, y and z");

  // Walk the elements in file order up to and including the vertex element.
  const char* const begin = file.data();
  const char* const end = file.data() + file.size();
  const char* c = begin + pos;
  const auto truncated = [&](const PlyElement& e, std::size_t i) {
    fail(path, "truncated: element '" + e.name + "' announces " + std::to_string(e.count) +
                   " entries but the data ends in entry " + std::to_string(i + 1) +
                   "; the file is incomplete");
  };
  const auto nextToken = [&](const ScalarType& t, double* v) {
    while (c < end && (*c == ' ' || *c == '\t' || *c == '\r' || *c == '\n')) ++c;
    const char* b = c;
    while (c < end && !(*c == ' ' || *c == '\t' || *c == '\r' || *c == '\n')) ++c;
    if (b == c) return false;
    if (!parseNumber(b, c, t.kind == 'F' && t.size == 4, v))
      fail(path, "'" + std::string(b, c).substr(0, 20) + "' in the ascii data is not a number");
    return true;
  };
  const auto nextBinary = [&](const ScalarType& t, double* v) {
    if (end - c < t.size) return false;
    *v = readScalar(t, c);
    c += t.size;
    return true;
  };
  const auto next = [&](const ScalarType& t, double* v) {
    return ascii ? nextToken(t, v) : nextBinary(t, v);
  };
  for (const auto& e : elements) {
    const bool is_vertex = &e == vertex;
    // An element without properties has no data, whatever its count (a count of 2^64 once
    // looped for hours over nothing).
    if (e.properties.empty()) continue;
    if (is_vertex) cloud.points.reserve(std::min<std::size_t>(e.count, static_cast<std::size_t>(end - c) / 3));
    for (std::size_t i = 0; i < e.count; ++i) {
      double v[3] = {0, 0, 0};
      for (std::size_t j = 0; j < e.properties.size(); ++j) {
        const PlyProperty& p = e.properties[j];
        double value = 0;
        if (p.is_list) {
          double n = 0;
          if (!next(p.count_type, &n)) truncated(e, i);
          // Every entry takes at least one byte: a count beyond the bytes left is a lie (and
          // casting a count beyond size_t, or a NaN, to size_t is undefined).
          if (!(n >= 0) || std::floor(n) != n)
            fail(path, "element '" + e.name + "' entry " + std::to_string(i + 1) + ": list '" +
                           p.name + "' has count " + std::to_string(n) +
                           "; expected a non-negative integer");
          if (n > static_cast<double>(end - c)) truncated(e, i);
          for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
            if (!next(p.type, &value)) truncated(e, i);
          continue;
        }
        if (!next(p.type, &value)) truncated(e, i);
        for (int k = 0; k < 3; ++k)
          if (static_cast<int>(j) == xyz[k]) v[k] = value;
      }
      if (is_vertex) addPoint(&cloud, v[0], v[1], v[2]);
    }
    if (is_vertex) break;
  }
  return cloud;
}

PointCloudFile parsePointCloud(const std::string& bytes, const std::string& name) {
  if (bytes.compare(0, 3, "ply") == 0) return parsePly(bytes, name);
  return parsePcd(bytes, name);
}

PointCloudFile readPointCloud(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {0, 0, 0, 0};
  if (in) in.read(magic, 3);
  if (in && std::string(magic, 3) == "ply") return readPly(path);
  return readPcd(path);  // it names a missing or empty file and a non-PCD one
}

PointList loadPointCloud(const std::string& path) {
  PointCloudFile cloud = readPointCloud(path);
  if (cloud.dropped_non_finite > 0)
    spdlog::warn("point cloud '{}': dropped {} with a NaN or infinite coordinate", path,
                 plural(cloud.dropped_non_finite, "point"));
  if (cloud.points.empty())
    fail(path, "holds no finite points; nothing to plan in");
  return std::move(cloud.points);
}

// --------------------------------------------------------------- writers ---

namespace {

void appendFloat(std::string& out, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, r.ptr);
}

void appendFloats(std::string& out, const PointList& points) {
  out.reserve(out.size() + points.size() * 12);
  for (const auto& p : points)
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      out.append(reinterpret_cast<const char*>(&f), 4);
    }
}

}  // namespace

void writePcd(const std::string& path, const PointList& points, PcdEncoding encoding) {
  const char* data = encoding == PcdEncoding::kAscii    ? "ascii"
                     : encoding == PcdEncoding::kBinary ? "binary"
                                                        : "binary_compressed";
  const std::string n = std::to_string(points.size());
  std::string out = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\n"
                    "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + n + "\nHEIGHT 1\n"
                    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA " + data + "\n";
  if (encoding == PcdEncoding::kAscii) {
    for (const auto& p : points) {
      for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        appendFloat(out, static_cast<float>(p[k]));
      }
      out += '\n';
    }
  } else if (encoding == PcdEncoding::kBinary) {
    appendFloats(out, points);
  } else {
    // Column-wise (all x, then all y, then all z), as PCL stores it.
    std::string raw;
    raw.reserve(points.size() * 12);
    for (int k = 0; k < 3; ++k)
      for (const auto& p : points) {
        const float f = static_cast<float>(p[k]);
        raw.append(reinterpret_cast<const char*>(&f), 4);
      }
    const auto packed =
        detail::lzfCompress(reinterpret_cast<const std::uint8_t*>(raw.data()), raw.size());
    const auto compressed = static_cast<std::uint32_t>(packed.size());
    const auto raw_size = static_cast<std::uint32_t>(raw.size());
    out.append(reinterpret_cast<const char*>(&compressed), 4);
    out.append(reinterpret_cast<const char*>(&raw_size), 4);
    out.append(reinterpret_cast<const char*>(packed.data()), packed.size());
  }
  writeFileAtomically(path, out);
}

void writePly(const std::string& path, const PointList& points, PlyEncoding encoding) {
  const bool ascii = encoding == PlyEncoding::kAscii;
  std::string out = std::string("ply\nformat ") + (ascii ? "ascii" : "binary_little_endian") +
                    " 1.0\ncomment written by poiplan\nelement vertex " +
                    std::to_string(points.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  if (ascii) {
    for (const auto& p : points) {
      for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        appendFloat(out, static_cast<float>(p[k]));
      }
      out += '\n';
    }
  } else {
    appendFloats(out, points);
  }
  writeFileAtomically(path, out);
}

}  // namespace poiplan::io
