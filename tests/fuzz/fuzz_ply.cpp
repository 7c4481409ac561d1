// Fuzz target: the PLY reader (ascii, binary_little_endian; other elements and list properties
// skipped) on a file's bytes. Invariants as for PCD: FileError is the only refusal, a cloud read
// has only finite points and no more than the bytes can hold.
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "poiplan/error.hpp"
#include "poiplan/io/pointcloud_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace poiplan;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  io::PointCloudFile cloud;
  if (!fuzz::expectOnly<FileError>([&] { cloud = io::parsePly(bytes, "fuzz.ply"); })) return 0;
  for (const auto& p : cloud.points) FUZZ_CHECK(fuzz::finite(p), "a non-finite point was kept");
  const std::size_t n = cloud.points.size() + cloud.dropped_non_finite;
  FUZZ_CHECK(n * 3 <= size, std::to_string(n) + " points from " + std::to_string(size) + " bytes");
  FUZZ_CHECK(cloud.format.rfind("ply ", 0) == 0, cloud.format);
  return 0;
}
