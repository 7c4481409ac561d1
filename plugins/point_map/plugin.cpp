// Registration of the point-map baseline plugin; the map itself is in poiplan_point_map_core.
#include "poiplan/plugin.hpp"

#include "point_map.hpp"

POIPLAN_PLUGINS(poiplan::makeMapPlugin<poiplan::point_map::PointMap>(
    "point_map", "1.0.0",
    "point-based baseline: log-odds occupancy and one k-d tree over every occupied voxel centre",
    poiplan::point_map::pointMapSchema()))
