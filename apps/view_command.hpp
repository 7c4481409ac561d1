// `poiplan view DIR` and the --view flag of plan, fly and bench: view.html, a page to open
// in a browser from disk (docs/view.md). The pages are drawn by render/html_view.hpp; this
// file gathers what they show from a run.
#pragma once

#include <string>
#include <vector>

#include "poiplan/config.hpp"
#include "poiplan/experiments/fly_job.hpp"
#include "poiplan/experiments/plan_job.hpp"

namespace poiplan::app {

/// Scene points a plan page carries at most (every k-th point beyond; ~2.4 MB of page).
inline constexpr std::size_t kPlanPointBudget = 300000;
/// Final-map voxels a flight page carries at most.
inline constexpr std::size_t kFlightVoxelBudget = 400000;
/// True scene points a flight page carries at most (grey, for what the map no longer holds).
inline constexpr std::size_t kFlightPointBudget = 200000;
/// [m] occupied voxels this near the trajectory (or the search path) are drawn as boxes.
inline constexpr double kVoxelRadius = 2.0;

/// Writes DIR/view.html of a plan run. @throw FileError (also when three.js is missing).
void writePlanView(const std::string& dir, const Configuration& config,
                   const experiments::PlanRun& run);
/// Writes DIR/view.html of a flight. @throw FileError.
void writeFlightView(const std::string& dir, const Configuration& config,
                     const experiments::FlightRun& run);
/// Writes DIR/view.html of a bench folder from its trials.csv. @throw FileError.
void writeBenchView(const std::string& dir);

/// `poiplan view DIR [--scene FILE]`: a bench folder (trials.csv) is drawn from its files; a
/// plan or flight folder is run again from its config.yaml (and report.json's query), since
/// its files hold neither the map nor the POIs, and the re-run is checked against
/// trajectory.csv or flight.csv (a warning when they differ). Returns the exit status.
int viewCommand(const std::vector<std::string>& plugin_paths, const std::string& dir,
                const std::string& scene_file);

}  // namespace poiplan::app
