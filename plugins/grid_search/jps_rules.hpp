// Neighbour pruning of 3-D jump point search, derived rather than hand-listed.
//
// For a cell x entered from p = x - d (d one of the 26 directions) and a
// neighbour n of x, the path p -> x -> n is dominated when another path from p
// to n inside the 3x3x3 block around x, avoiding x, is strictly shorter, or as
// long and starts with a move of more non-zero components than d (the
// "diagonal first" canonical order; equal diagonality never prunes, which is
// conservative). Paths of up to three moves are enough: a move costs at least
// 1 and p -> x -> n at most 2 sqrt 3 < 4; a three-move path can never tie a
// two-move one (1, sqrt 2, sqrt 3 are independent over the rationals).
//
// n is a successor of x when it is free and every dominating path is blocked:
// `natural` lists the n without any dominating path, `forced` the others with
// their dominating paths reduced to minimal sets of intermediate cells. With
// corner cutting allowed (a move only needs its target cell free), as the A*
// here. The unit tests check JPS against A* path costs on random grids.
#pragma once

#include <array>
#include <vector>

#include "search_grid.hpp"

namespace poiplan::grid_search {

struct ForcedCandidate {
  int direction = 0;  ///< the neighbour n, as a direction index from x
  /// Each entry: the cells (direction indices from x) of one dominating path; -1 = unused.
  std::vector<std::array<int, 2>> blockers;
};

struct DirectionRules {
  std::vector<int> natural;             ///< includes d itself
  std::vector<int> sub_directions;      ///< natural minus d: where diagonal jumps look sideways
  std::vector<ForcedCandidate> forced;
};

/// The rules for each of the 26 directions, computed once.
const std::array<DirectionRules, 26>& jpsRules();

}  // namespace poiplan::grid_search
