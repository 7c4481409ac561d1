#!/usr/bin/env bash
# layering.sh SOURCE_DIR: the framework's libraries depend only downward (docs/architecture.md):
#   core <- io <- {sim, render} <- experiments (sim and render are siblings: render draws
#   what it is given, a distance or error function included), and plugins see the core only.
# Fails naming the file and the include that breaks the order, or a cycle among the framework's
# headers and sources (A includes B includes ... A).
set -euo pipefail
root=$1
status=0
rank() { case $1 in core) echo 0 ;; io) echo 1 ;; sim) echo 2 ;; render) echo 3 ;; experiments) echo 4 ;; *) echo 9 ;; esac; }
# The library a poiplan/ include belongs to: poiplan/io/x.hpp -> io; poiplan/x.hpp -> core.
owner() {
  local inc=$1
  case $inc in
    poiplan/io/*) echo io ;; poiplan/sim/*) echo sim ;; poiplan/render/*) echo render ;;
    poiplan/experiments/*) echo experiments ;; poiplan/*/*) echo plugin ;; poiplan/*) echo core ;;
  esac
}
allowed() {  # may library $1 include from library $2?
  local a=$1 b=$2
  [ "$a" = "$b" ] && return 0
  # render and experiments reach io privately; sim needs io for scene files.
  case "$a:$b" in
    io:core|sim:core|sim:io|render:core|render:io) return 0 ;;
    experiments:core|experiments:io|experiments:sim|experiments:render) return 0 ;;
  esac
  return 1
}
for lib in core io sim render experiments; do
  while IFS= read -r line; do
    file=${line%%:*}
    inc=$(sed -E 's/.*#include [<"]([^>"]+)[>"].*/\1/' <<<"$line")
    dep=$(owner "$inc")
    [ -n "$dep" ] || continue
    if ! allowed "$lib" "$dep"; then
      echo "FAIL: ${file#$root/} (library $lib) includes $inc (library $dep): $lib may not depend on $dep"
      status=1
    fi
  done < <(grep -rHE '#include [<"]poiplan/' "$root/framework/$lib" || true)
done
# Plugins see the core's headers and their own families' (poiplan/<family>_common/...).
while IFS= read -r line; do
  file=${line%%:*}
  inc=$(sed -E 's/.*#include [<"]([^>"]+)[>"].*/\1/' <<<"$line")
  case $(owner "$inc") in
    io|sim|render|experiments)
      # A plugin's own tests may use the framework's test helpers, never its code.
      echo "FAIL: ${file#$root/} includes $inc: plugins depend on the core only"; status=1 ;;
  esac
done < <(grep -rHE '#include [<"]poiplan/' "$root/plugins" --include=*.cpp --include=*.hpp || true)

# No include cycle among the framework's files: a depth-first search over "A includes B".
declare -A path_of edges colour
while IFS= read -r f; do
  rel=${f#$root/framework/}
  lib=${rel%%/*}
  case $rel in
    */include/*) key=${rel#*/include/} ;;   # poiplan/sim/scene.hpp
    *) key=$lib/${rel##*/} ;;               # sim/scene_random.hpp (private)
  esac
  path_of[$key]=$f
done < <(find "$root/framework" -name '*.hpp' -o -name '*.cpp')
for key in "${!path_of[@]}"; do
  f=${path_of[$key]}
  lib=${f#$root/framework/}; lib=${lib%%/*}
  deps=""
  while IFS= read -r inc; do
    if [ -n "${path_of[$inc]+x}" ]; then deps+=" $inc"
    elif [ -n "${path_of[$lib/$inc]+x}" ]; then deps+=" $lib/$inc"; fi
  done < <(sed -nE 's/^#include "([^"]+)".*/\1/p' "$f")
  edges[$key]=$deps
done
visit() {
  local k=$1 trail=$2
  colour[$k]=grey
  for d in ${edges[$k]}; do
    if [ "${colour[$d]:-white}" = grey ]; then
      echo "FAIL: include cycle: $trail -> $d"; status=1
    elif [ "${colour[$d]:-white}" = white ]; then
      visit "$d" "$trail -> $d"
    fi
  done
  colour[$k]=black
}
for key in "${!path_of[@]}"; do
  [ "${colour[$key]:-white}" = white ] && visit "$key" "$key"
done
[ $status = 0 ] && echo "PASS: ${#path_of[@]} framework files, libraries in order, no include cycle"
exit $status
