// A configuration struct's parameters, each stated once.
//
// A ParamTable<Config> binds each schema entry to a member of Config: its name, range,
// unit and meaning are written in the table, its default is the member's value in a
// default-constructed Config. From that one statement the table derives
//   - the ParamSchema (what the YAML may say, `poiplan plugins --describe`, the docs),
//   - read(): the Config a resolved ParamSet stands for,
//   - check(): the same range and choice rules for a Config built in C++ (a test, a
//     library user), with the message the YAML path gives.
// A Config's own validate() keeps only the rules that join parameters (a < b).
//
//   struct Gains { double kp = 2.0; int steps = 4; bool fast = false; };
//   ParamTable<Gains> t;
//   t.number("kp", &Gains::kp, 0.0, 100.0, "1/s", "proportional gain")
//    .integer("steps", &Gains::steps, 1, 8, "", "sub-steps per control period")
//    .flag("fast", &Gains::fast, "skip the second pass");
//   ParamSchema s = t.schema();           // defaults 2.0, 4, false
//   Gains g = t.read(params);             // every member from the YAML's values
//   t.check(g, "controller 'pd'");        // @throw ConfigError naming key, value and range
//
// Tables nest (include()), so shared groups (the search budget, the occupancy model) are
// stated once and used by every plugin that has them. Header only: a plugin instantiates it,
// nothing crosses the plugin boundary but the ParamSchema and ParamSet of params.hpp.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "poiplan/error.hpp"
#include "poiplan/params.hpp"

namespace poiplan {

template <class Config>
class ParamTable {
 public:
  /// A real number [unit] in [min, max] (either bound may be nullopt).
  ParamTable& number(std::string name, double Config::*member, std::optional<double> min,
                     std::optional<double> max, std::string unit, std::string meaning) {
    return bindNumber(std::move(name), member, ParamType::kDouble, min, max, std::move(unit),
                      std::move(meaning));
  }
  /// An integer (int or std::int64_t member) in [min, max].
  template <class Int, class = std::enable_if_t<std::is_integral_v<Int> &&
                                                !std::is_same_v<Int, bool>>>
  ParamTable& integer(std::string name, Int Config::*member, std::optional<double> min,
                      std::optional<double> max, std::string unit, std::string meaning) {
    return bindNumber(std::move(name), member, ParamType::kInt, min, max, std::move(unit),
                      std::move(meaning));
  }
  ParamTable& flag(std::string name, bool Config::*member, std::string meaning) {
    ParamSpec spec = make(std::move(name), ParamType::kBool, std::move(meaning));
    return bind(std::move(spec), [member](const Config& c) { return ParamValue(c.*member); },
                [member](Config& c, const ParamValue& v) { c.*member = std::get<bool>(v); });
  }
  /// A string; `choices` empty: any text (parsed by the Config's validate()).
  ParamTable& text(std::string name, std::string Config::*member,
                   std::vector<std::string> choices, std::string meaning) {
    ParamSpec spec = make(std::move(name), ParamType::kString, std::move(meaning));
    spec.choices = std::move(choices);
    return bind(std::move(spec), [member](const Config& c) { return ParamValue(c.*member); },
                [member](Config& c, const ParamValue& v) {
                  c.*member = std::get<std::string>(v);
                });
  }
  /// An enumeration written as one of the given words in the YAML.
  template <class Enum>
  ParamTable& choice(std::string name, Enum Config::*member,
                     std::vector<std::pair<std::string, Enum>> words, std::string meaning) {
    ParamSpec spec = make(std::move(name), ParamType::kString, std::move(meaning));
    for (const auto& w : words) spec.choices.push_back(w.first);
    const std::string key = spec.name;
    return bind(
        std::move(spec),
        [member, words, key](const Config& c) {
          for (const auto& w : words)
            if (w.second == c.*member) return ParamValue(w.first);
          // A value no word names: the table and the enum disagree (a bug, named).
          throw std::logic_error("parameter '" + key + "': a value with no word in its table");
        },
        [member, words](Config& c, const ParamValue& v) {
          for (const auto& w : words)
            if (w.first == std::get<std::string>(v)) c.*member = w.second;
        });
  }
  /// Three numbers [unit], each in [min, max].
  ParamTable& vec3(std::string name, Vec3 Config::*member, std::optional<double> min,
                   std::optional<double> max, std::string unit, std::string meaning) {
    ParamSpec spec = make(std::move(name), ParamType::kVec3, std::move(meaning));
    spec.min = min;
    spec.max = max;
    spec.unit = std::move(unit);
    return bind(std::move(spec), [member](const Config& c) { return ParamValue(c.*member); },
                [member](Config& c, const ParamValue& v) { c.*member = std::get<Vec3>(v); });
  }
  /// A parameter whose YAML form is not the member's: `get` writes the member as the YAML would
  /// (e.g. "band" or "1.5" for a policy), `set` parses it back and throws ConfigError("is not
  /// allowed: ...") for a value the schema's type and choices let through but the member cannot
  /// take. check() runs the same parse on the member's written form.
  ParamTable& custom(ParamSpec spec, std::function<ParamValue(const Config&)> get,
                     std::function<void(Config&, const ParamValue&)> set) {
    return bind(std::move(spec), std::move(get), std::move(set));
  }
  /// Every entry of `sub`, bound to the member `part` (a group shared by several configs).
  template <class Part>
  ParamTable& include(Part Config::*part, const ParamTable<Part>& sub) {
    for (const auto& e : sub.entries()) {
      auto get = e.get;
      auto set = e.set;
      entries_.push_back({e.spec, [part, get](const Config& c) { return get(c.*part); },
                          [part, set](Config& c, const ParamValue& v) { set(c.*part, v); }});
    }
    return *this;
  }

  /// The declarations, with each default read from `defaults` (normally Config{}).
  ParamSchema schema(const Config& defaults = Config{}) const {
    ParamSchema s;
    appendTo(s, defaults);
    return s;
  }
  /// Adds the declarations to `schema` (after entries declared elsewhere).
  ParamSchema& appendTo(ParamSchema& schema, const Config& defaults = Config{}) const {
    for (const auto& e : entries_) {
      ParamSpec spec = e.spec;
      spec.default_value = e.get(defaults);
      schema.add(std::move(spec));
    }
    return schema;
  }
  /// The Config `params` stands for, starting from `base` (Config{}): every bound member
  /// set from its value. The values were checked against schema() when the configuration was
  /// resolved (config.hpp); check() repeats it for a ParamSet built by hand.
  Config read(const ParamSet& params, Config base = Config{}) const {
    for (const auto& e : entries_) {
      const auto it = params.values().find(e.spec.name);
      if (it == params.values().end())
        throw ConfigError(ownerOf(params) + ": no value for parameter '" + e.spec.name +
                          "' (the ParamSet was not resolved from this plugin's schema)");
      if (auto problem = problemWith(e, it->second, &base))
        throw ParamError(e.spec.name, ownerOf(params) + ": " + e.spec.name + " = " +
                                          formatValue(it->second) + " " + *problem);
    }
    return base;
  }
  /// Each bound member of `config` inside its declared range and choices.
  /// @throw ParamError "OWNER: NAME = VALUE is out of range: allowed [a, b] unit".
  void check(const Config& config, const std::string& owner) const {
    for (const auto& e : entries_) {
      const ParamValue v = e.get(config);
      Config copy = config;
      if (auto problem = problemWith(e, v, &copy))
        throw ParamError(e.spec.name,
                         owner + ": " + e.spec.name + " = " + formatValue(v) + " " + *problem);
    }
  }

  /// What is wrong with `value` for the parameter `name` (type, range, choices, or what a
  /// custom entry's parse says), or nothing; nothing for a name the table does not bind.
  std::optional<std::string> problem(const std::string& name, const ParamValue& value) const {
    for (const auto& e : entries_) {
      if (e.spec.name != name) continue;
      Config scratch{};
      return problemWith(e, value, &scratch);
    }
    return std::nullopt;
  }

  struct Entry {
    ParamSpec spec;  ///< everything but the default
    std::function<ParamValue(const Config&)> get;
    std::function<void(Config&, const ParamValue&)> set;
  };
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  /// What is wrong with `v` for entry `e` (its type, range, choices, or what its setter says
  /// while it stores `v` into `*into`), or nothing.
  static std::optional<std::string> problemWith(const Entry& e, const ParamValue& v, Config* into) {
    if (auto problem = ParamSchema::checkValue(e.spec, v)) return problem;
    try {
      e.set(*into, v);
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::nullopt;
  }
  static std::string ownerOf(const ParamSet& p) {
    return p.owner().empty() ? std::string("parameters") : p.owner();
  }
  static ParamSpec make(std::string name, ParamType type, std::string meaning) {
    ParamSpec spec;
    spec.name = std::move(name);
    spec.type = type;
    spec.description = std::move(meaning);
    return spec;
  }
  template <class T>
  ParamTable& bindNumber(std::string name, T Config::*member, ParamType type,
                         std::optional<double> min, std::optional<double> max, std::string unit,
                         std::string meaning) {
    ParamSpec spec = make(std::move(name), type, std::move(meaning));
    spec.min = min;
    spec.max = max;
    spec.unit = std::move(unit);
    return bind(
        std::move(spec),
        [member](const Config& c) {
          if constexpr (std::is_floating_point_v<T>)
            return ParamValue(static_cast<double>(c.*member));
          else
            return ParamValue(static_cast<std::int64_t>(c.*member));
        },
        [member](Config& c, const ParamValue& v) {
          if (const auto* i = std::get_if<std::int64_t>(&v))
            c.*member = static_cast<T>(*i);
          else
            c.*member = static_cast<T>(std::get<double>(v));
        });
  }
  ParamTable& bind(ParamSpec spec, std::function<ParamValue(const Config&)> get,
                   std::function<void(Config&, const ParamValue&)> set) {
    for (const auto& e : entries_)
      if (e.spec.name == spec.name)
        throw std::logic_error("parameter '" + spec.name + "' bound twice");
    entries_.push_back({std::move(spec), std::move(get), std::move(set)});
    return *this;
  }

  std::vector<Entry> entries_;
};

}  // namespace poiplan
