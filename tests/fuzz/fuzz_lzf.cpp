// Fuzz target: LZF (PCD's binary_compressed) directly. The first byte chooses:
//   even: the rest is a compressed stream, decompressed into the size the next 4 bytes give
//         (at most 1 MiB); whatever the stream says, nothing is written or read outside the
//         two buffers (ASan), and a stream accepted decompresses to exactly that size;
//   odd:  the rest is data; compress then decompress gives it back, in at most the size the
//         compressor reserves.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "lzf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace poiplan;
  if (size == 0) return 0;
  const bool round_trip = data[0] & 1;
  ++data;
  --size;
  if (!round_trip) {
    std::uint32_t out_size = 0;
    const std::size_t k = std::min<std::size_t>(size, 4);
    std::memcpy(&out_size, data, k);
    out_size %= (1u << 20) + 1;
    // Exact-size heap buffers, so that ASan sees one byte past either end.
    std::vector<std::uint8_t> in(data + k, data + size), out(out_size);
    const std::string problem = detail::lzfDecompress(in.data(), in.size(), out.data(), out.size());
    if (problem.empty()) {
      const auto again = detail::lzfCompress(out.data(), out.size());
      std::vector<std::uint8_t> back(out.size());
      FUZZ_CHECK(
          detail::lzfDecompress(again.data(), again.size(), back.data(), back.size()).empty(),
          "a recompressed stream does not decompress");
      FUZZ_CHECK(back == out, "recompressed data differs");
    }
    return 0;
  }
  const std::vector<std::uint8_t> raw(data, data + size);
  const auto packed = detail::lzfCompress(raw.data(), raw.size());
  FUZZ_CHECK(packed.size() <= size + size / 32 + 1, "the compressed stream outgrew its reserve");
  std::vector<std::uint8_t> back(size);
  const std::string problem =
      detail::lzfDecompress(packed.data(), packed.size(), back.data(), back.size());
  FUZZ_CHECK(problem.empty(), problem);
  FUZZ_CHECK(back == raw, "compress then decompress changed the data");
  return 0;
}
