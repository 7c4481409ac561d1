// What the contract suites (tests/contracts) need to find the plugins they test, in the
// poiplan tree and installed with the package (share/poiplan/contracts), where a third party
// builds them with poiplan_add_contract_tests() (cmake/poiplanContracts.cmake).
//
// Which plugins a suite runs:
//   POIPLAN_CONTRACT_PLUGIN=<name>      run the suite on this one plugin only (of the suite's
//                                       kind); it must load, else every test fails saying why
//   POIPLAN_CONTRACT_PLUGIN_PATH=<dir>  where to look for it (':'-separated folders); unset:
//                                       the usual search (POIPLAN_PLUGIN_PATH, the install prefix)
//   POIPLAN_CONTRACT_PARAMS="k=v k=v"   parameter overrides for that plugin, separated by
//                                       white space ("[1, 2, 3]" may hold spaces)
// Without POIPLAN_CONTRACT_PLUGIN a suite runs over the bundled plugins of the build tree (in
// the poiplan tree, where POIPLAN_BUILD_PLUGIN_DIR is defined). poiplan_add_contract_tests()
// compiles the three settings in as defaults (POIPLAN_CONTRACT_DEFAULT_PLUGIN, ..._PLUGIN_PATH,
// ..._PARAMS), so that its executable tests the plugin it was built for without an environment;
// the environment variables still override them.
//
// Header-only and free of build-tree paths, so that it installs as it is.
#pragma once

#include <cxxabi.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <future>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "poiplan/error.hpp"
#include "poiplan/plugin_registry.hpp"

// The failure lines below use GoogleTest's ADD_FAILURE(); the suites include gtest first.
#ifndef ADD_FAILURE
#include <gtest/gtest.h>
#endif

namespace poiplan::contract {

/// The environment variable `name`, else `fallback` (a compiled-in default); unset when both
/// are empty.
inline std::optional<std::string> setting(const char* name, const char* fallback = "") {
  const char* v = std::getenv(name);
  if (v && *v) return std::string(v);
  if (fallback && *fallback) return std::string(fallback);
  return std::nullopt;
}

#ifndef POIPLAN_CONTRACT_DEFAULT_PLUGIN
#define POIPLAN_CONTRACT_DEFAULT_PLUGIN ""
#endif
#ifndef POIPLAN_CONTRACT_DEFAULT_PLUGIN_PATH
#define POIPLAN_CONTRACT_DEFAULT_PLUGIN_PATH ""
#endif
#ifndef POIPLAN_CONTRACT_DEFAULT_PARAMS
#define POIPLAN_CONTRACT_DEFAULT_PARAMS ""
#endif

/// The one plugin to test (POIPLAN_CONTRACT_PLUGIN), when a third party's plugin is tested.
inline std::optional<std::string> pluginUnderTest() {
  return setting("POIPLAN_CONTRACT_PLUGIN", POIPLAN_CONTRACT_DEFAULT_PLUGIN);
}

/// `bundled` in the poiplan tree; only POIPLAN_CONTRACT_PLUGIN when it is set.
inline std::vector<std::string> pluginsToTest(std::vector<std::string> bundled) {
  if (const auto one = pluginUnderTest()) return {*one};
  return bundled;
}

/// True when a suite may use the bundled plugins (the poiplan tree, no single plugin chosen):
/// plugin-specific expectations and the bundled-only quality tests run only then.
inline bool bundledRun() {
#ifdef POIPLAN_BUILD_PLUGIN_DIR
  return !pluginUnderTest();
#else
  return false;
#endif
}

/// `name` as a GoogleTest parameter name (letters, digits and '_'): a plugin's name in the
/// suites' test names, e.g. SearcherContract.EmptyMapGivesAStraightFeasibleTrajectory/my_searcher.
inline std::string testName(std::string name) {
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

/// The folders the suites load plugins from (see the header comment).
inline std::vector<SearchDir> contractSearchDirs() {
  if (const auto path =
          setting("POIPLAN_CONTRACT_PLUGIN_PATH", POIPLAN_CONTRACT_DEFAULT_PLUGIN_PATH)) {
    std::vector<SearchDir> dirs;
    std::stringstream in(*path);
    for (std::string dir; std::getline(in, dir, ':');)
      if (!dir.empty()) dirs.push_back({dir, "POIPLAN_CONTRACT_PLUGIN_PATH"});
    return dirs;
  }
#ifdef POIPLAN_BUILD_PLUGIN_DIR
  if (!pluginUnderTest()) return {{POIPLAN_BUILD_PLUGIN_DIR, "build tree"}};
#endif
  return defaultSearchDirs({});
}

inline std::unique_ptr<PluginRegistry> contractRegistry() {
  return std::make_unique<PluginRegistry>(contractSearchDirs());
}

/// Whether `registry` holds a plugin of `kind` named `name`.
inline bool hasPlugin(const PluginRegistry& registry, PluginKind kind, const std::string& name) {
  for (const auto& p : registry.plugins())
    if (p.descriptor.kind == kind && p.descriptor.name == name) return true;
  return false;
}

/// Why `name` is missing: the registry's own message (folders searched, did-you-mean) and
/// every library it refused (a wrong interface version or fingerprint), for a failing test.
inline std::string whyMissing(const PluginRegistry& registry, PluginKind kind,
                              const std::string& name) {
  std::string why;
  try {
    registry.find(kind, name);
  } catch (const std::exception& e) {
    why = e.what();
  }
  for (const auto& r : registry.rejected()) why += "\n  refused " + r.path + ": " + r.reason;
  return why;
}

/// Splits POIPLAN_CONTRACT_PARAMS at white space outside brackets.
inline std::vector<std::string> splitOverrides(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (const char c : text) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (depth <= 0 && (c == ' ' || c == '\t' || c == '\n')) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

/// `text` read as a value of `spec`'s type. @throw ConfigError naming the key and the type.
inline ParamValue parseOverride(const ParamSpec& spec, const std::string& text) {
  const auto bad = [&]() {
    return ConfigError("POIPLAN_CONTRACT_PARAMS: " + spec.name + " = '" + text + "' is not a " +
                       toString(spec.type));
  };
  try {
    std::size_t used = 0;
    switch (spec.type) {
      case ParamType::kBool:
        if (text == "true") return true;
        if (text == "false") return false;
        throw bad();
      case ParamType::kInt: {
        const long long v = std::stoll(text, &used);
        if (used != text.size()) throw bad();
        return static_cast<std::int64_t>(v);
      }
      case ParamType::kDouble: {
        const double v = std::stod(text, &used);
        if (used != text.size()) throw bad();
        return v;
      }
      case ParamType::kString:
        return text;
      case ParamType::kVec3: {
        std::string s = text;
        for (char& c : s)
          if (c == '[' || c == ']' || c == ',') c = ' ';
        std::istringstream in(s);
        Vec3 v;
        if (!(in >> v.x() >> v.y() >> v.z())) throw bad();
        std::string rest;
        if (in >> rest) throw bad();
        return v;
      }
    }
  } catch (const std::logic_error&) {  // std::stod / std::stoll
    throw bad();
  }
  throw bad();
}

/// Applies POIPLAN_CONTRACT_PARAMS to `params` (resolved against `schema`), after the suite's
/// own settings, so that a third party can adapt its plugin to the suite's scenes.
/// @throw ConfigError on an unknown key, a malformed value or one out of range.
inline void applyOverrides(const ParamSchema& schema, ParamSet* params) {
  const auto text = setting("POIPLAN_CONTRACT_PARAMS", POIPLAN_CONTRACT_DEFAULT_PARAMS);
  if (!text) return;
  for (const std::string& item : splitOverrides(*text)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("POIPLAN_CONTRACT_PARAMS: '" + item + "': expected KEY=VALUE");
    const std::string key = item.substr(0, eq);
    const ParamSpec* spec = schema.find(key);
    if (!spec) {
      std::string msg = "POIPLAN_CONTRACT_PARAMS: unknown key '" + key + "' for " + params->owner();
      if (const auto hint = didYouMean(key, schema.names()))
        msg += "; did you mean '" + *hint + "'";
      throw ConfigError(msg);
    }
    const ParamValue value = parseOverride(*spec, item.substr(eq + 1));
    if (const auto why = ParamSchema::checkValue(*spec, value))
      throw ConfigError("POIPLAN_CONTRACT_PARAMS: " + key + ": " + *why);
    params->set(key, value);
  }
}

/// Sets `key` when the plugin declares it (a suite's scene settings: resolution, d_map, ...).
inline void setIfDeclared(const ParamSchema& schema, ParamSet* params, const std::string& key,
                          ParamValue value) {
  if (schema.find(key)) params->set(key, std::move(value));
}

// --- breaches: one line naming the plugin and the rule ------------------------------------

/// The rule that nothing escapes a call into a plugin (the host's own rule, plugin_contracts.hpp).
inline constexpr const char* kNoThrowRule =
    "no exception escapes a call into the plugin (report failure in the result)";
/// The rule the hang guard enforces (hangGuard()).
inline constexpr const char* kReturnsRule = "a call into the plugin returns";

/// One failure line: `who` (e.g. "searcher 'my_searcher'") broke `rule`, and how.
inline std::string breach(const std::string& who, const std::string& rule,
                          const std::string& how = "") {
  return who + " broke the rule \"" + rule + "\"" + (how.empty() ? "" : ": " + how);
}

/// `v` with at most `decimals` decimals and no trailing zeros ("5004.6", "20"), for messages.
inline std::string rounded(double v, int decimals = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s == "-0" ? "0" : s;
}

/// The demangled name of a type, e.g. "int", "std::runtime_error".
inline std::string typeName(const std::type_info& type) {
  int status = 0;
  char* name = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
  std::string out = status == 0 && name ? name : type.name();
  std::free(name);
  return out;
}

/// What the exception being handled is, for a failure line; call it in a catch block:
/// "std::runtime_error: <what>", or "a non-standard exception (int), not derived from
/// std::exception".
inline std::string describeCurrentException() {
  try {
    throw;
  } catch (const std::exception& e) {
    return typeName(typeid(e)) + ": \"" + e.what() + "\"";
  } catch (...) {
    const std::type_info* type = abi::__cxa_current_exception_type();
    return std::string("a non-standard exception (") +
           (type ? typeName(*type) : "of unknown type") + "), not derived from std::exception";
  }
}

/// One failure line per broken rule, not one per sample: counts the samples that break the
/// rule and reports how many, with the first, when it goes out of scope (a start 0.5 m off
/// used to print the same line for each of 360 samples). `rule` is the line's start, usually
/// breach(who, rule).
class RuleTally {
 public:
  explicit RuleTally(std::string rule) : rule_(std::move(rule)) {}
  RuleTally(const RuleTally&) = delete;
  RuleTally& operator=(const RuleTally&) = delete;
  /// `describe()` names the sample; called only for the first that breaks the rule.
  template <class Describe>
  void check(bool ok, Describe describe) {
    if (!ok && broken_++ == 0) first_ = describe();
  }
  std::size_t broken() const { return broken_; }
  ~RuleTally() {
    if (broken_ > 0)
      ADD_FAILURE() << rule_ << ": broken at " << broken_ << " sample(s); the first: " << first_;
  }

 private:
  std::string rule_;
  std::size_t broken_ = 0;
  std::string first_;
};

/// Thrown by the suites' wrappers of a plugin call once its breach is reported: guarded() ends
/// the test without another line. Not a std::exception, so that nothing else catches it.
struct Reported {};

/// Runs a test's `body`: an exception that escapes it (from a call into the plugin, or from
/// making it) is one failure line naming `who`, the rule and what was thrown, instead of
/// GoogleTest's "Unknown C++ exception thrown in the test body".
template <class Body>
void guarded(const std::string& who, Body&& body) {
  try {
    body();
  } catch (const Reported&) {
  } catch (...) {
    ADD_FAILURE() << breach(who, kNoThrowRule,
                            "a call into it threw " + describeCurrentException());
  }
}

/// How long a call into a plugin may take before the suite gives up on it: 20 s, or
/// POIPLAN_CONTRACT_HANG_GUARD_S. A guard against a hang only, never a verdict on speed: the
/// suites' scenes take milliseconds, and their deadline rules count polls, not time.
inline std::chrono::milliseconds hangGuard() {
  const auto text = setting("POIPLAN_CONTRACT_HANG_GUARD_S", "20");
  const double s = std::strtod(text->c_str(), nullptr);
  return std::chrono::milliseconds(static_cast<long long>(1000.0 * (s > 0.0 ? s : 20.0)));
}

/// `call()` (one call into the plugin, named `what`, e.g. "search()") on a thread of its own:
/// - what it throws is one failure line (kNoThrowRule), then Reported ends the test;
/// - if it has not returned after hangGuard(), one failure line (kReturnsRule) and the process
///   ends with status 1, since the call still runs and nothing else can be checked (ctest runs
///   each check in a process of its own).
template <class Call>
auto withinGuard(const std::string& who, const std::string& what, Call&& call) -> decltype(call()) {
  auto pending = std::async(std::launch::async, std::forward<Call>(call));
  const auto guard = hangGuard();
  if (pending.wait_for(guard) != std::future_status::ready) {
    ADD_FAILURE() << breach(who, kReturnsRule,
                            what + " did not return within " + rounded(guard.count() / 1000.0, 1) +
                                " s (the suite's hang guard; the scenes take milliseconds): it "
                                "ignores its deadline or hangs");
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(1);
  }
  try {
    return pending.get();
  } catch (...) {
    ADD_FAILURE() << breach(who, kNoThrowRule, what + " threw " + describeCurrentException());
    throw Reported{};
  }
}

}  // namespace poiplan::contract
