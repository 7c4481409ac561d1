// The fuzz targets' driver without libFuzzer (any compiler; the fuzz.* tests of ctest).
//
//   fuzz_<target>_replay [--runs N] [--seed S] [--dict FILE] [--max-len BYTES]
//                        [--hang-seconds S] PATH...
//
// Runs LLVMFuzzerTestOneInput on every file under PATH (files or folders, recursively, in
// name order), then on N inputs made from them by deterministic mutations (a seeded PRNG: bit
// flips, random and "interesting" bytes, inserts, deletes, duplicated ranges, splices of two
// inputs, dictionary tokens in libFuzzer's format). A count, not a time: the verdict is the same
// on a fast and a slow machine. When a target aborts (a FUZZ_CHECK, a sanitizer report), the
// input it was running is written to fuzz-crash-<target>-<run> in the working folder first and
// its name printed, ready to be replayed alone or added to the corpus. --hang-seconds S (off by
// default; for finding a hang by hand, not for a verdict) does the same for an input that runs
// longer than S seconds.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
// Both GCC's and clang's AddressSanitizer call this before they exit on a report.
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace {

namespace fs = std::filesystem;
using Input = std::vector<std::uint8_t>;

// What is running, for the crash handlers (set before every call).
const Input* g_current = nullptr;
char g_crash_path[512] = "";

void saveCurrent() {
  if (!g_current || !g_crash_path[0]) return;
  const int fd = ::open(g_crash_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  std::size_t done = 0;
  while (done < g_current->size()) {
    const ssize_t n = ::write(fd, g_current->data() + done, g_current->size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  const char msg[] = "\nfuzz replay: the failing input is in ";
  (void)!::write(2, msg, sizeof msg - 1);
  (void)!::write(2, g_crash_path, std::strlen(g_crash_path));
  (void)!::write(2, "\n", 1);
}

void onAlarm(int) {
  const char msg[] = "\nfuzz replay: an input ran longer than --hang-seconds";
  (void)!::write(2, msg, sizeof msg - 1);
  saveCurrent();
  ::_exit(3);
}

void onSignal(int sig) {
  saveCurrent();
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "fuzz replay: %s\nusage: %s [--runs N] [--seed S] [--dict FILE] [--max-len BYTES] "
               "[--hang-seconds S] PATH...\n",
               why.c_str(), program_invocation_short_name);
  std::exit(2);
}

Input readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) usage("cannot read '" + p.string() + "'");
  return Input(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// libFuzzer's dictionary format: one token a line, `name="value"` or `"value"`, with \\, \"
/// and \xNN escapes; '#' starts a comment line.
std::vector<Input> readDictionary(const fs::path& p) {
  std::ifstream in(p);
  if (!in) usage("cannot read the dictionary '" + p.string() + "'");
  std::vector<Input> tokens;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto open = line.find('"'), close = line.rfind('"');
    if (open == std::string::npos || close <= open)
      usage(p.string() + ":" + std::to_string(line_no) + ": expected a \"quoted\" token");
    Input t;
    for (std::size_t i = open + 1; i < close; ++i) {
      if (line[i] != '\\' || i + 1 >= close) {
        t.push_back(static_cast<std::uint8_t>(line[i]));
      } else if (line[i + 1] == 'x' && i + 3 < close) {
        t.push_back(static_cast<std::uint8_t>(std::stoi(line.substr(i + 2, 2), nullptr, 16)));
        i += 3;
      } else {
        t.push_back(static_cast<std::uint8_t>(line[++i]));
      }
    }
    if (!t.empty()) tokens.push_back(t);
  }
  return tokens;
}

class Mutator {
 public:
  Mutator(std::uint64_t seed, std::vector<Input> dict, std::size_t max_len)
      : rng_(seed), dict_(std::move(dict)), max_len_(max_len) {}

  Input mutate(const std::vector<Input>& corpus) {
    Input x = corpus[below(corpus.size())];
    const std::size_t steps = 1 + below(4);
    for (std::size_t s = 0; s < steps; ++s) once(x, corpus);
    if (x.size() > max_len_) x.resize(max_len_);
    return x;
  }

 private:
  std::size_t below(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  std::uint8_t anyByte() { return static_cast<std::uint8_t>(below(256)); }

  void insert(Input& x, const Input& what) {
    const std::size_t at = below(x.size() + 1);
    x.insert(x.begin() + static_cast<std::ptrdiff_t>(at), what.begin(), what.end());
  }

  void once(Input& x, const std::vector<Input>& corpus) {
    static const char* const kNumbers[] = {"0",
                                           "-1",
                                           "1",
                                           "4294967295",
                                           "4294967296",
                                           "2147483648",
                                           "18446744073709551615",
                                           "9223372036854775808",
                                           "1e308",
                                           "nan",
                                           "inf",
                                           "-0",
                                           "65536",
                                           "16777217",
                                           "99999999999"};
    static const std::uint32_t kWords[] = {0u,       1u,      0x7fffffffu, 0x80000000u, 0xffffffffu,
                                           0x10000u, 0xffffu, 255u,        256u};
    switch (below(x.empty() ? 3 : 11)) {
      case 0:  // a dictionary token, or a random byte without one
        if (!dict_.empty())
          insert(x, dict_[below(dict_.size())]);
        else
          insert(x, Input{anyByte()});
        break;
      case 1: {  // a number that is an edge of some type, as text
        const std::string n = kNumbers[below(std::size(kNumbers))];
        insert(x, Input(n.begin(), n.end()));
        break;
      }
      case 2: {  // a splice: the front of x and the back of another input
        const Input& other = corpus[below(corpus.size())];
        const std::size_t keep = below(x.size() + 1), from = below(other.size() + 1);
        x.resize(keep);
        x.insert(x.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
      case 3:
        x[below(x.size())] ^= static_cast<std::uint8_t>(1u << below(8));
        break;
      case 4:
        x[below(x.size())] = anyByte();
        break;
      case 5: {  // delete a range
        const std::size_t at = below(x.size()),
                          n = 1 + below(std::min<std::size_t>(x.size() - at, 16));
        x.erase(x.begin() + static_cast<std::ptrdiff_t>(at),
                x.begin() + static_cast<std::ptrdiff_t>(at + n));
        break;
      }
      case 6: {  // duplicate a range
        const std::size_t at = below(x.size()),
                          n = 1 + below(std::min<std::size_t>(x.size() - at, 64));
        const Input part(x.begin() + static_cast<std::ptrdiff_t>(at),
                         x.begin() + static_cast<std::ptrdiff_t>(at + n));
        insert(x, part);
        break;
      }
      case 7: {  // overwrite 4 bytes with an edge value (a binary size or count)
        if (x.size() < 4) break;
        const std::uint32_t w = kWords[below(std::size(kWords))];
        std::memcpy(x.data() + below(x.size() - 3), &w, 4);
        break;
      }
      case 8: {  // truncate
        x.resize(below(x.size() + 1));
        break;
      }
      case 9: {  // change a digit (header numbers)
        for (std::size_t tries = 0; tries < 16; ++tries) {
          const std::size_t at = below(x.size());
          if (x[at] >= '0' && x[at] <= '9') {
            x[at] = static_cast<std::uint8_t>('0' + below(10));
            break;
          }
        }
        break;
      }
      default:
        insert(x, Input{anyByte()});
        break;
    }
  }

  std::mt19937_64 rng_;
  std::vector<Input> dict_;
  std::size_t max_len_;
};

unsigned g_hang_seconds = 0;

void run(const Input& x) {
  g_current = &x;
  if (g_hang_seconds) ::alarm(g_hang_seconds);
  // An empty vector's data() may be null; libFuzzer never passes null.
  static const std::uint8_t kEmpty = 0;
  LLVMFuzzerTestOneInput(x.empty() ? &kEmpty : x.data(), x.size());
  if (g_hang_seconds) ::alarm(0);
  g_current = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t runs = 0, max_len = 1 << 16;
  unsigned hang_seconds = 0;
  std::uint64_t seed = 1;
  std::vector<Input> dict;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--runs")
        runs = std::stoull(value());
      else if (a == "--seed")
        seed = std::stoull(value());
      else if (a == "--max-len")
        max_len = std::stoull(value());
      else if (a == "--hang-seconds")
        hang_seconds = static_cast<unsigned>(std::stoul(value()));
      else if (a == "--dict")
        dict = readDictionary(value());
      else if (a.rfind("--", 0) == 0)
        usage("unknown option " + a);
      else {
        std::error_code ec;
        if (fs::is_directory(a, ec)) {
          std::vector<fs::path> found;
          for (const auto& e : fs::recursive_directory_iterator(a))
            if (e.is_regular_file()) found.push_back(e.path());
          std::sort(found.begin(), found.end());
          files.insert(files.end(), found.begin(), found.end());
        } else if (fs::is_regular_file(a, ec)) {
          files.emplace_back(a);
        } else {
          usage("'" + a + "' is neither a file nor a folder");
        }
      }
    } catch (const std::logic_error&) {
      usage("bad number for " + a);
    }
  }
  if (files.empty()) usage("no input files; give a corpus folder");

  std::snprintf(g_crash_path, sizeof g_crash_path, "fuzz-crash-%s", program_invocation_short_name);
  g_hang_seconds = hang_seconds;
  if (hang_seconds) ::signal(SIGALRM, onAlarm);
  // Under a sanitizer its own handlers report a SEGV (and call the death callback): keep them.
  if (__sanitizer_set_death_callback) {
    __sanitizer_set_death_callback(saveCurrent);
    ::signal(SIGABRT, onSignal);  // a FUZZ_CHECK
  } else {
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) ::signal(sig, onSignal);
  }

  std::vector<Input> corpus;
  std::size_t bytes = 0;
  for (const auto& f : files) {
    corpus.push_back(readFile(f));
    bytes += corpus.back().size();
    run(corpus.back());
  }
  Mutator mutator(seed, std::move(dict), max_len);
  for (std::size_t r = 0; r < runs; ++r) run(mutator.mutate(corpus));
  std::printf(
      "fuzz replay %s: %zu corpus files (%zu bytes) and %zu mutated inputs (seed %llu): "
      "no invariant violated\n",
      program_invocation_short_name, corpus.size(), bytes, runs,
      static_cast<unsigned long long>(seed));
  return 0;
}
