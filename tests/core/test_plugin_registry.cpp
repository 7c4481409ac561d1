#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "poiplan/config.hpp"
#include "poiplan/error.hpp"
#include "poiplan/plugin_registry.hpp"
#include "test_support.hpp"

using namespace poiplan;

namespace {
std::string badPlugin(const std::string& name) {
  return std::string(POIPLAN_TEST_BAD_PLUGIN_DIR) + "/libpoiplan_" + name + ".so";
}
}  // namespace

TEST(PluginRegistry, LoadsTestPluginsAndMakesObjects) {
  auto registry = test::testRegistry();
  ASSERT_EQ(registry->plugins().size(), 3u);
  EXPECT_TRUE(registry->rejected().empty());
  const auto& info = registry->find(PluginKind::kMap, "test_map");
  EXPECT_EQ(info.descriptor.version, "0.0.1");
  EXPECT_NE(info.library_path.find("libpoiplan_test_components.so"), std::string::npos);

  auto params = ParamSet::defaults(info.descriptor.schema, "map");
  auto map = registry->makeMap("test_map", params, PluginContext{});
  map->reset(Box3(Vec3(-1, -1, -1), Vec3(1, 1, 1)));
  map->insertObstacles({Vec3(0.05, 0.05, 0.05)});
  EXPECT_EQ(map->occupancy(Vec3(0.05, 0.05, 0.05)), Occupancy::kOccupied);
  EXPECT_EQ(map->occupancy(Vec3(5, 0, 0)), Occupancy::kOutOfBounds);
  const auto d = map->distance(Vec3(0.55, 0.05, 0.05));
  EXPECT_TRUE(d.valid);
  EXPECT_NEAR(d.distance, 0.5, 1e-12);

  auto searcher = registry->makeSearcher(
      "test_line", ParamSet::defaults(registry->find(PluginKind::kSearcher, "test_line").descriptor.schema, "s"),
      PluginContext{});
  const auto r = searcher->search(*map, State{Vec3(-0.5, 0, 0)}, State{Vec3(0.5, 0.5, 0)}, Deadline());
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.trajectory.sample(r.trajectory.duration()).p.isApprox(Vec3(0.5, 0.5, 0)));
}

TEST(PluginRegistry, ObjectOutlivesRegistry) {
  PluginPtr<Map> map;
  {
    auto registry = test::testRegistry();
    const auto& info = registry->find(PluginKind::kMap, "test_map");
    map = registry->makeMap("test_map", ParamSet::defaults(info.descriptor.schema, "m"), {});
  }  // registry and its handles gone; the object keeps its library loaded
  map->reset(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  map->insertObstacles({Vec3(0.5, 0.5, 0.5)});
  EXPECT_EQ(map->occupancy(Vec3(0.5, 0.5, 0.5)), Occupancy::kOccupied);
  EXPECT_EQ(map->stats().occupied_voxels, 1u);
  map.reset();  // the virtual destructor runs in the still-loaded library
}

TEST(PluginRegistry, DescriptorCopyKeepsLibraryLoaded) {
  PluginInfo copy;
  {
    auto registry = test::testRegistry();
    copy = registry->find(PluginKind::kOptimizer, "test_pass");
  }
  auto opt = copy.descriptor.make_optimizer(ParamSet::defaults(copy.descriptor.schema, "o"), {});
  ASSERT_TRUE(opt);
}

TEST(PluginRegistry, RefusesWrongInterfaceVersion) {
  try {
    PluginRegistry::loadLibrary(badPlugin("test_bad_version"));
    FAIL() << "expected PluginError";
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("interface version 999 does not match the host's 8"), std::string::npos) << msg;
    EXPECT_NE(msg.find("rebuild the plugin"), std::string::npos) << msg;
  }
}

TEST(PluginRegistry, RefusesTypeSizeMismatchNamingBothSides) {
  try {
    PluginRegistry::loadLibrary(badPlugin("test_bad_size"));
    FAIL() << "expected PluginError";
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    const std::string expected = "sizeof(Map) is " + std::to_string(sizeof(Map) + 8) +
                                 " in the plugin but " + std::to_string(sizeof(Map)) + " in the host";
    EXPECT_NE(msg.find(expected), std::string::npos) << msg;
  }
}

TEST(PluginRegistry, RefusesOtherInterfaceHeadersByFingerprintNamingBoth) {
  try {
    PluginRegistry::loadLibrary(badPlugin("test_bad_fingerprint"));
    FAIL() << "expected PluginError";
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("interface fingerprint 0123456789abcdef of the plugin does not match the "
                       "host's "),
              std::string::npos)
        << msg;
    // The host's own value, 16 hex digits, is named too.
    const auto at = msg.find("host's ");
    ASSERT_NE(at, std::string::npos);
    const std::string host = msg.substr(at + 7, 16);
    EXPECT_EQ(host.find_first_not_of("0123456789abcdef"), std::string::npos) << host;
    EXPECT_NE(host, "0123456789abcdef");
  }
}

TEST(PluginRegistry, RefusesAPluginNotBuiltWithPoiplanAddPlugin) {
  try {
    PluginRegistry::loadLibrary(badPlugin("test_no_fingerprint"));
    FAIL() << "expected PluginError";
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("it was not built with poiplan_add_plugin()"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("other interface headers"), std::string::npos) << msg;
  }
}

TEST(PluginRegistry, RefusesLibraryWithoutEntry) {
  EXPECT_THROW(PluginRegistry::loadLibrary(badPlugin("test_no_entry")), PluginError);
  EXPECT_THROW(PluginRegistry::loadLibrary("/nonexistent/libx.so"), PluginError);
}

TEST(PluginRegistry, ScanRecordsRejectedAndKeepsGood) {
  PluginRegistry registry({{POIPLAN_TEST_BAD_PLUGIN_DIR, "bad"}, {POIPLAN_TEST_PLUGIN_DIR, "good"}});
  EXPECT_EQ(registry.plugins().size(), 3u);
  EXPECT_EQ(registry.rejected().size(), 5u);  // one per test_bad_* library
}

TEST(PluginRegistry, MissingPluginListsPathsAndFoundPlugins) {
  PluginRegistry registry({{POIPLAN_TEST_PLUGIN_DIR, "--plugin-path"}, {"/no/such/dir", "POIPLAN_PLUGIN_PATH"}});
  try {
    registry.find(PluginKind::kMap, "test_mpa");
    FAIL();
  } catch (const PluginError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("did you mean 'test_map'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("map plugins found: test_map"), std::string::npos) << msg;
    EXPECT_NE(msg.find(POIPLAN_TEST_PLUGIN_DIR), std::string::npos) << msg;
    EXPECT_NE(msg.find("/no/such/dir (POIPLAN_PLUGIN_PATH, missing)"), std::string::npos) << msg;
  }
  // A plugin of another kind is named as such.
  try {
    registry.find(PluginKind::kMap, "test_line");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("'test_line' is a searcher plugin"), std::string::npos);
  }
}

TEST(PluginRegistry, SearchOrderAndFirstWins) {
  ::setenv("POIPLAN_PLUGIN_PATH", "/env/a:/env/b", 1);
  const auto dirs = defaultSearchDirs({"/cli/x:/cli/y", "/env/a"});
  ::unsetenv("POIPLAN_PLUGIN_PATH");
  ASSERT_GE(dirs.size(), 5u);
  EXPECT_EQ(dirs[0].path, "/cli/x");
  EXPECT_EQ(dirs[1].path, "/cli/y");
  EXPECT_EQ(dirs[2].path, "/env/a");
  EXPECT_EQ(dirs[2].origin, "--plugin-path");  // duplicate from the environment dropped
  EXPECT_EQ(dirs[3].path, "/env/b");
  EXPECT_EQ(dirs[3].origin, "POIPLAN_PLUGIN_PATH");
  EXPECT_EQ(dirs[4].origin, "next to libpoiplan");
  EXPECT_EQ(dirs.back().origin, "install prefix");

  // The same folder twice: its plugins are listed once.
  PluginRegistry twice({{POIPLAN_TEST_PLUGIN_DIR, "a"}, {POIPLAN_TEST_PLUGIN_DIR, "b"}});
  EXPECT_EQ(twice.plugins().size(), 3u);
  EXPECT_TRUE(twice.shadowed().empty());
}

TEST(PluginRegistry, APluginHiddenByOneOfTheSameNameIsReportedNamingBoth) {
  // A copy of the test plugins' library in a second folder: the first folder wins, and each
  // hidden plugin is reported with both libraries.
  namespace fs = std::filesystem;
  const fs::path copy = fs::temp_directory_path() / "poiplan_shadow_test";
  fs::remove_all(copy);
  fs::create_directories(copy);
  std::string original;
  for (const auto& e : fs::directory_iterator(POIPLAN_TEST_PLUGIN_DIR))
    if (e.path().extension() == ".so") {
      fs::copy_file(e.path(), copy / e.path().filename());
      original = e.path().string();
    }
  ASSERT_FALSE(original.empty());
  PluginRegistry registry({{POIPLAN_TEST_PLUGIN_DIR, "first"}, {copy.string(), "second"}});
  EXPECT_EQ(registry.plugins().size(), 3u);
  for (const auto& p : registry.plugins()) EXPECT_EQ(fs::path(p.search_dir), fs::path(POIPLAN_TEST_PLUGIN_DIR));
  ASSERT_EQ(registry.shadowed().size(), 3u);
  for (const auto& h : registry.shadowed()) {
    EXPECT_NE(h.reason.find((copy / fs::path(original).filename()).string()), std::string::npos) << h.reason;
    EXPECT_NE(h.reason.find("is hidden by the one of the same name in '" + original + "'"),
              std::string::npos) << h.reason;
  }
  fs::remove_all(copy);
}
