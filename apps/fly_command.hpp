// `poiplan fly`: closed-loop flight with a simulated sensor (docs/flight.md).
#pragma once

#include <string>
#include <vector>

namespace poiplan::app {

/// `poiplan fly CONFIG [--set K=V]... [--out DIR] [--view]`: flies, writes flight.csv,
/// summary.json, flight.png and config.yaml (and with `view` view.html) into out_dir. Returns 0 when the goal
/// was reached without collision, 1 otherwise; bad input throws InputError (2).
int flyCommand(const std::vector<std::string>& plugin_paths, const std::string& config_path,
               const std::vector<std::string>& sets, const std::string& out_dir,
               bool view = false);

}  // namespace poiplan::app
