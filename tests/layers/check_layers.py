#!/usr/bin/env python3
"""Fails when a library module includes a module above it in the data flow (README "Layout").

Usage: check_layers.py ROOT      checks ROOT/include/sphereguard/<module> and ROOT/src/<module>
       check_layers.py --self-test  a tree with one upward include must be refused (negative control)
"""
import pathlib
import re
import sys
import tempfile

# Modules in data-flow order, each with its library target (src/CMakeLists.txt). A module may
# include itself and the modules listed before it.
LAYERS = [
    ("core", "core"), ("simd", "core"), ("geometry", "core"), ("spheres", "core"),
    ("query", "core"), ("spherize", "core"), ("surface", "core"), ("kinematics", "core"),
    ("robot", "core"), ("pose", "core"), ("path", "core"), ("scene", "core"), ("plan", "core"),
    ("control", "core"),
    ("io", "io"), ("job", "job"), ("report", "report"), ("abi", "abi"),
]
RANK = {module: i for i, (module, _) in enumerate(LAYERS)}
TARGET = dict(LAYERS)
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"](?:sphereguard/)?([a-z_0-9]+)/[^">]+[">]')
# Third-party headers a layer may use (JSON, YAML and file-format libraries stay out of core).
FOREIGN = re.compile(r'^\s*#\s*include\s*[<"](nlohmann|yaml-cpp|urdf_model|urdf_parser|assimp|CLI)/')
FOREIGN_ALLOWED = {"core": set(), "io": {"nlohmann", "yaml-cpp", "urdf_model", "urdf_parser",
                                         "assimp"},
                   "job": {"nlohmann"}, "report": {"nlohmann"}, "abi": set()}


def violations(root: pathlib.Path):
    out = []
    for base in (root / "include" / "sphereguard", root / "src"):
        if not base.is_dir():
            continue
        for path in sorted(base.rglob("*")):
            if path.suffix not in (".hpp", ".cpp", ".in") or not path.is_file():
                continue
            module = path.relative_to(base).parts[0]
            if module not in RANK:
                if len(path.relative_to(base).parts) > 1:
                    out.append(f"{path}: module '{module}' is not in the layer table of {__file__}")
                continue
            for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if m and m.group(1) in RANK and RANK[m.group(1)] > RANK[module]:
                    out.append(f"{path}:{number}: module '{module}' includes '{m.group(1)}', "
                               f"which is above it in the data flow")
                f = FOREIGN.match(line)
                if f and f.group(1) not in FOREIGN_ALLOWED[TARGET[module]]:
                    out.append(f"{path}:{number}: module '{module}' (sphereguard::"
                               f"{TARGET[module]}) includes <{f.group(1)}/...>, which that layer "
                               f"does not link")
    return out


def self_test() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / "src" / "core").mkdir(parents=True)
        (root / "src" / "io").mkdir(parents=True)
        (root / "src" / "io" / "ok.cpp").write_text('#include "sphereguard/core/error.hpp"\n')
        if violations(root):
            print("self-test: a downward include was refused", file=sys.stderr)
            return 1
        (root / "src" / "core" / "bad.cpp").write_text('#include "sphereguard/io/scene_file.hpp"\n')
        (root / "src" / "core" / "json.cpp").write_text("#include <nlohmann/json.hpp>\n")
        found = violations(root)
        if len(found) != 2:
            print(f"self-test: expected 2 violations, found {found}", file=sys.stderr)
            return 1
    print("self-test: upward include and JSON in core refused")
    return 0


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    found = violations(pathlib.Path(sys.argv[1]))
    for line in found:
        print(line, file=sys.stderr)
    if found:
        return 1
    print(f"layers: {len(LAYERS)} modules, no upward includes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
