// The `poiplan` command: a thin shell over the framework. It parses
// arguments, prints, and maps exceptions to exit statuses:
// 0 success, 1 planning failed, 2 bad input (configuration, files, arguments).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "bench_command.hpp"
#include "commands.hpp"
#include "fly_command.hpp"
#include "view_command.hpp"
#include "poiplan/assembly.hpp"
#include "poiplan/config.hpp"
#include "poiplan/experiments/plugin_listing.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/error.hpp"
#include "poiplan/log.hpp"
#include "poiplan/plugin_contracts.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/io/pointcloud_io.hpp"
#include "poiplan/render/render.hpp"
#include "poiplan/sim/scene.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitPlanningFailed = 1;
constexpr int kExitBadInput = 2;

struct GlobalOptions {
  std::vector<std::string> plugin_paths;
  bool verbose = false;
};

poiplan::PluginRegistry makeRegistry(const GlobalOptions& g) {
  poiplan::PluginRegistry registry(poiplan::defaultSearchDirs(g.plugin_paths));
  for (const auto& r : registry.rejected()) spdlog::warn("{}", r.reason);
  for (const auto& r : registry.shadowed()) spdlog::warn("{}", r.reason);
  return registry;
}

int listPlugins(const GlobalOptions& g) {
  std::cout << poiplan::experiments::pluginListText(makeRegistry(g));
  return kExitOk;
}

int describePlugin(const GlobalOptions& g, const std::string& name) {
  std::cout << poiplan::experiments::pluginDescriptionText(makeRegistry(g), name);
  return kExitOk;
}

/// Loads, validates and builds every component a configuration names; runs nothing.
int checkConfig(const GlobalOptions& g, const std::string& path,
                const std::vector<std::string>& sets, bool print) {
  const auto registry = makeRegistry(g);
  const auto config = poiplan::experiments::loadConfiguration(path, sets, registry);
  // Building the objects runs each plugin's own cross-parameter validation.
  (void)poiplan::buildComponents(config, registry);
  if (print) std::cout << config.toYaml();
  std::cerr << path << ": OK (map " << config.map().plugin << ", searcher "
            << config.searcher().plugin << ", optimizer " << config.optimizer().plugin << ")\n";
  return kExitOk;
}

/// `poiplan scene`: generates (or loads) the configured scene and writes it as a
/// point cloud (.ply by extension, binary PCD otherwise) and, with --png, a top view.
int writeScene(const GlobalOptions& g, const std::string& path,
               const std::vector<std::string>& sets, const std::string& out_cloud,
               const std::string& out_png) {
  const auto registry = makeRegistry(g);
  const auto config = poiplan::experiments::loadConfiguration(path, sets, registry);
  const auto t0 = std::chrono::steady_clock::now();
  const poiplan::sim::Scene scene = poiplan::sim::makeScene(config.section("scene"), config.section("query"));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const std::string ext = std::filesystem::path(out_cloud).extension().string();
  if (ext == ".ply" || ext == ".PLY")
    poiplan::io::writePly(out_cloud, scene.points);
  else
    poiplan::io::writePcd(out_cloud, scene.points);
  if (!out_png.empty()) {
    // The slice at the configured flight height (the start's), else mid-height.
    const auto query = poiplan::sim::QuerySection::fromParams(config.section("query"));
    const bool fixed_query = !query.randomPairs();
    const poiplan::Vec3 start = query.start, goal = query.goal;
    const bool start_inside = fixed_query && scene.bounds.contains(start);
    const double z = start_inside ? start.z() : scene.bounds.center().z();
    poiplan::render::TopView view(scene.bounds, scene.description);
    // The ground slab would grey the whole footprint: show what stands on it.
    const double ground_top = scene.ground ? scene.ground->centre.z() + scene.ground->half.z()
                                           : -std::numeric_limits<double>::infinity();
    view.drawFootprint(scene.points, scene.resolution, ground_top);
    view.drawObstacles(scene.points, z, 0.0, scene.resolution);
    if (start_inside && scene.bounds.contains(goal)) view.drawStartGoal(start, goal);
    view.save(out_png);
  }
  std::cerr << "wrote " << scene.points.size() << " points to " << out_cloud
            << (out_png.empty() ? "" : " and a top view to " + out_png) << ": "
            << scene.description << " (" << std::fixed << std::setprecision(0) << ms
            << " ms to make)\n";
  return kExitOk;
}

}  // namespace

namespace {

/// A crash (a plugin's segfault, say) prints which plugin call it happened in, then ends the
/// process with the same signal, so the exit status and any core dump are those of the crash.
/// Only async-signal-safe calls: write() and raise().
void onCrash(int sig) {
  const char* what = sig == SIGSEGV ? "SIGSEGV (segmentation fault)"
                     : sig == SIGBUS ? "SIGBUS (bus error)"
                     : sig == SIGFPE ? "SIGFPE (arithmetic error)"
                     : sig == SIGILL ? "SIGILL (illegal instruction)"
                                     : "a fatal signal";
  const auto put = [](const char* text) {
    std::size_t n = 0;
    while (text[n] != '\0') ++n;
    if (::write(STDERR_FILENO, text, n) < 0) return;
  };
  const char* call = poiplan::contracts::currentPluginCall();
  put("error: poiplan crashed with ");
  put(what);
  if (call[0] != '\0') {
    put(" inside ");
    put(call);
    put("; the plugin crashed: report it to its authors, or try another plugin");
  } else {
    put(" (please report it)");
  }
  put("\n");
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void installCrashHandler() {
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, onCrash);
}

}  // namespace

int main(int argc, char** argv) {
  installCrashHandler();
  auto logger = spdlog::stderr_color_mt("poiplan");
  logger->set_pattern("%^%l%$: %v");
  spdlog::set_default_logger(logger);

  CLI::App app{"poiplan: plugin-based UAV motion planning (POI-guided heuristic mapping)"};
  app.require_subcommand(1);
  GlobalOptions g;
  app.add_option("--plugin-path", g.plugin_paths,
                 "extra folder(s) to search for plugins first (repeatable, or colon-separated)")
      ->take_all();
  app.add_flag("-v,--verbose", g.verbose, "print debug messages");

  std::string config_path, describe, out_dir, scene_path, start, goal;
  std::vector<std::string> sets;
  bool print = false;

  auto* plugins = app.add_subcommand("plugins", "list the plugins found, or describe one");
  plugins->add_option("--describe", describe, "print the parameter table of plugin NAME");
  bool markdown = false;
  plugins->add_flag("--markdown", markdown,
                    "print the configuration reference (every section and plugin) as Markdown");

  auto* check = app.add_subcommand("check", "validate a configuration: load every plugin it names "
                                            "and check every key; runs nothing");
  check->add_option("config", config_path, "configuration file (YAML)")->required();
  check->add_option("--set", sets, "override a key: --set map.params.d_map=0.5 (repeatable)")
      ->take_all();
  check->add_flag("--print", print, "print the resolved configuration (defaults filled in)");

  auto* plan = app.add_subcommand("plan", "plan one trajectory and write trajectory.csv, "
                                          "report.json, plan.png and the resolved configuration");
  plan->add_option("config", config_path, "configuration file (YAML)")->required();
  plan->add_option("--scene", scene_path, "point cloud (.pcd, .ply) instead of the configured scene");
  plan->add_option("--start", start, "start position X,Y,Z");
  plan->add_option("--goal", goal, "goal position X,Y,Z");
  plan->add_option("--set", sets, "override a key (repeatable)")->take_all();
  plan->add_option("--out", out_dir, "output folder (default out/plan)");
  bool view = false;
  plan->add_flag("--view", view, "also write view.html, a 3-D view to open in a browser (docs/view.md)");

  auto* bench = app.add_subcommand("bench", "run configurations on paired scenes and queries "
                                            "(or --merge the folders of shards)");
  poiplan::app::BenchCommandOptions bench_options;
  bench->add_option("configs", bench_options.configs,
                    "configuration files; FILE@KEY=VALUE overrides a key for that one only");
  bench->add_option("--trials", bench_options.trials,
                    "trials per configuration (default: query.random_pairs, else 1)");
  bench->add_option("--set", bench_options.sets, "override a key in every configuration (repeatable)")
      ->take_all();
  bench->add_option("--jobs,-j", bench_options.jobs, "worker processes (results do not depend on it)");
  bench->add_option("--shard", bench_options.shard, "run slice k of n of the trials, e.g. 2/4");
  bench->add_option("--merge", bench_options.merge, "join the --out folders of shards")->take_all();
  bench->add_option("--vary", bench_options.vary,
                    "what changes between trials: scene (scene and query seeds), query, none");
  bench->add_option("--pictures", bench_options.pictures,
                    "draw plan, e_d and e_g pictures of the first N trials per configuration");
  bench->add_option("--sweep-figure", bench_options.sweep_keys,
                    "draw metrics against the value of this per-configuration override key");
  bench->add_option("--timeout", bench_options.timeout_s,
                    "seconds one configuration of a trial may take before it is killed (0: none)");
  bench->add_option("--name", bench_options.name, "experiment name (default: the output folder's)");
  bench->add_flag("--quiet,-q", bench_options.quiet, "no progress bar");
  bench->add_flag("--view", bench_options.view, "also write view.html: charts and a sortable table "
                                                "of trials.csv for a browser (docs/view.md)");
  bench->add_option("--out", bench_options.out_dir, "output folder (default out/bench)");

  auto* fly = app.add_subcommand("fly", "closed-loop flight with a simulated sensor");
  fly->add_option("config", config_path, "configuration file (YAML)")->required();
  fly->add_option("--set", sets, "override a key: --set fly.sensor=lidar (repeatable)")->take_all();
  fly->add_option("--out", out_dir, "output folder (default out/fly)");
  fly->add_flag("--view", view, "also write view.html, a 3-D view of the flight (docs/view.md)");

  auto* view_cmd = app.add_subcommand("view", "write view.html into a run folder of plan, fly or "
                                              "bench: a page to open in a browser (docs/view.md)");
  std::string view_dir;
  view_cmd->add_option("dir", view_dir, "the run's --out folder")->required();
  view_cmd->add_option("--scene", scene_path,
                       "the point cloud the plan was made with (when it was run with --scene)");

  auto* scene = app.add_subcommand("scene", "write the configured scene as a point cloud");
  scene->add_option("config", config_path, "configuration file (YAML)")->required();
  scene->add_option("--out", out_dir, "output point cloud: binary .pcd (or .ply)")->required();
  std::string png_path;
  scene->add_option("--png", png_path, "also write a top view of the obstacles as PNG");
  scene->add_option("--set", sets, "override a key: --set scene.density=high (repeatable)")
      ->take_all();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (g.verbose) spdlog::set_level(spdlog::level::debug);
  // Plugins log through the core (poiplan/log.hpp); their messages go to this logger.
  poiplan::log::setSink(
      [](poiplan::log::Level level, const std::string& source, const std::string& text) {
        static constexpr spdlog::level::level_enum kLevels[] = {
            spdlog::level::debug, spdlog::level::info, spdlog::level::warn, spdlog::level::err};
        spdlog::log(kLevels[static_cast<int>(level)], "{}: {}", source, text);
      },
      g.verbose ? poiplan::log::Level::kDebug : poiplan::log::Level::kInfo);

  try {
    if (*plugins && markdown) {
      std::cout << poiplan::app::referenceMarkdown(makeRegistry(g));
      return kExitOk;
    }
    if (*plugins) return describe.empty() ? listPlugins(g) : describePlugin(g, describe);
    if (*check) return checkConfig(g, config_path, sets, print);
    if (*plan) {
      poiplan::experiments::PlanInputs inputs;
      inputs.scene_file = scene_path;
      if (!start.empty()) inputs.start = poiplan::app::parsePoint(start, "--start");
      if (!goal.empty()) inputs.goal = poiplan::app::parsePoint(goal, "--goal");
      return poiplan::app::planCommand(g.plugin_paths, config_path, sets, inputs,
                                       out_dir.empty() ? "out/plan" : out_dir, view);
    }
    if (*bench) return poiplan::app::benchCommand(g.plugin_paths, bench_options);
    if (*fly)
      return poiplan::app::flyCommand(g.plugin_paths, config_path, sets,
                                      out_dir.empty() ? "out/fly" : out_dir, view);
    if (*view_cmd) return poiplan::app::viewCommand(g.plugin_paths, view_dir, scene_path);
    if (*scene) return writeScene(g, config_path, sets, out_dir, png_path);
  } catch (const poiplan::InputError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const poiplan::PlanningError& e) {
    spdlog::error("planning failed: {}", e.what());
    return kExitPlanningFailed;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {} (please report it with the command you ran)", e.what());
    return kExitPlanningFailed;
  }
  return kExitOk;
}
