// LZF, the byte-oriented LZ77 variant PCL uses for DATA binary_compressed.
//
// A stream is a sequence of runs, each starting with a control byte c:
//   c < 32:  a literal run of c + 1 bytes follows;
//   c >= 32: a back reference of length (c >> 5) + 2 (with 7 meaning "7 plus
//            the next byte"), at distance ((c & 31) << 8 | next byte) + 1
//            behind the current output position.
// Private to the framework.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace poiplan::detail {

/// No stream decompresses to more than this many times its size (a 3-byte back reference
/// of the longest length, 264 bytes).
constexpr std::size_t kLzfMaxRatio = 88;

/// Compresses `size` bytes; the result always decompresses to the input.
std::vector<std::uint8_t> lzfCompress(const std::uint8_t* data, std::size_t size);

/// Decompresses into exactly `out_size` bytes at `out`. Returns an empty
/// string on success, otherwise what is wrong with the stream.
std::string lzfDecompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                          std::size_t out_size);

}  // namespace poiplan::detail
