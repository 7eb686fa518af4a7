#!/bin/sh
# ctest python_installed: pip installs the package from the source tree into a fresh venv (Debian's
# NumPy through --system-site-packages), reusing the CMake build directory, then runs the Python
# tests with the venv's interpreter and no PYTHONPATH, away from the source and build trees.
# Usage: installed_test.sh <python3> <source dir> <build dir>
set -eu
python="$1"; src="$2"; build="$3"
venv="$build/python-venv"
rm -rf "$venv"
"$python" -m venv --system-site-packages "$venv"
SPHEREGUARD_CMAKE_BUILD_DIR="$build" "$venv/bin/python" -m pip install --quiet --no-index \
  --no-build-isolation --no-deps "$src"
cd "$venv"
env -u PYTHONPATH "$venv/bin/python" -c '
import os, sys, sphereguard
where = os.path.dirname(sphereguard.__file__)
assert where.startswith(sys.prefix), f"imported from {where}, not the venv {sys.prefix}"
print("sphereguard", sphereguard.__version__, "installed in", where)'
exec env -u PYTHONPATH "$venv/bin/python" "$src/tests/python/test_sphereguard.py"
