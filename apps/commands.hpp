// Subcommands of `poiplan` that live in their own files. Each returns the
// exit status; exceptions (InputError -> 2) are mapped in main().
#pragma once

#include <string>
#include <vector>

#include "poiplan/experiments/plan_job.hpp"
#include "poiplan/experiments/sections.hpp"

namespace poiplan::app {

using namespace poiplan::sim;
using namespace poiplan::experiments;

/// Parses "X,Y,Z" (also "[X, Y, Z]"). @throw InputError naming `flag`.
Vec3 parsePoint(const std::string& text, const std::string& flag);

/// `poiplan plan CONFIG [--scene FILE] [--start X,Y,Z] [--goal X,Y,Z] [--set K=V]... [--out DIR]
/// [--view]` (--view: also view.html, docs/view.md)
int planCommand(const std::vector<std::string>& plugin_paths, const std::string& config_path,
                const std::vector<std::string>& sets, const PlanInputs& inputs,
                const std::string& out_dir, bool view = false);

/// A parameter table in Markdown.
std::string schemaMarkdown(const ParamSchema& schema);
/// The configuration reference of docs/configuration.md: the framework's
/// sections and every plugin found, generated from their schemas.
std::string referenceMarkdown(const PluginRegistry& registry);

}  // namespace poiplan::app
