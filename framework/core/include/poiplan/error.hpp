// Typed exceptions thrown by the framework and by plugins.
//
// Library code never prints or exits: it throws one of these and `apps/`
// decides the exit status (InputError and its children: 2; PlanningError: 1).
// A message names what is wrong (file, key, plugin, value) and how to fix it.
#pragma once

#include <stdexcept>
#include <string>

namespace poiplan {

/// Base of every poiplan exception.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what);
  ~Error() override;
};

/// Bad input from the user: configuration, arguments, files. Exit status 2.
class InputError : public Error {
 public:
  using Error::Error;
  ~InputError() override;
};

/// A configuration key is unknown, of the wrong type or out of range.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
  ~ConfigError() override;
};

/// A ConfigError about one parameter of a section or plugin, whose name it keeps so that the
/// configuration loader can point at the line that set it (param_table.hpp throws these).
class ParamError : public ConfigError {
 public:
  ParamError(std::string key, const std::string& what) : ConfigError(what), key_(std::move(key)) {}
  ~ParamError() override;
  /// The parameter's name within its section ("z_min").
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// A plugin could not be found, loaded, or refused the host's interface.
class PluginError : public InputError {
 public:
  using InputError::InputError;
  ~PluginError() override;
};

/// A file (point cloud, YAML) is missing, unreadable or malformed.
class FileError : public InputError {
 public:
  using InputError::InputError;
  ~FileError() override;
};

/// Planning itself failed for a well-formed request. Exit status 1.
class PlanningError : public Error {
 public:
  using Error::Error;
  ~PlanningError() override;
};

}  // namespace poiplan
