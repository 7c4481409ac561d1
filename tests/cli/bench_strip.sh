# Sourced by the bench tests: bench_strip FILE prints trials.csv without the columns that are
# times (*_ms), which vary from run to run. Commas inside quoted fields (the scene
# description) are protected first.
bench_strip() {
  awk 'function protect(s,   out, q, i, c) {
         out = ""; q = 0
         for (i = 1; i <= length(s); ++i) { c = substr(s, i, 1); if (c == "\"") q = !q; out = out ((q && c == ",") ? ";" : c) }
         return out }
       { $0 = protect($0); n = split($0, f, ",") }
       NR == 1 { for (i = 1; i <= n; ++i) keep[i] = (f[i] !~ /_ms$/) }
       { line = ""; for (i = 1; i <= n; ++i) if (keep[i]) line = line f[i] ","; print line }' "$1"
}
