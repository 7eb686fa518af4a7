"""The sphereguard package for pip: build_ext runs CMake for the extension (docs/python.md).

pip install --no-build-isolation . configures the project in a temporary build directory (tests,
benchmarks and the command-line tool off, the Python module on, for this interpreter), builds the
target sphereguard_python and copies the extension into the package. SPHEREGUARD_CMAKE_BUILD_DIR=dir
reuses an existing CMake build directory instead (only sphereguard_python is brought up to date);
its Python_EXECUTABLE must match this interpreter's extension suffix.
"""
import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
REUSED_BUILD = os.environ.get("SPHEREGUARD_CMAKE_BUILD_DIR")


def project_version():
    """The VERSION of project(sphereguard ...) in CMakeLists.txt."""
    text = (ROOT / "CMakeLists.txt").read_text()
    match = re.search(r"project\(\s*sphereguard\s+VERSION\s+([0-9][0-9.]*)", text)
    if not match:
        raise RuntimeError("CMakeLists.txt: expected project(sphereguard VERSION x.y.z ...)")
    return match.group(1)


class CMakeBuild(build_ext):
    """Builds sphereguard._sphereguard with CMake instead of compiling sources itself."""

    def build_extension(self, ext):
        if REUSED_BUILD:
            build_dir = Path(REUSED_BUILD).resolve()
            if not (build_dir / "CMakeCache.txt").is_file():
                raise RuntimeError(f"SPHEREGUARD_CMAKE_BUILD_DIR={REUSED_BUILD}: expected a "
                                   "configured CMake build directory (no CMakeCache.txt there)")
        else:
            build_dir = Path(self.build_temp).resolve() / "cmake"
            subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build_dir),
                            "-DCMAKE_BUILD_TYPE=Release", "-DBUILD_SHARED_LIBS=OFF",
                            "-DSPHEREGUARD_BUILD_TESTS=OFF", "-DSPHEREGUARD_BUILD_BENCH=OFF",
                            "-DSPHEREGUARD_BUILD_APP=OFF", "-DSPHEREGUARD_PYTHON=ON",
                            f"-DPython_EXECUTABLE={sys.executable}"], check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "sphereguard_python",
                        "--parallel", jobs], check=True)
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        built = build_dir / "python" / "sphereguard" / ("_sphereguard" + suffix)
        if not built.is_file():
            raise RuntimeError(f"{built}: not built; the CMake build's Python_EXECUTABLE must be "
                               f"a Python {sys.version_info.major}.{sys.version_info.minor} "
                               f"(extension suffix {suffix}), like {sys.executable}")
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


# setuptools' own scratch files go under the CMake build directory in use (or build/pip).
BUILD_BASE = Path(REUSED_BUILD).resolve() / "pip" if REUSED_BUILD else ROOT / "build" / "pip"

setup(
    version=project_version(),
    packages=["sphereguard"],
    package_dir={"": "python"},
    package_data={"sphereguard": ["__init__.pyi", "py.typed"]},
    ext_modules=[Extension("sphereguard._sphereguard", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(BUILD_BASE)}},
    zip_safe=False,
)
