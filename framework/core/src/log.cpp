#include "poiplan/log.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>
#include <utility>

namespace poiplan::log {
namespace {

struct State {
  std::mutex mutex;
  Sink sink;
  std::atomic<int> threshold{static_cast<int>(Level::kInfo)};
};

State& state() {
  static State s;  // constructed on first use, so plugins may log from their constructors
  return s;
}

}  // namespace

const char* toString(Level level) {
  switch (level) {
    case Level::kDebug: return "debug";
    case Level::kInfo: return "info";
    case Level::kWarn: return "warning";
    case Level::kError: return "error";
  }
  return "?";
}

Sink setSink(Sink sink, Level threshold) {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.threshold = static_cast<int>(threshold);
  return std::exchange(s.sink, std::move(sink));
}

void setThreshold(Level threshold) { state().threshold = static_cast<int>(threshold); }

bool enabled(Level level) { return static_cast<int>(level) >= state().threshold.load(); }

void write(Level level, const std::string& source, const std::string& text) {
  if (!enabled(level)) return;
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.sink) {
    s.sink(level, source, text);
  } else {
    std::fprintf(stderr, "%s: %s: %s\n", toString(level), source.c_str(), text.c_str());
  }
}

}  // namespace poiplan::log
