// What `poiplan bench` writes and reads back: bench.json, trials.jsonl,
// trials.csv, summary.md, summary.csv, ompl_benchmark.log; and --merge.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "bench_internal.hpp"
#include "poiplan/error.hpp"
#include "poiplan/experiments/bench.hpp"
#include "poiplan/io/trajectory_io.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace poiplan::experiments {

using namespace poiplan::io;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kFormatVersion = 1;

json vecJson(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
Vec3 vecFrom(const json& j) {
  if (!j.is_array() || j.size() != 3) return Vec3::Zero();
  return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

json rowJson(const TrialRow& r) {
  json values = json::object();
  for (const auto& name : benchNumericColumns()) {
    const double x = r.value(name);
    values[name] = std::isfinite(x) ? json(x) : json(nullptr);
  }
  return {{"config", r.config},   {"config_index", r.config_index}, {"trial", r.trial},
          {"scene", r.scene},     {"scene_seed", r.scene_seed},     {"query_seed", r.query_seed},
          {"start", vecJson(r.start)}, {"goal", vecJson(r.goal)},   {"status", r.status},
          {"message", r.message}, {"values", values}};
}

/// The most trials and shards a bench folder may declare (a bench of more would run for years);
/// bounded so that a corrupt count cannot make the merge loop over billions.
constexpr std::int64_t kMaxTrials = 1000000;

/// j[key] (or `fallback` when absent and fallback is given) as an integer in [lo, hi]. nlohmann's
/// get<int>() wraps a large integer and casts a float out of range (undefined behaviour), so a
/// bench file's integers are read through this.
/// @throw FileError "KEY = VALUE is not an integer in [lo, hi]" (the caller adds the file).
std::int64_t integerIn(const json& j, const char* key, std::int64_t lo, std::int64_t hi,
                       std::optional<std::int64_t> fallback = std::nullopt) {
  if (fallback && !j.contains(key)) return *fallback;
  const json& v = j.at(key);
  bool ok = false;
  std::int64_t x = 0;
  if (v.is_number_unsigned()) {
    ok = v.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi);
    if (ok) x = static_cast<std::int64_t>(v.get<std::uint64_t>());
  } else if (v.is_number_integer()) {
    x = v.get<std::int64_t>();
    ok = true;
  } else if (v.is_number_float()) {
    const double d = v.get<double>();
    ok = std::floor(d) == d && d >= static_cast<double>(lo) && d <= static_cast<double>(hi);
    if (ok) x = static_cast<std::int64_t>(d);
  }
  if (!ok || x < lo || x > hi)
    throw FileError(std::string(key) + " = " + v.dump().substr(0, 40) + " is not an integer in [" +
                    std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

/// The most optimisation loops a row may report (planner.max_loops is at most 100).
constexpr int kMaxLoops = 1000;

constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();

TrialRow rowFrom(const json& j) {
  TrialRow r;
  r.config = j.at("config").get<std::string>();
  r.config_index = static_cast<std::size_t>(integerIn(j, "config_index", 0, kInt64Max));
  r.trial = static_cast<int>(integerIn(j, "trial", 0, kMaxTrials - 1));
  r.scene = j.value("scene", "");
  r.scene_seed = integerIn(j, "scene_seed", -kInt64Max, kInt64Max, 0);
  r.query_seed = integerIn(j, "query_seed", -kInt64Max, kInt64Max, 0);
  r.start = vecFrom(j.value("start", json()));
  r.goal = vecFrom(j.value("goal", json()));
  r.status = j.at("status").get<std::string>();
  r.message = j.value("message", "");
  const json values = j.value("values", json::object());  // a named copy: items() refers to it
  for (const auto& [k, v] : values.items()) r.values[k] = v.is_number() ? v.get<double>() : kNaN;
  return r;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot read '" + path + "': no such file (is it a `poiplan bench --out` folder?)");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string number(double x, const char* fmt = "%.10g") {
  if (!std::isfinite(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

/// Decimals for a column in summary.md.
int decimalsOf(const std::string& col) {
  if (col.size() > 3 && col.compare(col.size() - 3, 3, "_ms") == 0) return 2;
  if (col == "loops" || col.rfind("pois", 0) == 0 || col.find("nodes") != std::string::npos)
    return 1;
  return 2;
}

std::string meanStd(const ColumnStats& s, int decimals) {
  if (s.n == 0) return "–";
  char buf[96];
  if (s.n == 1)
    std::snprintf(buf, sizeof buf, "%.*f", decimals, s.mean);
  else
    std::snprintf(buf, sizeof buf, "%.*f ± %.*f", decimals, s.mean, decimals, s.std);
  return buf;
}

struct StatusCounts {
  std::size_t success = 0, search_failed = 0, unsafe = 0, error = 0, total = 0;
};
StatusCounts countStatus(const BenchResult& r, std::size_t c) {
  StatusCounts k;
  for (const auto& row : r.rows) {
    if (row.config_index != c) continue;
    ++k.total;
    if (row.status == "success") ++k.success;
    else if (row.status == "search_failed") ++k.search_failed;
    else if (row.status == "unsafe") ++k.unsafe;
    else ++k.error;
  }
  return k;
}

/// Loop counts of the successful trials of configuration c: histogram[loops] = trials.
std::map<int, std::size_t> loopHistogram(const BenchResult& r, std::size_t c) {
  std::map<int, std::size_t> h;
  for (const auto& row : r.rows)
    if (row.config_index == c && row.ok() && std::isfinite(row.value("loops")))
      ++h[static_cast<int>(row.value("loops"))];
  return h;
}

json manifestJson(const BenchResult& r) {
  json configs = json::array();
  for (const auto& c : r.configs)
    configs.push_back({{"label", c.label}, {"path", c.path}, {"overrides", c.overrides},
                       {"yaml", c.yaml}});
  json shards = json::array();
  for (const auto& s : r.shards) shards.push_back({{"index", s.index}, {"count", s.count}});
  return {{"format", kFormatVersion},
          {"tool", std::string("poiplan ") + POIPLAN_VERSION},
          {"name", r.name},
          {"trials", r.trials},
          {"variation", toString(r.variation)},
          {"shards", shards},
          {"sweep_keys", r.sweep_keys},
          {"jobs", r.jobs},
          {"wall_s", r.wall_s},
          {"started", r.started},
          {"host", r.host},
          {"cpu", r.cpu},
          {"rows", r.rows.size()},
          {"configs", configs}};
}

}  // namespace

namespace bench_detail {

std::string rowToJsonLine(const TrialRow& row) { return rowJson(row).dump(); }

TrialRow rowFromJsonLine(const std::string& line) {
  try {
    return rowFrom(json::parse(line));
  } catch (const json::exception& e) {
    throw FileError(std::string("malformed bench row: ") + e.what());
  }
}

std::string localTimeIso() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string hostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0 || !buf[0]) return "unknown";
  return buf;
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown";
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(line.find_first_not_of(" \t", colon + 1));
      break;
    }
  }
  const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
  return model + ", " + std::to_string(cpus) + " CPUs online";
}

}  // namespace bench_detail

std::string benchTrialsCsv(const BenchResult& result) {
  std::ostringstream os;
  bool first = true;
  for (const auto& c : benchIdentityColumns()) {
    os << (first ? "" : ",") << c;
    first = false;
  }
  for (const auto& c : benchNumericColumns()) os << ',' << c;
  os << '\n';
  for (const auto& r : result.rows) {
    os << csvField(r.config) << ',' << r.trial << ',' << r.scene_seed << ',' << r.query_seed << ','
       << csvField(r.scene);
    for (const Vec3* v : {&r.start, &r.goal})
      for (int i = 0; i < 3; ++i) os << ',' << number((*v)[i]);
    os << ',' << r.status << ',' << csvField(r.message);
    for (const auto& c : benchNumericColumns()) os << ',' << number(r.value(c));
    os << '\n';
  }
  return os.str();
}

std::string benchSummaryCsv(const BenchResult& result) {
  std::ostringstream os;
  os << "config,trials,success,search_failed,unsafe,error,within_two_loops_pct,max_loops,collisions";
  for (const auto& c : benchNumericColumns()) os << ',' << c << "_mean," << c << "_std," << c << "_n";
  os << '\n';
  for (std::size_t i = 0; i < result.configs.size(); ++i) {
    const StatusCounts k = countStatus(result, i);
    const auto h = loopHistogram(result, i);
    std::size_t le2 = 0, n = 0;
    int max_loops = 0;
    for (const auto& [loops, count] : h) {
      n += count;
      if (loops <= 2) le2 += count;
      max_loops = std::max(max_loops, loops);
    }
    std::size_t collisions = 0;
    for (const auto& row : result.rows)
      if (row.config_index == i && row.ok() && row.value("collides") == 1.0) ++collisions;
    os << csvField(result.configs[i].label) << ',' << k.total << ',' << k.success << ','
       << k.search_failed << ',' << k.unsafe << ',' << k.error << ','
       << (n ? number(100.0 * static_cast<double>(le2) / static_cast<double>(n), "%.2f") : "")
       << ',' << (n ? std::to_string(max_loops) : "") << ',' << collisions;
    for (const auto& c : benchNumericColumns()) {
      const ColumnStats s = result.stats(i, c);
      os << ',' << (s.n ? number(s.mean) : "") << ',' << (s.n > 1 ? number(s.std) : "") << ','
         << s.n;
    }
    os << '\n';
  }
  return os.str();
}

std::string benchSummaryMarkdown(const BenchResult& result) {
  std::ostringstream os;
  os << "# Bench `" << result.name << "`\n\n";
  os << result.trials << " trial(s) per configuration, trials vary: "
     << (result.variation == TrialVariation::kSceneAndQuery ? "scene and query"
         : result.variation == TrialVariation::kQuery         ? "query only"
                                                              : "nothing (repeats)")
     << "; " << result.rows.size() << " runs in " << number(result.wall_s, "%.1f") << " s with "
     << result.jobs << " job(s) on " << result.cpu << " (" << result.host << "), started "
     << result.started << ".\n";
  if (!result.coversAllTrials()) {
    os << "\nShard(s)";
    for (const auto& s : result.shards) os << ' ' << s.index << '/' << s.count;
    os << " only; `poiplan bench --merge` joins the slices.\n";
  }
  const auto missing = result.missingTrials();
  if (!missing.empty()) {
    os << "\n**Missing rows** for trial(s):";
    for (std::size_t i = 0; i < missing.size() && i < 20; ++i) os << ' ' << missing[i];
    if (missing.size() > 20) os << " ...";
    os << "\n";
  }
  if (result.jobs > 1)
    os << "\nTimes were measured with " << result.jobs
       << " trials running at once and are noisier than with --jobs 1.\n";
  os << "\nMean ± sample standard deviation over the successful trials (`ok`).\n\n";

  const auto table = [&](const std::vector<std::pair<std::string, std::string>>& cols) {
    os << "| configuration | ok |";
    for (const auto& c : cols) os << ' ' << c.second << " |";
    os << "\n|---|---|";
    for (std::size_t i = 0; i < cols.size(); ++i) os << "---|";
    os << "\n";
    for (std::size_t i = 0; i < result.configs.size(); ++i) {
      const StatusCounts k = countStatus(result, i);
      os << "| " << result.configs[i].label << " | " << k.success << "/" << k.total << " |";
      for (const auto& c : cols) os << ' ' << meanStd(result.stats(i, c.first), decimalsOf(c.first)) << " |";
      os << "\n";
    }
    os << "\n";
  };
  os << "## Time\n\n";
  table({{"map_ms", "map [ms]"},
         {"search_ms", "search [ms]"},
         {"optimize_ms", "optimize [ms]"},
         {"planning_ms", "planning [ms]"},
         {"total_ms", "map + planning [ms]"},
         {"cpu_ms", "CPU [ms]"}});
  os << "`planning` is search to validated trajectory (PlanTiming::total_ms); `CPU` is the "
        "worker's CPU time for map and planning, less sensitive to other load.\n\n";
  os << "## Trajectory\n\n";
  table({{"path_length", "length [m]"},
         {"min_clearance", "min clearance [m]"},
         {"mean_clearance", "mean clearance [m]"},
         {"accumulated_clearance", "accumulated [m]"},
         {"max_speed", "max speed [m/s]"},
         {"max_acc", "max acc [m/s²]"}});
  os << "## Search, POIs and refinement\n\n";
  table({{"pois_search", "POIs search"},
         {"pois_optimization", "POIs opt."},
         {"pois_beyond", "POIs beyond band"},
         {"search_poi_error", "POI err. search [m]"},
         {"final_poi_error", "POI err. final [m]"},
         {"search_min_clearance", "search min cl. [m]"},
         {"search_mean_clearance", "search mean cl. [m]"},
         {"loops", "loops"}});

  os << "## Refinement loops\n\nShare of the successful trials that ended after each number "
        "of optimisation loops; `collisions` counts successful (validated) trajectories whose "
        "body sphere reaches an obstacle point of the ground truth.\n\n";
  int max_loops = 1;
  for (std::size_t i = 0; i < result.configs.size(); ++i)
    for (const auto& [loops, count] : loopHistogram(result, i)) max_loops = std::max(max_loops, loops);
  os << "| configuration |";
  for (int l = 1; l <= max_loops; ++l) os << ' ' << l << " |";
  os << " ≤ 2 | collisions | search failed | unsafe | error |\n|---|";
  for (int l = 0; l < max_loops + 5; ++l) os << "---|";
  os << "\n";
  for (std::size_t i = 0; i < result.configs.size(); ++i) {
    const auto h = loopHistogram(result, i);
    std::size_t n = 0, le2 = 0, collisions = 0;
    for (const auto& [loops, count] : h) {
      n += count;
      if (loops <= 2) le2 += count;
    }
    for (const auto& row : result.rows)
      if (row.config_index == i && row.ok() && row.value("collides") == 1.0) ++collisions;
    const auto pct = [&](std::size_t k) {
      return n ? number(100.0 * static_cast<double>(k) / static_cast<double>(n), "%.1f") + " %" : "–";
    };
    os << "| " << result.configs[i].label << " |";
    for (int l = 1; l <= max_loops; ++l) os << ' ' << pct(h.count(l) ? h.at(l) : 0) << " |";
    const StatusCounts k = countStatus(result, i);
    os << ' ' << pct(le2) << " | " << collisions << " | " << k.search_failed << " | " << k.unsafe
       << " | " << k.error << " |\n";
  }

  // Failures, so a reader sees why without opening the CSV.
  bool header = false;
  for (std::size_t i = 0; i < result.configs.size(); ++i) {
    std::map<std::string, std::vector<int>> why;
    for (const auto& row : result.rows)
      if (row.config_index == i && !row.ok()) why[row.status + ": " + row.message].push_back(row.trial);
    for (const auto& [msg, trials] : why) {
      if (!header) {
        os << "\n## Failed trials\n\n";
        header = true;
      }
      os << "- " << result.configs[i].label << ", trial(s)";
      for (std::size_t k = 0; k < trials.size() && k < 10; ++k) os << ' ' << trials[k];
      if (trials.size() > 10) os << " ... (" << trials.size() << ")";
      std::string m = msg;
      for (char& ch : m)
        if (ch == '\n' || ch == '|') ch = ' ';
      os << ": " << m << "\n";
    }
  }
  return os.str();
}

std::string benchOmplLog(const BenchResult& result) {
  // ompl::tools::Benchmark::saveResultsToStream's layout (OMPL's doc/markdown/benchmark.md,
  // "The benchmark logfile format"): the experiment name and host are single words, every
  // run is a line of "value; " per property, "." ends a planner.
  std::ostringstream os;
  std::string name;
  for (char c : result.name) name += std::isspace(static_cast<unsigned char>(c)) ? '_' : c;
  double limit_s = 0.0;
  // The time limit per run: the largest budget any configuration sets (planner or searcher).
  for (const auto& c : result.configs)
    for (auto at = c.yaml.find("time_budget_ms:"); at != std::string::npos;
         at = c.yaml.find("time_budget_ms:", at + 1))
      limit_s = std::max(limit_s, std::atof(c.yaml.c_str() + at + 15) / 1e3);
  std::string host;
  for (char c : result.host) host += std::isspace(static_cast<unsigned char>(c)) ? '_' : c;
  os << "poiplan version " << POIPLAN_VERSION << "\n";
  os << "Experiment " << (name.empty() ? "NO_NAME" : name) << "\n";
  os << "Running on " << (host.empty() ? "UNKNOWN" : host) << "\n";
  os << "Starting at " << result.started << "\n";
  os << "<<<|\n" << result.trials << " trials per configuration, varying "
     << toString(result.variation) << "; poiplan bench (paired scenes and queries)\n|>>>\n";
  os << "<<<|\n" << result.cpu << "\n|>>>\n";
  std::int64_t seed = 0;
  if (!result.rows.empty()) seed = result.rows.front().scene_seed;
  os << seed << " is the random seed\n";
  os << limit_s << " seconds per run\n";
  os << "0 MB per run\n";
  os << result.trials << " runs per planner\n";
  os << result.wall_s << " seconds spent to collect the data\n";
  os << "1 enum type\n";
  os << "status|success|search failed|unsafe|error\n";
  os << result.configs.size() << " planners\n";
  struct Prop {
    const char* name;  // with its type, as OMPL writes it
    const char* column;
    double scale;
  };
  static const Prop kProps[] = {
      {"time REAL", "planning_ms", 1e-3},
      {"map time REAL", "map_ms", 1e-3},
      {"search time REAL", "search_ms", 1e-3},
      {"optimization time REAL", "optimize_ms", 1e-3},
      {"total time REAL", "total_ms", 1e-3},
      {"cpu time REAL", "cpu_ms", 1e-3},
      {"solution length REAL", "path_length", 1.0},
      {"solution clearance REAL", "min_clearance", 1.0},
      {"mean clearance REAL", "mean_clearance", 1.0},
      {"accumulated clearance REAL", "accumulated_clearance", 1.0},
      {"max speed REAL", "max_speed", 1.0},
      {"max acceleration REAL", "max_acc", 1.0},
      {"loops INTEGER", "loops", 1.0},
      {"pois INTEGER", "pois", 1.0},
      {"search pois INTEGER", "pois_search", 1.0},
      {"search expanded nodes INTEGER", "search_expanded_nodes", 1.0},
      {"search clearance REAL", "search_min_clearance", 1.0},
      {"search poi error REAL", "search_poi_error", 1.0},
      {"final poi error REAL", "final_poi_error", 1.0},
  };
  for (std::size_t c = 0; c < result.configs.size(); ++c) {
    const BenchConfig& bc = result.configs[c];
    os << bc.label << "\n";
    // Common properties: the resolved configuration, one "key = value" per leaf line.
    std::vector<std::string> common;
    {
      std::istringstream is(bc.yaml);
      std::string line, section;
      while (std::getline(is, line)) {
        if (line.empty() || line[0] == '#') continue;
        const auto colon = line.find(':');
        if (colon == std::string::npos) continue;
        const std::size_t indent = line.find_first_not_of(' ');
        std::string key = line.substr(indent, colon - indent);
        std::string value = colon + 1 < line.size() ? line.substr(colon + 1) : "";
        value.erase(0, value.find_first_not_of(' '));
        if (indent == 0) section = key;
        if (value.empty()) continue;
        common.push_back((indent == 0 ? key : section + "." + key) + " = " + value);
      }
    }
    os << common.size() << " common properties\n";
    for (const auto& p : common) os << p << "\n";
    os << (std::size(kProps) + 3) << " properties for each run\n";
    os << "solved BOOLEAN\nstatus ENUM\ntrial INTEGER\n";
    for (const auto& p : kProps) os << p.name << "\n";
    std::size_t runs = 0;
    for (const auto& row : result.rows) runs += row.config_index == c;
    os << runs << " runs\n";
    for (const auto& row : result.rows) {
      if (row.config_index != c) continue;
      const int status = row.status == "success"         ? 0
                         : row.status == "search_failed" ? 1
                         : row.status == "unsafe"        ? 2
                                                         : 3;
      os << (row.ok() ? 1 : 0) << "; " << status << "; " << row.trial << "; ";
      for (const auto& p : kProps) {
        const double x = row.value(p.column);
        os << (std::isfinite(x) ? number(x * p.scale) : "") << "; ";
      }
      os << "\n";
    }
    os << ".\n";
  }
  return os.str();
}

void writeBenchOutputs(const std::string& dir, const BenchResult& result) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError("cannot create output folder '" + dir + "': " + ec.message());
  const fs::path d(dir);
  std::string jsonl;
  for (const auto& r : result.rows) jsonl += bench_detail::rowToJsonLine(r) + "\n";
  writeFileAtomically((d / "trials.jsonl").string(), jsonl);
  writeFileAtomically((d / "trials.csv").string(), benchTrialsCsv(result));
  writeFileAtomically((d / "summary.md").string(), benchSummaryMarkdown(result));
  writeFileAtomically((d / "summary.csv").string(), benchSummaryCsv(result));
  writeFileAtomically((d / "ompl_benchmark.log").string(), benchOmplLog(result));
  bench_detail::writeBenchFigures(dir, result);
  // Last: a folder with bench.json is complete.
  writeFileAtomically((d / "bench.json").string(), manifestJson(result).dump(2) + "\n");
}

BenchResult readBenchFolder(const std::string& dir) {
  const fs::path d(dir);
  const std::string manifest = readFile((d / "bench.json").string());
  return bench_detail::parseBenchFolder(dir, manifest, readFile((d / "trials.jsonl").string()));
}

namespace bench_detail {

BenchResult parseBenchFolder(const std::string& dir, const std::string& bench_json,
                             const std::string& trials_jsonl) {
  const fs::path d(dir);
  const std::string manifest = (d / "bench.json").string();
  BenchResult r;
  try {
    const json m = json::parse(bench_json);
    if (!m.is_object()) throw FileError("'" + manifest + "' is not a JSON object");
    const std::int64_t format = integerIn(m, "format", -kInt64Max, kInt64Max, 0);
    if (format != kFormatVersion)
      throw FileError("'" + manifest + "' has format " + std::to_string(format) +
                      "; this poiplan reads format " + std::to_string(kFormatVersion));
    r.name = m.at("name").get<std::string>();
    r.trials = static_cast<int>(integerIn(m, "trials", 1, kMaxTrials));
    r.variation = parseTrialVariation(m.at("variation").get<std::string>());
    std::set<std::pair<int, int>> seen;
    for (const auto& s : m.at("shards")) {
      const int count = static_cast<int>(integerIn(s, "count", 1, kMaxTrials));
      const int index = static_cast<int>(integerIn(s, "index", 1, count));
      if (!seen.insert({index, count}).second)
        throw FileError("'" + manifest + "' lists shard " + std::to_string(index) + "/" +
                        std::to_string(count) + " twice");
      r.shards.push_back({index, count});
    }
    r.sweep_keys = m.value("sweep_keys", std::vector<std::string>{});
    r.jobs = static_cast<int>(integerIn(m, "jobs", 1, 1 << 16, 1));
    r.wall_s = m.value("wall_s", 0.0);
    r.started = m.value("started", "");
    r.host = m.value("host", "");
    r.cpu = m.value("cpu", "");
    for (const auto& c : m.at("configs")) {
      BenchConfig bc;
      bc.label = c.at("label").get<std::string>();
      bc.path = c.value("path", "");
      bc.overrides = c.value("overrides", std::vector<std::string>{});
      bc.yaml = c.value("yaml", "");
      r.configs.push_back(std::move(bc));
    }
  } catch (const json::exception& e) {
    throw FileError("malformed '" + manifest + "': " + e.what());
  } catch (const InputError& e) {  // integerIn, parseTrialVariation
    const std::string what = e.what();
    throw FileError(
        what.rfind("'" + manifest + "'", 0) == 0 ? what : "malformed '" + manifest + "': " + what);
  }
  // Every row must belong to this folder: a configuration it lists, a trial it has (the merge
  // and the summaries index with them), a loop count a planner can report (the figures make
  // a bar per loop).
  const std::string jsonl = (d / "trials.jsonl").string();
  std::istringstream rows(trials_jsonl);
  std::string line;
  for (std::size_t line_no = 1; std::getline(rows, line); ++line_no) {
    if (line.empty()) continue;
    const auto bad = [&](const std::string& what) {
      throw FileError("'" + jsonl + "':" + std::to_string(line_no) + ": " + what);
    };
    TrialRow row;
    try {
      row = bench_detail::rowFromJsonLine(line);
    } catch (const FileError& e) {
      bad(e.what());
    }
    if (row.config_index >= r.configs.size())
      bad("config_index " + std::to_string(row.config_index) + " but bench.json lists " +
          std::to_string(r.configs.size()) + " configurations");
    if (row.trial >= r.trials)
      bad("trial " + std::to_string(row.trial) + " but the bench has " + std::to_string(r.trials));
    const double loops = row.value("loops");
    if (std::isfinite(loops) && !(loops >= 0 && loops <= kMaxLoops && std::floor(loops) == loops))
      bad("loops = " + std::to_string(loops) + " is not a loop count in [0, " +
          std::to_string(kMaxLoops) + "]");
    r.rows.push_back(std::move(row));
  }
  return r;
}

}  // namespace bench_detail

BenchResult mergeBenchResults(const std::vector<BenchResult>& parts) {
  if (parts.empty()) throw InputError("--merge: give at least one bench folder");
  BenchResult out = parts.front();
  out.rows.clear();
  out.shards.clear();
  out.wall_s = 0.0;
  std::map<std::pair<int, std::size_t>, TrialRow> rows;
  std::set<std::pair<int, int>> shards;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const BenchResult& p = parts[i];
    const auto differ = [&](const std::string& what) {
      throw InputError("--merge: folder " + std::to_string(i + 1) + " is from another bench: its " +
                       what + " differ(s) from the first folder's; merge only shards of one run");
    };
    if (p.trials != out.trials) differ("trial count");
    if (p.variation != out.variation) differ("trial variation");
    if (p.configs.size() != out.configs.size()) differ("configurations");
    for (std::size_t c = 0; c < p.configs.size(); ++c)
      if (p.configs[c].label != out.configs[c].label || p.configs[c].yaml != out.configs[c].yaml)
        differ("configuration '" + p.configs[c].label + "'");
    for (const auto& s : p.shards) {
      if (!shards.insert({s.index, s.count}).second)
        throw InputError("--merge: shard " + std::to_string(s.index) + "/" + std::to_string(s.count) +
                         " is given twice");
      out.shards.push_back(s);
    }
    for (const auto& row : p.rows) {
      if (!rows.emplace(std::make_pair(row.trial, row.config_index), row).second)
        throw InputError("--merge: trial " + std::to_string(row.trial) + " of " + row.config +
                         " is in two folders; the shards overlap");
    }
    out.wall_s += p.wall_s;
    out.jobs = std::max(out.jobs, p.jobs);
    if (!p.started.empty() && (out.started.empty() || p.started < out.started)) out.started = p.started;
  }
  // One shard covering everything reads as the whole bench.
  for (auto& [key, row] : rows) out.rows.push_back(std::move(row));
  return out;
}

}  // namespace poiplan::experiments
