#include "poiplan/config.hpp"

#include "poiplan/sequential_planner.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "poiplan/error.hpp"
#include "poiplan/param_table.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/sequential_planner.hpp"

namespace fs = std::filesystem;

namespace poiplan {

// ---------------------------------------------------------------- schemas ---

// Each default is the struct's own (Vehicle, PlannerOptions): declared once.

namespace {
const ParamTable<Vehicle>& vehicleTable() {
  static const ParamTable<Vehicle> table = [] {
    ParamTable<Vehicle> t;
    t.number("max_vel", &Vehicle::max_vel, 0.01, 100.0, "m/s", "speed limit")
        .number("max_acc", &Vehicle::max_acc, 0.01, 100.0, "m/s^2", "acceleration limit")
        .number("radius", &Vehicle::radius, 0.0, 5.0, "m",
                "body sphere radius: swept by the safety check, kept inside the map's bounds");
    return t;
  }();
  return table;
}
}  // namespace

const ParamSchema& vehicleSchema() {
  static const ParamSchema schema = vehicleTable().schema();
  return schema;
}

const ParamSchema& plannerSchema() {
  static const ParamSchema schema = PlannerOptions::schema();
  return schema;
}

// ---------------------------------------------------------------- parsing ---

ConfigOverride parseOverride(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + text +
                      "': expected KEY=VALUE with a dotted key, e.g. --set map.params.d_map=0.5");
  }
  ConfigOverride o;
  o.text = text;
  o.value = text.substr(eq + 1);
  std::string key = text.substr(0, eq), part;
  std::istringstream is(key);
  while (std::getline(is, part, '.')) {
    if (part.empty()) {
      throw ConfigError("--set '" + text + "': the key '" + key +
                        "' has an empty part; write it like map.params.d_map");
    }
    o.path.push_back(part);
  }
  return o;
}

namespace {

const char* const kCoreSections[] = {"vehicle", "map", "searcher", "optimizer", "planner"};

/// Every section's name in the order of messages and of toYaml(): leading registered
/// sections, the core's, then the other registered ones.
std::vector<std::string> sectionOrder(const std::vector<ConfigSection>& registered) {
  std::vector<std::string> out;
  for (const auto& s : registered)
    if (s.leading) out.push_back(s.name);
  out.insert(out.end(), std::begin(kCoreSections), std::end(kCoreSections));
  for (const auto& s : registered)
    if (!s.leading) out.push_back(s.name);
  return out;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

std::string joinPath(const std::vector<std::string>& path, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n && i < path.size(); ++i) s += (i ? "." : "") + path[i];
  return s;
}

/// Knows where each value came from, for messages.
class Locator : public ConfigSource {
 public:
  Locator(std::string source, std::vector<ConfigOverride> overrides)
      : source_(std::move(source)), overrides_(std::move(overrides)) {}

  void setRoot(const YAML::Node& root) { root_.reset(root); }
  const std::string& sourceName() const override { return source_; }
  bool given(const std::string& key) const override { return static_cast<bool>(node(key)); }
  bool fromOverride(const std::string& key) const override {
    return where(key, node(key)).rfind("--set", 0) == 0;
  }
  std::string where(const std::string& key) const override { return where(key, node(key)); }

  /// "file.yaml:12" or "--set a.b=c" for the value at `key` (dotted), whose node is `node`.
  std::string where(const std::string& key, const YAML::Node& node) const {
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      const std::string k = joinPath(it->path, it->path.size());
      if (key == k || key.rfind(k + ".", 0) == 0) return "--set " + it->text;
    }
    if (node && node.Mark().line >= 0) return source_ + ":" + std::to_string(node.Mark().line + 1);
    return source_;
  }
  const std::string& source() const { return source_; }

 private:
  /// The node at dotted `key`, or an invalid node.
  YAML::Node node(const std::string& key) const {
    YAML::Node cur;
    cur.reset(root_);
    std::istringstream is(key);
    std::string part;
    while (std::getline(is, part, '.')) {
      if (!cur || !cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node child = static_cast<const YAML::Node&>(cur)[part];
      if (!child) return YAML::Node(YAML::NodeType::Undefined);
      cur.reset(child);
    }
    return cur;
  }

  std::string source_;
  std::vector<ConfigOverride> overrides_;
  YAML::Node root_;
};

[[noreturn]] void fail(const Locator& loc, const std::string& key, const YAML::Node& node,
                       const std::string& problem) {
  throw ConfigError(loc.where(key, node) + ": " + key + ": " + problem);
}

std::string describeNode(const YAML::Node& node) {
  if (!node || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "?";
}

/// The name of a mapping key. YAML allows any node as a key (`? [a, b]: 1`, `!tag : 1`, an
/// empty key); a configuration's keys are names, so anything else is refused here (it once
/// escaped as yaml-cpp's TypedBadConversion instead of a ConfigError).
std::string keyName(const Locator& loc, const std::string& prefix, const YAML::Node& key) {
  if (key.IsScalar()) return key.Scalar();
  const std::string where = prefix.empty() ? "the top level" : "'" + prefix + "'";
  throw ConfigError(loc.where(prefix, key) + ": a key of " + where + " is " + describeNode(key) +
                    ", not a name; write `name: value`");
}

bool parseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  // YAML's spellings of the special values, so that they reach the finiteness check.
  for (const char* nan : {".nan", ".NaN", ".NAN"})
    if (s == nan) return *out = std::numeric_limits<double>::quiet_NaN(), true;
  for (const char* inf : {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"})
    if (s == inf) return *out = std::numeric_limits<double>::infinity(), true;
  for (const char* inf : {"-.inf", "-.Inf", "-.INF"})
    if (s == inf) return *out = -std::numeric_limits<double>::infinity(), true;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE) return false;
  *out = v;
  return true;
}

bool parseInt(const std::string& s, std::int64_t* out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) return false;
  *out = static_cast<std::int64_t>(v);
  return true;
}

ParamValue convert(const Locator& loc, const std::string& key, const YAML::Node& node,
                   const ParamSpec& spec) {
  const std::string want = std::string("expected ") + toString(spec.type) + " " +
                           spec.rangeText() + (spec.unit.empty() ? "" : " " + spec.unit);
  if (!node || node.IsNull()) fail(loc, key, node, "has no value; " + want);
  if (spec.type == ParamType::kVec3) {
    if (!node.IsSequence() || node.size() != 3)
      fail(loc, key, node, "is " + describeNode(node) + "; expected a list of 3 numbers [x, y, z]");
    Vec3 v;
    for (std::size_t i = 0; i < 3; ++i) {
      const YAML::Node item = node[i];
      if (!item.IsScalar() || !parseDouble(item.Scalar(), &v[static_cast<int>(i)]))
        fail(loc, key, node, "component " + std::to_string(i) + " is " + describeNode(item) +
                                 "; expected a number");
    }
    return v;
  }
  if (!node.IsScalar()) fail(loc, key, node, "is " + describeNode(node) + "; " + want);
  const std::string& s = node.Scalar();
  switch (spec.type) {
    case ParamType::kBool: {
      bool b = false;
      if (!YAML::convert<bool>::decode(node, b))
        fail(loc, key, node, "= '" + s + "' is not a boolean; write true or false");
      return b;
    }
    case ParamType::kInt: {
      std::int64_t i = 0;
      if (!parseInt(s, &i)) fail(loc, key, node, "= '" + s + "' is not an integer; " + want);
      return i;
    }
    case ParamType::kDouble: {
      double d = 0;
      if (!parseDouble(s, &d)) fail(loc, key, node, "= '" + s + "' is not a number; " + want);
      return d;
    }
    case ParamType::kString: return s;
    case ParamType::kVec3: break;
  }
  fail(loc, key, node, "has an unsupported type");
}

/// Resolves `node` (a mapping or absent) against `schema`; `prefix` is the dotted key of node.
ParamSet resolve(const Locator& loc, const std::string& prefix, const YAML::Node& node,
                 const ParamSchema& schema, const std::string& owner,
                 const std::string& unknown_hint) {
  ParamSet params = ParamSet::defaults(schema, owner);
  if (!node || node.IsNull()) return params;
  if (!node.IsMap())
    fail(loc, prefix, node, "is " + describeNode(node) + "; expected a mapping of key: value");
  for (const auto& kv : node) {
    const std::string name = keyName(loc, prefix, kv.first);
    const std::string key = prefix + "." + name;
    const ParamSpec* spec = schema.find(name);
    if (!spec) {
      std::string msg = "unknown key for " + owner;
      if (auto guess = didYouMean(name, schema.names())) msg += "; did you mean '" + *guess + "'?";
      msg += "; known keys: ";
      const auto names = schema.names();
      for (std::size_t i = 0; i < names.size(); ++i) msg += (i ? ", " : "") + names[i];
      if (names.empty()) msg += "none";
      msg += unknown_hint;
      fail(loc, key, kv.first, msg);
    }
    ParamValue value = convert(loc, key, kv.second, *spec);
    if (auto problem = ParamSchema::checkValue(*spec, value))
      fail(loc, key, kv.second, "= " + formatValue(value) + " " + *problem);
    if (spec->type == ParamType::kDouble && std::holds_alternative<std::int64_t>(value))
      value = static_cast<double>(std::get<std::int64_t>(value));
    params.set(name, value);
  }
  return params;
}

void applyOverride(YAML::Node root, const ConfigOverride& o) {
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + o.text + ": the value is not valid YAML (" + e.msg +
                      "); quote it or fix its syntax");
  }
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t i = 0; i + 1 < o.path.size(); ++i) {
    YAML::Node child = cur[o.path[i]];
    if (!child || child.IsNull()) {
      cur[o.path[i]] = YAML::Node(YAML::NodeType::Map);
      child = cur[o.path[i]];
    } else if (!child.IsMap()) {
      throw ConfigError("--set " + o.text + ": '" + joinPath(o.path, i + 1) +
                        "' is a value, not a section, so it has no key '" + o.path[i + 1] + "'");
    }
    cur.reset(child);
  }
  cur[o.path.back()] = value;
}

ComponentConfig resolveComponent(const Locator& loc, const YAML::Node& root,
                                 const std::string& section, PluginKind kind,
                                 const PluginRegistry& registry) {
  const YAML::Node node = root[section];
  if (!node || node.IsNull()) {
    throw ConfigError(loc.source() + ": missing section '" + section + "'; add for example '" +
                      section + ": {plugin: NAME}' (list plugins with `poiplan plugins`)");
  }
  if (!node.IsMap())
    fail(loc, section, node, "is " + describeNode(node) + "; expected {plugin: NAME, params: {...}}");
  for (const auto& kv : node) {
    const std::string k = keyName(loc, section, kv.first);
    if (k != "plugin" && k != "params") {
      std::string msg = "unknown key; a component section has only 'plugin' and 'params'";
      if (auto guess = didYouMean(k, {"plugin", "params"})) msg += "; did you mean '" + *guess + "'?";
      if (registry.plugins().size()) msg += " (plugin parameters go under '" + section + ".params')";
      fail(loc, section + "." + k, kv.first, msg);
    }
  }
  const YAML::Node plugin = node["plugin"];
  if (!plugin || !plugin.IsScalar() || plugin.Scalar().empty())
    fail(loc, section + ".plugin", plugin ? plugin : node,
         "is missing; name the " + std::string(toString(kind)) + " plugin to use");
  ComponentConfig c;
  c.kind = kind;
  c.plugin = plugin.Scalar();
  const PluginInfo* info = nullptr;
  try {
    info = &registry.find(kind, c.plugin);
  } catch (const PluginError& e) {
    throw PluginError(loc.where(section + ".plugin", plugin) + ": " + section + ".plugin: " +
                      e.what());
  }
  const std::string owner = std::string(toString(kind)) + " plugin '" + c.plugin + "'";
  c.params = resolve(loc, section + ".params", node["params"], info->descriptor.schema, owner,
                     " (see `poiplan plugins --describe " + c.plugin + "`)");
  return c;
}

YAML::Node toNode(const ParamSet& params, const ParamSchema& schema) {
  YAML::Node n(YAML::NodeType::Map);
  for (const auto& spec : schema.specs()) {
    if (!params.has(spec.name)) continue;
    const ParamValue& v = params.values().at(spec.name);
    if (const auto* x = std::get_if<Vec3>(&v)) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (int i = 0; i < 3; ++i) seq.push_back(formatValue(ParamValue((*x)[i])));
      seq.SetStyle(YAML::EmitterStyle::Flow);
      n[spec.name] = seq;
    } else {
      n[spec.name] = formatValue(v);
    }
  }
  return n;
}

}  // namespace

ConfigSource::~ConfigSource() = default;

void ConfigSource::fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(where(key) + ": " + key + ": " + problem);
}

Configuration Configuration::load(const std::string& path,
                                  const std::vector<std::string>& overrides,
                                  const PluginRegistry& registry,
                                  const std::vector<ConfigSection>& sections) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw FileError("configuration '" + path + "' is a folder; give a .yaml file");
  std::ifstream in(path);
  if (!in) {
    throw FileError("cannot read configuration '" + path + "': " + std::strerror(errno) +
                    "; check the path (examples are in configs/)");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path, overrides, registry, sections);
}

Configuration Configuration::parse(const std::string& yaml_text, const std::string& source_name,
                                   const std::vector<std::string>& override_texts,
                                   const PluginRegistry& registry,
                                   const std::vector<ConfigSection>& registered) {
  std::vector<ConfigOverride> overrides;
  for (const auto& t : override_texts) overrides.push_back(parseOverride(t));
  Locator loc(source_name, overrides);
  const std::vector<std::string> sections = sectionOrder(registered);

  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg +
                      "; fix the syntax there");
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ": malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) {
    if (overrides.empty())
      throw ConfigError(source_name + ": the configuration is empty; it needs at least the "
                        "sections map, searcher and optimizer (see configs/default.yaml)");
    root = YAML::Node(YAML::NodeType::Map);
  }
  if (!root.IsMap()) {
    throw ConfigError(loc.where("", root) + ": the configuration must be a mapping of sections "
                      "(" + joinNames(sections) + "), not " + describeNode(root));
  }
  // Whatever yaml-cpp throws while the document is walked (a conversion of a node it cannot
  // make) is a ConfigError too: only InputErrors leave a loader.
  try {
    for (const auto& o : overrides) applyOverride(root, o);
    loc.setRoot(root);

    for (const auto& kv : root) {
      const std::string k = keyName(loc, "", kv.first);
      if (std::find(sections.begin(), sections.end(), k) == sections.end()) {
        std::string msg = "unknown section";
        if (auto guess = didYouMean(k, sections)) msg += "; did you mean '" + *guess + "'?";
        msg += "; sections: " + joinNames(sections);
        fail(loc, k, kv.first, msg);
      }
    }

    Configuration c;
    c.source_name_ = source_name;
    c.vehicle_ = resolve(loc, "vehicle", root["vehicle"], vehicleSchema(), "section 'vehicle'", "");
    c.planner_ = resolve(loc, "planner", root["planner"], plannerSchema(), "section 'planner'", "");
    c.map_ = resolveComponent(loc, root, "map", PluginKind::kMap, registry);
    c.searcher_ = resolveComponent(loc, root, "searcher", PluginKind::kSearcher, registry);
    c.optimizer_ = resolveComponent(loc, root, "optimizer", PluginKind::kOptimizer, registry);

    // The planner's words and numbers (poi_radius, preferred_z), then its cross-key rules,
    // as PlannerOptions reads them.
    const YAML::Node planner = root["planner"];
    for (const auto& [key, value] : c.planner_.values())
      if (auto problem = PlannerOptions::problemWith(key, value))
        fail(loc, "planner." + key, planner && planner.IsMap() ? planner[key] : YAML::Node(),
             "= " + (std::holds_alternative<std::string>(value) ? "'" + formatValue(value) + "'"
                                                                : formatValue(value)) +
                 " " + *problem);
    try {
      (void)PlannerOptions::fromParams(c.planner_);
    } catch (const ParamError& e) {
      throw ConfigError(loc.where("planner." + e.key(),
                                  planner && planner.IsMap() ? planner[e.key()] : YAML::Node()) +
                        ": " + e.what());
    }
    c.section_specs_ = registered;
    for (const auto& spec : registered) {
      ParamSet values =
          resolve(loc, spec.name, root[spec.name], *spec.schema, "section '" + spec.name + "'", "");
      if (spec.finish) spec.finish(values, loc);
      c.sections_.push_back(std::move(values));
    }
    return c;
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg +
                      "; fix the YAML there");
  }
}

PlannerOptions Configuration::plannerOptions() const {
  return PlannerOptions::fromParams(planner_);
}

Vehicle Configuration::vehicle() const { return vehicleTable().read(vehicle_); }

PluginContext Configuration::context() const {
  PluginContext ctx;
  ctx.vehicle = vehicle();
  for (std::size_t i = 0; i < section_specs_.size(); ++i)
    if (!section_specs_[i].context_seed_key.empty())
      ctx.seed = static_cast<std::uint64_t>(sections_[i].getInt(section_specs_[i].context_seed_key));
  return ctx;
}

const ParamSet& Configuration::section(const std::string& name) const {
  for (std::size_t i = 0; i < section_specs_.size(); ++i)
    if (section_specs_[i].name == name) return sections_[i];
  throw std::logic_error("configuration section '" + name +
                         "' was not registered with Configuration::load/parse");
}

bool Configuration::hasSection(const std::string& name) const {
  for (const auto& s : section_specs_)
    if (s.name == name) return true;
  return false;
}

std::string Configuration::toYaml() const {
  YAML::Node root(YAML::NodeType::Map);
  const auto registered = [&](bool leading) {
    for (std::size_t i = 0; i < section_specs_.size(); ++i) {
      const ConfigSection& spec = section_specs_[i];
      if (spec.leading != leading) continue;
      YAML::Node n = toNode(sections_[i], *spec.schema);
      if (spec.omit_in_output)
        for (const auto& key : spec.omit_in_output(sections_[i])) n.remove(key);
      root[spec.name] = n;
    }
  };
  registered(true);
  root["vehicle"] = toNode(vehicle_, vehicleSchema());
  const auto component = [](const ComponentConfig& cc) {
    YAML::Node n(YAML::NodeType::Map);
    n["plugin"] = cc.plugin;
    YAML::Node params(YAML::NodeType::Map);
    for (const auto& [name, value] : cc.params.values()) {
      if (const auto* x = std::get_if<Vec3>(&value)) {
        YAML::Node seq(YAML::NodeType::Sequence);
        for (int i = 0; i < 3; ++i) seq.push_back(formatValue(ParamValue((*x)[i])));
        seq.SetStyle(YAML::EmitterStyle::Flow);
        params[name] = seq;
      } else {
        params[name] = formatValue(value);
      }
    }
    n["params"] = params;
    return n;
  };
  root["map"] = component(map_);
  root["searcher"] = component(searcher_);
  root["optimizer"] = component(optimizer_);
  root["planner"] = toNode(planner_, plannerSchema());
  registered(false);
  YAML::Emitter out;
  out << YAML::Comment("resolved poiplan configuration (from " + source_name_ +
                       ", defaults filled in)")
      << YAML::Newline << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace poiplan
