#include "poiplan/io/trajectory_io.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "poiplan/error.hpp"

namespace fs = std::filesystem;

namespace poiplan::io {

namespace {
constexpr const char* kCsvHeader = "t,x,y,z,vx,vy,vz,ax,ay,az";

// snprintf with "%.6f" would follow LC_NUMERIC; a host may have set a locale
// with a decimal comma, which would break the CSV. Format by hand instead.
void appendFixed6(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return;
  }
  const bool negative = v < 0;
  const double scaled = std::round(std::fabs(v) * 1e6);
  if (scaled >= 9e18) {  // beyond int64: fall back to exponent notation, still '.'-free of locale
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6e", v);
    out += buf;
    return;
  }
  const auto n = static_cast<long long>(scaled);
  const long long whole = n / 1000000, frac = n % 1000000;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%lld.%06lld", (negative && n != 0) ? "-" : "", whole, frac);
  out += buf;
}
}  // namespace

std::string trajectoryCsv(const Trajectory& trajectory, double dt) {
  std::string out = std::string(kCsvHeader) + "\n";
  const auto samples = trajectory.sampleEvery(dt);
  out.reserve(out.size() + samples.size() * 100);
  for (const auto& s : samples) {
    appendFixed6(out, s.t);
    for (const Vec3* v : {&s.p, &s.v, &s.a})
      for (int i = 0; i < 3; ++i) {
        out += ',';
        appendFixed6(out, (*v)[i]);
      }
    out += '\n';
  }
  return out;
}

void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory, double dt) {
  writeFileAtomically(path, trajectoryCsv(trajectory, dt));
}

std::vector<TrajectorySample> readTrajectoryCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError("cannot read trajectory '" + path + "': " + std::strerror(errno) +
                    "; check the path");
  std::ostringstream text;
  text << in.rdbuf();
  return parseTrajectoryCsv(text.str(), path);
}

std::vector<TrajectorySample> parseTrajectoryCsv(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kCsvHeader)
    throw FileError("trajectory '" + path + "': the first line is not the header '" +
                    kCsvHeader + "'; is this a poiplan trajectory.csv?");
  std::vector<TrajectorySample> out;
  std::size_t row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    double v[10];
    const char* c = line.c_str();
    for (int i = 0; i < 10; ++i) {
      char* end = nullptr;
      v[i] = std::strtod(c, &end);
      const char want = i < 9 ? ',' : '\0';
      if (end == c || *end != want)
        throw FileError("trajectory '" + path + "':" + std::to_string(row) +
                        ": expected 10 comma-separated numbers; the row is malformed");
      c = end + (i < 9 ? 1 : 0);
    }
    TrajectorySample s;
    s.t = v[0];
    s.p = Vec3(v[1], v[2], v[3]);
    s.v = Vec3(v[4], v[5], v[6]);
    s.a = Vec3(v[7], v[8], v[9]);
    out.push_back(s);
  }
  return out;
}

void writeFileAtomically(const std::string& path, const std::string& contents) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const fs::path tmp = target.string() + ".tmp" + std::to_string(::getpid()) + "_" +
                       std::to_string(counter++);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      const std::string why = std::strerror(errno);
      const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
      std::error_code ec;
      const std::string hint = fs::is_directory(dir, ec)
                                   ? "check that the folder is writable"
                                   : "the folder '" + dir.string() + "' does not exist; create it first";
      throw FileError("cannot write '" + path + "': " + why + "; " + hint);
    }
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw FileError("cannot write '" + path + "': " + why + " while writing (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw FileError("cannot write '" + path + "': " + ec.message() +
                    "; is it a folder or on another file system?");
  }
}

}  // namespace poiplan::io
