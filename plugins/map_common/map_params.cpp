#include "map_params.hpp"

namespace poiplan::map_common {

const ParamTable<OccupancyConfig>& occupancyTable() {
  static const ParamTable<OccupancyConfig> table = [] {
    using C = OccupancyConfig;
    ParamTable<C> t;
    t.number("resolution", &C::resolution, 0.01, 10.0, "m",
             "voxel edge; the paper's maps use 0.1 m")
        .number("p_hit", &C::p_hit, 0.501, 0.999, "",
                "occupancy probability a hit moves a voxel to, from 0.5 (log-odds sensor model)")
        .number("p_miss", &C::p_miss, 0.001, 0.499, "",
                "occupancy probability a miss moves a voxel to, from 0.5")
        .number("clamp_min", &C::clamp_min, 0.001, 0.499, "",
                "lower clamp of the occupancy probability: bounds how long a free voxel takes "
                "to turn occupied")
        .number("clamp_max", &C::clamp_max, 0.501, 0.999, "",
                "upper clamp: bounds how many misses clear a long-seen obstacle (four by "
                "default)")
        .number("p_occupied", &C::p_occupied, 0.001, 0.999, "",
                "a voxel is occupied above this probability (two hits from unknown)")
        .number("max_range", &C::max_range, 0.1, 1000.0, "m",
                "rays are cut at the smaller of this and the frame's max_range; the cut end is "
                "free space")
        .choice("raycast", &C::raycast, {{"merge", C::Raycast::kMerge}, {"exact", C::Raycast::kExact}},
                "how far each ray of free space is walked: exact, every ray to the sensor (the "
                "union of the rays' voxel walks); merge, a ray walked from its end stops once it "
                "has run merge_run voxels along earlier rays of the frame (each voxel it updates "
                "gets the exact walk's update; docs/maps.md measures what it leaves out)")
        .integer("merge_run", &C::merge_run, 1, 1000, "voxels",
                 "raycast merge: the run of voxels that earlier rays of the frame traversed "
                 "which ends a walk; 1 is Fast-Planner's shortcut, which leaves walls standing "
                 "behind a dense fan of rays")
        .flag("rolling", &C::rolling,
              "keep only a window of voxels centred on the sensor, moved as it flies (memory "
              "independent of the world's size and the flight's length); every insertFrame "
              "re-centres it")
        .number("window_xy", &C::window_xy, 0.0, 10000.0, "m",
                "rolling: the window's x and y extent, rounded up to whole bricks of 8 voxels")
        .number("window_z", &C::window_z, 0.0, 10000.0, "m",
                "rolling: the window's z extent; 0 keeps the whole height of the map's box")
        .number("window_recentre", &C::window_recentre, 0.0, 1e6, "m",
                "rolling: the window re-centres on the sensor once the sensor is this far from "
                "its centre along an axis; keep window_xy >= 2 (max_range + window_recentre) so "
                "that every ray ends inside it");
    return t;
  }();
  return table;
}

}  // namespace poiplan::map_common
