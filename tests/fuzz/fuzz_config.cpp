// Fuzz target: the configuration (YAML text, the schemas of the core's and the experiments'
// sections and of the test plugins, --set texts). The input is the YAML text, then after a NUL
// byte up to 8 NUL-separated --set texts.
// Invariants: InputError (ConfigError, FileError, PluginError) is the only refusal; a
// configuration accepted prints (toYaml) a text that loads again and prints the same.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "poiplan/config.hpp"
#include "poiplan/error.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/plugin_registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace poiplan;
  static const PluginRegistry registry(
      std::vector<SearchDir>{SearchDir{POIPLAN_TEST_PLUGIN_DIR, "--plugin-path"}});
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  std::vector<std::string> sets;
  while (nul != std::string::npos && sets.size() < 8) {
    const std::size_t next = input.find('\0', nul + 1);
    sets.push_back(input.substr(nul + 1, next == std::string::npos ? next : next - nul - 1));
    nul = next;
  }
  std::unique_ptr<Configuration> config;
  if (!fuzz::expectOnly<InputError>([&] {
        config = std::make_unique<Configuration>(
            experiments::parseConfiguration(yaml, "fuzz.yaml", sets, registry));
      }))
    return 0;
  const std::string printed = config->toYaml();
  std::unique_ptr<Configuration> again;
  try {
    again = std::make_unique<Configuration>(
        experiments::parseConfiguration(printed, "printed.yaml", {}, registry));
  } catch (const std::exception& e) {
    fuzz::violated(__FILE__, __LINE__,
                   std::string("the printed configuration does not load: ") + e.what() +
                       "\n--- printed:\n" + printed);
  }
  const std::string twice = again->toYaml();
  // The first line names the source file; the rest must be equal.
  FUZZ_CHECK(printed.substr(printed.find('\n')) == twice.substr(twice.find('\n')),
             "printing is not stable:\n" + printed + "\n--- then:\n" + twice);
  return 0;
}
