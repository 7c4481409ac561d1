#include "jps_rules.hpp"

#include <algorithm>
#include <cmath>

namespace poiplan::grid_search {
namespace {

constexpr double kEps = 1e-9;

bool adjacent(const Vec3i& a, const Vec3i& b) {
  const Vec3i d = b - a;
  return !d.isZero() && d.cwiseAbs().maxCoeff() <= 1;
}
double len(const Vec3i& d) { return std::sqrt(static_cast<double>(d.squaredNorm())); }
int nnz(const Vec3i& d) { return (d.x() != 0) + (d.y() != 0) + (d.z() != 0); }

DirectionRules rulesFor(int d_index) {
  const Directions& dirs = Directions::get();
  const Vec3i D = dirs.offset[d_index];
  const Vec3i p = -D;
  DirectionRules rules;
  for (int n_index = 0; n_index < 26; ++n_index) {
    const Vec3i N = dirs.offset[n_index];
    if (N == p) continue;
    const double L = len(D) + len(N);
    auto dominates = [&](double length, const Vec3i& first_move) {
      return length < L - kEps || (std::abs(length - L) <= kEps && nnz(first_move) > nnz(D));
    };
    // One move: p -> n directly. Such an n is never a successor.
    if (adjacent(p, N) && dominates(len(N - p), N - p)) continue;
    std::vector<std::array<int, 2>> blockers;
    // Candidate intermediate cells: the block around x, without x, p and n.
    std::vector<Vec3i> cells;
    for (int i = 0; i < 26; ++i) {
      const Vec3i c = dirs.offset[i];
      if (c != p && c != N) cells.push_back(c);
    }
    for (const Vec3i& y : cells) {
      if (!adjacent(p, y)) continue;
      if (adjacent(y, N) && dominates(len(y - p) + len(N - y), y - p))
        blockers.push_back({Directions::indexOf(y), -1});
      for (const Vec3i& z : cells) {
        if (z == y || !adjacent(y, z) || !adjacent(z, N)) continue;
        if (dominates(len(y - p) + len(z - y) + len(N - z), y - p))
          blockers.push_back({Directions::indexOf(y), Directions::indexOf(z)});
      }
    }
    if (blockers.empty()) {
      rules.natural.push_back(n_index);
      continue;
    }
    // Keep minimal sets: a path whose cells include another path's cells is blocked whenever
    // that one is.
    auto contains = [](const std::array<int, 2>& big, const std::array<int, 2>& small) {
      for (int c : small)
        if (c >= 0 && c != big[0] && c != big[1]) return false;
      return true;
    };
    std::vector<std::array<int, 2>> minimal;
    for (std::size_t i = 0; i < blockers.size(); ++i) {
      bool redundant = false;
      for (std::size_t j = 0; j < blockers.size() && !redundant; ++j) {
        if (i == j || !contains(blockers[i], blockers[j])) continue;
        // Equal sets: keep the first only.
        redundant = !contains(blockers[j], blockers[i]) || j < i;
      }
      if (!redundant) minimal.push_back(blockers[i]);
    }
    // Single cells first: they decide most checks.
    std::stable_sort(minimal.begin(), minimal.end(),
                     [](const auto& a, const auto& b) { return (a[1] < 0) > (b[1] < 0); });
    rules.forced.push_back({n_index, minimal});
  }
  for (int n : rules.natural)
    if (n != d_index) rules.sub_directions.push_back(n);
  return rules;
}

}  // namespace

const std::array<DirectionRules, 26>& jpsRules() {
  static const std::array<DirectionRules, 26> rules = [] {
    std::array<DirectionRules, 26> r;
    for (int d = 0; d < 26; ++d) r[static_cast<std::size_t>(d)] = rulesFor(d);
    return r;
  }();
  return rules;
}

}  // namespace poiplan::grid_search
