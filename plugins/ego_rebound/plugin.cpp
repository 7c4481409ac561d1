#include "poiplan/plugin.hpp"
#include "rebound_optimizer.hpp"

POIPLAN_PLUGINS(poiplan::makeOptimizerPlugin<poiplan::optim::ReboundOptimizer>(
    "ego_rebound", "1.0.0",
    "EgoPlanner-style baseline: {p, v} pairs from A* detours instead of a distance field",
    poiplan::optim::ReboundOptimizer::schema()))
