// Registration of the ESDF baseline plugin; the map itself is in poiplan_esdf_map_core.
#include "poiplan/plugin.hpp"

#include "esdf_map.hpp"

POIPLAN_PLUGINS(poiplan::makeMapPlugin<poiplan::esdf_map::EsdfMap>(
    "esdf_map", "1.0.0",
    "Fast-Planner-style baseline: log-odds occupancy and an exact Euclidean distance field "
    "(Felzenszwalb-Huttenlocher) truncated at d_map, trilinear interpolation",
    poiplan::esdf_map::esdfMapSchema()))
