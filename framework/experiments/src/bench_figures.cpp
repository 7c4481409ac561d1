// The figures every bench writes (bench_internal.hpp: writeBenchFigures).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "bench_internal.hpp"
#include "poiplan/error.hpp"
#include "poiplan/render/charts.hpp"
#include "poiplan/render/render.hpp"

namespace fs = std::filesystem;

namespace poiplan::experiments {

using namespace poiplan::render;

namespace bench_detail {

namespace {

/// The value of `key` among a configuration's own overrides, as a number.
std::optional<double> overrideValue(const BenchConfig& c, const std::string& key) {
  for (const auto& o : c.overrides) {
    const auto eq = o.find('=');
    if (eq != std::string::npos && o.substr(0, eq) == key) {
      char* end = nullptr;
      const std::string v = o.substr(eq + 1);
      const double x = std::strtod(v.c_str(), &end);
      if (end && end != v.c_str()) return x;
    }
  }
  return std::nullopt;
}

/// The line a configuration belongs to in a sweep chart: its file's stem (the overrides
/// that make the sweep, e.g. "@d_opt=1.5@d_map=0.75", are the x axis).
std::string sweepFamily(const BenchConfig& c) {
  const std::string stem = fs::path(c.path).stem().string();
  return stem.empty() ? c.label : stem;
}

}  // namespace

void writeBenchFigures(const std::string& dir, const BenchResult& result) {
  const fs::path d(dir);
  const std::size_t n = result.configs.size();
  bool any_ok = false;
  for (const auto& r : result.rows) any_ok = any_ok || r.ok();
  if (!any_ok || n == 0) return;

  if (n <= 12) {
    // The map build is far larger than the rest (a whole scene); it gets its own chart so
    // that search and optimisation stay readable.
    BarChart time;
    time.title = result.name + ": planning time per stage (mean over successful trials)";
    time.y_label = "ms";
    time.width = std::max(800, 120 * static_cast<int>(n));
    BarChart clearance = time;
    clearance.title = result.name + ": clearance of the returned trajectory";
    clearance.y_label = "m";
    clearance.value_decimals = 2;
    for (const auto& c : result.configs) {
      time.categories.push_back(c.label);
      clearance.categories.push_back(c.label);
    }
    for (const auto& [col, name] : std::vector<std::pair<std::string, std::string>>{
             {"search_ms", "search"}, {"optimize_ms", "optimize"}, {"planning_ms", "planning (all stages)"}}) {
      BarSeries s{name, {}};
      for (std::size_t i = 0; i < n; ++i) s.values.push_back(result.stats(i, col).mean);
      time.series.push_back(s);
    }
    BarChart map = time;
    map.title = result.name + ": map build (reset + insert the scene; mean over successful trials)";
    map.series = {BarSeries{"map build", {}}, BarSeries{"CPU, map + planning", {}}};
    for (std::size_t i = 0; i < n; ++i) {
      map.series[0].values.push_back(result.stats(i, "map_ms").mean);
      map.series[1].values.push_back(result.stats(i, "cpu_ms").mean);
    }
    for (const auto& [col, name] : std::vector<std::pair<std::string, std::string>>{
             {"min_clearance", "min clearance"}, {"mean_clearance", "mean clearance"}}) {
      BarSeries s{name, {}};
      for (std::size_t i = 0; i < n; ++i) s.values.push_back(result.stats(i, col).mean);
      clearance.series.push_back(s);
    }
    saveBarChart(time, (d / "bench_time.png").string());
    saveBarChart(map, (d / "bench_map.png").string());
    saveBarChart(clearance, (d / "bench_clearance.png").string());

    // Fig. 7b: share of successful trials per number of refinement loops.
    int max_loops = 1;
    for (const auto& r : result.rows)
      if (r.ok() && std::isfinite(r.value("loops"))) max_loops = std::max(max_loops, static_cast<int>(r.value("loops")));
    BarChart loops;
    loops.title = result.name + ": refinement loops";
    loops.x_label = "optimisation loops";
    loops.y_label = "share of successful trials [%]";
    loops.value_suffix = "%";
    loops.width = std::max(800, 70 * max_loops * static_cast<int>(n));
    for (int l = 1; l <= max_loops; ++l) loops.categories.push_back(std::to_string(l));
    for (std::size_t i = 0; i < n; ++i) {
      BarSeries s{result.configs[i].label, std::vector<double>(static_cast<std::size_t>(max_loops), 0.0)};
      double total = 0;
      for (const auto& r : result.rows)
        if (r.config_index == i && r.ok() && r.value("loops") >= 1.0) {  // NaN fails too
          s.values[static_cast<std::size_t>(r.value("loops")) - 1] += 1.0;
          total += 1.0;
        }
      for (double& v : s.values) v = total > 0 ? 100.0 * v / total : 0.0;
      loops.series.push_back(s);
    }
    saveBarChart(loops, (d / "bench_loops.png").string());
  }

  // Fig. 6: the first trial's pictures of every configuration, one row each.
  {
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> labels;
    for (const auto& c : result.configs) {
      std::string stem;
      for (char ch : c.label)
        stem += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.' ||
                 ch == '=') ? ch : '_';
      const fs::path p = d / "pictures" / (stem + "_t0");
      if (!fs::exists(p.string() + "_plan.png")) continue;
      rows.push_back({p.string() + "_plan.png", p.string() + "_ed.png", p.string() + "_eg.png"});
      labels.push_back(c.label);
    }
    if (!rows.empty())
      tilePngs(rows, labels, {"map, search path (orange), trajectory (green)", "distance error e_d (Eq. 14)",
                              "gradient error e_g (Eq. 15)"},
               result.name + ": trial 0", (d / "bench_pictures.png").string(), 460);
  }

  // Sweeps: every metric against the swept value, one line per configuration family.
  for (const auto& key : result.sweep_keys) {
    std::map<std::string, std::vector<std::size_t>> families;
    std::vector<std::string> order;
    for (std::size_t i = 0; i < n; ++i) {
      if (!overrideValue(result.configs[i], key)) continue;
      const std::string fam = sweepFamily(result.configs[i]);
      if (!families.count(fam)) order.push_back(fam);
      families[fam].push_back(i);
    }
    if (families.empty()) continue;
    const std::string leaf = key.substr(key.rfind('.') + 1);
    std::vector<LineChart> charts;
    for (const auto& [col, ylabel, title] : std::vector<std::tuple<std::string, std::string, std::string>>{
             {"map_ms", "ms", "mapping time"},
             {"search_ms", "ms", "search time"},
             {"optimize_ms", "ms", "optimization time"},
             {"planning_ms", "ms", "planning time"},
             {"min_clearance", "m", "min clearance"},
             {"mean_clearance", "m", "mean clearance"}}) {
      LineChart chart;
      chart.title = title;
      chart.x_label = leaf + " [m]";
      chart.y_label = ylabel;
      chart.width = 520;
      chart.height = 360;
      for (const auto& fam : order) {
        LineSeries s;
        s.name = fam;
        for (std::size_t i : families[fam]) {
          const ColumnStats st = result.stats(i, col);
          s.x.push_back(*overrideValue(result.configs[i], key));
          s.y.push_back(st.n ? st.mean : std::numeric_limits<double>::quiet_NaN());
          s.err.push_back(st.n > 1 ? st.std : 0.0);
        }
        chart.series.push_back(s);
      }
      charts.push_back(chart);
    }
    saveLineChartGrid(charts, 3, result.name + ": sweep over " + key + " (mean ± std)",
                      (d / ("bench_sweep_" + leaf + ".png")).string());
  }
}

}  // namespace bench_detail

}  // namespace poiplan::experiments
