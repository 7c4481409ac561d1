#!/usr/bin/env bash
# Reproduces the experiments of the paper's §4.1 (Li et al., Drones 2026, 10(5), 332) with
# `poiplan bench` and regenerates docs/results.md and docs/images/results_*.png.
#
#   scripts/reproduce-paper.sh [--quick | --ci] [--poiplan BIN] [--out DIR] [--runs DIR] [--jobs J]
#
#   (default)  the full run: trial counts as in docs/results.md (it says how long it takes)
#   --quick    2 to 3 trials per experiment (Fig. 7: 30 per density), the paper's scenes
#   --ci       the pipeline end to end in CI size: small scenes, 1 to 2 trials, into --out
#   --poiplan  the poiplan binary (default: build/bin/poiplan, built if missing)
#   --out      where results.md and images/ go (default: docs)
#   --runs     where the bench folders go (default: out/paper, or OUT/runs with --ci)
#   --jobs     worker processes for Fig. 7 (default 2); timing experiments always use 1,
#              because times measured under parallel load are noisier
#   --report-only  rewrite results.md from the bench folders of an earlier run (same mode)
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode=full
POIPLAN=""
OUT="$ROOT/docs"
RUNS=""
JOBS=2
report_only=0
while [ $# -gt 0 ]; do
  case $1 in
    --quick) mode=quick ;;
    --ci) mode=ci ;;
    --poiplan) POIPLAN=$2; shift ;;
    --out) OUT=$2; shift ;;
    --runs) RUNS=$2; shift ;;
    --jobs) JOBS=$2; shift ;;
    --report-only) report_only=1 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "reproduce-paper.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
if [ -z "$POIPLAN" ]; then
  POIPLAN="$ROOT/build/bin/poiplan"
  if [ ! -x "$POIPLAN" ]; then
    source "$ROOT/scripts/setup.sh"
    poiplan_build "$ROOT/build"
  fi
fi
[ -n "$RUNS" ] || { if [ $mode = ci ]; then RUNS="$OUT/runs"; else RUNS="$ROOT/out/paper"; fi; }
CFG="$ROOT/configs/paper"
IMG="$OUT/images"
mkdir -p "$RUNS" "$IMG"

# ------------------------------------------------------------ trial counts ---
case $mode in
  full)  T_FIG5=5; T_TABLE1=30; T_FIG7=1000; T_TABLE2=30; T_FIG9=30; T_ABL=30; T_3D=40
         DOPTS="0.5 1.0 1.5 2.0"; DENSITIES="low medium high" ;;
  quick) T_FIG5=1; T_TABLE1=3; T_FIG7=30; T_TABLE2=3; T_FIG9=2; T_ABL=3; T_3D=4
         DOPTS="0.5 1.0 1.5 2.0"; DENSITIES="low medium high" ;;
  ci)    T_FIG5=1; T_TABLE1=1; T_FIG7=4; T_TABLE2=2; T_FIG9=1; T_ABL=1; T_3D=1
         DOPTS="1.0 2.0"; DENSITIES="low high" ;;
esac
# Scene and query size: the paper's, or a small one in CI.
FIXED=(); RANDOM_Q=(); FIG7_SCENE=(); STRUCTURE_Q=(--set query.distance=15)
if [ $mode = ci ]; then
  # CI's run must not depend on the machine's speed: no wall-clock budgets, only counts.
  UNTIMED=(--set planner.time_budget_ms=0 --set searcher.params.time_budget_ms=0)
  FIXED=(--set scene.size=[14,14,3] --set query.start=[-6,0,1.5] --set query.goal=[6,0,1.5] "${UNTIMED[@]}")
  RANDOM_Q=(--set scene.size=[16,16,3] --set query.distance=6 "${UNTIMED[@]}")
  FIG7_SCENE=(--set scene.size=[20,20,3] --set query.distance=6 "${UNTIMED[@]}")
  STRUCTURE_Q=(--set scene.size=[16,12,5] --set query.distance=8 "${UNTIMED[@]}")
fi

bench() { [ $report_only = 1 ] || "$POIPLAN" bench "$@"; }
half() { awk -v x="$1" 'BEGIN { printf "%g", x / 2 }'; }
started=$(date +%s)

# ------------------------------------------------------------- experiments ---
echo "== Fig. 5: heuristic map vs ESDF vs point map, d_opt sweep ($mode)" >&2
for density in $DENSITIES; do
  args=()
  for d in $DOPTS; do
    args+=("$CFG/fig5_heuristic.yaml@optimizer.params.d_opt=$d@map.params.d_map=$(half "$d")"
           "$CFG/fig5_esdf.yaml@optimizer.params.d_opt=$d@map.params.d_map=$d"
           "$CFG/fig5_point.yaml@optimizer.params.d_opt=$d")
  done
  bench "${args[@]}" --set scene.density="$density" "${FIXED[@]}" --trials $T_FIG5 --jobs 1 \
    --sweep-figure optimizer.params.d_opt --name "fig5_$density" --out "$RUNS/fig5_$density"
done

echo "== Table 1 and Fig. 6: searchers with the heuristic map" >&2
bench "$CFG/table1_astar.yaml" "$CFG/table1_jps.yaml" "$CFG/table1_hybrid_astar.yaml" \
  "$CFG/table1_ompl_rrtconnect.yaml" "${FIXED[@]}" --trials $T_TABLE1 --jobs 1 --pictures 1 \
  --name table1 --out "$RUNS/table1"

echo "== Table 1 beyond the paper: the searchers in 3-D structure (hall, canopy)" >&2
for kind in hall canopy; do
  bench "$CFG/table1_astar.yaml" "$CFG/table1_jps.yaml" "$CFG/table1_hybrid_astar.yaml" \
    "$CFG/table1_hybrid_astar.yaml@searcher.params.poi_source=path" "$CFG/table1_ompl_rrtconnect.yaml" \
    --set scene.generator=$kind --set query.random_pairs=$T_3D "${STRUCTURE_Q[@]}" --vary query \
    --trials $T_3D --jobs 1 --name "table1_$kind" --out "$RUNS/table1_$kind"
done

echo "== Fig. 7: refinement loops over random 10 m queries" >&2
bench "$CFG/fig7_low.yaml" "$CFG/fig7_medium.yaml" "$CFG/fig7_high.yaml" "${FIG7_SCENE[@]}" \
  --vary query --trials $T_FIG7 --jobs "$JOBS" --name fig7 --out "$RUNS/fig7"

echo "== Table 2: ours vs FastPlanner-style vs EgoPlanner-style" >&2
for scene in forest buildings; do
  bench "$CFG/table2_ours_$scene.yaml" "$CFG/table2_fastplanner_$scene.yaml" \
    "$CFG/table2_egoplanner_$scene.yaml" "${RANDOM_Q[@]}" --trials $T_TABLE2 --jobs 1 \
    --name "table2_$scene" --out "$RUNS/table2_$scene"
done

echo "== Fig. 9: d_opt sweep, FastPlanner-style with d_map = d_opt vs ours with d_map 0.5" >&2
for scene in forest buildings; do
  args=()
  for d in $DOPTS; do
    args+=("$CFG/table2_ours_$scene.yaml@optimizer.params.d_opt=$d"
           "$CFG/table2_fastplanner_$scene.yaml@optimizer.params.d_opt=$d@map.params.d_map=$d")
  done
  bench "${args[@]}" "${RANDOM_Q[@]}" --trials $T_FIG9 --jobs 1 \
    --sweep-figure optimizer.params.d_opt --name "fig9_$scene" --out "$RUNS/fig9_$scene"
done

echo "== Optimizer ablation: nlopt_lbfgs vs ipopt" >&2
bench "$CFG/ablation_nlopt_lbfgs.yaml" "$CFG/ablation_ipopt.yaml" "${RANDOM_Q[@]}" \
  --trials $T_ABL --jobs 1 --name ablation --out "$RUNS/ablation"

finished=$(date +%s)
if [ $report_only = 1 ]; then
  read -r started finished <"$RUNS/run_times.txt"
else
  echo "$started $finished" >"$RUNS/run_times.txt"
fi

# ----------------------------------------------------------------- figures ---
for density in $DENSITIES; do cp "$RUNS/fig5_$density/bench_sweep_d_opt.png" "$IMG/results_fig5_$density.png"; done
cp "$RUNS/table1/bench_pictures.png" "$IMG/results_fig6.png"
cp "$RUNS/table1/bench_time.png" "$IMG/results_table1_time.png"
cp "$RUNS/fig7/bench_loops.png" "$IMG/results_fig7.png"
for scene in forest buildings; do
  cp "$RUNS/table2_$scene/bench_clearance.png" "$IMG/results_table2_${scene}_clearance.png"
  cp "$RUNS/table2_$scene/bench_time.png" "$IMG/results_table2_${scene}_time.png"
  cp "$RUNS/fig9_$scene/bench_sweep_d_opt.png" "$IMG/results_fig9_$scene.png"
done
cp "$RUNS/ablation/bench_time.png" "$IMG/results_ablation_time.png"

# ----------------------------------------------------------------- results ---
# Every summary.csv, read once: S["DIR|CONFIG|COLUMN"] = cell.
declare -A S
for dir in "$RUNS"/*/; do
  dir=${dir%/}
  [ -f "$dir/summary.csv" ] || continue
  while IFS=$'\t' read -r k v; do S["$dir|$k"]=$v; done < <(awk -F, '
    NR == 1 { for (i = 1; i <= NF; ++i) h[i] = $i; next }
    { for (i = 2; i <= NF; ++i) print $1 "|" h[i] "\t" $i }' "$dir/summary.csv")
done
# stat DIR CONFIG COLUMN: a cell of DIR/summary.csv (empty when missing).
stat() { printf '%s' "${S["$1|$2|$3"]-}"; }
# ms DIR CONFIG COLUMN [DECIMALS]: "mean ± std" of a column.
ms() {
  local m s d=${4:-2}
  m=$(stat "$1" "$2" "${3}_mean"); s=$(stat "$1" "$2" "${3}_std")
  if [ -z "$m" ]; then printf '–'
  elif [ -n "$s" ]; then LC_ALL=C printf '%.*f ± %.*f' "$d" "$m" "$d" "$s"
  else LC_ALL=C printf '%.*f' "$d" "$m"; fi
}
mean() { stat "$1" "$2" "${3}_mean"; }
num() { if [ -n "$1" ]; then LC_ALL=C printf '%.*f' "${2:-2}" "$1"; else printf '–'; fi; }
# pct A B: (A / B - 1) * 100 with a sign.
pct() { [ -n "$1" ] && [ -n "$2" ] && awk -v a="$1" -v b="$2" 'BEGIN { printf "%+.1f %%", (a / b - 1) * 100 }' || printf '–'; }
# paired DIR COLUMN CONFIG...: means of COLUMN over the trials where every CONFIG succeeded,
# then the number of those trials ("m1 m2 ... n").
paired() {
  local dir=$1 col=$2; shift 2
  awk -v col="$col" -v cfgs="$*" '
    function protect(s,   out, q, i, c) {
      out = ""; q = 0
      for (i = 1; i <= length(s); ++i) { c = substr(s, i, 1); if (c == "\"") q = !q; out = out ((q && c == ",") ? ";" : c) }
      return out }
    BEGIN { nc = split(cfgs, C, " ") }
    { $0 = protect($0); n = split($0, f, ",") }
    NR == 1 { for (i = 1; i <= n; ++i) { if (f[i] == "config") ci = i; if (f[i] == "trial") ti = i
                                          if (f[i] == "status") si = i; if (f[i] == col) vi = i }
              next }
    { k = f[ti] SUBSEP f[ci]; good[k] = (f[si] == "success"); val[k] = f[vi]; seen[f[ti]] = 1 }
    END { m = 0
          for (t in seen) { all = 1; for (j = 1; j <= nc; ++j) if (!good[t SUBSEP C[j]]) all = 0
                            if (all) { ++m; for (j = 1; j <= nc; ++j) sum[j] += val[t SUBSEP C[j]] } }
          for (j = 1; j <= nc; ++j) printf "%s ", (m ? sum[j] / m : "")
          print m }' "$dir/trials.csv"
}
ok() { stat "$1" "$2" success; }
# fallbacks DIR CONFIG: successful trials that returned the search trajectory.
fallbacks() {
  local m n
  m=$(stat "$1" "$2" used_search_fallback_mean); n=$(stat "$1" "$2" used_search_fallback_n)
  [ -n "$m" ] && awk -v m="$m" -v n="$n" 'BEGIN { printf "%d", m * n + 0.5 }' || printf '–'
}
total() { stat "$1" "$2" trials; }
wall() { awk -F'[:,]' '/"wall_s"/ { printf "%.0f", $2 }' "$1/bench.json"; }
verdict() { awk -v a="$1" -v op="$2" -v b="$3" 'BEGIN { r = (op == ">=") ? (a >= b) : (a <= b); print (r ? "**met**" : "**missed**") }'; }

# What the numbers mean and where they fall short of the paper (written after the full run of
# the date in docs/results.md; the verdicts above are computed, these paragraphs are not).
notes() {
cat <<'EOF'
## Where we fall short of the paper, and why

Written after the full run of 2026-12-13 at 12:20 UTC (4.5 min of benches, with the
workspace box of [optimizers.md](optimizers.md#the-workspace-box); the tables above are
regenerated by every run, this section is not). The Fig. 7 figures below are from a second
full run at 12:58 UTC, after the convergence rule was added. Elsewhere that run gave the
same statuses and clearances (Table 1's A* row: 7.5 POIs from optimisation instead of 7.6,
1.52 m POI error instead of 1.53). Its times differ from the first run's by the machine's
noise, so the times quoted here may differ a little from the tables. The per-trial rows behind each statement are
in `out/paper/`.

**Table 2, minimum distance (targets missed).** In the forest our minimum distance is
42.5 % above the FastPlanner-style baseline and 48.2 % above the EgoPlanner-style one
(paired means over 29 trials), not the paper's +115.7 % and +182.1 %; accumulated distance
is above both (met) and our planning time is 0.20 times the EgoPlanner-style baseline's
(met). In the buildings the same comparison gives +46.3 % and +33.6 % (28 trials).
The baselines behave as the paper describes them: the ESDF baseline's trajectories end at the
edge of its 0.5 m band (0.53 m, paper 0.51 m), the rebound baseline's close to the search
(0.51 m, paper 0.39 m). Ours reaches 0.75 m where the paper reports 1.10 m, for two
reasons visible in `out/paper/table2_forest/trials.csv`:

1. *Random queries in a cluttered scene.* The paper's Table 2 is one query (its Fig. 8; the
   ±0.01 m deviations of the baselines' path lengths say the 30 trials repeat it), in a
   region where 1.1 m of clearance exists. Our 30 trials are 30 different 12 m queries in a
   medium forest of 80 cylinders and 60 rings per 40 × 40 m, where the scene itself limits
   the clearance: even the ESDF baseline with its band widened to d_map = d_opt = 1.5 m
   reaches only 0.86 m on these queries (Fig. 9 above). In 4 of our trials no obstacle
   comes within d_map of the search, so no POI exists and our optimiser keeps the search's
   clearance (0.50 to 1.67 m).
2. *POIs only from the band.* An obstacle becomes a POI only after the search or an
   optimised trajectory passes within d_map = 0.5 m of it; obstacles between 0.5 and 1.5 m
   from every intermediate trajectory stay invisible to the optimiser. The Fig. 9 sweep
   shows the consequence: our minimum distance grows little beyond d_opt = 1 m (0.69 to
   0.77 m in the forest, 0.75 to 0.89 m in the buildings) while the ESDF baseline with
   d_map = d_opt grows further (0.86 m in the forest at d_opt = 1.5 m, 1.11 m in the
   buildings at 2 m, where only 24 of its 30 trials succeed), at 3.8 to 7.6 times our map +
   planning time.

Search fallbacks no longer pull our mean down: all 30 forest trials return an optimised
trajectory, and 29 of 30 in the buildings (the 30th is `unsafe`: its optimised trajectory
touches a building and its search trajectory fails the check too). In none of this run's
4,020 trials did a trajectory fail validation by leaving the map (the generated scenes have
no ground or ceiling; every optimizer now keeps its control points inside the map's bounds
shrunk by the body radius). The 19 search fallbacks and 28 `unsafe` results of the whole run
all come from the vehicle body touching an obstacle, in 44 of the 47 together with a speed or
acceleration limit broken by a large detour.

**Mapping time.** Our mapping times are 40 to 96 ms for the heuristic map and 189 to 310 ms
for the ESDF over 40 × 40 × 5 m, 11 to 62 ms for the point map, and 465 to 697 ms for the
heuristic map over 80 × 80 × 5 m (Fig. 7), against the paper's 9 to 36 ms: Table 1's
heuristic map takes 40 to 54 ms (paper 35 to 36 ms), Table 2's 66 and 79 ms (paper 9.09 and
20.86 ms). Every map here covers the whole scene (40 × 40 × 5 m or 80 × 80 × 5 m at 0.1 m,
8 to 32 million voxels, 61,000 to 857,000 of them occupied) while the paper's Table 2 map
covers the query's surroundings (12 × 28 × 3 m in its Fig. 8). The order of the three maps
is the paper's, point map < heuristic map < ESDF, in 11 of the 12 Fig. 5 points (at high
density and d_opt 0.5 m the heuristic map builds in 59.6 ms, the point map in 61.7). Unlike the paper's Fig. 5, the ESDF's
mapping time does not grow with its band in this run (264 to 189 ms from d_map 0.5 to 2 m in
the low-density forest); what grows with it is the search time over it (3.2 to 140 ms).

**Fig. 7, refinement loops (targets missed).** Within two loops: 93.0 / 83.7 / 74.1 % (low,
medium, high) against the paper's 99.7 / 95.7 / 93.9 %; the loop count reaches the cap of 8
(paper: never more than 4). If the paper counts map rebuilds rather than optimisations
(ours minus one), ours would be 96.9 / 92.9 / 87.7 % within two, still below. Our refinement
loop offers as POIs the closest obstacles of samples every voxel along each optimised
trajectory, and in dense scenes each optimisation uncovers a few new ones, so the long tail
comes from trajectories that slide along obstacles; keeping the trajectories inside the map
does not shorten it. Nor does the paper's second stopping rule, "or the trajectory
converges" (`planner.converge_tolerance`, 0.05 m): a quick run (30 queries per density,
2026-12-13) gave the same counts with and without it, and the full run of 12:58 UTC moved
the three figures by 0.1, 0 and 0.2 points (92.9 / 83.7 / 73.9 % without it, at 12:20),
because in queries that need more
than one loop every optimisation moves the control points by 0.26 to 1.1 m (9 of 12
high-density queries, `report.json` `loop_details`):
each loop's new POIs reshape the trajectory, and L-BFGS stops at its 200-evaluation cap in
most first loops (600 evaluations changed the count of 1 of 7 such queries, from 4 to 1). No validated trajectory collided (0 in 3,000 queries); 1 / 4 / 9
queries ended `unsafe` (the planner refused: neither the optimised nor the search
trajectory passed the check) and 0 / 0 / 5 returned the search trajectory, every one of
them because the optimised trajectory's body touched an obstacle. The 1,000 queries per
density are the paper's count, in one 80 × 80 × 5 m scene per density (`--vary query`), as
its Fig. 7a suggests.

**Table 1.** The order of the search times is the paper's (hybrid A* 2.3 ms < JPS 19.6 ms <
A* 36.0 ms; paper 0.61 / 3.83 / 9.18 ms), the optimisation times are near-equal (6.7 to
8.7 ms; paper 15.9 to 25.9 ms), and A* records the most POIs (126); but our hybrid A*
records more POIs than JPS (45 vs 34, paper 13 vs 135) and our "POI error" is 1.5 to 3.7 m
instead of 0.03 to 0.38 m. The paper does not define where it measures the error; ours is the
mean e_d over samples every 0.1 m of the whole 36 m trajectory wherever the map answers, and
far from every POI the fused distance d_S overestimates by metres (the dark red of Fig. 6's
e_d maps). The paper's Table 1 is one query repeated; ours changes the scene every trial.

**Fig. 5 and Fig. 9.** The paper gives these as plots without numbers, so only the trends can
be compared. The ESDF's search time grows with d_opt (its band grows with it: 3.2 to 140,
11 to 242 and 13 to 329 ms from d_opt 0.5 to 2 m at low, medium and high density) while the
heuristic map's stays at 1.6 to 4.6 ms, as in the paper; the point map builds fastest but
pays in search time (12 to 26 ms). Average clearance is nearly the same for all three maps
at d_opt 0.5 m and grows with d_opt at every density, to 2.55 / 2.65 / 2.65 m (heuristic
map / ESDF / point map) from 2.18 m at low density, to 1.90 / 1.98 / 1.98 m from 1.50 m at
medium and to 1.62 / 1.75 / 1.64 m from 1.30 m at high density; the minimum clearance at
high density stays between 0.34 and 0.51 m for every map and d_opt, set by the narrowest
gaps of the 36 m query through the whole forest.

**Timing in general.** This run had the machine (2-core AMD EPYC VM) to itself: the 1-minute
load stayed between 0.4 and 1.7, and each configuration's mean map + planning wall time was
0.75 to 0.99 of the worker's CPU time. Every timing experiment ran with `--jobs 1`; Fig. 7
(loop counts) with two jobs. The paper configurations give every searcher a 1 s budget
instead of hybrid A*'s default 100 ms, which ran out in ESDF and point-map runs on a loaded
machine in earlier runs (its one-shot and clearance checks query those maps slowly).
EOF
}

cpu=$(lscpu 2>/dev/null | awk -F: '/Model name/ { gsub(/^ +/, "", $2); print $2; exit }')
cores=$(nproc 2>/dev/null || echo "?")
elapsed=$(( finished - started ))
R=$RUNS
md="$OUT/results.md"
{
cat <<EOF
# Results: the paper's experiments with \`poiplan bench\`

This page puts our measurements beside the numbers of Li et al., "POI-Guided Heuristic
Mapping for UAV Motion Planning with Bounded Distance Updates", *Drones* 2026, 10(5), 332
(§4.1). It is generated by one command, \`scripts/reproduce-paper.sh\` (\`--quick\` for small
trial counts; CI runs \`--ci\`, the same pipeline on small scenes). Every number below was
measured in that run; nothing is copied from elsewhere except the columns marked *paper*.

- **Run**: \`$mode\`, $(date -u +%Y-%m-%d), $((elapsed / 60)) min $((elapsed % 60)) s wall time for all experiments.
- **Machine**: ${cpu:-unknown}, $cores cores, possibly shared with other work while it ran (so wall
  times are noisy; the \`CPU\` columns are the worker's CPU time). The paper used a
  single-threaded Intel Core i7-9700K at 3.6 GHz.
- **Trials**: trial *t* of every configuration in an experiment runs on the same scene
  (\`scene.seed + t\`) and query (\`query.seed + t\`), so comparisons are paired; means ±
  sample standard deviations are over the successful trials. Per-trial rows, summaries,
  the OMPL benchmark log and all figures are in the bench folders (\`${R#"$ROOT"/}/\`, not in git).
- How \`poiplan bench\` works, its files and its options: [performance.md](performance.md#whole-runs-poiplan-bench).
- These runs use the paper's POI and loop rules (\`configs/paper/*\`: \`poi_radius: band\`, \`poi_tolerance: 0\`). POIs out to \`d_opt\`, the default since 2026-12-16, against the full-information oracle on ten scene kinds, and Fig. 7 with them: [results-poi.md](results-poi.md).

EOF

# ---------------------------------------------------------------- Table 2 ---
cat <<EOF
## Table 2 (§4.1.4): ours vs FastPlanner-style vs EgoPlanner-style

\`configs/paper/table2_*.yaml\`: d_map 0.5 m, d_opt 1.5 m, λ_s/λ_f/λ_o 2.0/0.01/1.0, random
start/goal pairs 12 m apart in a 40 × 40 × 5 m medium forest or buildings scene, $T_TABLE2
trials each, \`--jobs 1\`. Planning time is search to validated trajectory; the paper's
"min distance" and "accumulated distance" are our \`min_clearance\` and
\`accumulated_clearance\` (ground-truth distance to the obstacle points, sampled every 0.1 m).

| scene | method | ok | mapping [ms] | planning [ms] | CPU [ms] | path length [m] | min distance [m] | accum. distance [m] | paper: mapping / planning / length / min / accum. |
|---|---|---|---|---|---|---|---|---|---|
EOF
paper_t2() {
  case "$1_$2" in
    forest_ours) echo "9.09 / 8.26 / 14.54 / 1.10 / 120.39" ;;
    forest_egoplanner) echo "8.86 / 6.81 / 13.86 / 0.39 / 113.42" ;;
    forest_fastplanner) echo "9.09 / 3.76 / 13.10 / 0.51 / 94.61" ;;
    buildings_ours) echo "20.86 / 12.46 / 12.32 / 0.69 / 78.12" ;;
    buildings_egoplanner) echo "19.75 / 5.89 / 11.42 / 0.39 / 72.60" ;;
    buildings_fastplanner) echo "20.86 / 3.83 / 11.45 / 0.54 / 67.22" ;;
  esac
}
for scene in forest buildings; do
  for m in ours fastplanner egoplanner; do
    d="$R/table2_$scene"; c="table2_${m}_$scene"
    echo "| $scene | $m | $(ok "$d" "$c")/$(total "$d" "$c") | $(ms "$d" "$c" map_ms) | $(ms "$d" "$c" planning_ms) | $(ms "$d" "$c" cpu_ms 0) | $(ms "$d" "$c" path_length) | $(ms "$d" "$c" min_clearance) | $(ms "$d" "$c" accumulated_clearance 1) | $(paper_t2 $scene $m) |"
  done
done
f="$R/table2_forest"
T2=(table2_ours_forest table2_fastplanner_forest table2_egoplanner_forest)
read -r o_min fp_min eg_min n_pair <<<"$(paired "$f" min_clearance "${T2[@]}")"
read -r o_acc fp_acc eg_acc _ <<<"$(paired "$f" accumulated_clearance "${T2[@]}")"
read -r o_pl fp_pl eg_pl _ <<<"$(paired "$f" planning_ms "${T2[@]}")"
read -r o_cpu fp_cpu eg_cpu _ <<<"$(paired "$f" cpu_ms "${T2[@]}")"
r_fp=$(awk -v a="$o_min" -v b="$fp_min" 'BEGIN { print (a / b - 1) * 100 }')
r_eg=$(awk -v a="$o_min" -v b="$eg_min" 'BEGIN { print (a / b - 1) * 100 }')
r_pl=$(awk -v a="$o_pl" -v b="$eg_pl" 'BEGIN { print a / b }')
cat <<EOF

Relative results in the forest, ours against each baseline (the issue's targets), paired: means
over the $n_pair trials in which all three methods returned a validated trajectory:

| measure | ours vs FastPlanner-style | ours vs EgoPlanner-style | paper | target | verdict |
|---|---|---|---|---|---|
| min distance | $(pct "$o_min" "$fp_min") | $(pct "$o_min" "$eg_min") | +115.7 % / +182.1 % | ≥ +100 % / ≥ +150 % | $(verdict "$r_fp" ">=" 100) / $(verdict "$r_eg" ">=" 150) |
| accumulated distance | $(pct "$o_acc" "$fp_acc") | $(pct "$o_acc" "$eg_acc") | +27.3 % / +6.2 % | above both | $(verdict "$o_acc" ">=" "$fp_acc") / $(verdict "$o_acc" ">=" "$eg_acc") |
| planning time | $(pct "$o_pl" "$fp_pl") | $(pct "$o_pl" "$eg_pl") ($(num "$r_pl") ×) | +35.0 % / +10.7 % (map + planning) | ≤ 1.5 × EgoPlanner-style | $(verdict "$r_pl" "<=" 1.5) |
| CPU time (map + planning) | $(pct "$o_cpu" "$fp_cpu") | $(pct "$o_cpu" "$eg_cpu") | | | |

![Table 2 forest clearance](images/results_table2_forest_clearance.png)
![Table 2 buildings clearance](images/results_table2_buildings_clearance.png)
![Table 2 forest planning time](images/results_table2_forest_time.png)
![Table 2 buildings planning time](images/results_table2_buildings_time.png)

EOF

# ------------------------------------------------------------------ Fig. 7 ---
cat <<EOF
## Fig. 7 (§4.1.3): refinement loops

\`configs/paper/fig7_*.yaml\`: one $( [ $mode = ci ] && echo "20 × 20 × 3" || echo "80 × 80 × 5" ) m forest per density, $T_FIG7 random
queries 10 m apart in it (\`--vary query\`; each worker starts from the map built once), heuristic
map d_map 0.5, hybrid A* d_sear 0.2, d_opt 1.0, λ 2.0/0.01/1.0, 3 m/s, 2 m/s², \`--jobs $JOBS\`.
"Loops" counts optimisations of the refinement loop (1 = no new POI after the first; the
planner stops at \`planner.max_loops\` = 8). "Collisions": validated trajectories whose body
sphere (0.15 m) reaches an obstacle point of the ground truth. "Search fallback": the
optimised trajectory failed validation and the (valid) search trajectory was returned.

| density | ok | within two loops | paper | max loops | paper | collisions | search fallback | search failed / unsafe / error |
|---|---|---|---|---|---|---|---|---|
EOF
for density in low medium high; do
  d="$R/fig7"; c="fig7_$density"
  paper=$(case $density in low) echo 99.7;; medium) echo 95.7;; high) echo 93.9;; esac)
  le2=$(stat "$d" "$c" within_two_loops_pct)
  echo "| $density | $(ok "$d" "$c")/$(total "$d" "$c") | $(num "$le2" 1) % $( [ -n "$le2" ] && verdict "$le2" ">=" "$paper") | $paper % | $(stat "$d" "$c" max_loops) | 4 | $(stat "$d" "$c" collisions) | $(fallbacks "$d" "$c") | $(stat "$d" "$c" search_failed) / $(stat "$d" "$c" unsafe) / $(stat "$d" "$c" error) |"
done
cat <<EOF

Loops per trial: mean $(ms "$R/fig7" fig7_low loops) (low), $(ms "$R/fig7" fig7_medium loops) (medium),
$(ms "$R/fig7" fig7_high loops) (high); planning time $(ms "$R/fig7" fig7_low planning_ms 1),
$(ms "$R/fig7" fig7_medium planning_ms 1), $(ms "$R/fig7" fig7_high planning_ms 1) ms (measured with $JOBS jobs).

![Fig. 7 refinement loops](images/results_fig7.png)

EOF

# ---------------------------------------------------------------- Table 1 ---
cat <<EOF
## Table 1 (§4.1.2) and Fig. 6: searchers with the heuristic map

\`configs/paper/table1_*.yaml\`: medium forest 40 × 40 × 5 m, start (-18, 0, 1.5) to goal
(18, 0, 1.5) (a 36 m query; the scene changes per trial), heuristic map d_map 0.5, d_sear 0.2,
d_opt 1.0, $T_TABLE1 trials, \`--jobs 1\`. "POI err." is the mean distance error e_d (Eq. 14) of
the map along the trajectory, after the search with only the search's POIs and after the
optimisation with all of them (where the map answers). Paper values in brackets.

| searcher | ok | mapping [ms] | search [ms] | POIs (search) | POI err. [m] | min / avg safety [m] | optimize [ms] | POIs (opt.) | POI err. [m] | min / avg safety [m] |
|---|---|---|---|---|---|---|---|---|---|---|
EOF
paper_t1() {
  case $1 in
    astar) echo "35.85|9.18|372|0.30|0.22 / 0.87|25.94|2|0.22|0.68 / 1.16" ;;
    jps) echo "35.28|3.83|135|0.21|0.31 / 0.73|20.97|0|0.03|0.68 / 1.25" ;;
    hybrid_astar) echo "35.72|0.61|13|0.38|0.34 / 1.05|15.89|7|0.30|0.69 / 1.23" ;;
    *) echo "–|–|–|–|–|–|–|–|–" ;;
  esac
}
for s in astar jps hybrid_astar ompl_rrtconnect; do
  d="$R/table1"; c="table1_$s"
  IFS='|' read -r p1 p2 p3 p4 p5 p6 p7 p8 p9 <<<"$(paper_t1 $s)"
  echo "| $s | $(ok "$d" "$c")/$(total "$d" "$c") | $(ms "$d" "$c" map_ms) ($p1) | $(ms "$d" "$c" search_ms) ($p2) | $(num "$(mean "$d" "$c" pois_search)" 1) ($p3) | $(num "$(mean "$d" "$c" search_poi_error)") ($p4) | $(num "$(mean "$d" "$c" search_min_clearance)") / $(num "$(mean "$d" "$c" search_mean_clearance)") ($p5) | $(ms "$d" "$c" optimize_ms) ($p6) | $(num "$(mean "$d" "$c" pois_optimization)" 1) ($p7) | $(num "$(mean "$d" "$c" final_poi_error)") ($p8) | $(num "$(mean "$d" "$c" min_clearance)") / $(num "$(mean "$d" "$c" mean_clearance)") ($p9) |"
done
cat <<EOF

Fig. 6: the first trial of each searcher: the map slice at flight height with the search path
and the trajectory, then e_d (0 to 5 m) and e_g (0 to 2) of the final heuristic map (grey: the
map has no distance there: outside the band and with no POI to fall back on).

![Fig. 6 heat maps](images/results_fig6.png)
![Table 1 times](images/results_table1_time.png)

EOF

cat <<EOF
### Table 1 beyond the paper: 3-D structure

The same searcher configurations in scenes the paper has no counterpart for (docs/scenes.md
"Halls and canopies"): the medium \`hall\` (walls from floor to ceiling whose windows are the only
way on) and the medium \`canopy\` (trunks with level branches across the flight heights),
$T_3D random queries each (\`--vary query\`, the same in every row), every searcher with the
budget of its Table 1 configuration. "(path)" is hybrid A* with \`poi_source: path\` (POIs along
the chosen trajectory, the default outside configs/paper); the other rows record the paper's way.

| scene | searcher | ok | search [ms] | POIs (search) | POIs (all) | loops | min / avg safety [m] |
|---|---|---|---|---|---|---|---|
EOF
for kind in hall canopy; do
  d="$R/table1_$kind"
  for c in table1_astar table1_jps table1_hybrid_astar table1_hybrid_astar@poi_source=path table1_ompl_rrtconnect; do
    name=${c#table1_}; name=${name/@poi_source=path/ (path)}
    echo "| $kind | $name | $(ok "$d" "$c")/$(total "$d" "$c") | $(ms "$d" "$c" search_ms) | $(num "$(mean "$d" "$c" pois_search)" 1) | $(num "$(mean "$d" "$c" pois)" 1) | $(num "$(mean "$d" "$c" loops)" 2) | $(num "$(mean "$d" "$c" min_clearance)") / $(num "$(mean "$d" "$c" mean_clearance)") |"
  done
done
echo

# ------------------------------------------------------------------ Fig. 5 ---
cat <<EOF
## Fig. 5 (§4.1.1): heuristic map vs ESDF vs point map

\`configs/paper/fig5_*.yaml\`: start (-18, 0, 1.5) to goal (18, 0, 1.5) in a 40 × 40 × 5 m
forest, d_opt in {$(echo $DOPTS | sed 's/ /, /g')} m with d_map = d_opt / 2 (heuristic) and
d_map = d_opt (ESDF), $T_FIG5 trial(s) per point, \`--jobs 1\`. The paper gives Fig. 5 as plots
only (no numbers), so we compare the trends it describes: the ESDF's mapping time grows with
its band while the heuristic map's stays low, the point map pays in search and optimisation
time, and the average clearance of all three follows d_opt.

EOF
for density in $DENSITIES; do
  d="$R/fig5_$density"
  echo "### $density density"
  echo
  echo "| map | d_opt [m] | ok | mapping [ms] | search [ms] | optimize [ms] | mean clearance [m] | min clearance [m] |"
  echo "|---|---|---|---|---|---|---|---|"
  for m in heuristic esdf point; do
    for x in $DOPTS; do
      case $m in
        heuristic) c="fig5_heuristic@d_opt=$x@d_map=$(half "$x")" ;;
        esdf) c="fig5_esdf@d_opt=$x@d_map=$x" ;;
        point) c="fig5_point@d_opt=$x" ;;
      esac
      echo "| $m | $x | $(ok "$d" "$c")/$(total "$d" "$c") | $(ms "$d" "$c" map_ms 1) | $(ms "$d" "$c" search_ms 1) | $(ms "$d" "$c" optimize_ms 1) | $(ms "$d" "$c" mean_clearance) | $(ms "$d" "$c" min_clearance) |"
    done
  done
  echo
  echo "![Fig. 5 $density](images/results_fig5_$density.png)"
  echo
done

# ------------------------------------------------------------------ Fig. 9 ---
cat <<EOF
## Fig. 9 (§4.1.4): safety and runtime over d_opt

The Table 2 configurations with d_opt in {$(echo $DOPTS | sed 's/ /, /g')} m: ours keeps d_map 0.5, the
FastPlanner-style baseline gets d_map = d_opt so that its ESDF reaches the target. $T_FIG9 trial(s) (paper: 30)
per point, \`--jobs 1\`. The paper shows Fig. 9 as plots only: at equal safety, ours needs less
time than an ESDF that must be updated out to d_opt.

| scene | d_opt [m] | ours: map + planning [ms] | ours: min / mean clearance [m] | FastPlanner-style: map + planning [ms] | FastPlanner-style: min / mean clearance [m] |
|---|---|---|---|---|---|
EOF
for scene in forest buildings; do
  d="$R/fig9_$scene"
  for x in $DOPTS; do
    a="table2_ours_$scene@d_opt=$x"; b="table2_fastplanner_$scene@d_opt=$x@d_map=$x"
    echo "| $scene | $x | $(ms "$d" "$a" total_ms 1) | $(num "$(mean "$d" "$a" min_clearance)") / $(num "$(mean "$d" "$a" mean_clearance)") | $(ms "$d" "$b" total_ms 1) | $(num "$(mean "$d" "$b" min_clearance)") / $(num "$(mean "$d" "$b" mean_clearance)") |"
  done
done
cat <<EOF

![Fig. 9 forest](images/results_fig9_forest.png)
![Fig. 9 buildings](images/results_fig9_buildings.png)

EOF

# ---------------------------------------------------------------- ablation ---
cat <<EOF
## Optimizer ablation (beyond the paper): L-BFGS vs Ipopt

\`configs/paper/ablation_*.yaml\`: the same $T_ABL random 10 m queries in the medium forest,
heuristic map and hybrid A*, d_opt 1.0; Ipopt holds the speed and acceleration limits as
constraints (λ_f = 0).

| optimizer | ok | optimize [ms] | planning [ms] | loops | path length [m] | min clearance [m] | mean clearance [m] | max speed [m/s] | max acc [m/s²] |
|---|---|---|---|---|---|---|---|---|---|
EOF
for o in nlopt_lbfgs ipopt; do
  d="$R/ablation"; c="ablation_$o"
  echo "| $o | $(ok "$d" "$c")/$(total "$d" "$c") | $(ms "$d" "$c" optimize_ms) | $(ms "$d" "$c" planning_ms) | $(ms "$d" "$c" loops 1) | $(ms "$d" "$c" path_length) | $(ms "$d" "$c" min_clearance) | $(ms "$d" "$c" mean_clearance) | $(ms "$d" "$c" max_speed) | $(ms "$d" "$c" max_acc) |"
done
echo
echo "![Ablation times](images/results_ablation_time.png)"
echo

# ------------------------------------------------------------ wall times ---
echo "## Wall time per experiment"
echo
echo "| experiment | runs | wall time [s] |"
echo "|---|---|---|"
for dir in "$R"/*/; do
  dir=${dir%/}
  [ -f "$dir/bench.json" ] || continue
  echo "| $(basename "$dir") | $(($(wc -l <"$dir/trials.jsonl"))) | $(wall "$dir") |"
done
echo
[ $mode = ci ] || notes
} >"$md"
echo "wrote $md and $IMG/results_*.png ($((elapsed / 60)) min $((elapsed % 60)) s of benches)" >&2
