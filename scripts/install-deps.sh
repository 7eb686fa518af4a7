#!/usr/bin/env bash
# Installs the Debian 12 packages sphereguard needs, only those that are missing.
set -euo pipefail
pkgs=(cmake make ninja-build g++ clang libclang-rt-14-dev clang-format pkg-config
      libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
      libgtest-dev libgmock-dev libbenchmark-dev libtbb-dev libfcl-dev
      libompl-dev  # OMPL 1.5, the planning peer of `sphereguard bench --plan` (peer/)
      liburdfdom-dev  # URDF robots (pulls in urdfdom-headers, console-bridge, tinyxml)
      libassimp-dev  # structure meshes (STL, OBJ, PLY)
      pybind11-dev python3-dev python3-numpy  # the Python module (python/) and its tests
      python3-venv python3-pip python3-setuptools python3-wheel  # pip install . (pyproject.toml)
      chromium)  # chromium: the report's browser test (tests/report/browser_test.mjs)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
# node and npm bundle the report viewer (viewer/) at build time; any install that provides the
# commands will do (another node distribution may ship npm inside its nodejs package).
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "sphereguard: installing missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
