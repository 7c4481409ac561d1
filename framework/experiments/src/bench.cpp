// The bench runner: configurations, trials in worker processes, rows.
// Output formats are in bench_io.cpp, figures in bench_charts.cpp.
#include "poiplan/experiments/bench.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "bench_internal.hpp"
#include "poiplan/error.hpp"
#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/experiments/plan_job.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/render/render.hpp"
#include "poiplan/sim/scene.hpp"

namespace fs = std::filesystem;

namespace poiplan::experiments {

using namespace poiplan::sim;
using namespace poiplan::render;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPoiErrorStep = 0.1;  // [m] arc-length spacing of the POI-error samples

double processCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  const auto b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

/// Mean e_d (Eq. 14) of the map's distance along `traj`, where the map answers.
double meanDistanceError(const MapQueries& map, const GroundTruth& truth, const Trajectory& traj) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const Vec3& p : traj.samplePositionsByArcLength(kPoiErrorStep)) {
    const FieldError e = fieldError(map, truth, p);
    if (e.e_d && std::isfinite(*e.e_d)) {
      sum += *e.e_d;
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : kNaN;
}

void putMetrics(const std::optional<TrajectoryMetrics>& m, const std::string& prefix,
                TrialRow& row) {
  auto& v = row.values;
  const auto put = [&](const char* name, double x) { v[prefix + name] = m ? x : kNaN; };
  const TrajectoryMetrics z = m.value_or(TrajectoryMetrics{});
  put("path_length", z.path_length);
  put("min_clearance", z.min_clearance);
  put("mean_clearance", z.mean_clearance);
  put("accumulated_clearance", z.accumulated_clearance);
  if (prefix.empty()) {
    put("max_speed", z.max_speed);
    put("max_acc", z.max_acc);
    put("max_jerk", z.max_jerk);
    put("duration", z.duration);
  }
}

std::string safeFileName(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ||
                           c == '.' || c == '=') ? c : '_';
  return out;
}

/// Pictures of one trial: the plan, and Eq. (14)/(15) error slices of the final map with the
/// search path and trajectory on top (the paper's Fig. 6).
void drawTrialPictures(const std::string& dir, const std::string& stem, const PlanRun& run) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path d(dir);
  drawPlanPicture((d / (stem + "_plan.png")).string(), run);
  const MapQueries& map = *run.prepared.map;
  const double z = run.start.p.z();
  for (int which = 0; which < 2; ++which) {
    TopView view(map.bounds(), run.prepared.scene.description + (which == 0 ? " | e_d" : " | e_g"));
    const GroundTruth& truth = *run.prepared.truth;
    if (which == 0)
      view.drawDistanceError([&](const Vec3& p) { return fieldError(map, truth, p).e_d; },
                             map.resolution(), z, 5.0);
    else
      view.drawGradientError([&](const Vec3& p) { return fieldError(map, truth, p).e_g; },
                             map.resolution(), z);
    view.drawObstacles(run.prepared.scene.points, z, 0.0, map.resolution());
    if (run.result.search.ok())
      view.drawSearchPath(run.result.search.trajectory.samplePositionsByArcLength(0.05));
    if (run.result.trajectory && run.result.ok())
      view.drawTrajectory(run.result.trajectory->samplePositionsByArcLength(0.05));
    view.drawStartGoal(run.start.p, run.goal.p);
    view.save((d / (stem + (which == 0 ? "_ed.png" : "_eg.png"))).string());
  }
}

// ------------------------------------------------------------ the runner ---

/// A generated scene with its ground truth, shared by the configurations of a trial.
struct CachedScene {
  Scene scene;
  std::shared_ptr<const GroundTruth> truth;
};

/// What decides the generated scene: the scene section, and the fixed query (keep-out).
std::string sceneKey(const Configuration& c) {
  std::ostringstream os;
  for (const auto& [k, v] : c.section("scene").values()) os << k << '=' << formatValue(v) << ';';
  const QuerySection q = QuerySection::fromParams(c.section("query"));
  if (!q.randomPairs())
    os << "start=" << formatValue(ParamValue(q.start)) << ";goal=" << formatValue(ParamValue(q.goal));
  return os.str();
}

class BenchRunner {
 public:
  BenchRunner(const BenchSpec& spec, const PluginRegistry& registry, std::string out_dir,
              TrialFunction trial_fn)
      : spec_(spec), registry_(registry), out_dir_(std::move(out_dir)),
        trial_fn_(std::move(trial_fn)) {}

  BenchResult run();

 private:
  struct Worker {
    pid_t pid = -1;
    int fd = -1;
    int trial = 0;
    std::size_t next_config = 0;  ///< first configuration without a row yet
    std::string buffer;
    std::chrono::steady_clock::time_point last;
    bool timed_out = false;
  };

  void loadConfigs();
  std::int64_t sceneSeed(std::size_t c, int t) const;
  std::int64_t querySeed(std::size_t c, int t) const;
  Configuration trialConfig(std::size_t c, int t) const;
  std::shared_ptr<const CachedScene> sceneFor(const Configuration& config);
  TrialRow runOne(std::size_t c, int t);
  [[noreturn]] void childMain(int t, std::size_t first_config, int fd);
  void spawn(int t, std::size_t first_config);
  void collect(Worker& w, bool eof);
  void finish(Worker& w);
  void progress(bool final);

  const BenchSpec& spec_;
  const PluginRegistry& registry_;
  std::string out_dir_;
  TrialFunction trial_fn_;
  std::vector<BenchConfig> configs_;
  std::vector<std::int64_t> base_scene_seed_, base_query_seed_;
  int trials_ = 1;
  std::map<std::string, std::shared_ptr<const CachedScene>> scenes_;
  /// Maps built once before the workers fork (scenes that do not change with the trial).
  std::map<std::size_t, PreparedScene> prebuilt_;
  std::vector<Worker> workers_;
  std::map<std::pair<int, std::size_t>, TrialRow> rows_;
  std::size_t total_runs_ = 0, errors_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_progress_;
  int last_progress_decile_ = -1;
};

void BenchRunner::loadConfigs() {
  if (spec_.configs.empty()) throw InputError("poiplan bench: give at least one configuration");
  std::map<std::string, int> seen;
  for (const auto& cs : spec_.configs) {
    std::vector<std::string> overrides = spec_.overrides;
    overrides.insert(overrides.end(), cs.overrides.begin(), cs.overrides.end());
    const Configuration config = loadConfiguration(cs.path, overrides, registry_);
    // Build each plugin once: its own cross-parameter checks fail here, before any trial.
    (void)buildComponents(config, registry_);
    BenchConfig bc;
    bc.path = cs.path;
    bc.overrides = cs.overrides;
    bc.yaml = config.toYaml();
    bc.label = fs::path(cs.path).stem().string();
    for (const auto& o : cs.overrides) {
      const ConfigOverride parsed = parseOverride(o);
      bc.label += "@" + parsed.path.back() + "=" + parsed.value;
    }
    if (int n = ++seen[bc.label]; n > 1) bc.label += "#" + std::to_string(n);
    base_scene_seed_.push_back(config.section("scene").getInt("seed"));
    base_query_seed_.push_back(config.section("query").getInt("seed"));
    if (configs_.empty()) {
      const QuerySection q = QuerySection::fromParams(config.section("query"));
      trials_ = spec_.trials.value_or(q.randomPairs() ? static_cast<int>(q.random_pairs) : 1);
    }
    configs_.push_back(std::move(bc));
  }
  if (trials_ < 1) throw InputError("--trials " + std::to_string(trials_) + ": give at least 1");
}

std::int64_t BenchRunner::sceneSeed(std::size_t c, int t) const {
  return base_scene_seed_[c] + (spec_.variation == TrialVariation::kSceneAndQuery ? t : 0);
}
std::int64_t BenchRunner::querySeed(std::size_t c, int t) const {
  return base_query_seed_[c] + (spec_.variation == TrialVariation::kNone ? 0 : t);
}

Configuration BenchRunner::trialConfig(std::size_t c, int t) const {
  return poiplan::experiments::parseConfiguration(configs_[c].yaml, configs_[c].label,
                              {"scene.seed=" + std::to_string(sceneSeed(c, t)),
                               "query.seed=" + std::to_string(querySeed(c, t))},
                              registry_);
}

std::shared_ptr<const CachedScene> BenchRunner::sceneFor(const Configuration& config) {
  const std::string key = sceneKey(config);
  if (auto it = scenes_.find(key); it != scenes_.end()) return it->second;
  auto cached = std::make_shared<CachedScene>();
  cached->scene = makeScene(config.section("scene"), config.section("query"));
  cached->truth = std::make_shared<GroundTruth>(cached->scene.points);
  scenes_[key] = cached;
  return cached;
}

TrialRow BenchRunner::runOne(std::size_t c, int t) {
  TrialRow row;
  try {
    const Configuration config = trialConfig(c, t);
    if (trial_fn_) {
      row = trial_fn_(TrialContext{config, configs_[c], t}, registry_);
    } else {
      std::optional<PreparedScene> prepared;
      if (auto it = prebuilt_.find(c); it != prebuilt_.end()) {
        prepared = std::move(it->second);  // this worker's copy, used once
        prebuilt_.erase(it);
      }
      const auto cached = prepared ? nullptr : sceneFor(config);
      const double cpu0 = processCpuMs();
      const Stopwatch sw;
      PlanRun run = prepared ? runPlan(config, registry_, std::move(*prepared), PlanInputs{})
                             : runPlan(config, registry_, cached->scene, cached->truth, PlanInputs{});
      row.values["trial_wall_ms"] = sw.elapsedMs();
      row.values["cpu_ms"] = processCpuMs() - cpu0;
      fillPlanValues(run, config.vehicle(), row);
      row.scene = run.prepared.scene.description;
      row.start = run.start.p;
      row.goal = run.goal.p;
      row.status = toString(run.result.status);
      row.message = run.result.message;
      if (t < spec_.pictures && !out_dir_.empty()) {
        drawTrialPictures((fs::path(out_dir_) / "pictures").string(),
                          safeFileName(configs_[c].label) + "_t" + std::to_string(t), run);
      }
    }
  } catch (const std::exception& e) {
    row.status = "error";
    row.message = e.what();
  }
  row.config = configs_[c].label;
  row.config_index = c;
  row.trial = t;
  row.scene_seed = sceneSeed(c, t);
  row.query_seed = querySeed(c, t);
  return row;
}

void writeAll(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the runner went away; nothing to tell it
    off += static_cast<std::size_t>(n);
  }
}

void BenchRunner::childMain(int t, std::size_t first_config, int fd) {
  // Keep plugin chatter out of the progress bar: into a log per trial, when there is a folder.
  if (!out_dir_.empty()) {
    const std::string log = (fs::path(out_dir_) / "logs" / ("trial_" + std::to_string(t) + ".log")).string();
    const int lf = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (lf >= 0) {
      ::dup2(lf, 1);
      ::dup2(lf, 2);
      ::close(lf);
    }
  }
  int code = 0;
  try {
    for (std::size_t c = first_config; c < configs_.size(); ++c) {
      const TrialRow row = runOne(c, t);
      writeAll(fd, bench_detail::rowToJsonLine(row) + "\n");
    }
  } catch (...) {
    code = 3;  // runOne catches std::exception; anything else is a worker failure
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::close(fd);
  // _exit: no static destructors or atexit handlers of the runner run twice.
  ::_exit(code);
}

void BenchRunner::spawn(int t, std::size_t first_config) {
  int p[2];
  if (::pipe(p) != 0) throw Error(std::string("poiplan bench: pipe: ") + std::strerror(errno));
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(p[0]);
    ::close(p[1]);
    throw Error(std::string("poiplan bench: fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(p[0]);
    for (const auto& w : workers_) ::close(w.fd);
    childMain(t, first_config, p[1]);
  }
  ::close(p[1]);
  Worker w;
  w.pid = pid;
  w.fd = p[0];
  w.trial = t;
  w.next_config = first_config;
  w.last = std::chrono::steady_clock::now();
  workers_.push_back(std::move(w));
}

void BenchRunner::collect(Worker& w, bool eof) {
  std::size_t pos;
  while ((pos = w.buffer.find('\n')) != std::string::npos) {
    const std::string line = w.buffer.substr(0, pos);
    w.buffer.erase(0, pos + 1);
    TrialRow row = bench_detail::rowFromJsonLine(line);
    w.next_config = row.config_index + 1;
    w.last = std::chrono::steady_clock::now();
    if (row.status == "error") ++errors_;
    rows_[{row.trial, row.config_index}] = std::move(row);
    progress(false);
  }
  if (eof) w.buffer.clear();
}

std::string describeExit(int status, bool timed_out, double timeout_s) {
  std::ostringstream os;
  if (timed_out) {
    os << "killed after the --timeout of " << timeout_s << " s";
  } else if (WIFSIGNALED(status)) {
    os << "worker process ended by signal " << WTERMSIG(status) << " (" << strsignal(WTERMSIG(status))
       << ")";
  } else if (WIFEXITED(status)) {
    os << "worker process exited with status " << WEXITSTATUS(status);
  } else {
    os << "worker process ended abnormally";
  }
  return os.str();
}

void BenchRunner::finish(Worker& w) {
  ::close(w.fd);
  int status = 0;
  while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (w.next_config < configs_.size()) {
    // The worker died inside configuration next_config: record it, go on with the others.
    TrialRow row;
    row.config = configs_[w.next_config].label;
    row.config_index = w.next_config;
    row.trial = w.trial;
    row.scene_seed = sceneSeed(w.next_config, w.trial);
    row.query_seed = querySeed(w.next_config, w.trial);
    row.status = "error";
    row.message = describeExit(status, w.timed_out, spec_.timeout_s) + " during " +
                  configs_[w.next_config].label + ", trial " + std::to_string(w.trial);
    ++errors_;
    rows_[{w.trial, w.next_config}] = std::move(row);
    progress(false);
    if (w.next_config + 1 < configs_.size()) spawn(w.trial, w.next_config + 1);
  }
  if (!out_dir_.empty()) {  // drop empty per-trial logs
    std::error_code ec;
    const fs::path log = fs::path(out_dir_) / "logs" / ("trial_" + std::to_string(w.trial) + ".log");
    if (fs::exists(log, ec) && fs::file_size(log, ec) == 0) fs::remove(log, ec);
  }
}

std::string clock(double s) {
  const long t = std::lround(std::max(0.0, s));
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

void BenchRunner::progress(bool final) {
  if (!spec_.progress) return;
  const auto now = std::chrono::steady_clock::now();
  const std::size_t done = rows_.size();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = done ? elapsed / static_cast<double>(done) *
                                static_cast<double>(total_runs_ - done)
                          : 0.0;
  const double frac = total_runs_ ? static_cast<double>(done) / static_cast<double>(total_runs_) : 1.0;
  const bool tty = ::isatty(2);
  if (!tty && !final) {
    // A log, not a terminal: one line per tenth of the run.
    const int decile = static_cast<int>(frac * 10.0);
    if (decile == last_progress_decile_) return;
    last_progress_decile_ = decile;
  } else if (tty && !final &&
             std::chrono::duration<double>(now - last_progress_).count() < 0.1 && done < total_runs_) {
    return;
  }
  last_progress_ = now;
  constexpr int kWidth = 28;
  const int filled = static_cast<int>(frac * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '=');
  if (filled < kWidth) bar += '>' + std::string(static_cast<std::size_t>(kWidth - filled - 1), ' ');
  char line[256];
  std::snprintf(line, sizeof line, "bench [%s] %zu/%zu runs (%3.0f%%), %zu failed, %s elapsed, ETA %s",
                bar.c_str(), done, total_runs_, 100.0 * frac, errors_, clock(elapsed).c_str(),
                done ? clock(eta).c_str() : "?");
  if (tty)
    std::cerr << '\r' << line << (final ? "\n" : "") << std::flush;
  else
    std::cerr << line << "\n" << std::flush;
}

BenchResult BenchRunner::run() {
  if (spec_.jobs < 1) throw InputError("--jobs " + std::to_string(spec_.jobs) + ": give at least 1");
  if (spec_.shard.count < 1 || spec_.shard.index < 1 || spec_.shard.index > spec_.shard.count)
    throw InputError("--shard: expected k/n with 1 <= k <= n");
  loadConfigs();
  std::vector<int> trials;
  for (int t = 0; t < trials_; ++t)
    if (spec_.shard.contains(t)) trials.push_back(t);
  total_runs_ = trials.size() * configs_.size();

  if (!out_dir_.empty()) {
    std::error_code ec;
    fs::create_directories(fs::path(out_dir_) / "logs", ec);
    if (ec) throw FileError("cannot create output folder '" + out_dir_ + "': " + ec.message());
  }
  // A scene that does not change with the trial is made once, here, and so is each
  // configuration's map over it: every worker gets a pristine copy through fork and only
  // plans (map_ms is then that one build, the same in every row).
  if (!trial_fn_ && spec_.variation != TrialVariation::kSceneAndQuery && !trials.empty()) {
    for (std::size_t c = 0; c < configs_.size(); ++c) {
      try {
        const Configuration config = trialConfig(c, trials.front());
        const auto cached = sceneFor(config);
        prebuilt_.emplace(c, prepareScene(config, registry_, cached->scene, cached->truth));
      } catch (const std::exception&) {
        // recorded per trial when the worker tries again
      }
    }
  }

  // Children must not inherit a SIGPIPE death if the runner closes early; the runner must
  // not die of one either.
  struct sigaction ignore{};
  ignore.sa_handler = SIG_IGN;
  struct sigaction old_pipe{};
  ::sigaction(SIGPIPE, &ignore, &old_pipe);

  start_ = last_progress_ = std::chrono::steady_clock::now();
  progress(false);
  std::size_t next = 0;
  while (next < trials.size() || !workers_.empty()) {
    while (workers_.size() < static_cast<std::size_t>(spec_.jobs) && next < trials.size())
      spawn(trials[next++], 0);
    std::vector<pollfd> fds;
    for (const auto& w : workers_) fds.push_back({w.fd, POLLIN, 0});
    const int r = ::poll(fds.data(), fds.size(), 200);
    if (r < 0 && errno != EINTR) throw Error(std::string("poiplan bench: poll: ") + std::strerror(errno));
    std::vector<std::size_t> ended;
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      Worker& w = workers_[i];
      if (r > 0 && (fds[i].revents & (POLLIN | POLLHUP | POLLERR))) {
        char buf[65536];
        const ssize_t n = ::read(w.fd, buf, sizeof buf);
        if (n > 0) {
          w.buffer.append(buf, static_cast<std::size_t>(n));
          collect(w, false);
        } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
          collect(w, true);
          ended.push_back(i);
          continue;
        }
      }
      if (spec_.timeout_s > 0 && !w.timed_out &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - w.last).count() >
              spec_.timeout_s) {
        w.timed_out = true;
        ::kill(w.pid, SIGKILL);
      }
    }
    // finish() may spawn a worker for the rest of a trial: take the ended ones out first.
    std::vector<Worker> done;
    for (auto it = ended.rbegin(); it != ended.rend(); ++it) {
      done.push_back(std::move(workers_[*it]));
      workers_.erase(workers_.begin() + static_cast<std::ptrdiff_t>(*it));
    }
    for (auto& w : done) finish(w);
  }
  ::sigaction(SIGPIPE, &old_pipe, nullptr);
  progress(true);

  BenchResult result;
  result.name = spec_.name;
  if (result.name.empty())
    result.name = out_dir_.empty() ? "poiplan_bench" : fs::path(out_dir_).lexically_normal().filename().string();
  if (result.name.empty() || result.name == ".") result.name = "poiplan_bench";
  result.configs = configs_;
  result.trials = trials_;
  result.variation = spec_.variation;
  result.shards = {spec_.shard};
  result.sweep_keys = spec_.sweep_keys;
  result.jobs = spec_.jobs;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  result.started = bench_detail::localTimeIso();
  result.host = bench_detail::hostName();
  result.cpu = bench_detail::cpuModel();
  for (auto& [key, row] : rows_) result.rows.push_back(std::move(row));
  if (!out_dir_.empty()) {
    std::error_code ec;
    fs::remove(fs::path(out_dir_) / "logs", ec);  // only when empty
  }
  return result;
}

}  // namespace

// ------------------------------------------------------------ public API ---

const char* toString(TrialVariation v) {
  switch (v) {
    case TrialVariation::kSceneAndQuery: return "scene";
    case TrialVariation::kQuery: return "query";
    case TrialVariation::kNone: return "none";
  }
  return "?";
}

TrialVariation parseTrialVariation(const std::string& text) {
  if (text == "scene") return TrialVariation::kSceneAndQuery;
  if (text == "query") return TrialVariation::kQuery;
  if (text == "none") return TrialVariation::kNone;
  throw InputError("--vary '" + text +
                   "': expected scene (new scene and query per trial), query (the configured "
                   "scene, a new query per trial) or none (the same problem every trial)");
}

ShardSpec parseShard(const std::string& text) {
  ShardSpec s;
  char slash = 0;
  std::istringstream is(text);
  std::string rest;
  if (!(is >> s.index >> slash >> s.count) || slash != '/' || (is >> rest) || s.count < 1 ||
      s.index < 1 || s.index > s.count) {
    throw InputError("--shard '" + text + "': expected k/n with 1 <= k <= n, e.g. --shard 2/4");
  }
  return s;
}

BenchConfigSpec parseBenchConfigArgument(const std::string& text) {
  BenchConfigSpec spec;
  std::size_t at = text.find('@');
  spec.path = text.substr(0, at);
  if (trimmed(spec.path).empty())
    throw InputError("configuration '" + text + "': the file name is empty");
  while (at != std::string::npos) {
    const std::size_t next = text.find('@', at + 1);
    const std::string o = text.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1);
    if (o.find('=') == std::string::npos || o.front() == '=')
      throw InputError("configuration '" + text + "': '@" + o +
                       "' is not KEY=VALUE; write e.g. " + spec.path + "@optimizer.params.d_opt=1.5");
    spec.overrides.push_back(o);
    at = next;
  }
  return spec;
}

double TrialRow::value(const std::string& column) const {
  const auto it = values.find(column);
  return it == values.end() ? kNaN : it->second;
}

const std::vector<std::string>& benchIdentityColumns() {
  static const std::vector<std::string> cols = {
      "config", "trial", "scene_seed", "query_seed", "scene",  "start_x", "start_y",
      "start_z", "goal_x", "goal_y",   "goal_z",     "status", "message"};
  return cols;
}

const std::vector<std::string>& benchNumericColumns() {
  static const std::vector<std::string> cols = {
      // times [ms]: map = reset + insertObstacles; planning = search .. safety (PlanTiming)
      "map_ms", "search_ms", "fit_ms", "optimize_ms", "poi_ms", "safety_ms", "planning_ms",
      "total_ms", "trial_wall_ms", "cpu_ms",
      // the refinement loop
      "loops", "pois", "pois_search", "pois_optimization", "pois_beyond", "map_pois",
      "safety_retries",
      "used_search_fallback", "time_rescaled", "collision_free", "dynamics_ok", "collides",
      // the search trajectory
      "search_expanded_nodes", "search_generated_nodes", "search_cost", "search_path_length",
      "search_min_clearance", "search_mean_clearance", "search_accumulated_clearance",
      "search_poi_error",
      // the returned trajectory
      "path_length", "min_clearance", "mean_clearance", "accumulated_clearance", "max_speed",
      "max_acc", "max_jerk", "duration", "final_poi_error",
      // the map
      "map_occupied_voxels", "map_memory_mb"};
  return cols;
}

void fillPlanValues(PlanRun& run, const Vehicle& vehicle, TrialRow& row) {
  const PlanResult& r = run.result;
  auto& v = row.values;
  v["map_ms"] = run.prepared.map_ms;
  v["search_ms"] = r.timing.search_ms;
  v["fit_ms"] = r.timing.fit_ms;
  v["optimize_ms"] = r.timing.optimize_ms;
  v["poi_ms"] = r.timing.poi_ms;
  v["safety_ms"] = r.timing.safety_ms;
  v["planning_ms"] = r.timing.total_ms;
  v["total_ms"] = run.prepared.map_ms + r.timing.total_ms;
  v["loops"] = static_cast<double>(r.loops.size());
  v["pois"] = static_cast<double>(r.pois_from_search + r.pois_from_optimization);
  v["pois_search"] = static_cast<double>(r.pois_from_search);
  v["pois_optimization"] = static_cast<double>(r.pois_from_optimization);
  std::size_t beyond = r.pois_from_search_beyond;
  for (const auto& l : r.loops) beyond += l.new_pois_beyond;
  v["pois_beyond"] = static_cast<double>(beyond);
  v["safety_retries"] = r.safety_retries;
  v["used_search_fallback"] = r.used_search_fallback ? 1.0 : 0.0;
  v["time_rescaled"] = r.time_rescaled ? 1.0 : 0.0;
  v["collision_free"] = r.trajectory ? (r.safety.collision_free ? 1.0 : 0.0) : kNaN;
  v["dynamics_ok"] = run.metrics ? (run.metrics->dynamics_ok ? 1.0 : 0.0) : kNaN;
  // Against ground truth: the body sphere reaches an obstacle point.
  v["collides"] = run.metrics ? (run.metrics->min_clearance < vehicle.radius ? 1.0 : 0.0) : kNaN;
  v["search_expanded_nodes"] = static_cast<double>(r.search.expanded_nodes);
  v["search_generated_nodes"] = static_cast<double>(r.search.generated_nodes);
  v["search_cost"] = r.search.ok() ? r.search.cost : kNaN;
  putMetrics(run.search_metrics, "search_", row);
  putMetrics(run.metrics, "", row);

  Map& map = *run.prepared.map;
  const GroundTruth& truth = *run.prepared.truth;
  v["final_poi_error"] = r.trajectory ? meanDistanceError(map, truth, *r.trajectory) : kNaN;
  v["search_poi_error"] = kNaN;
  if (r.search.ok()) {
    if (PoiMemory* pois = map.pois()) {
      // The map as the search left it: only the search's POIs.
      pois->clearPois();
      pois->addPois(r.search.pois);
      v["search_poi_error"] = meanDistanceError(map, truth, r.search.trajectory);
      pois->clearPois();
      pois->addPois(r.pois);
    } else {
      v["search_poi_error"] = meanDistanceError(map, truth, r.search.trajectory);
    }
  }
  const MapStats ms = map.stats();
  v["map_pois"] = static_cast<double>(ms.pois);
  v["map_occupied_voxels"] = static_cast<double>(ms.occupied_voxels);
  v["map_memory_mb"] = static_cast<double>(ms.memory_bytes) / (1024.0 * 1024.0);
}

BenchResult runBench(const BenchSpec& spec, const PluginRegistry& registry,
                     const std::string& out_dir, const TrialFunction& trial_fn) {
  BenchRunner runner(spec, registry, out_dir, trial_fn);
  return runner.run();
}

ColumnStats BenchResult::stats(std::size_t config_index, const std::string& column) const {
  ColumnStats s;
  double sum = 0.0, sq = 0.0;
  for (const auto& row : rows) {
    if (row.config_index != config_index || !row.ok()) continue;
    const double x = row.value(column);
    if (!std::isfinite(x)) continue;
    if (s.n == 0) s.min = s.max = x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
    sum += x;
    sq += x * x;
    ++s.n;
  }
  if (s.n == 0) return s;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n > 1) {
    double acc = 0.0;  // two-pass for accuracy
    for (const auto& row : rows) {
      if (row.config_index != config_index || !row.ok()) continue;
      const double x = row.value(column);
      if (std::isfinite(x)) acc += (x - s.mean) * (x - s.mean);
    }
    s.std = std::sqrt(acc / static_cast<double>(s.n - 1));
  }
  (void)sq;
  return s;
}

std::vector<int> BenchResult::missingTrials() const {
  std::set<std::pair<int, std::size_t>> have;
  for (const auto& r : rows) have.insert({r.trial, r.config_index});
  std::vector<int> missing;
  for (int t = 0; t < trials; ++t) {
    bool covered = false;
    for (const auto& s : shards) covered = covered || s.contains(t);
    if (!covered) continue;
    for (std::size_t c = 0; c < configs.size(); ++c) {
      if (!have.count({t, c})) {
        missing.push_back(t);
        break;
      }
    }
  }
  return missing;
}

bool BenchResult::coversAllTrials() const {
  for (int t = 0; t < trials; ++t) {
    bool covered = false;
    for (const auto& s : shards) covered = covered || s.contains(t);
    if (!covered) return false;
  }
  return true;
}

}  // namespace poiplan::experiments
