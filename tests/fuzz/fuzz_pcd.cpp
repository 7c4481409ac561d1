// Fuzz target: the PCD reader (ascii, binary, binary_compressed with LZF) on a file's bytes.
// Invariants: FileError is the only refusal; a cloud read has only finite points, no more of
// them than the bytes can hold, and says which encoding it read.
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "poiplan/error.hpp"
#include "poiplan/io/pointcloud_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace poiplan;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  io::PointCloudFile cloud;
  if (!fuzz::expectOnly<FileError>([&] { cloud = io::parsePcd(bytes, "fuzz.pcd"); })) return 0;
  for (const auto& p : cloud.points) FUZZ_CHECK(fuzz::finite(p), "a non-finite point was kept");
  // A point takes at least 3 bytes (x, y, z of 1 byte), LZF expands at most 88 times.
  const std::size_t n = cloud.points.size() + cloud.dropped_non_finite;
  FUZZ_CHECK(n * 3 <= 88 * size + 3,
             std::to_string(n) + " points from " + std::to_string(size) + " bytes");
  FUZZ_CHECK(cloud.format.rfind("pcd ", 0) == 0, cloud.format);
  return 0;
}
