#include "map_params.hpp"

namespace poiplan::map_common {

ParamSchema& addOccupancyParams(ParamSchema& schema) {
  const OccupancyConfig d;
  return schema
      .addDouble("resolution", d.resolution, 0.01, 10.0, "m",
                 "voxel edge; the paper's maps use 0.1 m")
      .addDouble("inflation", d.resolution, 0.0, 5.0, "m",
                 "collision checks treat voxels within this distance (centre to centre) of an "
                 "occupied voxel as occupied; default one voxel")
      .addDouble("p_hit", d.p_hit, 0.501, 0.999, "",
                 "occupancy probability a hit moves a voxel to, from 0.5 (log-odds sensor model)")
      .addDouble("p_miss", d.p_miss, 0.001, 0.499, "",
                 "occupancy probability a miss moves a voxel to, from 0.5")
      .addDouble("clamp_min", d.clamp_min, 0.001, 0.499, "",
                 "lower clamp of the occupancy probability: bounds how long a free voxel takes "
                 "to turn occupied")
      .addDouble("clamp_max", d.clamp_max, 0.501, 0.999, "",
                 "upper clamp: bounds how many misses clear a long-seen obstacle (four by "
                 "default)")
      .addDouble("p_occupied", d.p_occupied, 0.001, 0.999, "",
                 "a voxel is occupied above this probability (two hits from unknown)")
      .addDouble("max_range", d.max_range, 0.1, 1000.0, "m",
                 "rays are cut at the smaller of this and the frame's max_range; the cut end "
                 "is free space")
      .addBool("rolling", d.rolling,
               "keep only a window of voxels centred on the sensor, moved as it flies (memory "
               "independent of the world's size and the flight's length); every insertFrame "
               "re-centres it")
      .addDouble("window_xy", d.window_xy, 0.0, 10000.0, "m",
                 "rolling: the window's x and y extent, rounded up to whole bricks of 8 voxels")
      .addDouble("window_z", d.window_z, 0.0, 10000.0, "m",
                 "rolling: the window's z extent; 0 keeps the whole height of the map's box")
      .addDouble("window_recentre", d.window_recentre, 0.0, 1e6, "m",
                 "rolling: the window re-centres on the sensor once the sensor is this far "
                 "from its centre along an axis; keep window_xy >= 2 (max_range + "
                 "window_recentre) so that every ray ends inside it");
}

OccupancyConfig occupancyConfig(const ParamSet& params) {
  OccupancyConfig c;
  c.resolution = params.getDouble("resolution");
  c.p_hit = params.getDouble("p_hit");
  c.p_miss = params.getDouble("p_miss");
  c.clamp_min = params.getDouble("clamp_min");
  c.clamp_max = params.getDouble("clamp_max");
  c.p_occupied = params.getDouble("p_occupied");
  c.max_range = params.getDouble("max_range");
  c.rolling = params.getBool("rolling");
  c.window_xy = params.getDouble("window_xy");
  c.window_z = params.getDouble("window_z");
  c.window_recentre = params.getDouble("window_recentre");
  c.validate();
  return c;
}

}  // namespace poiplan::map_common
