#!/usr/bin/env bash
# run.sh BUILD_DIR SOURCE_DIR: installs the build into a temporary prefix,
# builds SOURCE_DIR's plugin against it with find_package(poiplan), runs the
# installed Optimizer contract suite on it (poiplan_add_contract_tests, ctest),
# and checks that the installed `poiplan` lists the bundled plugins and the new
# one and can describe it, and that a plugin built against other interface
# headers is refused by its fingerprint, and one built against headers with only comments
# changed is not. POIPLAN_OOT_JOBS: build jobs (2).
set -euo pipefail
build=$1; src=$2
jobs=${POIPLAN_OOT_JOBS:-2}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_INSTALL_PREFIX="$prefix" >"$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j"$jobs" >"$work/build.log" || { cat "$work/build.log"; exit 1; }
plugin_dir=$work/build
ls "$plugin_dir"/libpoiplan_example_optimizer.so
# The guide and the example project are installed with the headers (issue 25).
for f in README.md plugin-guide.md library.md configuration.md; do
  [ -s "$prefix/share/doc/poiplan/$f" ] || { echo "FAIL: share/doc/poiplan/$f is not installed"; exit 1; }
done
for f in CMakeLists.txt example_optimizer.cpp; do
  cmp -s "$src/$f" "$prefix/share/doc/poiplan/example/$f" \
    || { echo "FAIL: share/doc/poiplan/example/$f is not the example project's $f"; exit 1; }
done
# The installed contract suite, built by poiplan_add_contract_tests, passes on the plugin.
ls "$prefix"/share/poiplan/contracts/optimizer_contract_test.cpp
(cd "$work/build" && ctest --output-on-failure >"$work/ctest.log" 2>&1) \
  || { cat "$work/ctest.log"; echo "FAIL: the contract suite failed on the out-of-tree plugin"; exit 1; }
grep -E "tests passed|Total Test" "$work/ctest.log"
grep -q "contract.optimizer.*example_smoother" "$work/ctest.log" \
  || { cat "$work/ctest.log"; echo "FAIL: ctest did not run the contract suite on example_smoother"; exit 1; }
# A plugin links the core only: no cairo, FCL, spdlog (or the header-only nanoflann and
# nlohmann-json, whose headers the core's public headers do not include), and ldd resolves at
# most 10 libraries (issue 13).
libs=$(ldd "$plugin_dir"/libpoiplan_example_optimizer.so)
echo "$libs"
count=$(grep -c . <<<"$libs")
echo "ldd: $count libraries"
[ "$count" -le 10 ] || { echo "FAIL: the plugin resolves $count libraries (at most 10)"; exit 1; }
if grep -Eq "cairo|fcl|spdlog|fmt|octomap|ccd|X11|fontconfig" <<<"$libs"; then
  echo "FAIL: the plugin links more than the core (libpoiplan, yaml-cpp) and the C++ runtime"; exit 1
fi
if grep -Elq "nlohmann|nanoflann|cairo|fcl/|spdlog" "$prefix"/include/poiplan/*.hpp; then
  echo "FAIL: a core header includes a private dependency"; exit 1
fi
# docs/library.md's program, extracted from the page, built against the installed package
# (find_package(poiplan COMPONENTS io)) and run on a generated forest.
lib_src=$src/library
docs=$src/../../docs/library.md
mkdir -p "$work/library"
cp "$lib_src"/CMakeLists.txt "$work/library/"
sed -n '/<!-- library example: begin -->/,/<!-- library example: end -->/p' "$docs" \
  | sed '1,2d;$d' | sed '$d' >"$work/library/plan_once.cpp"
grep -q "int main" "$work/library/plan_once.cpp" || { echo "FAIL: no program in $docs"; exit 1; }
cmake -S "$work/library" -B "$work/library-build" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release >"$work/library-configure.log" \
  || { cat "$work/library-configure.log"; exit 1; }
cmake --build "$work/library-build" -j"$jobs" >"$work/library-build.log" \
  || { cat "$work/library-build.log"; echo "FAIL: docs/library.md's program does not build"; exit 1; }
"$prefix/bin/poiplan" scene "$prefix/share/poiplan/configs/default.yaml" \
  --set scene.size=[20,12,4] --set query.start=[-8,0,1.5] --set query.goal=[8,0,1.5] \
  --out "$work/forest.pcd" >/dev/null 2>&1
planned=$(env -u POIPLAN_PLUGIN_PATH "$work/library-build/plan_once" "$lib_src/forest.yaml" \
          "$work/forest.pcd" -8,0,1.5 8,0,1.5)
head -3 <<<"$planned"
last=$(tail -1 <<<"$planned")
echo "last sample: $last"
# The trajectory ends at the goal, at rest.
awk '{ d = sqrt(($2 - 8)^2 + $3^2 + ($4 - 1.5)^2); if (d > 1e-3 || $5 > 1e-3) exit 1 }' <<<"$last" \
  || { echo "FAIL: the library example's trajectory does not end at the goal at rest"; exit 1; }
# A configuration with a section only the experiments know is refused with the section named.
if env -u POIPLAN_PLUGIN_PATH "$work/library-build/plan_once" "$prefix/share/poiplan/configs/default.yaml" \
     "$work/forest.pcd" -8,0,1.5 8,0,1.5 2>"$work/refused.log"; then
  echo "FAIL: the core accepted the experiments' sections"; exit 1
fi
grep -q "scene: unknown section" "$work/refused.log" \
  || { cat "$work/refused.log"; echo "FAIL: the unknown section is not named"; exit 1; }
out=$("$prefix/bin/poiplan" --plugin-path "$plugin_dir" plugins)
echo "$out"
grep -q "example_smoother.*$plugin_dir/libpoiplan_example_optimizer.so" <<<"$out" \
  || { echo "FAIL: the out-of-tree plugin is not listed"; exit 1; }
# The bundled plugins come from the install prefix, not from the build tree.
if ls "$prefix"/lib/poiplan/plugins/*.so >/dev/null 2>&1; then
  grep -q "$prefix/lib/poiplan/plugins/" <<<"$out" \
    || { echo "FAIL: bundled plugins are not listed from the install prefix"; exit 1; }
fi
if grep -q "$build/lib/poiplan/plugins" <<<"$out"; then
  echo "FAIL: the installed poiplan loaded plugins from the build tree"; exit 1
fi
desc=$("$prefix/bin/poiplan" --plugin-path "$plugin_dir" plugins --describe example_smoother)
echo "$desc"
grep -q "iterations" <<<"$desc" || { echo "FAIL: describe did not print the schema"; exit 1; }
# Installing the plugin into the prefix makes it found without --plugin-path.
cmake --install "$work/build" >/dev/null
"$prefix/bin/poiplan" plugins | grep -q "example_smoother.*$prefix/lib/poiplan/plugins" \
  || { echo "FAIL: the plugin installed into the prefix is not found"; exit 1; }
# The interface fingerprint hashes what the compiler sees of the interface headers (issue 25):
# - a comment-only edit of an installed header changes nothing: the plugin still loads;
cp -r "$prefix" "$work/commented"
sed -i '1i // A comment added to the installed header: it changes nothing the compiler sees.' \
  "$work/commented/include/poiplan/map.hpp"
printf '/* and a block comment\n   at the end */\n' >>"$work/commented/include/poiplan/types.hpp"
cmake -S "$src" -B "$work/build-commented" -DCMAKE_PREFIX_PATH="$work/commented" \
      -DCMAKE_BUILD_TYPE=Release -DEXAMPLE_CONTRACT_TESTS=OFF >"$work/configure-commented.log" \
  || { cat "$work/configure-commented.log"; exit 1; }
cmake --build "$work/build-commented" -j"$jobs" >"$work/build-commented.log" \
  || { cat "$work/build-commented.log"; exit 1; }
commented=$("$prefix/bin/poiplan" --plugin-path "$work/build-commented" plugins 2>&1)
grep -q "example_smoother.*$work/build-commented/libpoiplan_example_optimizer.so" <<<"$commented" \
  || { echo "$commented"; echo "FAIL: a plugin built against headers with only comments changed was refused"; exit 1; }
echo "a comment-only header edit: the plugin loads"
# - a header whose code changed (a new inline member of Map: every size stays the same) in a copy
#   of the installed headers is refused;
cp -r "$prefix" "$work/other"
sed -i 's|^\( *\)virtual void reset(const Box3& bounds_W) = 0;|&\n\1bool changedInterface() const { return true; }|' \
  "$work/other/include/poiplan/map.hpp"
grep -q changedInterface "$work/other/include/poiplan/map.hpp" || { echo "FAIL: map.hpp was not changed"; exit 1; }
cmake -S "$src" -B "$work/build-other" -DCMAKE_PREFIX_PATH="$work/other" -DCMAKE_BUILD_TYPE=Release \
      >"$work/configure-other.log" || { cat "$work/configure-other.log"; exit 1; }
cmake --build "$work/build-other" -j"$jobs" >"$work/build-other.log" || { cat "$work/build-other.log"; exit 1; }
refused=$("$prefix/bin/poiplan" --plugin-path "$work/build-other" plugins 2>&1)
echo "$refused"
grep -q "interface fingerprint [0-9a-f]* of the plugin does not match the host's [0-9a-f]*" <<<"$refused" \
  || { echo "FAIL: a plugin built against other headers was not refused by fingerprint"; exit 1; }
# - a changed header that the plugin's compiler finds first (an include directory put BEFORE the
#   installed one) is refused, although the installed headers are the host's.
mkdir -p "$work/inject/include/poiplan" "$work/inject/project"
cp "$work/other/include/poiplan/map.hpp" "$work/inject/include/poiplan/map.hpp"
cat >"$work/inject/project/CMakeLists.txt" <<EOF2
cmake_minimum_required(VERSION 3.16)
project(injected_header LANGUAGES CXX)
find_package(poiplan REQUIRED)
poiplan_add_plugin(example_optimizer SOURCES $src/example_optimizer.cpp NO_INSTALL)
target_include_directories(example_optimizer BEFORE PRIVATE $work/inject/include)
EOF2
cmake -S "$work/inject/project" -B "$work/build-inject" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release >"$work/configure-inject.log" || { cat "$work/configure-inject.log"; exit 1; }
cmake --build "$work/build-inject" -j"$jobs" >"$work/build-inject.log" || { cat "$work/build-inject.log"; exit 1; }
injected=$("$prefix/bin/poiplan" --plugin-path "$work/build-inject" plugins 2>&1)
grep -q "interface fingerprint [0-9a-f]* of the plugin does not match the host's [0-9a-f]*" <<<"$injected" \
  || { echo "$injected"; echo "FAIL: a plugin compiled with an injected changed header loaded"; exit 1; }
echo "an injected changed header (target_include_directories BEFORE): refused by its fingerprint"
# The contract suite refuses it too, naming the fingerprint.
if (cd "$work/build-other" && ctest -R KeepsTheContractOnAnEmptyMap --output-on-failure \
      >"$work/ctest-other.log" 2>&1); then
  cat "$work/ctest-other.log"; echo "FAIL: the contract suite passed on a plugin with another fingerprint"; exit 1
fi
grep -q "refused .*interface fingerprint" "$work/ctest-other.log" \
  || { cat "$work/ctest-other.log"; echo "FAIL: the contract suite did not name the fingerprint"; exit 1; }
echo PASS
