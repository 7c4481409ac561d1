// Registration of the heuristic map plugin; the map itself is in poiplan_heuristic_map_core.
#include "poiplan/plugin.hpp"

#include "heuristic_map.hpp"

POIPLAN_PLUGINS(poiplan::makeMapPlugin<poiplan::heuristic_map::HeuristicMap>(
    "heuristic_map", "1.0.0",
    "the paper's heuristic map: log-odds occupancy, incremental distance band d_map, "
    "short-term POI map, blended fusion (Eq. 2-3)",
    poiplan::heuristic_map::heuristicMapSchema()))
