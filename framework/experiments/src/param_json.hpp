// Parameter values and sets as JSON, for the report.json and summary.json writers
// (plan_job.cpp, flight.cpp). Internal to libpoiplan: not installed.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>

#include "poiplan/params.hpp"

namespace poiplan::experiments::param_json {

inline nlohmann::json toJson(const ParamValue& v) {
  if (auto b = std::get_if<bool>(&v)) return *b;
  if (auto i = std::get_if<std::int64_t>(&v)) return *i;
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto s = std::get_if<std::string>(&v)) return *s;
  const Vec3& x = std::get<Vec3>(v);
  return nlohmann::json::array({x.x(), x.y(), x.z()});
}

/// {name: value} of every parameter of the set.
inline nlohmann::json toJson(const ParamSet& params) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : params.values()) j[name] = toJson(value);
  return j;
}

}  // namespace poiplan::experiments::param_json
