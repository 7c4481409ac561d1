// Fuzz target: `poiplan bench --merge`'s reader of a bench folder (bench.json, then after a NUL
// byte trials.jsonl), the merge and the summaries written from the merged result.
// Invariants: FileError/InputError are the only refusals; whatever a folder holds, the merge
// and every summary text are computed without a crash, an allocation bomb or a hang.
#include <cstdint>
#include <string>
#include <vector>

#include "bench_internal.hpp"
#include "fuzz_support.hpp"
#include "poiplan/error.hpp"
#include "poiplan/experiments/bench.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace poiplan;
  using namespace poiplan::experiments;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string manifest = input.substr(0, nul);
  const std::string rows = nul == std::string::npos ? "" : input.substr(nul + 1);
  BenchResult folder;
  if (!fuzz::expectOnly<InputError>(
          [&] { folder = bench_detail::parseBenchFolder("fuzz", manifest, rows); }))
    return 0;
  BenchResult merged;
  if (!fuzz::expectOnly<InputError>([&] { merged = mergeBenchResults({folder}); })) return 0;
  FUZZ_CHECK(merged.rows.size() == folder.rows.size(), "the merge of one folder lost rows");
  // Merging a folder with itself must be refused (the shards or the rows overlap), or be
  // the same when it has neither.
  BenchResult twice;
  if (fuzz::expectOnly<InputError>([&] { twice = mergeBenchResults({folder, folder}); }))
    FUZZ_CHECK(folder.rows.empty() && folder.shards.empty(), "a folder merged with itself");
  fuzz::expectOnly<InputError>([&] {
    (void)merged.coversAllTrials();
    (void)merged.missingTrials();
    (void)benchTrialsCsv(merged);
    (void)benchSummaryMarkdown(merged);
    (void)benchSummaryCsv(merged);
    (void)benchOmplLog(merged);
  });
  return 0;
}
