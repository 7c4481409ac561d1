// Pieces shared by bench.cpp, bench_io.cpp and bench_charts.cpp; not installed.
#pragma once

#include <string>

#include "poiplan/experiments/bench.hpp"

namespace poiplan::experiments::bench_detail {

/// One row as a single line of JSON (no newline), and back. @throw FileError when malformed.
std::string rowToJsonLine(const TrialRow& row);
TrialRow rowFromJsonLine(const std::string& line);

/// readBenchFolder on the texts of a folder's bench.json and trials.jsonl (`dir` names the
/// folder in messages). @throw FileError when malformed.
BenchResult parseBenchFolder(const std::string& dir, const std::string& bench_json,
                             const std::string& trials_jsonl);

/// Now as local ISO 8601 ("2026-05-01T12:34:56").
std::string localTimeIso();
/// gethostname(), or "unknown".
std::string hostName();
/// "Model name" of /proc/cpuinfo (or "unknown") and the number of online CPUs.
std::string cpuModel();

/// Writes the figures of a bench (bench_*.png) into `dir`.
void writeBenchFigures(const std::string& dir, const BenchResult& result);

}  // namespace poiplan::experiments::bench_detail
