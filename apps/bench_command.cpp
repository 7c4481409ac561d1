// `poiplan bench`: runs configurations on paired scenes and queries, or merges shards.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "bench_command.hpp"
#include "poiplan/experiments/bench.hpp"
#include "poiplan/error.hpp"
#include "poiplan/plugin_registry.hpp"
#include "view_command.hpp"

namespace fs = std::filesystem;

namespace poiplan::app {

using namespace poiplan::experiments;

namespace {

void printDone(const BenchResult& result, const std::string& out_dir) {
  std::size_t ok = 0, failed = 0;
  for (const auto& r : result.rows) (r.ok() ? ok : failed)++;
  std::cerr << "bench " << result.name << ": " << result.rows.size() << " runs ("
            << result.configs.size() << " configuration(s) x " << result.trials << " trial(s)";
  if (!result.coversAllTrials()) {
    std::cerr << ", shard";
    for (const auto& s : result.shards) std::cerr << ' ' << s.index << '/' << s.count;
  }
  std::cerr << "), " << ok << " succeeded, " << failed << " did not\nwrote " << out_dir
            << "/{trials.csv, summary.md, summary.csv, ompl_benchmark.log, bench_*.png}\n";
  const auto missing = result.missingTrials();
  if (!missing.empty())
    spdlog::warn("{} trial(s) have no row for some configuration; see {}/summary.md",
                 missing.size(), out_dir);
}

}  // namespace

int benchCommand(const std::vector<std::string>& plugin_paths, const BenchCommandOptions& o) {
  if (!o.merge.empty()) {
    if (!o.configs.empty())
      throw InputError("poiplan bench --merge joins folders; give no configuration files with it");
    std::vector<BenchResult> parts;
    for (const auto& dir : o.merge) parts.push_back(readBenchFolder(dir));
    BenchResult merged = mergeBenchResults(parts);
    if (!merged.coversAllTrials())
      spdlog::warn("the merged shards do not cover every trial; the summary says which are missing");
    writeBenchOutputs(o.out_dir, merged);
    printDone(merged, o.out_dir);
    if (o.view) writeBenchView(o.out_dir);
    return 0;
  }
  if (o.configs.empty())
    throw InputError("poiplan bench: give at least one configuration file (or --merge DIR...)");
  BenchSpec spec;
  for (const auto& c : o.configs) spec.configs.push_back(parseBenchConfigArgument(c));
  spec.overrides = o.sets;
  if (o.trials > 0) spec.trials = o.trials;
  if (o.trials < 0) throw InputError("--trials " + std::to_string(o.trials) + ": give at least 1");
  spec.variation = parseTrialVariation(o.vary);
  spec.jobs = o.jobs;
  if (!o.shard.empty()) spec.shard = parseShard(o.shard);
  spec.name = o.name;
  spec.pictures = o.pictures;
  spec.sweep_keys = o.sweep_keys;
  spec.timeout_s = o.timeout_s;
  spec.progress = !o.quiet;

  PluginRegistry registry(defaultSearchDirs(plugin_paths));
  for (const auto& r : registry.rejected()) spdlog::warn("{}", r.reason);
  for (const auto& r : registry.shadowed()) spdlog::warn("{}", r.reason);
  const BenchResult result = runBench(spec, registry, o.out_dir);
  writeBenchOutputs(o.out_dir, result);
  printDone(result, o.out_dir);
  if (o.view) writeBenchView(o.out_dir);
  return 0;  // failed trials are results, reported in the files
}

}  // namespace poiplan::app
