// Shared objects whose manifests the loader must refuse. Which one is built
// is chosen by a compile definition: BAD_VERSION, BAD_SIZE, BAD_FINGERPRINT, NO_FINGERPRINT or
// NO_ENTRY.
#include <vector>

#include "poiplan/plugin.hpp"

#if defined(BAD_VERSION) || defined(BAD_SIZE) || defined(BAD_FINGERPRINT) || defined(NO_FINGERPRINT)
static void describeNothing(std::vector<poiplan::PluginDescriptor>* out) {
  // Must never run: the loader refuses the manifest first.
  out->clear();
  __builtin_trap();
}

extern "C" __attribute__((visibility("default"))) const PoiplanPluginManifest*
poiplan_plugin_manifest() {
  static PoiplanPluginManifest m = POIPLAN_MANIFEST_INITIALIZER(&describeNothing);
#if defined(BAD_VERSION)
  m.interface_version = 999;
#elif defined(BAD_SIZE)
  m.sizeof_map += 8;
#elif defined(NO_FINGERPRINT)
  // What plugin.hpp stamps when the build did not define it: a plain add_library().
  m.interface_fingerprint = "none";
#else
  // Every size as the host's, but built against other headers (a virtual added, say).
  m.interface_fingerprint = "0123456789abcdef";
#endif
  return &m;
}
#else
extern "C" __attribute__((visibility("default"))) int not_a_poiplan_plugin() { return 42; }
#endif
