// Logging for plugins (and any code on the core alone): one process-wide sink that the host
// sets, so that a plugin's messages reach the host's own logger without the plugin linking a
// logging library. The `poiplan` command forwards them to its own logger (with -v from
// kDebug); without a sink set, messages from kInfo up go to stderr as "level: source: text".
//
//   if (poiplan::log::enabled(poiplan::log::Level::kDebug))
//     poiplan::log::write(poiplan::log::Level::kDebug, "searcher 'my_searcher'", "expanded " + n);
//
// Not part of the plugin interface (POIPLAN_INTERFACE_HEADERS): these are functions of
// libpoiplan, which every plugin links.
#pragma once

#include <functional>
#include <string>

namespace poiplan::log {

enum class Level { kDebug, kInfo, kWarn, kError };
const char* toString(Level level);

/// Receives each message at or above the threshold: its level, its source (who speaks, e.g.
/// "searcher 'ompl'") and its text, one line without a newline.
using Sink = std::function<void(Level level, const std::string& source, const std::string& text)>;

/// Sets the sink (an empty one restores the default, stderr) and the threshold; returns the
/// previous sink. Thread-safe.
Sink setSink(Sink sink, Level threshold = Level::kInfo);
/// Messages below `threshold` are dropped before they reach the sink.
void setThreshold(Level threshold);
/// Whether a message at `level` would be written: test it before formatting an expensive one.
bool enabled(Level level);
/// Writes one message through the sink. Thread-safe: the sink is called under a lock.
void write(Level level, const std::string& source, const std::string& text);

inline void debug(const std::string& source, const std::string& text) {
  write(Level::kDebug, source, text);
}
inline void info(const std::string& source, const std::string& text) {
  write(Level::kInfo, source, text);
}
inline void warn(const std::string& source, const std::string& text) {
  write(Level::kWarn, source, text);
}
inline void error(const std::string& source, const std::string& text) {
  write(Level::kError, source, text);
}

}  // namespace poiplan::log
