#include "lzf.hpp"

#include <algorithm>
#include <cstring>

namespace poiplan::detail {

namespace {
constexpr std::size_t kMaxLiteral = 32;      // control byte 0..31
constexpr std::size_t kMaxOffset = 8192;     // 13 bits of distance
constexpr std::size_t kMaxMatch = 7 + 255 + 2;
constexpr int kHashBits = 14;

std::uint32_t hash3(const std::uint8_t* p) {
  const std::uint32_t v = (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
  return (v * 2654435761u) >> (32 - kHashBits);
}
}  // namespace

std::vector<std::uint8_t> lzfCompress(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> out;
  out.reserve(size + size / kMaxLiteral + 1);
  // Last position (+1, 0 = none) where each 3-byte hash was seen.
  std::vector<std::size_t> table(std::size_t(1) << kHashBits, 0);
  std::size_t literal_start = 0, i = 0;
  const auto flushLiterals = [&](std::size_t end) {
    while (literal_start < end) {
      const std::size_t n = std::min(kMaxLiteral, end - literal_start);
      out.push_back(static_cast<std::uint8_t>(n - 1));
      out.insert(out.end(), data + literal_start, data + literal_start + n);
      literal_start += n;
    }
  };
  while (i + 2 < size) {
    const std::uint32_t h = hash3(data + i);
    const std::size_t candidate = table[h];
    table[h] = i + 1;
    if (candidate != 0) {
      const std::size_t ref = candidate - 1;
      const std::size_t distance = i - ref;
      if (distance <= kMaxOffset && std::memcmp(data + ref, data + i, 3) == 0) {
        std::size_t len = 3;
        const std::size_t limit = std::min(kMaxMatch, size - i);
        while (len < limit && data[ref + len] == data[i + len]) ++len;
        flushLiterals(i);
        const std::size_t code_len = len - 2, off = distance - 1;
        if (code_len < 7) {
          out.push_back(static_cast<std::uint8_t>((code_len << 5) | (off >> 8)));
        } else {
          out.push_back(static_cast<std::uint8_t>((7u << 5) | (off >> 8)));
          out.push_back(static_cast<std::uint8_t>(code_len - 7));
        }
        out.push_back(static_cast<std::uint8_t>(off & 0xff));
        for (std::size_t k = 1; k < len && i + k + 2 < size; ++k) table[hash3(data + i + k)] = i + k + 1;
        i += len;
        literal_start = i;
        continue;
      }
    }
    ++i;
  }
  flushLiterals(size);
  return out;
}

std::string lzfDecompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                          std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const std::size_t ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t n = ctrl + 1;
      if (ip + n > in_size) return "a literal run of " + std::to_string(n) + " bytes runs past the end of the compressed data";
      if (op + n > out_size) return "the data decompresses to more than the " + std::to_string(out_size) + " bytes the header announces";
      std::memcpy(out + op, in + ip, n);
      ip += n;
      op += n;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= in_size) return "a back reference is cut off at the end of the compressed data";
      len += in[ip++];
    }
    len += 2;
    if (ip >= in_size) return "a back reference is cut off at the end of the compressed data";
    const std::size_t distance = (((ctrl & 0x1f) << 8) | in[ip++]) + 1;
    if (distance > op) return "a back reference points before the start of the data";
    if (op + len > out_size) return "the data decompresses to more than the " + std::to_string(out_size) + " bytes the header announces";
    // Byte by byte: source and destination overlap when distance < len (a repeat).
    for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - distance];
  }
  if (op != out_size)
    return "the data decompresses to " + std::to_string(op) + " bytes, not the " + std::to_string(out_size) + " the header announces";
  return {};
}

}  // namespace poiplan::detail
