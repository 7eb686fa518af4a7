#!/usr/bin/env bash
# Builds tests/consumer against sphereguard twice: installed (find_package) and add_subdirectory.
set -euo pipefail
src="$1"; build="$2"; work="$3"
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$src/tests/consumer" -B "$work/installed" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure1.log"
cmake --build "$work/installed" -j 2 > "$work/build1.log"
"$work/installed/consumer"
cmake -S "$src/tests/consumer" -B "$work/subdir" -DSPHEREGUARD_SOURCE_DIR="$src" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure2.log"
cmake --build "$work/subdir" -j 2 > "$work/build2.log"
"$work/subdir/consumer"
