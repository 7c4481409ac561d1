// Run outputs: trajectory.csv, and the atomic file write every writer uses.
//
// trajectory.csv (DESIGN.md "The command line"): header
// `t,x,y,z,vx,vy,vz,ax,ay,az`, then one row every 0.01 s from t = 0 to the
// trajectory's duration inclusive (the last row is at the duration even when
// it is not a multiple of the step). Units s, m, m/s, m/s^2; values with six
// decimals, '.' as the decimal point whatever the locale.
#pragma once

#include <string>
#include <vector>

#include "poiplan/trajectory.hpp"

namespace poiplan::io {

/// The sampling step of trajectory.csv [s].
inline constexpr double kTrajectoryCsvStep = 0.01;

/// The CSV text of `trajectory` sampled every `dt` seconds (Trajectory::sampleEvery).
std::string trajectoryCsv(const Trajectory& trajectory, double dt = kTrajectoryCsvStep);

/// Writes trajectoryCsv() to `path` atomically.
/// @throw FileError when the file cannot be written.
void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory,
                        double dt = kTrajectoryCsvStep);

/// Reads a trajectory.csv back (t, p, v, a; jerk left zero), for tools and tests.
/// @throw FileError when the file is missing, has another header or a malformed row.
std::vector<TrajectorySample> readTrajectoryCsv(const std::string& path);
/// readTrajectoryCsv on the file's text; `path` stands for the file in messages.
std::vector<TrajectorySample> parseTrajectoryCsv(const std::string& text, const std::string& path);

/// Writes `contents` to a temporary file beside `path`, then renames it over
/// `path`: readers see the old file or the complete new one, never a part.
/// @throw FileError naming `path` when the folder is missing or not writable.
void writeFileAtomically(const std::string& path, const std::string& contents);

}  // namespace poiplan::io
