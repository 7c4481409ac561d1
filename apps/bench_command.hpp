// `poiplan bench`: the options main() collects and the command that runs them.
#pragma once

#include <string>
#include <vector>

namespace poiplan::app {

/// What `poiplan bench` was given on the command line.
struct BenchCommandOptions {
  std::vector<std::string> configs;     ///< CONFIG[@KEY=VALUE]...
  std::vector<std::string> sets;        ///< --set, for every configuration
  std::vector<std::string> merge;       ///< --merge DIR...
  std::vector<std::string> sweep_keys;  ///< --sweep-figure KEY
  int trials = 0;                       ///< 0: from the configuration
  int jobs = 1;
  int pictures = 0;
  double timeout_s = 0.0;
  std::string vary = "scene", shard, name, out_dir = "out/bench";
  bool quiet = false;
  bool view = false;                    ///< --view: also view.html (docs/view.md)
};

/// `poiplan bench CONFIG... [--trials N] [--set K=V]... [--jobs J] [--shard k/n] [--out DIR]`
/// and `poiplan bench --merge DIR... --out DIR`. Returns the exit status (0 when the bench
/// ran, failed trials included); bad input throws InputError (exit status 2).
int benchCommand(const std::vector<std::string>& plugin_paths, const BenchCommandOptions& options);

}  // namespace poiplan::app
