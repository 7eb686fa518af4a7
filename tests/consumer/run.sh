#!/usr/bin/env bash
# Builds tests/consumer against sphereguard twice: installed (find_package) and add_subdirectory.
set -euo pipefail
src="$1"; build="$2"; work="$3"
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
# The installed Python module imports from the prefix (when the build has one).
module=$(find "$work/prefix" -name 'sphereguard*.so' -path '*dist-packages*' | head -n 1)
if [ -n "$module" ]; then
  PYTHONPATH="$(dirname "$module")" /usr/bin/python3 -c \
    'import sphereguard as sg; r = sg.spherize(); assert r.safe and len(r) > 1000, r'
fi
cmake -S "$src/tests/consumer" -B "$work/installed" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure1.log"
cmake --build "$work/installed" -j 2 > "$work/build1.log"
"$work/installed/consumer"
cmake -S "$src/tests/consumer" -B "$work/subdir" -DSPHEREGUARD_SOURCE_DIR="$src" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure2.log"
cmake --build "$work/subdir" -j 2 > "$work/build2.log"
"$work/subdir/consumer"
