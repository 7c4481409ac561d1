// Typed plugin parameters, declared once.
//
// A plugin declares each parameter with its type, default, unit, valid range
// and a one-line meaning in a ParamSchema. The same declaration validates the
// YAML configuration (config.hpp), prints `poiplan plugins --describe NAME`
// and fills the documentation. A ParamSet is a schema's resolved values:
// every declared key present, each of its declared type and inside its range.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "poiplan/types.hpp"

namespace poiplan {

enum class ParamType { kBool, kInt, kDouble, kString, kVec3 };
const char* toString(ParamType type);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, Vec3>;
/// Human-readable form of a value ("0.5", "true", "forest", "[1, 2, 3]").
std::string formatValue(const ParamValue& value);

/// The declaration of one parameter.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  ParamValue default_value;
  std::string unit;         ///< "m", "m/s", "" for none
  std::optional<double> min;  ///< inclusive lower bound for numbers (each component of a vec3)
  std::optional<double> max;  ///< inclusive upper bound
  std::vector<std::string> choices;  ///< allowed values of a string; empty = any
  std::string description;

  /// "[0, 5]", ">= 0", "one of: a, b" or "any".
  std::string rangeText() const;
};

/// An ordered list of parameter declarations with a fluent builder.
class ParamSchema {
 public:
  ParamSchema& addBool(std::string name, bool def, std::string description);
  ParamSchema& addInt(std::string name, std::int64_t def, std::optional<double> min,
                      std::optional<double> max, std::string unit, std::string description);
  ParamSchema& addDouble(std::string name, double def, std::optional<double> min,
                         std::optional<double> max, std::string unit, std::string description);
  ParamSchema& addString(std::string name, std::string def, std::vector<std::string> choices,
                         std::string description);
  ParamSchema& addVec3(std::string name, const Vec3& def, std::optional<double> min,
                       std::optional<double> max, std::string unit, std::string description);

  /// Adds a whole declaration (param_table.hpp builds them). @throw std::logic_error for a
  /// name declared twice or a default outside its own range (a bug in the plugin).
  ParamSchema& add(ParamSpec spec);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;
  std::vector<std::string> names() const;

  /// Checks `value` against `spec`'s type, range and choices; returns an
  /// explanation of what is wrong, or nothing when the value is valid.
  static std::optional<std::string> checkValue(const ParamSpec& spec, const ParamValue& value);

 private:
  std::vector<ParamSpec> specs_;
};

/// Resolved values of one schema. Getters throw ConfigError on a name the
/// schema does not declare or a type mismatch (a bug in the plugin, named).
class ParamSet {
 public:
  ParamSet() = default;
  /// Every declared parameter at its default.
  static ParamSet defaults(const ParamSchema& schema, std::string owner);

  void set(const std::string& name, ParamValue value);
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, ParamValue>& values() const { return values_; }
  /// Who these belong to, for messages: "map 'heuristic_map'".
  const std::string& owner() const { return owner_; }
  void setOwner(std::string owner) { owner_ = std::move(owner); }

  bool getBool(const std::string& name) const;
  std::int64_t getInt(const std::string& name) const;
  double getDouble(const std::string& name) const;  ///< accepts an int value too
  const std::string& getString(const std::string& name) const;
  Vec3 getVec3(const std::string& name) const;

 private:
  const ParamValue& at(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
  std::string owner_;
};

/// The closest candidate by edit distance, when it is close enough to be a likely typo.
std::optional<std::string> didYouMean(const std::string& word,
                                      const std::vector<std::string>& candidates);

}  // namespace poiplan
