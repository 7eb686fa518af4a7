#!/usr/bin/env bash
# Builds tests/consumer against sphereguard: installed (find_package; plain and AVX2 flags; with
# plain flags the examples/ programs too, run and checked), and add_subdirectory with the report
# layer off and no usable npm (configured, not rebuilt).
set -euo pipefail
src="$1"; build="$2"; work="$3"
rm -rf "$work" && mkdir -p "$work"
# `make install` for the default prefix /usr/local, staged under $work/root (DESTDIR); the
# consumers below use the staged prefix.
root="$work/root"
DESTDIR="$root" cmake --install "$build" --prefix /usr/local > "$work/install.log"
prefix="$root/usr/local"
# The Python package (when the build has one) lands where Debian's python3 looks for prefix
# /usr/local (site.getsitepackages(): what site puts on sys.path once the directory exists), with
# its stubs and PEP 561 marker, and imports from there.
module=$(find "$root" -name '_sphereguard*.so' -path '*/sphereguard/*' | head -n 1)
if [ -n "$module" ]; then
  package=$(dirname "$module")
  site_dir=${package%/sphereguard}
  site_dir=${site_dir#"$root"}
  /usr/bin/python3 -c 'import site, sys
assert sys.argv[1] in site.getsitepackages(), f"{sys.argv[1]} is not searched: {site.getsitepackages()}"' \
    "$site_dir"
  for file in __init__.py __init__.pyi py.typed; do test -f "$package/$file"; done
  # A real install would need no PYTHONPATH; the staged copy is outside the interpreter's paths.
  PYTHONPATH="$root$site_dir" /usr/bin/python3 -c 'import sphereguard as sg, sys
assert sg.__file__.startswith(sys.argv[1]), sg.__file__
r = sg.spherize(); assert r.safe and len(r) > 1000, r' "$root"
fi
# The layout rule is enforced: a consumer compiled with AVX but without the exported Eigen setting
# must not compile (negative control); with it, it does.
probe='#include "sphereguard/kinematics/robot_model.hpp"'
plain=(g++ -std=c++20 -fsyntax-only -mavx2 -mfma -I "$prefix/include" -I /usr/include/eigen3 -x c++ -)
if echo "$probe" | "${plain[@]}" 2> "$work/avx_probe.log"; then
  echo "consumer: an AVX consumer without EIGEN_MAX_ALIGN_BYTES=16 compiled" >&2; exit 1
fi
grep -q 'EIGEN_MAX_ALIGN_BYTES=16' "$work/avx_probe.log"
echo "$probe" | "${plain[@]}" -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1
# Plain flags (baseline x86-64, as the library but for its kernel objects): every public type's
# layout must match the library's.
cmake -S "$src/tests/consumer" -B "$work/installed" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure1.log"
cmake --build "$work/installed" -j 2 > "$work/build1.log"
"$work/installed/consumer"
# The C++ examples (examples/), built above with the same plain flags: what they print is checked
# against the staged Python module and brute force (without a module they only run).
if [ -n "$module" ]; then
  PYTHONPATH="$root$site_dir" /usr/bin/python3 "$src/tests/consumer/check_examples.py" \
    "$work/installed/examples" "$work"
else
  echo "consumer: no Python module to check the examples against; running them only" >&2
  "$work/installed/examples/distance_collide"
  "$work/installed/examples/solve_pose"
fi
# The same consumer with AVX2 flags (unlike the library), against the same installed library.
cmake -S "$src/tests/consumer" -B "$work/installed-avx" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-mavx2 -mfma" -DSPHEREGUARD_CONSUMER_EXAMPLES=OFF \
  > "$work/configure3.log"
cmake --build "$work/installed-avx" -j 2 > "$work/build3.log"
"$work/installed-avx/consumer"
"$work/installed/consumer_core"
# add_subdirectory without the report layer: the configure step must not need node or npm (an npm
# that cannot run must not matter) and must define every other layer. Those layers' sources are
# the ones the enclosing build compiled (the report layer is the only one that node changes), so
# they are not compiled a second time here; the installed consumer_core above links core alone.
cmake -S "$src/tests/consumer" -B "$work/subdir" -DSPHEREGUARD_SOURCE_DIR="$src" \
  -DSPHEREGUARD_BUILD_REPORT=OFF -DSPHEREGUARD_NPM=/nonexistent/npm \
  -DSPHEREGUARD_NODE=/nonexistent/node -DCMAKE_BUILD_TYPE=Release \
  -DSPHEREGUARD_CONSUMER_EXAMPLES=OFF > "$work/configure2.log"
targets=$(cmake --build "$work/subdir" --target help)
for layer in sphereguard_core sphereguard_io sphereguard_job sphereguard_abi consumer; do
  grep -q "$layer\b" <<< "$targets" || { echo "consumer: no $layer target in $work/subdir" >&2; exit 1; }
done
if grep -q "sphereguard_report" <<< "$targets"; then
  echo "consumer: SPHEREGUARD_BUILD_REPORT=OFF still has a report target" >&2; exit 1
fi
