// `poiplan bench`: whole plans of several configurations on paired scenes and
// queries, with a per-trial table, a summary and figures (DESIGN.md "The
// command line"; the paper's experiments, §4.1, in docs/results.md).
//
// Pairing. Trial t of every configuration runs on the same scene and query:
//   TrialVariation::kSceneAndQuery  scene.seed + t and query.seed + t  (default)
//   TrialVariation::kQuery          the configured scene; query.seed + t
//   TrialVariation::kNone           the configured scene and query every time (timing repeats)
// With query.random_pairs > 0 the query is the first pair sampleQueryPairs()
// draws from that seed (10 m apart by default, §4.1.3); otherwise the fixed
// start and goal. Configurations whose scene and query sections agree share
// one generated scene and ground truth per trial.
//
// Processes. Every trial (all configurations of one t) runs in a child process
// forked from the runner, which has loaded the plugins but never planned: so a
// trial starts from the same state whatever ran before it, the results do not
// depend on --jobs, and a plugin that crashes or aborts costs one row, not the
// run. Children send their rows over a pipe; the runner orders them by
// (trial, configuration). Plugins need not be thread-safe.
//
// Failures. A trial that throws (InputError or any std::exception) or whose
// worker dies is recorded with status "error" and the message; the run goes on.
// Only bad input found before any trial runs (configuration files, plugin
// parameters, arguments) throws out of runBench().
//
// Thread safety: runBench() forks; call it from a single-threaded process.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "poiplan/config.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/types.hpp"

namespace poiplan::experiments {

struct PlanRun;

/// How trial t derives its scene and query from the configuration (header comment).
enum class TrialVariation { kSceneAndQuery, kQuery, kNone };
const char* toString(TrialVariation variation);
/// "scene" (kSceneAndQuery), "query" or "none". @throw InputError otherwise.
TrialVariation parseTrialVariation(const std::string& text);

/// One slice `index` of `count` of the trials: trial t belongs to shard (t mod count) + 1.
struct ShardSpec {
  int index = 1;  ///< 1-based
  int count = 1;
  bool contains(int trial) const { return trial % count == index - 1; }
};
/// Parses "k/n" with 1 <= k <= n. @throw InputError naming --shard.
ShardSpec parseShard(const std::string& text);

/// One configuration of a bench: a file plus overrides that apply to it alone.
struct BenchConfigSpec {
  std::string path;
  std::vector<std::string> overrides;  ///< applied after the bench-wide --set values
};
/// Parses a configuration argument `FILE[@KEY=VALUE]...` (e.g.
/// `fig5_heuristic.yaml@optimizer.params.d_opt=1.5@map.params.d_map=0.75`), so that a sweep
/// is several configurations of one bench.
/// @throw InputError for an empty file name or an override without '='.
BenchConfigSpec parseBenchConfigArgument(const std::string& text);

/// What to run.
struct BenchSpec {
  std::vector<BenchConfigSpec> configs;
  std::vector<std::string> overrides;  ///< --set, for every configuration
  std::optional<int> trials;           ///< default: query.random_pairs of the first config, else 1
  TrialVariation variation = TrialVariation::kSceneAndQuery;
  int jobs = 1;
  ShardSpec shard;
  std::string name;  ///< experiment name (OMPL log, titles); default: the output folder's name
  /// Per configuration, the first `pictures` trials also draw plan, e_d and e_g pictures
  /// (Fig. 6) into DIR/pictures.
  int pictures = 0;
  /// Override keys to draw line charts against (a sweep, e.g. optimizer.params.d_opt).
  std::vector<std::string> sweep_keys;
  /// Seconds a worker may spend on one configuration of a trial before it is killed and the
  /// row recorded as an error; 0 = no limit.
  double timeout_s = 0.0;
  bool progress = true;  ///< progress bar with ETA on stderr
};

/// A resolved configuration of the bench.
struct BenchConfig {
  std::string label;  ///< unique: the file's stem, plus "@key=value" per own override
  std::string path;
  std::vector<std::string> overrides;  ///< its own (not the bench-wide ones)
  std::string yaml;  ///< the resolved configuration (Configuration::toYaml), bench-wide --set applied
};

/// One configuration in one trial: identity, outcome and numbers.
struct TrialRow {
  std::string config;       ///< BenchConfig::label
  std::size_t config_index = 0;
  int trial = 0;
  std::string scene;        ///< Scene::description
  std::int64_t scene_seed = 0, query_seed = 0;
  Vec3 start{Vec3::Zero()}, goal{Vec3::Zero()};
  std::string status;       ///< success, search_failed, unsafe or error
  std::string message;
  /// Numeric columns by name (benchNumericColumns()); NaN where not measured.
  std::map<std::string, double> values;

  double value(const std::string& column) const;  ///< NaN when absent
  bool ok() const { return status == "success"; }
};

/// Names of the numeric columns of trials.csv, in order. Columns ending in "_ms" are times
/// (they vary from run to run); every other column is a function of the trial alone.
const std::vector<std::string>& benchNumericColumns();
/// Names of the identity columns that precede them in trials.csv.
const std::vector<std::string>& benchIdentityColumns();

/// Mean and sample standard deviation of a column over a configuration's successful trials.
struct ColumnStats {
  std::size_t n = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;
};

/// Everything a bench produced; written to and read back from a folder.
struct BenchResult {
  std::string name;
  std::vector<BenchConfig> configs;
  int trials = 0;  ///< per configuration, in the whole bench (not only this shard)
  TrialVariation variation = TrialVariation::kSceneAndQuery;
  std::vector<ShardSpec> shards;  ///< the slices these rows cover (one, or several after a merge)
  std::vector<std::string> sweep_keys;
  std::vector<TrialRow> rows;     ///< ordered by (trial, config_index)
  double wall_s = 0.0;            ///< time spent collecting the rows (summed over shards)
  int jobs = 1;
  std::string started;            ///< ISO 8601 local time of the (first) start
  std::string host, cpu;

  /// Statistics of `column` over the successful rows of configuration `config_index`.
  ColumnStats stats(std::size_t config_index, const std::string& column) const;
  /// Trials of the covered shards that lack a row for some configuration.
  std::vector<int> missingTrials() const;
  /// Whether the shards together cover every trial (false for one shard of several).
  bool coversAllTrials() const;
};

/// What a trial gets to run: the resolved configuration, the scene, the query.
struct TrialContext {
  const Configuration& config;
  const BenchConfig& bench_config;
  int trial;
};
/// Replaces the whole-plan step for tests: return the row, or throw to record an error.
using TrialFunction = std::function<TrialRow(const TrialContext&, const PluginRegistry&)>;

/// Loads and validates every configuration (building each plugin once), runs the trials of
/// `spec.shard` in worker processes and returns the rows. Does not write files.
/// `trial_fn` replaces the plan for tests (nullptr: a real plan per trial). With an output
/// folder, pictures are drawn there.
/// @throw InputError for bad configurations, arguments or plugin parameters.
BenchResult runBench(const BenchSpec& spec, const PluginRegistry& registry,
                     const std::string& out_dir = "", const TrialFunction& trial_fn = nullptr);

/// Writes into `dir` (created): bench.json (what ran), trials.jsonl (the rows, for --merge),
/// trials.csv, summary.md, summary.csv, ompl_benchmark.log and figures (bench_*.png).
/// @throw FileError when the folder cannot be written.
void writeBenchOutputs(const std::string& dir, const BenchResult& result);

/// Reads bench.json and trials.jsonl of a folder written by writeBenchOutputs().
/// @throw FileError when missing or malformed.
BenchResult readBenchFolder(const std::string& dir);

/// Joins the results of shards of one bench. @throw InputError when the folders come from
/// different benches (other configurations or trial counts) or overlap.
BenchResult mergeBenchResults(const std::vector<BenchResult>& parts);

/// trials.csv's text (header, then one row per TrialRow).
std::string benchTrialsCsv(const BenchResult& result);
/// summary.md's text: mean ± std per configuration, as the paper reports.
std::string benchSummaryMarkdown(const BenchResult& result);
/// summary.csv's text: one row per configuration, `<column>_mean`, `_std`, `_n` for every
/// numeric column, plus the counts of each status.
std::string benchSummaryCsv(const BenchResult& result);
/// The OMPL benchmark log (ompl_benchmark_statistics.py, Planner Arena): one "planner" per
/// configuration, one run per trial.
std::string benchOmplLog(const BenchResult& result);

/// The numeric part of a plan: timings, loops, POIs, metrics, search metrics, POI errors.
/// Evaluates the POI error of the map (mean e_d along the search trajectory with only the
/// search POIs, and along the final trajectory with all of them); leaves the map with all POIs.
void fillPlanValues(PlanRun& run, const Vehicle& vehicle, TrialRow& row);

}  // namespace poiplan::experiments
