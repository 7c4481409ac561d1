// Finding, checking and loading plugin shared objects.
//
// The registry scans an ordered list of folders for shared objects that
// export `poiplan_plugin_manifest`, checks each manifest against the host
// (plugin.hpp) and keeps every plugin it accepted. Objects it makes hold a
// reference to their library, so a library stays loaded while any object
// made from it lives, even after the registry itself is gone.
//
// Search order (first plugin of a name wins): the `--plugin-path` folders,
// then POIPLAN_PLUGIN_PATH (colon-separated), then the plugin folder next to
// libpoiplan (the build tree when running from it), then the install prefix.
// Thread safety: none; build and use from one thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "poiplan/plugin.hpp"

namespace poiplan {

class LoadedLibrary;  // an open dlopen handle, closed when the last reference goes

/// Deleter that keeps the object's library loaded until the object is gone.
template <class T>
struct PluginDeleter {
  std::shared_ptr<const LoadedLibrary> library;
  void operator()(T* object) const { delete object; }  // runs before `library` is released
};
template <class T>
using PluginPtr = std::unique_ptr<T, PluginDeleter<T>>;

/// A plugin that passed the checks.
struct PluginInfo {
  /// Declared first so it is released last: the descriptor's factories are code in the library.
  std::shared_ptr<const LoadedLibrary> library;
  PluginDescriptor descriptor;
  std::string library_path;
  std::string search_dir;
  std::string built_with;
};

/// A shared object that was looked at and refused, with the reason.
struct RejectedLibrary {
  std::string path;
  std::string reason;
};

/// Where to look, in order; each entry says where it came from.
struct SearchDir {
  std::string path;
  std::string origin;  ///< "--plugin-path", "POIPLAN_PLUGIN_PATH", "build tree", "install prefix"
};

/// The default search list: `extra_dirs` (from --plugin-path) first, then the environment,
/// the folder next to libpoiplan and the install prefix. Duplicates removed.
std::vector<SearchDir> defaultSearchDirs(const std::vector<std::string>& extra_dirs);

class PluginRegistry {
 public:
  /// Scans `dirs` now. Never throws for a bad library: it is recorded as rejected.
  explicit PluginRegistry(std::vector<SearchDir> dirs);
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;
  PluginRegistry(PluginRegistry&&) noexcept;
  PluginRegistry& operator=(PluginRegistry&&) noexcept;

  /// Loads a single library file and checks it. @throw PluginError with the reason it was refused.
  static std::vector<PluginInfo> loadLibrary(const std::string& path);

  const std::vector<PluginInfo>& plugins() const;
  const std::vector<RejectedLibrary>& rejected() const;
  /// Plugins not registered because one of the same kind and name was found first (an earlier
  /// folder, or an earlier library of the same folder); `reason` names both libraries.
  const std::vector<RejectedLibrary>& shadowed() const;
  const std::vector<SearchDir>& searchDirs() const;

  /// @throw PluginError naming every folder tried and every plugin found, with a did-you-mean.
  const PluginInfo& find(PluginKind kind, const std::string& name) const;

  /// Builds an object; `params` must be resolved against the plugin's schema.
  /// @throw PluginError / ConfigError (the plugin's own validation) naming the plugin.
  PluginPtr<Map> makeMap(const std::string& name, const ParamSet& params,
                         const PluginContext& context) const;
  PluginPtr<Searcher> makeSearcher(const std::string& name, const ParamSet& params,
                                   const PluginContext& context) const;
  PluginPtr<Optimizer> makeOptimizer(const std::string& name, const ParamSet& params,
                                     const PluginContext& context) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace poiplan
