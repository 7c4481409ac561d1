#include "poiplan/plugin_registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "poiplan/error.hpp"

#ifndef POIPLAN_INSTALL_PLUGIN_DIR
#error "POIPLAN_INSTALL_PLUGIN_DIR must be defined by the build"
#endif
#ifndef POIPLAN_PLUGIN_SUBDIR
#error "POIPLAN_PLUGIN_SUBDIR must be defined by the build"
#endif

namespace fs = std::filesystem;

namespace poiplan {

/// Owns one dlopen handle.
class LoadedLibrary {
 public:
  LoadedLibrary(void* handle, std::string path) : handle_(handle), path_(std::move(path)) {}
  ~LoadedLibrary() {
    if (handle_) dlclose(handle_);
  }
  LoadedLibrary(const LoadedLibrary&) = delete;
  LoadedLibrary& operator=(const LoadedLibrary&) = delete;
  const std::string& path() const { return path_; }

 private:
  void* handle_;
  std::string path_;
};

namespace {

// The host's own manifest, built by the same macro the plugins use.
const PoiplanPluginManifest kHostManifest = POIPLAN_MANIFEST_INITIALIZER(nullptr);

std::string compareManifest(const PoiplanPluginManifest& plugin) {
  if (plugin.magic != kHostManifest.magic) return "it is not a poiplan plugin (bad magic number)";
  if (plugin.interface_version != kHostManifest.interface_version) {
    return "plugin interface version " + std::to_string(plugin.interface_version) +
           " does not match the host's " + std::to_string(kHostManifest.interface_version) +
           "; rebuild the plugin against this poiplan";
  }
  struct Field {
    const char* name;
    std::uint32_t plugin, host;
  };
  const Field fields[] = {
      {"_GLIBCXX_USE_CXX11_ABI", plugin.cxx11_abi, kHostManifest.cxx11_abi},
      {"Eigen version", plugin.eigen_version, kHostManifest.eigen_version},
      {"sizeof(std::string)", plugin.sizeof_string, kHostManifest.sizeof_string},
      {"sizeof(ParamSet)", plugin.sizeof_param_set, kHostManifest.sizeof_param_set},
      {"sizeof(PluginDescriptor)", plugin.sizeof_descriptor, kHostManifest.sizeof_descriptor},
      {"sizeof(PluginContext)", plugin.sizeof_context, kHostManifest.sizeof_context},
      {"sizeof(Map)", plugin.sizeof_map, kHostManifest.sizeof_map},
      {"sizeof(Searcher)", plugin.sizeof_searcher, kHostManifest.sizeof_searcher},
      {"sizeof(Optimizer)", plugin.sizeof_optimizer, kHostManifest.sizeof_optimizer},
      {"sizeof(SearchResult)", plugin.sizeof_search_result, kHostManifest.sizeof_search_result},
      {"sizeof(OptimizeResult)", plugin.sizeof_optimize_result,
       kHostManifest.sizeof_optimize_result},
  };
  for (const auto& f : fields) {
    if (f.plugin != f.host) {
      return std::string(f.name) + " is " + std::to_string(f.plugin) + " in the plugin but " +
             std::to_string(f.host) + " in the host; rebuild the plugin against this poiplan" +
             " with the same compiler";
    }
  }
  // Sizes can agree while a virtual was added or a field moved: the headers' hash cannot.
  const std::string fp = plugin.interface_fingerprint ? plugin.interface_fingerprint : "none";
  if (fp == "none")
    return "it carries no interface fingerprint: it was not built with poiplan_add_plugin(); "
           "build it with find_package(poiplan) and poiplan_add_plugin() (docs/plugin-guide.md), "
           "which stamps the hash of the interface headers it is compiled against";
  if (fp != kHostManifest.interface_fingerprint) {
    return "interface fingerprint " + fp + " of the plugin does not match the host's " +
           kHostManifest.interface_fingerprint +
           ": it was compiled against other interface headers; rebuild it against this "
           "poiplan's installed headers with poiplan_add_plugin()";
  }
  return {};
}

std::vector<std::string> splitPath(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream is(s);
  while (std::getline(is, item, ':'))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// Folder of the shared object this function lives in (libpoiplan).
std::string frameworkLibraryDir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&frameworkLibraryDir), &info) == 0 || !info.dli_fname)
    return {};
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  return p.parent_path().string();
}

bool looksLikeSharedObject(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.size() > 3 &&
         (p.extension() == ".so" || name.find(".so.") != std::string::npos);
}

}  // namespace

std::vector<SearchDir> defaultSearchDirs(const std::vector<std::string>& extra_dirs) {
  std::vector<SearchDir> dirs;
  for (const auto& d : extra_dirs)
    for (const auto& part : splitPath(d)) dirs.push_back({part, "--plugin-path"});
  if (const char* env = std::getenv("POIPLAN_PLUGIN_PATH"))
    for (const auto& part : splitPath(env)) dirs.push_back({part, "POIPLAN_PLUGIN_PATH"});
  const std::string libdir = frameworkLibraryDir();
  if (!libdir.empty()) {
    dirs.push_back({(fs::path(libdir) / POIPLAN_PLUGIN_SUBDIR).string(), "next to libpoiplan"});
  }
  dirs.push_back({POIPLAN_INSTALL_PLUGIN_DIR, "install prefix"});
  // Remove duplicates (same canonical folder), keeping the first.
  std::vector<SearchDir> unique;
  std::vector<std::string> seen;
  for (auto& d : dirs) {
    std::error_code ec;
    std::string key = fs::weakly_canonical(fs::path(d.path), ec).string();
    if (ec) key = d.path;
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
    seen.push_back(key);
    unique.push_back(std::move(d));
  }
  return unique;
}

struct PluginRegistry::Impl {
  std::vector<SearchDir> dirs;
  std::vector<PluginInfo> plugins;
  std::vector<RejectedLibrary> rejected;
  std::vector<RejectedLibrary> shadowed;
};

std::vector<PluginInfo> PluginRegistry::loadLibrary(const std::string& path) {
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    throw PluginError("cannot load '" + path + "': " + (err ? err : "unknown dlopen error"));
  }
  auto library = std::make_shared<const LoadedLibrary>(handle, path);
  dlerror();
  void* sym = dlsym(handle, POIPLAN_PLUGIN_ENTRY_SYMBOL);
  if (!sym) {
    throw PluginError("'" + path + "' has no entry point " POIPLAN_PLUGIN_ENTRY_SYMBOL
                      "(); it is not a poiplan plugin (declare it with POIPLAN_PLUGINS)");
  }
  const auto entry = reinterpret_cast<PoiplanPluginEntry>(sym);
  const PoiplanPluginManifest* manifest = entry();
  if (!manifest) throw PluginError("'" + path + "': its manifest is null");
  const std::string mismatch = compareManifest(*manifest);
  if (!mismatch.empty()) {
    throw PluginError("refusing plugin '" + path + "': " + mismatch + " (plugin built with " +
                      (manifest->built_with ? manifest->built_with : "?") + ")");
  }
  if (!manifest->describe) throw PluginError("'" + path + "': its manifest has no describe()");
  std::vector<PluginDescriptor> descriptors;
  try {
    manifest->describe(&descriptors);
  } catch (const std::exception& e) {
    throw PluginError("'" + path + "': describing its plugins failed: " + e.what());
  }
  std::vector<PluginInfo> out;
  for (auto& d : descriptors) {
    const bool has_factory = (d.kind == PluginKind::kMap && d.make_map) ||
                             (d.kind == PluginKind::kSearcher && d.make_searcher) ||
                             (d.kind == PluginKind::kOptimizer && d.make_optimizer);
    if (d.name.empty() || !has_factory) {
      throw PluginError("'" + path + "': plugin '" + d.name + "' has no name or no " +
                        toString(d.kind) + " factory");
    }
    PluginInfo info;
    info.library = library;
    info.descriptor = std::move(d);
    info.library_path = path;
    info.built_with = manifest->built_with ? manifest->built_with : "";
    out.push_back(std::move(info));
  }
  return out;
}

PluginRegistry::PluginRegistry(std::vector<SearchDir> dirs) : impl_(std::make_unique<Impl>()) {
  impl_->dirs = std::move(dirs);
  for (const auto& dir : impl_->dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir.path, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir.path, ec)) {
      if (entry.is_regular_file(ec) && looksLikeSharedObject(entry.path()))
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());  // deterministic order
    for (const auto& file : files) {
      try {
        for (auto& info : loadLibrary(file.string())) {
          const auto winner =
              std::find_if(impl_->plugins.begin(), impl_->plugins.end(), [&](const PluginInfo& p) {
                return p.descriptor.kind == info.descriptor.kind &&
                       p.descriptor.name == info.descriptor.name;
              });
          if (winner != impl_->plugins.end()) {  // an earlier folder wins; say so
            std::error_code same_ec;
            if (fs::equivalent(winner->library_path, file, same_ec)) continue;  // the same file
            impl_->shadowed.push_back(
                {file.string(), std::string(toString(info.descriptor.kind)) + " plugin '" +
                                    info.descriptor.name + "' in '" + file.string() +
                                    "' is hidden by the one of the same name in '" +
                                    winner->library_path +
                                    "', found first; remove one, or change the order of "
                                    "--plugin-path / POIPLAN_PLUGIN_PATH"});
            continue;
          }
          info.search_dir = dir.path;
          impl_->plugins.push_back(std::move(info));
        }
      } catch (const PluginError& e) {
        impl_->rejected.push_back({file.string(), e.what()});
      }
    }
  }
}

PluginRegistry::~PluginRegistry() = default;
PluginRegistry::PluginRegistry(PluginRegistry&&) noexcept = default;
PluginRegistry& PluginRegistry::operator=(PluginRegistry&&) noexcept = default;

const std::vector<PluginInfo>& PluginRegistry::plugins() const { return impl_->plugins; }
const std::vector<RejectedLibrary>& PluginRegistry::rejected() const { return impl_->rejected; }
const std::vector<RejectedLibrary>& PluginRegistry::shadowed() const { return impl_->shadowed; }
const std::vector<SearchDir>& PluginRegistry::searchDirs() const { return impl_->dirs; }

const PluginInfo& PluginRegistry::find(PluginKind kind, const std::string& name) const {
  std::vector<std::string> same_kind;
  for (const auto& p : impl_->plugins) {
    if (p.descriptor.kind != kind) continue;
    if (p.descriptor.name == name) return p;
    same_kind.push_back(p.descriptor.name);
  }
  std::ostringstream msg;
  msg << "no " << toString(kind) << " plugin named '" << name << "'";
  if (auto guess = didYouMean(name, same_kind)) msg << "; did you mean '" << *guess << "'?";
  for (const auto& p : impl_->plugins) {
    if (p.descriptor.name == name) {
      msg << " ('" << name << "' is a " << toString(p.descriptor.kind) << " plugin)";
      break;
    }
  }
  msg << "; " << toString(kind) << " plugins found: ";
  if (same_kind.empty()) msg << "none";
  for (std::size_t i = 0; i < same_kind.size(); ++i) msg << (i ? ", " : "") << same_kind[i];
  msg << "; folders searched: ";
  for (std::size_t i = 0; i < impl_->dirs.size(); ++i) {
    std::error_code ec;
    msg << (i ? ", " : "") << impl_->dirs[i].path << " (" << impl_->dirs[i].origin
        << (fs::is_directory(impl_->dirs[i].path, ec) ? "" : ", missing") << ")";
  }
  if (!impl_->rejected.empty()) msg << "; " << impl_->rejected.size() << " library(ies) refused";
  msg << "; add the plugin's folder with --plugin-path or POIPLAN_PLUGIN_PATH";
  throw PluginError(msg.str());
}

namespace {
template <class T, class Factory>
PluginPtr<T> make(const PluginInfo& info, const Factory& factory, const ParamSet& params,
                  const PluginContext& context) {
  std::unique_ptr<T> object;
  try {
    object = factory(params, context);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(toString(info.descriptor.kind)) + " plugin '" +
                      info.descriptor.name + "': " + e.what());
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError(std::string(toString(info.descriptor.kind)) + " plugin '" +
                      info.descriptor.name + "' failed to start: " + e.what());
  }
  if (!object) {
    throw PluginError(std::string(toString(info.descriptor.kind)) + " plugin '" +
                      info.descriptor.name + "' returned no object");
  }
  return PluginPtr<T>(object.release(), PluginDeleter<T>{info.library});
}
}  // namespace

PluginPtr<Map> PluginRegistry::makeMap(const std::string& name, const ParamSet& params,
                                       const PluginContext& context) const {
  const auto& info = find(PluginKind::kMap, name);
  return make<Map>(info, info.descriptor.make_map, params, context);
}
PluginPtr<Searcher> PluginRegistry::makeSearcher(const std::string& name, const ParamSet& params,
                                                 const PluginContext& context) const {
  const auto& info = find(PluginKind::kSearcher, name);
  return make<Searcher>(info, info.descriptor.make_searcher, params, context);
}
PluginPtr<Optimizer> PluginRegistry::makeOptimizer(const std::string& name, const ParamSet& params,
                                                   const PluginContext& context) const {
  const auto& info = find(PluginKind::kOptimizer, name);
  return make<Optimizer>(info, info.descriptor.make_optimizer, params, context);
}

}  // namespace poiplan
