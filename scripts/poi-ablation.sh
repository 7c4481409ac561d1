#!/usr/bin/env bash
# POI-rule ablation (issue 12): the paper's rule (POIs from the band only), POIs out to
# d_opt, and the full-information oracle (an ESDF with d_map = d_opt), on the same paired
# queries in every scene kind; writes a Markdown table of medians and ratios.
#
#   scripts/poi-ablation.sh [--trials N] [--poiplan BIN] [--out DIR] [--doc FILE] [--kinds "K..."]
#
#   --trials   queries per scene kind (default 20), 15 m apart (Table 2's setting: d_map 0.5,
#              d_opt 1.5); every configuration plans the same ones
#   --poiplan  the binary (default build/bin/poiplan)
#   --out      where the bench folders go (default out/poi-ablation)
#   --doc      where the Markdown table goes (default OUT/poi-ablation.md); a file with the
#              markers of docs/results-poi.md gets the table between them
#   --kinds    scene kinds, each generator:density or file:PATH (default: every generator at
#              medium, the forest at low and high too, and ../shared/maps/*.pcd when present)
#
# Planning runs without wall-clock budgets (planner and searcher time_budget_ms 0): node,
# iteration and loop counts end the work, so the clearances do not depend on the machine.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
POIPLAN=$ROOT/build/bin/poiplan
OUT=$ROOT/out/poi-ablation
DOC=""
TRIALS=20
KINDS=""
while [ $# -gt 0 ]; do
  case $1 in
    --trials) TRIALS=$2; shift ;;
    --poiplan) POIPLAN=$2; shift ;;
    --out) OUT=$2; shift ;;
    --doc) DOC=$2; shift ;;
    --kinds) KINDS=$2; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "poi-ablation.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ $TRIALS =~ ^[0-9]+$ ]] && [ "$TRIALS" -gt 0 ] ||
  { echo "poi-ablation.sh: --trials '$TRIALS' is not a positive whole number" >&2; exit 2; }
[ -x "$POIPLAN" ] || { echo "poi-ablation.sh: no poiplan at '$POIPLAN'; build first (scripts/setup.sh)" >&2; exit 2; }
DOC=${DOC:-$OUT/poi-ablation.md}
CFG=$ROOT/configs/ablation
CONFIGS=(poi_band poi_d_opt oracle_esdf)
if [ -z "$KINDS" ]; then
  KINDS="forest:low forest:medium forest:high buildings:medium pillars:medium trees:medium"
  for g in poles boulders plates hall canopy; do
    "$POIPLAN" check "$CFG/poi_band.yaml" --set scene.generator=$g >/dev/null 2>&1 && KINDS="$KINDS $g:medium"
  done
  for f in "$ROOT"/../shared/maps/*.pcd; do
    [ -f "$f" ] && [[ $f != *_compressed.pcd ]] && KINDS="$KINDS file:$(cd "$(dirname "$f")" && pwd)/$(basename "$f")"
  done
fi
mkdir -p "$OUT"
UNTIMED=(--set planner.time_budget_ms=0 --set searcher.params.time_budget_ms=0)

started=$(date +%s)
for kind in $KINDS; do
  name=${kind//[:\/]/_}; name=${name#file__}
  scene=()
  case $kind in
    file:*) scene=(--set scene.file="${kind#file:}" --set scene.margin=0.5) ;;
    *:*) scene=(--set scene.generator="${kind%%:*}" --set scene.density="${kind#*:}") ;;
    *) echo "poi-ablation.sh: scene kind '$kind' is not generator:density or file:PATH" >&2; exit 2 ;;
  esac
  echo "== $kind" >&2
  args=()
  for c in "${CONFIGS[@]}"; do args+=("$CFG/$c.yaml"); done
  "$POIPLAN" bench "${args[@]}" "${scene[@]}" "${UNTIMED[@]}" --vary query --trials "$TRIALS" \
    --jobs "$(nproc 2>/dev/null || echo 2)" --quiet --name "poi_$name" --out "$OUT/$name" >&2
done
finished=$(date +%s)

# paired DIR COLUMN STAT: STAT (median | max) of COLUMN for each configuration over the trials
# where all of them succeeded, then the number of those trials.
paired() {
  awk -v col="$2" -v what="$3" -v cfgs="${CONFIGS[*]}" '
    function protect(s,   out, q, i, c) {
      out = ""; q = 0
      for (i = 1; i <= length(s); ++i) { c = substr(s, i, 1); if (c == "\"") q = !q; out = out ((q && c == ",") ? ";" : c) }
      return out }
    function median(a, n,   i, j, t) {
      for (i = 2; i <= n; ++i) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; --j) a[j + 1] = a[j]; a[j + 1] = t }
      return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2 }
    BEGIN { nc = split(cfgs, C, " ") }
    { $0 = protect($0); n = split($0, f, ",") }
    NR == 1 { for (i = 1; i <= n; ++i) { if (f[i] == "config") ci = i; if (f[i] == "trial") ti = i
                                          if (f[i] == "status") si = i; if (f[i] == col) vi = i }
              next }
    { k = f[ti] SUBSEP f[ci]; good[k] = (f[si] == "success"); val[k] = f[vi]; seen[f[ti]] = 1 }
    END { m = 0
          for (t in seen) { all = 1; for (j = 1; j <= nc; ++j) if (!good[t SUBSEP C[j]]) all = 0
                            if (!all) continue
                            ++m; for (j = 1; j <= nc; ++j) v[j, m] = val[t SUBSEP C[j]] }
          for (j = 1; j <= nc; ++j) {
            if (!m) { printf "- "; continue }
            delete a; mx = v[j, 1]
            for (i = 1; i <= m; ++i) { a[i] = v[j, i]; if (v[j, i] > mx) mx = v[j, i] }
            printf "%s ", (what == "max" ? mx : median(a, m)) }
          print m }' "$1/trials.csv"
}
ok() { awk -F, -v c="$2" 'NR > 1 && $1 == c { n++; if ($0 ~ /,success,/) s++ } END { printf "%d/%d", s, n }' "$1/trials.csv"; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "-" || b == "-" || b == 0) print "–"; else printf "%.2f", a / b }'; }
f2() { [ "$1" = "-" ] && printf '–' || LC_ALL=C printf '%.2f' "$1"; }

table=$(mktemp)
{
  echo "| scene | paired | min clearance: band / d_opt / oracle [m] | ratio to oracle: band / d_opt | mean clearance: band / d_opt / oracle [m] | loops median (max): band / d_opt | POIs median: band / d_opt (beyond band) | planning median [ms]: band / d_opt / oracle | map median [ms]: heuristic / oracle | succeeded: band / d_opt / oracle |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for kind in $KINDS; do
    name=${kind//[:\/]/_}; name=${name#file__}
    d=$OUT/$name
    [ -f "$d/trials.csv" ] || continue
    read -r mb md mo n < <(paired "$d" min_clearance median)
    read -r ab ad ao _ < <(paired "$d" mean_clearance median)
    read -r lb ld _ _ < <(paired "$d" loops median)
    read -r xb xd _ _ < <(paired "$d" loops max)
    read -r pb pd _ _ < <(paired "$d" pois median)
    read -r _ qd _ _ < <(paired "$d" pois_beyond median)
    read -r tb td to _ < <(paired "$d" planning_ms median)
    read -r gb _ go _ < <(paired "$d" map_ms median)
    label=${kind#file:}; label=${label##*/}
    echo "| $label | $n | $(f2 "$mb") / $(f2 "$md") / $(f2 "$mo") | $(ratio "$mb" "$mo") / **$(ratio "$md" "$mo")** | $(f2 "$ab") / $(f2 "$ad") / $(f2 "$ao") | ${lb%.*} (${xb%.*}) / ${ld%.*} (${xd%.*}) | ${pb%.*} / ${pd%.*} (${qd%.*}) | $(f2 "$tb") / $(f2 "$td") / $(f2 "$to") | $(f2 "$gb") / $(f2 "$go") | $(ok "$d" poi_band) / $(ok "$d" poi_d_opt) / $(ok "$d" oracle_esdf) |"
  done
  echo
  echo "$TRIALS queries per scene kind, 15 m apart; $(($finished - $started)) s of benches on $(nproc) core(s), $(date -u '+%Y-%m-%d %H:%M UTC'); \`scripts/poi-ablation.sh\`."
} >"$table"
# Into --doc between its markers (the prose around them stays), or the table alone.
begin='<!-- begin: generated by scripts/poi-ablation.sh -->' end='<!-- end: generated -->'
if [ -f "$DOC" ] && grep -qF "$begin" "$DOC" && grep -qF "$end" "$DOC"; then
  awk -v b="$begin" -v e="$end" -v t="$table" '
    $0 == b { print; while ((getline line < t) > 0) print line; skip = 1; next }
    $0 == e { skip = 0 }
    !skip' "$DOC" >"$DOC.new" && mv "$DOC.new" "$DOC"
else
  cp "$table" "$DOC"
fi
cat "$table"
rm -f "$table"
