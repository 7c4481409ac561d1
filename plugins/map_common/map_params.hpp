// The parameters every map plugin shares, declared once (DESIGN.md "Configuration":
// common names keep one --set meaningful across maps).
#pragma once

#include <cmath>

#include "occupancy_grid.hpp"
#include "poiplan/param_table.hpp"
#include "poiplan/params.hpp"

namespace poiplan::map_common {

/// resolution, the log-odds sensor model, max_range and the rolling window, each stated once
/// (param_table.hpp).
const ParamTable<OccupancyConfig>& occupancyTable();

/// Every map plugin's shared parameters: occupancyTable() bound to `Config::occupancy`, and
/// `inflation` bound to `Config::inflation`.
template <class Config>
ParamTable<Config>& includeOccupancy(ParamTable<Config>& table) {
  table.include(&Config::occupancy, occupancyTable());
  return table.number("inflation", &Config::inflation, 0.0, 5.0, "m",
                      "collision checks treat voxels within this distance (centre to centre) of "
                      "an occupied voxel as occupied; default one voxel");
}

/// Squared inflation radius in voxel units, rounded so that a radius of exactly k
/// voxels includes the voxels k voxels away along an axis.
inline int inflationSqVoxels(double inflation, double resolution) {
  const double r = inflation / resolution;
  return int(std::floor(r * r + 1e-6));
}

}  // namespace poiplan::map_common
