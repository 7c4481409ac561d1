#include "poiplan/params.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "poiplan/error.hpp"

namespace poiplan {

const char* toString(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kVec3: return "vec3";
  }
  return "?";
}

namespace {
std::string formatNumber(double x) {
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}
}  // namespace

std::string formatValue(const ParamValue& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return formatNumber(d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const Vec3& v) const {
      return "[" + formatNumber(v.x()) + ", " + formatNumber(v.y()) + ", " + formatNumber(v.z()) +
             "]";
    }
  };
  return std::visit(Visitor{}, value);
}

std::string ParamSpec::rangeText() const {
  if (!choices.empty()) {
    std::string s = "one of: ";
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
    return s;
  }
  if (min && max) return "[" + formatNumber(*min) + ", " + formatNumber(*max) + "]";
  if (min) return ">= " + formatNumber(*min);
  if (max) return "<= " + formatNumber(*max);
  return "any";
}

ParamSchema& ParamSchema::add(ParamSpec spec) {
  if (find(spec.name)) throw std::logic_error("parameter '" + spec.name + "' declared twice");
  if (auto problem = checkValue(spec, spec.default_value)) {
    throw std::logic_error("default of parameter '" + spec.name + "' is invalid: " + *problem);
  }
  specs_.push_back(std::move(spec));
  return *this;
}

namespace {
ParamSpec makeSpec(std::string name, ParamType type, ParamValue def, std::optional<double> min,
                   std::optional<double> max, std::string unit, std::string description) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = type;
  s.default_value = std::move(def);
  s.min = min;
  s.max = max;
  s.unit = std::move(unit);
  s.description = std::move(description);
  return s;
}
}  // namespace

ParamSchema& ParamSchema::addBool(std::string name, bool def, std::string description) {
  return add(makeSpec(std::move(name), ParamType::kBool, def, std::nullopt, std::nullopt, "",
                      std::move(description)));
}

ParamSchema& ParamSchema::addInt(std::string name, std::int64_t def, std::optional<double> min,
                                 std::optional<double> max, std::string unit,
                                 std::string description) {
  return add(makeSpec(std::move(name), ParamType::kInt, def, min, max, std::move(unit),
                      std::move(description)));
}

ParamSchema& ParamSchema::addDouble(std::string name, double def, std::optional<double> min,
                                    std::optional<double> max, std::string unit,
                                    std::string description) {
  return add(makeSpec(std::move(name), ParamType::kDouble, def, min, max, std::move(unit),
                      std::move(description)));
}

ParamSchema& ParamSchema::addString(std::string name, std::string def,
                                    std::vector<std::string> choices, std::string description) {
  ParamSpec s = makeSpec(std::move(name), ParamType::kString, std::move(def), std::nullopt,
                         std::nullopt, "", std::move(description));
  s.choices = std::move(choices);
  return add(std::move(s));
}

ParamSchema& ParamSchema::addVec3(std::string name, const Vec3& def, std::optional<double> min,
                                  std::optional<double> max, std::string unit,
                                  std::string description) {
  return add(makeSpec(std::move(name), ParamType::kVec3, def, min, max, std::move(unit),
                      std::move(description)));
}

const ParamSpec* ParamSchema::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> ParamSchema::names() const {
  std::vector<std::string> out;
  for (const auto& s : specs_) out.push_back(s.name);
  return out;
}

std::optional<std::string> ParamSchema::checkValue(const ParamSpec& spec, const ParamValue& value) {
  const auto inRange = [&](double x) -> std::optional<std::string> {
    if (!std::isfinite(x)) return std::string("must be a finite number");
    if ((spec.min && x < *spec.min) || (spec.max && x > *spec.max)) {
      return "is out of range: allowed " + spec.rangeText() +
             (spec.unit.empty() ? std::string() : " " + spec.unit);
    }
    return std::nullopt;
  };
  switch (spec.type) {
    case ParamType::kBool:
      if (!std::holds_alternative<bool>(value)) return std::string("must be true or false");
      return std::nullopt;
    case ParamType::kInt:
      if (!std::holds_alternative<std::int64_t>(value)) return std::string("must be an integer");
      return inRange(static_cast<double>(std::get<std::int64_t>(value)));
    case ParamType::kDouble:
      if (std::holds_alternative<std::int64_t>(value))
        return inRange(static_cast<double>(std::get<std::int64_t>(value)));
      if (!std::holds_alternative<double>(value)) return std::string("must be a number");
      return inRange(std::get<double>(value));
    case ParamType::kString: {
      if (!std::holds_alternative<std::string>(value)) return std::string("must be a string");
      const auto& s = std::get<std::string>(value);
      if (!spec.choices.empty() &&
          std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
        std::string msg = "is not allowed: " + spec.rangeText();
        if (auto guess = didYouMean(s, spec.choices)) msg += "; did you mean '" + *guess + "'?";
        return msg;
      }
      return std::nullopt;
    }
    case ParamType::kVec3: {
      if (!std::holds_alternative<Vec3>(value)) return std::string("must be a list of 3 numbers");
      const Vec3& v = std::get<Vec3>(value);
      for (int i = 0; i < 3; ++i)
        if (auto problem = inRange(v[i])) return "component " + std::to_string(i) + " " + *problem;
      return std::nullopt;
    }
  }
  return std::string("has an unknown type");
}

ParamSet ParamSet::defaults(const ParamSchema& schema, std::string owner) {
  ParamSet p;
  p.owner_ = std::move(owner);
  for (const auto& s : schema.specs()) {
    ParamValue v = s.default_value;
    if (s.type == ParamType::kDouble && std::holds_alternative<std::int64_t>(v))
      v = static_cast<double>(std::get<std::int64_t>(v));
    p.values_[s.name] = v;
  }
  return p;
}

void ParamSet::set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }

const ParamValue& ParamSet::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    throw ConfigError((owner_.empty() ? std::string("parameters") : owner_) +
                      ": no parameter named '" + name + "' was declared (a bug in the plugin)");
  }
  return it->second;
}

namespace {
[[noreturn]] void wrongType(const std::string& owner, const std::string& name, const char* want) {
  throw ConfigError(owner + ": parameter '" + name + "' is not of type " + want +
                    " (a bug in the plugin's schema)");
}
}  // namespace

bool ParamSet::getBool(const std::string& name) const {
  const auto& v = at(name);
  if (auto b = std::get_if<bool>(&v)) return *b;
  wrongType(owner_, name, "bool");
}
std::int64_t ParamSet::getInt(const std::string& name) const {
  const auto& v = at(name);
  if (auto i = std::get_if<std::int64_t>(&v)) return *i;
  wrongType(owner_, name, "int");
}
double ParamSet::getDouble(const std::string& name) const {
  const auto& v = at(name);
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  wrongType(owner_, name, "double");
}
const std::string& ParamSet::getString(const std::string& name) const {
  const auto& v = at(name);
  if (auto s = std::get_if<std::string>(&v)) return *s;
  wrongType(owner_, name, "string");
}
Vec3 ParamSet::getVec3(const std::string& name) const {
  const auto& v = at(name);
  if (auto x = std::get_if<Vec3>(&v)) return *x;
  wrongType(owner_, name, "vec3");
}

namespace {
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::optional<std::string> didYouMean(const std::string& word,
                                      const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = 0;
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(word, c);
    if (!best || d < best_d) {
      best = c;
      best_d = d;
    }
  }
  // A typo: at most a third of the longer word changed (and at least one edit allowed).
  if (best && best_d <= std::max<std::size_t>(2, std::max(word.size(), best->size()) / 3))
    return best;
  return std::nullopt;
}

}  // namespace poiplan
