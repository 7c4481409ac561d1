// Shared by the fuzz targets (tests/fuzz/fuzz_*.cpp): invariant checks that abort, so that
// libFuzzer and our replay driver (replay_main.cpp) both report the input that broke one.
//
// A target calls the code under test through expectOnly<E>(): E (FileError, InputError, ...) is
// the reader's documented way to refuse an input; anything else that escapes, or a failed
// FUZZ_CHECK, prints one line and aborts.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

namespace poiplan::fuzz {

[[noreturn]] inline void violated(const char* file, int line, const std::string& what) {
  std::fprintf(stderr, "FUZZ INVARIANT VIOLATED at %s:%d: %s\n", file, line, what.c_str());
  std::fflush(stderr);
  std::abort();
}

#define FUZZ_CHECK(cond, what)                                                  \
  do {                                                                          \
    if (!(cond))                                                                \
      ::poiplan::fuzz::violated(__FILE__, __LINE__,                             \
                                std::string(#cond) + ": " + std::string(what)); \
  } while (0)

/// Runs `f`; an exception of type Allowed is a refusal (returns false), any other aborts.
template <class Allowed, class F>
bool expectOnly(F&& f) {
  try {
    f();
    return true;
  } catch (const Allowed& e) {
    const std::string what = e.what();
    if (what.empty()) violated(__FILE__, __LINE__, "a refusal without a message");
    return false;
  } catch (const std::exception& e) {
    violated(__FILE__, __LINE__,
             std::string("unexpected exception ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    violated(__FILE__, __LINE__, "an exception that is not a std::exception");
  }
}

inline bool finite(const Eigen::Vector3d& p) {
  return p.allFinite();
}

/// Reads little-endian integers and doubles from the front of a fuzz input, then hands out
/// the rest; past the end every read gives 0 (libFuzzer's FuzzedDataProvider, in small).
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  template <class T>
  T take() {
    T v{};
    unsigned char buf[sizeof(T)] = {};
    for (std::size_t i = 0; i < sizeof(T) && n_ > 0; ++i, ++p_, --n_) buf[i] = *p_;
    __builtin_memcpy(&v, buf, sizeof(T));
    return v;
  }
  std::uint8_t byte() { return take<std::uint8_t>(); }
  /// A string of at most `max` bytes, its length from one byte.
  std::string text(std::size_t max) {
    std::size_t len = std::min<std::size_t>(byte(), max);
    len = std::min(len, n_);
    std::string s(reinterpret_cast<const char*>(p_), len);
    p_ += len;
    n_ -= len;
    return s;
  }
  std::string rest() {
    std::string s(reinterpret_cast<const char*>(p_), n_);
    p_ += n_;
    n_ = 0;
    return s;
  }
  std::size_t left() const { return n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

}  // namespace poiplan::fuzz
