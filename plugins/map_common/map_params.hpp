// The parameters every map plugin shares, declared once (DESIGN.md "Configuration":
// common names keep one --set meaningful across maps).
#pragma once

#include <cmath>

#include "occupancy_grid.hpp"
#include "poiplan/params.hpp"

namespace poiplan::map_common {

/// Adds resolution, inflation, the log-odds sensor model and max_range to `schema`.
ParamSchema& addOccupancyParams(ParamSchema& schema);
/// Reads and validates what addOccupancyParams() declared. @throw ConfigError.
OccupancyConfig occupancyConfig(const ParamSet& params);

/// Squared inflation radius in voxel units, rounded so that a radius of exactly k
/// voxels includes the voxels k voxels away along an axis.
inline int inflationSqVoxels(double inflation, double resolution) {
  const double r = inflation / resolution;
  return int(std::floor(r * r + 1e-6));
}

}  // namespace poiplan::map_common
