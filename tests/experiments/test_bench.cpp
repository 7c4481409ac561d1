// `poiplan bench` runner: pairing, --jobs independence, shards and merge,
// failure capture, output formats. Uses the test plugins (fast, deterministic);
// one test plans with the bundled ones.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "poiplan/experiments/bench.hpp"
#include "poiplan/error.hpp"
#include "png_summary.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::experiments;
namespace fs = std::filesystem;

namespace {

/// A small scene over the brute-force test map, random 4 m queries.
constexpr const char* kConfig = R"(scene: {generator: forest, density: low, size: [8, 8, 3], seed: 11}
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map: {plugin: test_map, params: {resolution: 0.2, d_map: 0.5}}
searcher: {plugin: test_line, params: {d_sear: 0.2}}
optimizer: {plugin: test_pass, params: {d_opt: 1.0}}
planner: {max_loops: 4, check_body: false, time_budget_ms: 0}
query: {random_pairs: 3, distance: 4.0, min_clearance: 0.4, seed: 5}
)";

class BenchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("poiplan_bench_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    writeConfig("a.yaml", kConfig);
    writeConfig("b.yaml", std::string(kConfig) + "");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string writeConfig(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  BenchSpec spec(int trials, int jobs = 1) const {
    BenchSpec s;
    s.configs = {{(dir_ / "a.yaml").string(), {}},
                 {(dir_ / "b.yaml").string(), {"optimizer.params.d_opt=1.5"}}};
    s.trials = trials;
    s.jobs = jobs;
    s.progress = false;
    return s;
  }

  fs::path dir_;
  std::unique_ptr<PluginRegistry> registry_ = test::testRegistry();
};

/// Rows without the columns that vary from run to run (times).
std::string deterministicPart(const BenchResult& r) {
  std::ostringstream os;
  for (const auto& row : r.rows) {
    os << row.config << '|' << row.trial << '|' << row.scene << '|' << row.scene_seed << '|'
       << row.query_seed << '|' << row.start.transpose() << '|' << row.goal.transpose() << '|'
       << row.status << '|' << row.message;
    for (const auto& c : benchNumericColumns()) {
      if (c.size() > 3 && c.compare(c.size() - 3, 3, "_ms") == 0) continue;
      os << '|' << c << '=' << row.value(c);
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace

TEST_F(BenchTest, TrialsArePairedAcrossConfigurations) {
  const BenchResult r = runBench(spec(3), *registry_);
  ASSERT_EQ(r.rows.size(), 6u);
  ASSERT_EQ(r.configs.size(), 2u);
  EXPECT_EQ(r.configs[0].label, "a");
  EXPECT_EQ(r.configs[1].label, "b@d_opt=1.5");
  for (int t = 0; t < 3; ++t) {
    const TrialRow& a = r.rows[2 * t];
    const TrialRow& b = r.rows[2 * t + 1];
    EXPECT_EQ(a.trial, t);
    EXPECT_EQ(b.trial, t);
    EXPECT_EQ(a.config_index, 0u);
    EXPECT_EQ(b.config_index, 1u);
    EXPECT_EQ(a.scene_seed, 11 + t);  // scene.seed + t
    EXPECT_EQ(a.query_seed, 5 + t);   // query.seed + t
    EXPECT_EQ(a.scene_seed, b.scene_seed);
    EXPECT_EQ(a.scene, b.scene);
    EXPECT_EQ(a.start, b.start) << "trial " << t;
    EXPECT_EQ(a.goal, b.goal) << "trial " << t;
    EXPECT_NE(a.status, "error") << a.message;
    EXPECT_NEAR((a.goal - a.start).norm(), 4.0, 1e-9);
  }
  EXPECT_NE(r.rows[0].start, r.rows[2].start);  // trials differ
}

TEST_F(BenchTest, VariationQueryKeepsTheSceneAndNoneRepeatsTheProblem) {
  BenchSpec s = spec(2);
  s.variation = TrialVariation::kQuery;
  const BenchResult q = runBench(s, *registry_);
  EXPECT_EQ(q.rows[0].scene_seed, q.rows[2].scene_seed);
  EXPECT_NE(q.rows[0].start, q.rows[2].start);
  s.variation = TrialVariation::kNone;
  const BenchResult n = runBench(s, *registry_);
  EXPECT_EQ(n.rows[0].start, n.rows[2].start);
  EXPECT_EQ(n.rows[0].value("path_length"), n.rows[2].value("path_length"));
}

TEST_F(BenchTest, ResultsDoNotDependOnJobs) {
  const BenchResult one = runBench(spec(4, 1), *registry_);
  const BenchResult two = runBench(spec(4, 2), *registry_);
  ASSERT_EQ(one.rows.size(), 8u);
  EXPECT_EQ(deterministicPart(one), deterministicPart(two));
}

TEST_F(BenchTest, ShardsMergeToTheUnshardedResult) {
  const BenchResult whole = runBench(spec(5), *registry_);
  std::vector<BenchResult> parts;
  for (int k = 1; k <= 3; ++k) {
    BenchSpec s = spec(5);
    s.shard = {k, 3};
    const std::string out = (dir_ / ("shard" + std::to_string(k))).string();
    const BenchResult part = runBench(s, *registry_, out);
    EXPECT_FALSE(part.coversAllTrials());
    for (const auto& row : part.rows) EXPECT_EQ(row.trial % 3, k - 1);
    writeBenchOutputs(out, part);
    parts.push_back(readBenchFolder(out));  // through the files, as --merge does
  }
  const BenchResult merged = mergeBenchResults(parts);
  EXPECT_TRUE(merged.coversAllTrials());
  EXPECT_TRUE(merged.missingTrials().empty());
  EXPECT_EQ(deterministicPart(merged), deterministicPart(whole));

  // A shard given twice, or a folder of another bench, is refused.
  EXPECT_THROW(mergeBenchResults({parts[0], parts[0]}), InputError);
  BenchResult other = parts[1];
  other.trials = 6;
  EXPECT_THROW(mergeBenchResults({parts[0], other}), InputError);
  // A missing shard is reported, not hidden.
  const BenchResult partial = mergeBenchResults({parts[0], parts[2]});
  EXPECT_FALSE(partial.coversAllTrials());
}

TEST_F(BenchTest, AFailingTrialIsRecordedAndTheRunGoesOn) {
  const TrialFunction fn = [](const TrialContext& ctx, const PluginRegistry&) -> TrialRow {
    if (ctx.trial == 1 && ctx.bench_config.label == "a") throw InputError("query blocked in trial 1");
    if (ctx.trial == 2 && ctx.bench_config.label == "a") ::kill(::getpid(), SIGKILL);  // a plugin that crashes its host
    if (ctx.trial == 3 && ctx.bench_config.label == "a") throw std::runtime_error("internal");
    TrialRow row;
    row.status = "success";
    row.values["path_length"] = ctx.trial;
    return row;
  };
  const BenchResult r = runBench(spec(4, 2), *registry_, "", fn);
  ASSERT_EQ(r.rows.size(), 8u);
  const auto row = [&](int t, std::size_t c) { return r.rows[2 * static_cast<std::size_t>(t) + c]; };
  EXPECT_EQ(row(0, 0).status, "success");
  EXPECT_EQ(row(1, 0).status, "error");
  EXPECT_EQ(row(1, 0).message, "query blocked in trial 1");
  EXPECT_EQ(row(2, 0).status, "error");
  EXPECT_NE(row(2, 0).message.find("signal"), std::string::npos) << row(2, 0).message;
  EXPECT_EQ(row(2, 1).status, "success");  // the rest of the crashed trial still ran
  EXPECT_EQ(row(3, 0).message, "internal");
  for (int t = 0; t < 4; ++t) EXPECT_EQ(row(t, 1).status, "success");
  // Statistics use the successful trials only.
  const ColumnStats s = r.stats(1, "path_length");
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 1.5);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_EQ(r.stats(0, "path_length").n, 1u);
  const std::string md = benchSummaryMarkdown(r);
  EXPECT_NE(md.find("1.50 ± 1.29"), std::string::npos) << md;
  EXPECT_NE(md.find("query blocked in trial 1"), std::string::npos) << md;
}

TEST_F(BenchTest, AHungTrialIsKilledAfterTheTimeout) {
  const TrialFunction fn = [](const TrialContext& ctx, const PluginRegistry&) -> TrialRow {
    // Hangs for good: only the timeout can end this trial (else ctest's own limit fails the
    // test), so the verdict does not depend on how long anything takes.
    if (ctx.trial == 0 && ctx.bench_config.label == "a")
      for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
    TrialRow row;
    row.status = "success";
    return row;
  };
  BenchSpec s = spec(1);
  // Long enough that the other trial, which returns at once, finishes on a busy machine too.
  s.timeout_s = 5.0;
  const BenchResult r = runBench(s, *registry_, "", fn);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].status, "error");
  EXPECT_NE(r.rows[0].message.find("timeout"), std::string::npos) << r.rows[0].message;
  EXPECT_EQ(r.rows[1].status, "success");
}

TEST_F(BenchTest, BadInputThrowsBeforeAnyTrial) {
  BenchSpec s = spec(2);
  s.overrides = {"map.params.d_mapp=0.3"};
  EXPECT_THROW(runBench(s, *registry_), ConfigError);
  s = spec(2);
  s.configs.push_back({(dir_ / "missing.yaml").string(), {}});
  EXPECT_THROW(runBench(s, *registry_), FileError);
  s = spec(2);
  s.jobs = 0;
  EXPECT_THROW(runBench(s, *registry_), InputError);
}

TEST_F(BenchTest, OutputFilesHaveTheDocumentedColumns) {
  const std::string out = (dir_ / "out").string();
  const BenchResult r = runBench(spec(2), *registry_, out);
  writeBenchOutputs(out, r);
  for (const char* f : {"bench.json", "trials.jsonl", "trials.csv", "summary.md", "summary.csv",
                        "ompl_benchmark.log"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  std::ifstream csv(fs::path(out) / "trials.csv");
  std::string header, line;
  std::getline(csv, header);
  for (const char* col : {"config", "trial", "scene_seed", "query_seed", "status", "message",
                          "map_ms", "search_ms", "optimize_ms", "planning_ms", "loops", "pois",
                          "pois_search", "pois_optimization", "path_length", "min_clearance",
                          "mean_clearance", "accumulated_clearance", "max_speed", "max_acc",
                          "search_min_clearance", "search_poi_error", "final_poi_error"})
    EXPECT_NE(("," + header + ",").find("," + std::string(col) + ","), std::string::npos) << col;
  // Fields outside quotes (the scene description has commas and is quoted).
  const auto fields = [](const std::string& l) {
    std::size_t n = 1;
    bool quoted = false;
    for (char ch : l) {
      if (ch == '"') quoted = !quoted;
      if (ch == ',' && !quoted) ++n;
    }
    return n;
  };
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(fields(line), fields(header)) << line;
    EXPECT_NE(line.find("\"forest (low)"), std::string::npos) << line;
  }
  EXPECT_EQ(rows, 4);
  std::ifstream summary(fs::path(out) / "summary.csv");
  std::getline(summary, header);
  EXPECT_NE(header.find("path_length_mean,path_length_std,path_length_n"), std::string::npos);
}

TEST_F(BenchTest, OmplLogFollowsTheOmplGrammar) {
  const BenchResult r = runBench(spec(3), *registry_);
  std::istringstream log(benchOmplLog(r));
  std::string line;
  const auto next = [&] {
    EXPECT_TRUE(static_cast<bool>(std::getline(log, line)));
    return line;
  };
  EXPECT_EQ(next().rfind("poiplan version ", 0), 0u);
  EXPECT_EQ(next().rfind("Experiment ", 0), 0u);
  EXPECT_EQ(line.find(' ', 11), std::string::npos) << "one word: " << line;
  EXPECT_EQ(next().rfind("Running on ", 0), 0u);
  EXPECT_EQ(next().rfind("Starting at ", 0), 0u);
  for (int block = 0; block < 2; ++block) {  // setup, cpu info
    EXPECT_EQ(next(), "<<<|");
    while (next() != "|>>>") {
    }
  }
  EXPECT_NE(next().find(" is the random seed"), std::string::npos);
  EXPECT_NE(next().find(" seconds per run"), std::string::npos);
  EXPECT_NE(next().find(" MB per run"), std::string::npos);
  EXPECT_EQ(next(), "3 runs per planner");
  EXPECT_NE(next().find(" seconds spent to collect the data"), std::string::npos);
  EXPECT_EQ(next(), "1 enum type");
  EXPECT_EQ(next().rfind("status|", 0), 0u);
  EXPECT_EQ(next(), "2 planners");
  for (const char* name : {"a", "b@d_opt=1.5"}) {
    EXPECT_EQ(next(), name);
    const int common = std::stoi(next());
    for (int i = 0; i < common; ++i) EXPECT_NE(next().find(" = "), std::string::npos) << line;
    const int props = std::stoi(next());
    EXPECT_NE(line.find(" properties for each run"), std::string::npos);
    for (int i = 0; i < props; ++i) {
      const std::string type = next().substr(line.rfind(' ') + 1);
      EXPECT_TRUE(type == "REAL" || type == "INTEGER" || type == "BOOLEAN" || type == "ENUM") << line;
    }
    EXPECT_EQ(next(), "3 runs");
    for (int i = 0; i < 3; ++i) {
      next();
      std::size_t fields = 0;
      for (std::size_t p = 0; (p = line.find("; ", p)) != std::string::npos; p += 2) ++fields;
      EXPECT_EQ(fields, static_cast<std::size_t>(props)) << line;
    }
    EXPECT_EQ(next(), ".");
  }
}

TEST(BenchParsing, ShardsAndConfigurationArguments) {
  EXPECT_EQ(parseShard("2/4").index, 2);
  EXPECT_EQ(parseShard("2/4").count, 4);
  EXPECT_TRUE(parseShard("2/4").contains(5));
  EXPECT_FALSE(parseShard("2/4").contains(4));
  for (const char* bad : {"0/4", "5/4", "2", "2/", "a/b", "2/4x", "-1/2"})
    EXPECT_THROW(parseShard(bad), InputError) << bad;
  const auto c = parseBenchConfigArgument("x.yaml@map.params.d_map=0.25@optimizer.params.d_opt=0.5");
  EXPECT_EQ(c.path, "x.yaml");
  ASSERT_EQ(c.overrides.size(), 2u);
  EXPECT_EQ(c.overrides[1], "optimizer.params.d_opt=0.5");
  EXPECT_THROW(parseBenchConfigArgument("@a=1"), InputError);
  EXPECT_THROW(parseBenchConfigArgument("x.yaml@d_map"), InputError);
  EXPECT_EQ(parseTrialVariation("query"), TrialVariation::kQuery);
  EXPECT_THROW(parseTrialVariation("seed"), InputError);
}

// The real pipeline: the paper's map, searcher and optimizer on a small forest.
TEST(BenchBundled, RealPlansFillEveryMeasure) {
  auto registry = test::bundledRegistry();
  bool have = false;
  for (const auto& p : registry->plugins()) have = have || p.descriptor.name == "heuristic_map";
  if (!have) GTEST_SKIP() << "bundled plugins not built";
  const fs::path dir = fs::temp_directory_path() / ("poiplan_bench_real_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "ours.yaml") << R"(scene: {generator: forest, density: high, size: [12, 12, 3], seed: 3}
map: {plugin: heuristic_map, params: {resolution: 0.1, d_map: 0.5}}
searcher: {plugin: hybrid_astar, params: {d_sear: 0.2, time_budget_ms: 0}}
optimizer: {plugin: nlopt_lbfgs, params: {d_opt: 1.0}}
planner: {time_budget_ms: 0}
query: {random_pairs: 3, distance: 8.0}
)";
  BenchSpec s;
  s.configs = {{(dir / "ours.yaml").string(), {}}};
  s.progress = false;
  s.pictures = 1;
  const BenchResult r = runBench(s, *registry, (dir / "out").string());
  ASSERT_EQ(r.rows.size(), 3u);
  int with_pois = 0;
  for (const auto& row : r.rows) {
    ASSERT_TRUE(row.ok()) << row.status << ": " << row.message;
    EXPECT_GE(row.value("loops"), 1.0);
    EXPECT_GT(row.value("min_clearance"), 0.15);
    EXPECT_GT(row.value("path_length"), 8.0);
    EXPECT_GE(row.value("search_min_clearance"), 0.0);
    EXPECT_GT(row.value("map_ms"), 0.0);
    EXPECT_GT(row.value("cpu_ms"), 0.0);
    EXPECT_EQ(row.value("pois"), row.value("pois_search") + row.value("pois_optimization"));
    if (row.value("pois_search") > 0) {
      // With POIs the map answers along the search path: its error is measured.
      ++with_pois;
      EXPECT_GE(row.value("search_poi_error"), 0.0);
      EXPECT_GE(row.value("final_poi_error"), 0.0);
    }
  }
  EXPECT_GT(with_pois, 0);
  for (const char* f : {"ours_t0_plan.png", "ours_t0_ed.png", "ours_t0_eg.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / "pictures" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "out" / "pictures" / "ours_t1_plan.png"));
  fs::remove_all(dir);
}

// Found by fuzzing `--merge`'s reader (tests/fuzz/corpus/bench_merge/regress-*): a lying count
// in bench.json or trials.jsonl was used as it came. trials 32147483648 wrapped through
// get<int>() and the coverage loop ran for billions of trials; shard count 0 divided by zero;
// config_index past the configurations indexed outside them in the summaries; loops = 1e9 made
// the figure allocate a bar per loop; a float beyond int cast with undefined behaviour. Each is
// now a FileError naming the file (and the line of trials.jsonl).
TEST_F(BenchTest, FuzzLyingCountsInABenchFolderAreRefused) {
  const auto manifest = [](const std::string& trials, const std::string& shard) {
    return R"({"format": 1, "name": "n", "trials": )" + trials +
           R"(, "variation": "scene", "shards": [)" + shard +
           R"(], "configs": [{"label": "a", "yaml": "x: 1\n"}]})";
  };
  const std::string row0 =
      R"({"config": "a", "config_index": 0, "trial": 0, "status": "success", "values": {"loops": 2}})";
  const auto message = [&](const std::string& bench_json, const std::string& rows) {
    const fs::path d = dir_ / "folder";
    fs::create_directories(d);
    std::ofstream(d / "bench.json") << bench_json;
    std::ofstream(d / "trials.jsonl") << rows;
    try {
      const BenchResult r = readBenchFolder(d.string());
      (void)r.coversAllTrials();
      return std::string("(no error)");
    } catch (const FileError& e) {
      return std::string(e.what());
    }
  };
  const std::string one = R"({"index": 1, "count": 1})";
  EXPECT_EQ(message(manifest("2", one), row0 + "\n"), "(no error)");
  EXPECT_NE(message(manifest("32147483648", one), "")
                .find("bench.json': trials = 32147483648 is not an integer in [1, 1000000]"),
            std::string::npos);
  EXPECT_NE(message(manifest("2.5", one), "").find("trials = 2.5 is not an integer"),
            std::string::npos);
  EXPECT_NE(message(manifest("2", R"({"index": 1, "count": 0})"), "")
                .find("count = 0 is not an integer in [1, 1000000]"),
            std::string::npos);
  EXPECT_NE(message(manifest("2", R"({"index": 3, "count": 2})"), "")
                .find("index = 3 is not an integer in [1, 2]"),
            std::string::npos);
  EXPECT_NE(message(manifest("2", one + ", " + one), "").find("lists shard 1/1 twice"),
            std::string::npos);
  std::string bad = row0;
  bad.replace(bad.find("\"config_index\": 0"), 17, "\"config_index\": 7");
  EXPECT_NE(message(manifest("2", one), row0 + "\n" + bad + "\n")
                .find("trials.jsonl':2: config_index 7 but bench.json lists 1"),
            std::string::npos);
  bad = row0;
  bad.replace(bad.find("\"trial\": 0"), 10, "\"trial\": 1e300");
  EXPECT_NE(
      message(manifest("2", one), bad).find("trials.jsonl':1: trial = 1e+300 is not an integer"),
      std::string::npos);
  bad = row0;
  bad.replace(bad.find("\"trial\": 0"), 10, "\"trial\": 5");
  EXPECT_NE(message(manifest("2", one), bad).find("trial 5 but the bench has 2"),
            std::string::npos);
  bad = row0;
  bad.replace(bad.find("\"loops\": 2"), 10, "\"loops\": 1e9");
  EXPECT_NE(message(manifest("2", one), bad)
                .find("loops = 1000000000.000000 is not a loop count in [0, 1000]"),
            std::string::npos);
  // A truncated trials.jsonl: the cut line is named.
  EXPECT_NE(message(manifest("2", one), row0 + "\n" + row0.substr(0, 40))
                .find("trials.jsonl':2: malformed bench row"),
            std::string::npos);
}
