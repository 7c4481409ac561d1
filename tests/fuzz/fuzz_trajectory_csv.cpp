// Fuzz target: trajectory.csv read back (readTrajectoryCsv's parser). FileError is the only
// refusal; a file read has no more samples than lines.
#include <algorithm>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "poiplan/error.hpp"
#include "poiplan/io/trajectory_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace poiplan;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<TrajectorySample> samples;
  if (!fuzz::expectOnly<FileError>([&] { samples = io::parseTrajectoryCsv(text, "fuzz.csv"); }))
    return 0;
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  FUZZ_CHECK(samples.size() < lines,
             std::to_string(samples.size()) + " samples from " + std::to_string(lines) + " lines");
  return 0;
}
