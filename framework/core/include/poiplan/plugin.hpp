// What a plugin shared object exports, and how to declare one.
//
// A plugin is one shared object with one extern "C" entry,
// `poiplan_plugin_manifest()`, returning a constant-initialised plain C
// struct. The loader reads and checks that struct (magic, interface
// version, the sizes of the C++ types that cross the boundary, the C++ ABI)
// before it calls anything that builds or touches a C++ object. Only then
// does it call `describe`, which fills the plugin's descriptors.
//
// Writing a plugin (see docs/plugin-guide.md):
//
//   class MyMap : public poiplan::Map { ... MyMap(const ParamSet&, const PluginContext&); };
//   poiplan::ParamSchema myMapSchema() { return poiplan::ParamSchema().addDouble(...); }
//   POIPLAN_PLUGINS(poiplan::makeMapPlugin<MyMap>("my_map", "1.0.0", "what it is", myMapSchema()))
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "poiplan/map.hpp"
#include "poiplan/optimizer.hpp"
#include "poiplan/params.hpp"
#include "poiplan/searcher.hpp"

/// Bump on any change to Map, Searcher, Optimizer, ParamSchema, ParamSet,
/// PluginContext, PluginDescriptor or the structs they pass.
#define POIPLAN_PLUGIN_INTERFACE_VERSION 8
/// Set by poiplan_add_plugin() (cmake/poiplanPlugin.cmake) from the headers the plugin is
/// compiled against; the loader refuses a plugin whose fingerprint is not the host's.
#ifndef POIPLAN_INTERFACE_FINGERPRINT
#define POIPLAN_INTERFACE_FINGERPRINT "none"
#endif
#define POIPLAN_PLUGIN_MAGIC 0x504f4950u /* "POIP" */
#define POIPLAN_PLUGIN_ENTRY_SYMBOL "poiplan_plugin_manifest"

namespace poiplan {

enum class PluginKind { kMap, kSearcher, kOptimizer };
const char* toString(PluginKind kind);

using MapFactory = std::function<std::unique_ptr<Map>(const ParamSet&, const PluginContext&)>;
using SearcherFactory =
    std::function<std::unique_ptr<Searcher>(const ParamSet&, const PluginContext&)>;
using OptimizerFactory =
    std::function<std::unique_ptr<Optimizer>(const ParamSet&, const PluginContext&)>;

/// One plugin: kind, name, version, parameter schema and a factory of its kind.
struct PluginDescriptor {
  PluginKind kind = PluginKind::kMap;
  std::string name;
  std::string version;
  std::string summary;
  ParamSchema schema;
  MapFactory make_map;            ///< set when kind == kMap
  SearcherFactory make_searcher;  ///< set when kind == kSearcher
  OptimizerFactory make_optimizer;///< set when kind == kOptimizer
};

template <class T>
PluginDescriptor makeMapPlugin(std::string name, std::string version, std::string summary,
                               ParamSchema schema) {
  PluginDescriptor d;
  d.kind = PluginKind::kMap;
  d.name = std::move(name);
  d.version = std::move(version);
  d.summary = std::move(summary);
  d.schema = std::move(schema);
  d.make_map = [](const ParamSet& p, const PluginContext& c) { return std::make_unique<T>(p, c); };
  return d;
}
template <class T>
PluginDescriptor makeSearcherPlugin(std::string name, std::string version, std::string summary,
                                    ParamSchema schema) {
  PluginDescriptor d;
  d.kind = PluginKind::kSearcher;
  d.name = std::move(name);
  d.version = std::move(version);
  d.summary = std::move(summary);
  d.schema = std::move(schema);
  d.make_searcher = [](const ParamSet& p, const PluginContext& c) {
    return std::make_unique<T>(p, c);
  };
  return d;
}
template <class T>
PluginDescriptor makeOptimizerPlugin(std::string name, std::string version, std::string summary,
                                     ParamSchema schema) {
  PluginDescriptor d;
  d.kind = PluginKind::kOptimizer;
  d.name = std::move(name);
  d.version = std::move(version);
  d.summary = std::move(summary);
  d.schema = std::move(schema);
  d.make_optimizer = [](const ParamSet& p, const PluginContext& c) {
    return std::make_unique<T>(p, c);
  };
  return d;
}

}  // namespace poiplan

extern "C" {

/// The plain-C manifest. Every field is readable without running C++ code of the plugin.
struct PoiplanPluginManifest {
  std::uint32_t magic;              ///< POIPLAN_PLUGIN_MAGIC
  std::uint32_t interface_version;  ///< POIPLAN_PLUGIN_INTERFACE_VERSION the plugin was built with
  std::uint32_t cxx11_abi;          ///< _GLIBCXX_USE_CXX11_ABI (std::string layout)
  std::uint32_t eigen_version;      ///< EIGEN_WORLD*10000 + MAJOR*100 + MINOR
  std::uint32_t sizeof_string;
  std::uint32_t sizeof_param_set;
  std::uint32_t sizeof_descriptor;
  std::uint32_t sizeof_context;
  std::uint32_t sizeof_map;
  std::uint32_t sizeof_searcher;
  std::uint32_t sizeof_optimizer;
  std::uint32_t sizeof_search_result;
  std::uint32_t sizeof_optimize_result;
  const char* built_with;           ///< "poiplan 0.1.0 / GCC 12.2.0", for messages
  /// Hash of the interface headers it was compiled against (POIPLAN_INTERFACE_FINGERPRINT).
  const char* interface_fingerprint;
  /// Fills the plugin's descriptors. Called only after every check passed.
  void (*describe)(std::vector<poiplan::PluginDescriptor>* out);
};
typedef const PoiplanPluginManifest* (*PoiplanPluginEntry)();
}

#define POIPLAN_DETAIL_STR2(x) #x
#define POIPLAN_DETAIL_STR(x) POIPLAN_DETAIL_STR2(x)

/// The manifest the host compares a plugin's against: the same macro on both sides.
#define POIPLAN_MANIFEST_INITIALIZER(describe_fn)                                           \
  {POIPLAN_PLUGIN_MAGIC,                                                                     \
   POIPLAN_PLUGIN_INTERFACE_VERSION,                                                         \
   static_cast<std::uint32_t>(_GLIBCXX_USE_CXX11_ABI),                                       \
   static_cast<std::uint32_t>(EIGEN_WORLD_VERSION * 10000 + EIGEN_MAJOR_VERSION * 100 +      \
                              EIGEN_MINOR_VERSION),                                          \
   sizeof(std::string),                                                                      \
   sizeof(::poiplan::ParamSet),                                                              \
   sizeof(::poiplan::PluginDescriptor),                                                      \
   sizeof(::poiplan::PluginContext),                                                         \
   sizeof(::poiplan::Map),                                                                   \
   sizeof(::poiplan::Searcher),                                                              \
   sizeof(::poiplan::Optimizer),                                                             \
   sizeof(::poiplan::SearchResult),                                                          \
   sizeof(::poiplan::OptimizeResult),                                                        \
   "poiplan interface " POIPLAN_DETAIL_STR(POIPLAN_PLUGIN_INTERFACE_VERSION) " / GCC " __VERSION__, \
   POIPLAN_INTERFACE_FINGERPRINT,                                                            \
   describe_fn}

/// Declares the plugins of this shared object. Use once per shared object.
#define POIPLAN_PLUGINS(...)                                                                \
  static void poiplanDescribePlugins(std::vector<::poiplan::PluginDescriptor>* out) {       \
    *out = std::vector<::poiplan::PluginDescriptor>{__VA_ARGS__};                            \
  }                                                                                          \
  extern "C" __attribute__((visibility("default"))) const PoiplanPluginManifest*            \
  poiplan_plugin_manifest() {                                                                \
    static const PoiplanPluginManifest manifest =                                            \
        POIPLAN_MANIFEST_INITIALIZER(&poiplanDescribePlugins);                               \
    return &manifest;                                                                        \
  }
