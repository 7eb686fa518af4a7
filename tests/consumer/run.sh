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
# The layout rule is enforced: a consumer compiled with AVX but without the exported Eigen setting
# must not compile (negative control); with it, it does.
probe='#include "sphereguard/kinematics/robot_model.hpp"'
plain=(g++ -std=c++20 -fsyntax-only -mavx2 -mfma -I "$work/prefix/include" -I /usr/include/eigen3 -x c++ -)
if echo "$probe" | "${plain[@]}" 2> "$work/avx_probe.log"; then
  echo "consumer: an AVX consumer without EIGEN_MAX_ALIGN_BYTES=16 compiled" >&2; exit 1
fi
grep -q 'EIGEN_MAX_ALIGN_BYTES=16' "$work/avx_probe.log"
echo "$probe" | "${plain[@]}" -DEIGEN_MAX_ALIGN_BYTES=16
# Plain flags (no -mavx2, unlike the library): every public type's layout must match the library's.
cmake -S "$src/tests/consumer" -B "$work/installed" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure1.log"
cmake --build "$work/installed" -j 2 > "$work/build1.log"
"$work/installed/consumer"
# The same consumer with AVX2 flags, against the same installed library.
cmake -S "$src/tests/consumer" -B "$work/installed-avx" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-mavx2 -mfma" > "$work/configure3.log"
cmake --build "$work/installed-avx" -j 2 > "$work/build3.log"
"$work/installed-avx/consumer"
cmake -S "$src/tests/consumer" -B "$work/subdir" -DSPHEREGUARD_SOURCE_DIR="$src" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure2.log"
cmake --build "$work/subdir" -j 2 > "$work/build2.log"
"$work/subdir/consumer"
