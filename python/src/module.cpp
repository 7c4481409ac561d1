// `import poiplan`: the framework from Python (docs/python.md). A thin layer: every step is a
// framework call (Configuration, buildComponents, Map, SequentialPlanner, runPlan, runBench);
// this file converts NumPy arrays and dicts, releases the GIL while C++ works, and maps the
// exceptions of error.hpp onto Python classes of the same names and hierarchy.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "poiplan/assembly.hpp"
#include "poiplan/config.hpp"
#include "poiplan/depth_image.hpp"
#include "poiplan/error.hpp"
#include "poiplan/experiments/bench.hpp"
#include "poiplan/experiments/plan_job.hpp"
#include "poiplan/experiments/plugin_listing.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/sequential_planner.hpp"
#include "poiplan/sim/scene.hpp"
#include "poiplan/sim/sensors.hpp"

namespace py = pybind11;
using namespace poiplan;

namespace {

using Registry = std::shared_ptr<PluginRegistry>;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// ----------------------------------------------------------------- conversions ---

std::string shapeText(const py::array& a) {
  std::ostringstream os;
  os << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

Vec3 toVec3(const DoubleArray& a, const char* what) {
  if (a.size() != 3)
    throw InputError(std::string(what) + ": expected 3 numbers (x, y, z), got an array of shape " +
                     shapeText(a));
  const Vec3 v(a.data()[0], a.data()[1], a.data()[2]);
  if (!v.allFinite()) throw InputError(std::string(what) + ": not finite");
  return v;
}

PointList toPoints(const DoubleArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InputError(std::string(what) + ": expected an N x 3 array of points, got shape " +
                     shapeText(a));
  PointList points(static_cast<std::size_t>(a.shape(0)));
  const double* d = a.data();
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return points;
}

Eigen::Isometry3d toPose(const DoubleArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw InputError(std::string(what) + ": expected a 4 x 4 homogeneous matrix, got shape " +
                     shapeText(a));
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = a.at(r, c);
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!m.allFinite() || !(R.transpose() * R).isIdentity(1e-6) || R.determinant() < 0.0 ||
      !m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)))
    throw InputError(std::string(what) +
                     ": not a rigid transform (rotation block not orthonormal, or last row not "
                     "[0, 0, 0, 1])");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

py::array_t<double> pointsArray(const PointList& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) d[3 * i + k] = points[i][k];
  return a;
}

py::array_t<double> poseArray(const Eigen::Isometry3d& T) {
  py::array_t<double> a({py::ssize_t{4}, py::ssize_t{4}});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = T.matrix()(r, c);
  return a;
}

py::object jsonToPython(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

py::dict mapStatsDict(const MapStats& s) {
  py::dict d;
  forEachField(s, [&](const char* key, auto value) { d[key] = value; });
  return d;
}

py::object paramValue(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> py::object {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Vec3>)
          return py::make_tuple(x.x(), x.y(), x.z());
        else
          return py::cast(x);
      },
      v);
}

// ------------------------------------------------------------------- registry ---

py::dict pluginDict(const PluginInfo& p) {
  py::dict d;
  d["kind"] = toString(p.descriptor.kind);
  d["name"] = p.descriptor.name;
  d["version"] = p.descriptor.version;
  d["summary"] = p.descriptor.summary;
  d["library"] = p.library_path;
  d["search_dir"] = p.search_dir;
  return d;
}

py::list pluginList(const PluginRegistry& registry) {
  py::list out;
  for (const auto& p : experiments::pluginsByKind(registry)) out.append(pluginDict(p));
  return out;
}

py::dict describePlugin(const PluginRegistry& registry, const std::string& name) {
  // The text's lookup gives the CLI's error (did-you-mean) for an unknown name.
  (void)experiments::pluginDescriptionText(registry, name);
  for (const auto& p : registry.plugins()) {
    if (p.descriptor.name != name) continue;
    py::dict d = pluginDict(p);
    py::list params;
    for (const auto& s : p.descriptor.schema.specs()) {
      py::dict q;
      q["name"] = s.name;
      q["type"] = toString(s.type);
      q["default"] = paramValue(s.default_value);
      q["unit"] = s.unit;
      q["min"] = s.min ? py::cast(*s.min) : py::none();
      q["max"] = s.max ? py::cast(*s.max) : py::none();
      q["choices"] = s.choices;
      q["range"] = s.rangeText();
      q["description"] = s.description;
      params.append(q);
    }
    d["params"] = params;
    return d;
  }
  throw PluginError("no plugin named '" + name + "'");  // not reached: the text threw
}

Registry makeRegistry(const std::vector<std::string>& plugin_path) {
  return std::make_shared<PluginRegistry>(defaultSearchDirs(plugin_path));
}

// -------------------------------------------------------------- configuration ---

/// A configuration with the registry it was validated against (its plugins are built from it).
struct BoundConfig {
  Configuration config;
  Registry registry;
};

// ----------------------------------------------------------------------- plans ---

/// A planner's cancel request: plan(cancel=...) stops at its next deadline poll once set.
struct Cancel {
  std::shared_ptr<std::atomic<bool>> flag = std::make_shared<std::atomic<bool>>(false);
};

/// One plan's outcome, with the report as JSON text.
struct BoundPlan {
  PlanResult result;
  std::string report_json;
};

py::dict sampleDict(const Trajectory& traj, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError("sample(dt=" + std::to_string(dt) + "): dt must be a positive number of seconds");
  std::vector<TrajectorySample> s;
  {
    py::gil_scoped_release release;
    s = traj.sampleEvery(dt);
  }
  const auto n = static_cast<py::ssize_t>(s.size());
  py::array_t<double> t(n), p({n, py::ssize_t{3}}), v({n, py::ssize_t{3}}), a({n, py::ssize_t{3}}),
      j({n, py::ssize_t{3}});
  auto tt = t.mutable_unchecked<1>();
  auto pp = p.mutable_unchecked<2>(), vv = v.mutable_unchecked<2>(), aa = a.mutable_unchecked<2>(),
       jj = j.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& x = s[static_cast<std::size_t>(i)];
    tt(i) = x.t;
    for (int k = 0; k < 3; ++k) {
      pp(i, k) = x.p[k];
      vv(i, k) = x.v[k];
      aa(i, k) = x.a[k];
      jj(i, k) = x.j[k];
    }
  }
  py::dict d;
  d["t"] = t;
  d["p"] = p;
  d["v"] = v;
  d["a"] = a;
  d["j"] = j;
  return d;
}

/// A configuration's map, searcher and optimizer (buildComponents) and the planner over them.
class BoundPlanner {
 public:
  explicit BoundPlanner(const BoundConfig& c)
      : config_(c.config), registry_(c.registry), parts_(buildComponents(config_, *registry_)) {}

  void reset(const DoubleArray& lo, const DoubleArray& hi) {
    const Box3 box(toVec3(lo, "bounds_min"), toVec3(hi, "bounds_max"));
    Busy busy(*this);
    py::gil_scoped_release release;
    parts_.map->reset(box);
  }
  void insertPoints(const DoubleArray& points) {
    const PointList p = toPoints(points, "points");
    Busy busy(*this);
    py::gil_scoped_release release;
    parts_.map->insertObstacles(p);
  }
  void insertFrame(const DoubleArray& pose, const DoubleArray& points, double max_range) {
    SensorFrame frame;
    frame.T_W_S = toPose(pose, "T_W_S");
    frame.points_W = toPoints(points, "points_W");
    if (!(max_range > 0.0))
      throw InputError("max_range = " + std::to_string(max_range) + " m: give the sensor's range");
    frame.max_range = max_range;
    Busy busy(*this);
    py::gil_scoped_release release;
    parts_.map->insertFrame(frame);
  }
  void insertDepth(const DoubleArray& pose, const FloatArray& depth, double fx, double fy,
                   double cx, double cy, double max_range) {
    const Eigen::Isometry3d T = toPose(pose, "T_W_S");
    if (depth.ndim() != 2)
      throw InputError("depth: expected an H x W image of z-depths in metres, got shape " +
                       shapeText(depth));
    const int h = static_cast<int>(depth.shape(0)), w = static_cast<int>(depth.shape(1));
    Busy busy(*this);
    py::gil_scoped_release release;
    const SensorFrame frame =
        depthImageFrame(T, depth.data(), w, h, static_cast<std::size_t>(w), {fx, fy, cx, cy}, max_range);
    parts_.map->insertFrame(frame);
  }

  BoundPlan plan(const DoubleArray& start, const DoubleArray& goal, const DoubleArray& start_vel,
              const DoubleArray& start_acc, const DoubleArray& goal_vel, bool keep_pois,
              const Cancel* cancel) {
    const State s{toVec3(start, "start"), toVec3(start_vel, "start_vel"), toVec3(start_acc, "start_acc")};
    const State g{toVec3(goal, "goal"), toVec3(goal_vel, "goal_vel")};
    Deadline host;
    if (cancel) host = Deadline::when([flag = cancel->flag] { return flag->load(); });
    BoundPlan out;
    {
      Busy busy(*this);
      py::gil_scoped_release release;
      if (!keep_pois)
        if (poiplan::PoiMemory* pois = parts_.map->pois()) pois->clearPois();
      SequentialPlanner planner(*parts_.map, *parts_.searcher, *parts_.optimizer,
                                config_.vehicle(), config_.plannerOptions(), parts_.names);
      out.result = planner.plan(s, g, host);
      out.report_json = experiments::planResultJson(out.result);
    }
    return out;
  }

  py::dict mapStats() const { return mapStatsDict(parts_.map->stats()); }
  py::tuple bounds() const {
    const Box3 b = parts_.map->bounds();
    return py::make_tuple(pointsArray({b.min()}).reshape({3}), pointsArray({b.max()}).reshape({3}));
  }
  BoundConfig pyConfig() const { return BoundConfig{config_, registry_}; }
  bool busy() const { return busy_.load(); }
  const Configuration& config() const { return config_; }

 private:
  /// Marks the planner busy for one call; a second call from another thread meanwhile is refused
  /// (the components serve one call at a time, map.hpp and sequential_planner.hpp).
  class Busy {
   public:
    explicit Busy(BoundPlanner& p) : p_(p) {
      bool idle = false;
      if (!p_.busy_.compare_exchange_strong(idle, true))
        throw InputError("this Planner is busy in another thread; make one Planner per thread");
    }
    ~Busy() { p_.busy_.store(false); }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;

   private:
    BoundPlanner& p_;
  };

  Configuration config_;
  Registry registry_;
  Components parts_;
  std::atomic<bool> busy_{false};
};

// ----------------------------------------------------------------------- bench ---

py::dict rowDict(const experiments::TrialRow& r) {
  py::dict d;
  d["config"] = r.config;
  d["config_index"] = r.config_index;
  d["trial"] = r.trial;
  d["scene_seed"] = r.scene_seed;
  d["query_seed"] = r.query_seed;
  d["scene"] = r.scene;
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) d[("start_" + std::string(axes[i])).c_str()] = r.start[i];
  for (int i = 0; i < 3; ++i) d[("goal_" + std::string(axes[i])).c_str()] = r.goal[i];
  d["status"] = r.status;
  d["message"] = r.message;
  for (const auto& c : experiments::benchNumericColumns()) d[c.c_str()] = r.value(c);
  return d;
}

experiments::BenchResult runBench(const std::vector<std::string>& configs,
                                  std::optional<int> trials, const std::vector<std::string>& sets,
                                  const std::string& vary, int jobs, const std::string& shard,
                                  const std::string& name, double timeout_s, int pictures,
                                  const std::string& out, const Registry& registry) {
  experiments::BenchSpec spec;
  if (configs.empty()) throw InputError("bench: give at least one configuration file");
  for (const auto& c : configs) spec.configs.push_back(experiments::parseBenchConfigArgument(c));
  spec.overrides = sets;
  if (trials) {
    if (*trials < 1) throw InputError("bench(trials=" + std::to_string(*trials) + "): give at least 1");
    spec.trials = trials;
  }
  spec.variation = experiments::parseTrialVariation(vary);
  if (jobs < 1) throw InputError("bench(jobs=" + std::to_string(jobs) + "): give at least 1");
  spec.jobs = jobs;
  if (!shard.empty()) spec.shard = experiments::parseShard(shard);
  spec.name = name;
  spec.timeout_s = timeout_s;
  spec.pictures = pictures;
  spec.progress = false;
  py::gil_scoped_release release;
  experiments::BenchResult result = experiments::runBench(spec, *registry, out);
  if (!out.empty()) experiments::writeBenchOutputs(out, result);
  return result;
}

}  // namespace

PYBIND11_MODULE(_poiplan, m) {
  m.doc() = "poiplan: plugin-based UAV motion planning (docs/python.md)";
  m.attr("__version__") = POIPLAN_VERSION;

  // error.hpp's hierarchy. A translator is tried newest first, so the most derived go last.
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<InputError> input_error(m, "InputError", error.ptr());
  static py::exception<PlanningError> planning_error(m, "PlanningError", error.ptr());
  static py::exception<ConfigError> config_error(m, "ConfigError", input_error.ptr());
  static py::exception<PluginError> plugin_error(m, "PluginError", input_error.ptr());
  static py::exception<FileError> file_error(m, "FileError", input_error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const PluginError& e) {
      plugin_error(e.what());
    } catch (const FileError& e) {
      file_error(e.what());
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const PlanningError& e) {
      planning_error(e.what());
    } catch (const Error& e) {
      error(e.what());
    }
  });

  py::class_<PluginRegistry, std::shared_ptr<PluginRegistry>>(m, "Registry",
      "The plugins found in the search folders (docs/architecture.md, 'Search path').")
      .def(py::init(&makeRegistry),
           py::arg("plugin_path") = std::vector<std::string>{})
      .def("plugins", &pluginList, "Every plugin found, as the CLI lists them: a list of dicts.")
      .def("describe", &describePlugin, py::arg("name"),
           "One plugin with its parameter table (a list of dicts under 'params').")
      .def("plugins_text", &experiments::pluginListText, "The text of `poiplan plugins`.")
      .def("describe_text", &experiments::pluginDescriptionText, py::arg("name"),
           "The text of `poiplan plugins --describe NAME`.")
      .def_property_readonly("search_dirs", [](const PluginRegistry& r) {
        py::list out;
        for (const auto& d : r.searchDirs()) out.append(py::make_tuple(d.path, d.origin));
        return out;
      })
      .def_property_readonly("rejected", [](const PluginRegistry& r) {
        py::list out;
        for (const auto& x : r.rejected()) {
          py::dict d;
          d["path"] = x.path;
          d["reason"] = x.reason;
          out.append(d);
        }
        return out;
      });

  py::class_<BoundConfig>(m, "Configuration", "A validated configuration (docs/configuration.md).")
      .def_property_readonly("source_name", [](const BoundConfig& c) { return c.config.sourceName(); })
      .def_property_readonly("plugins", [](const BoundConfig& c) {
        py::dict d;
        d["map"] = c.config.map().plugin;
        d["searcher"] = c.config.searcher().plugin;
        d["optimizer"] = c.config.optimizer().plugin;
        return d;
      })
      .def("to_yaml", [](const BoundConfig& c) { return c.config.toYaml(); },
           "The resolved configuration, defaults filled in (what config.yaml holds).")
      .def("to_dict", [](const BoundConfig& c) {
        return jsonToPython(experiments::configurationJson(c.config));
      });

  m.def("_load_config", [](const std::string& path, const std::vector<std::string>& sets,
                           const Registry& registry) {
    return BoundConfig{experiments::loadConfiguration(path, sets, *registry), registry};
  });
  m.def("_parse_config", [](const std::string& text, const std::string& source_name,
                            const std::vector<std::string>& sets, const Registry& registry) {
    return BoundConfig{experiments::parseConfiguration(text, source_name, sets, *registry), registry};
  });

  py::class_<Cancel>(m, "Cancel", "Pass to Planner.plan(cancel=...); cancel() from any thread.")
      .def(py::init<>())
      .def("cancel", [](Cancel& c) { c.flag->store(true); })
      .def_property_readonly("cancelled", [](const Cancel& c) { return c.flag->load(); });

  py::class_<BoundPlan>(m, "Plan", "One plan: status, report and trajectory.")
      .def_property_readonly("status", [](const BoundPlan& p) { return toString(p.result.status); })
      .def_property_readonly("ok", [](const BoundPlan& p) { return p.result.ok(); })
      .def_property_readonly("message", [](const BoundPlan& p) { return p.result.message; })
      .def_property_readonly("report", [](const BoundPlan& p) { return jsonToPython(p.report_json); })
      .def_property_readonly("duration", [](const BoundPlan& p) -> py::object {
        if (!p.result.trajectory) return py::none();
        return py::cast(p.result.trajectory->duration());
      })
      .def("sample", [](const BoundPlan& p, double dt) -> py::object {
        if (!p.result.trajectory) return py::none();
        return sampleDict(*p.result.trajectory, dt);
      }, py::arg("dt") = 0.01)
      .def_property_readonly("control_points", [](const BoundPlan& p) {
        const auto* b = dynamic_cast<const BSplineTrajectory*>(p.result.trajectory.get());
        return pointsArray(b ? b->controlPoints() : PointList{});
      })
      .def_property_readonly("knot_interval", [](const BoundPlan& p) -> py::object {
        const auto* b = dynamic_cast<const BSplineTrajectory*>(p.result.trajectory.get());
        return b ? py::cast(b->knotInterval()) : py::none();
      })
      .def_property_readonly("pois", [](const BoundPlan& p) { return pointsArray(p.result.pois); });

  py::class_<BoundPlanner>(m, "Planner", "A configuration's map, searcher and optimizer.")
      .def(py::init<const BoundConfig&>(), py::arg("config"))
      .def("reset", &BoundPlanner::reset, py::arg("bounds_min"), py::arg("bounds_max"))
      .def("insert_points", &BoundPlanner::insertPoints, py::arg("points"))
      .def("insert_frame", &BoundPlanner::insertFrame, py::arg("T_W_S"), py::arg("points_W"),
           py::arg("max_range") = 5.0)
      .def("insert_depth", &BoundPlanner::insertDepth, py::arg("T_W_S"), py::arg("depth"),
           py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::arg("max_range") = 5.0)
      .def("plan", &BoundPlanner::plan, py::arg("start"), py::arg("goal"),
           py::arg("start_vel") = std::vector<double>{0, 0, 0},
           py::arg("start_acc") = std::vector<double>{0, 0, 0},
           py::arg("goal_vel") = std::vector<double>{0, 0, 0}, py::arg("keep_pois") = false,
           py::arg("cancel") = nullptr)
      .def("map_stats", &BoundPlanner::mapStats)
      .def_property_readonly("busy", &BoundPlanner::busy,
                             "True while a call (a plan, a map update) runs in some thread.")
      .def_property_readonly("bounds", &BoundPlanner::bounds, "The map's (bounds_min, bounds_max).")
      .def_property_readonly("config", [](const BoundPlanner& p) { return p.pyConfig(); });

  m.def("_run_plan", [](const BoundConfig& c, std::optional<DoubleArray> start,
                        std::optional<DoubleArray> goal, const std::string& scene_file) {
    experiments::PlanInputs inputs;
    inputs.scene_file = scene_file;
    if (start) inputs.start = toVec3(*start, "start");
    if (goal) inputs.goal = toVec3(*goal, "goal");
    BoundPlan out;
    py::gil_scoped_release release;
    experiments::PlanRun run = experiments::runPlan(c.config, *c.registry, inputs);
    out.report_json = experiments::planReportJson(c.config, run);
    out.result = std::move(run.result);
    return out;
  });

  m.def("_scene", [](const BoundConfig& c) {
    sim::Scene scene;
    {
      py::gil_scoped_release release;
      scene = sim::makeScene(c.config.section("scene"), c.config.section("query"));
    }
    py::dict d;
    d["points"] = pointsArray(scene.points);
    d["bounds_min"] = pointsArray({scene.bounds.min()}).reshape({3});
    d["bounds_max"] = pointsArray({scene.bounds.max()}).reshape({3});
    d["resolution"] = scene.resolution;
    d["description"] = scene.description;
    return d;
  });

  m.def("sensor_pose", [](const DoubleArray& p, double yaw) {
    return poseArray(sim::sensorPose(toVec3(p, "p_W"), yaw));
  }, py::arg("p_W"), py::arg("yaw"),
        "T_W_S of a level sensor at p_W heading `yaw` [rad] about z (x forward, y left, z up).");

  py::class_<experiments::BenchResult>(m, "BenchResult", "What a bench produced.")
      .def_readonly("name", &experiments::BenchResult::name)
      .def_readonly("trials", &experiments::BenchResult::trials)
      .def_property_readonly("configs", [](const experiments::BenchResult& r) {
        std::vector<std::string> labels;
        for (const auto& c : r.configs) labels.push_back(c.label);
        return labels;
      })
      .def_property_readonly("rows", [](const experiments::BenchResult& r) {
        py::list out;
        for (const auto& row : r.rows) out.append(rowDict(row));
        return out;
      })
      .def_property_readonly("columns", [](const experiments::BenchResult&) {
        std::vector<std::string> cols = {"config", "config_index"};
        for (const auto& c : experiments::benchIdentityColumns())
          if (c != "config") cols.push_back(c);
        for (const auto& c : experiments::benchNumericColumns()) cols.push_back(c);
        return cols;
      })
      .def("covers_all_trials", &experiments::BenchResult::coversAllTrials)
      .def("trials_csv", &experiments::benchTrialsCsv)
      .def("summary_markdown", &experiments::benchSummaryMarkdown)
      .def("write", [](const experiments::BenchResult& r, const std::string& dir) {
        experiments::writeBenchOutputs(dir, r);
      }, py::arg("dir"));

  m.def("_bench", &runBench);
  m.def("read_bench", &experiments::readBenchFolder, py::arg("dir"),
        "A folder written by `poiplan bench` or BenchResult.write().");
  m.def("merge_bench", &experiments::mergeBenchResults, py::arg("parts"),
        "Joins the results of shards of one bench (as `poiplan bench --merge`).");
}
