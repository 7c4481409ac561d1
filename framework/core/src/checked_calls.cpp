// The host's side of each plugin call (plugin_contracts.hpp, "The host's side of each call").
#include <exception>

#include "poiplan/deadline.hpp"
#include "poiplan/plugin_contracts.hpp"

namespace poiplan::contracts {

std::string describeCurrentException() {
  try {
    throw;
  } catch (const std::exception& e) {
    return std::string("an exception: ") + e.what();
  } catch (...) {
    return "an exception of a type that is not std::exception";
  }
}

namespace {
std::string breach(const char* kind, const std::string& name, const std::string& rule) {
  return rule.empty() ? rule : std::string(kind) + " '" + name + "' broke its contract: " + rule;
}
}  // namespace

std::string CheckedSearcher::search(const MapQueries& map, const State& start, const State& goal,
                                    const Deadline& deadline, SearchResult* out) const {
  const double budget_ms = deadline.remainingMs();
  const Stopwatch sw;
  std::string broken;
  try {
    const PluginCallScope scope("searcher '" + name_ + "' in search()");
    *out = searcher_.search(map, start, goal, deadline);
  } catch (...) {
    broken = "threw " + describeCurrentException();
  }
  if (broken.empty() && out->ok()) broken = checkSearchResult(*out, start, goal);
  if (broken.empty()) broken = checkPunctuality(sw.elapsedMs(), budget_ms);
  if (!broken.empty()) out->trajectory = PolyTrajectory();
  return breach("searcher", name_, broken);
}

std::string CheckedOptimizer::optimize(const MapQueries& map, const BSplineTrajectory& input,
                                       const OptimizeRequest& request, OptimizeResult* out) const {
  const double budget_ms = request.deadline.remainingMs();
  const Stopwatch sw;
  std::string broken;
  try {
    const PluginCallScope scope("optimizer '" + name_ + "' in optimize()");
    *out = optimizer_.optimize(map, input, request);
  } catch (...) {
    broken = "threw " + describeCurrentException();
  }
  if (broken.empty()) broken = checkOptimizeResult(*out, input);
  if (broken.empty()) broken = checkPunctuality(sw.elapsedMs(), budget_ms);
  return breach("optimizer", name_, broken);
}

std::string CheckedMap::run(const std::function<std::string()>& calls) const {
  std::string broken;
  try {
    const PluginCallScope scope("map '" + name_ + "'");
    broken = calls();
  } catch (...) {
    broken = "threw " + describeCurrentException();
  }
  return breach("map", name_, broken);
}

}  // namespace poiplan::contracts
