#!/usr/bin/env python3
"""Runs the tool commands of the README's shell blocks as written; fails on any non-zero exit.

Usage: readme_commands.py ROOT BUILD   runs ROOT/README.md's `build/sphereguard ...` lines (and
                                       their pipes) in a fresh directory where `build` is BUILD
                                       and `scenes` is ROOT/scenes, in the README's order
       readme_commands.py --self-test  a README with a failing command must be refused (negative
                                       control)
The quick start's `make` lines are what `make demo` and `make test` already run, so they are
skipped; every other line of a ```sh block is run.
"""
import pathlib
import re
import subprocess
import sys
import tempfile
import time

BLOCK = re.compile(r"^```sh\n(.*?)^```", re.M | re.S)


def commands(readme: str):
    """The README's shell lines, comments removed, `make ...` lines left out."""
    out = []
    for block in BLOCK.findall(readme):
        for line in block.splitlines():
            line = re.sub(r"\s+#.*$", "", line).strip()
            if line and not line.startswith("#") and not line.startswith("make "):
                out.append(line)
    return out


def run_all(readme: str, root: pathlib.Path, build: pathlib.Path) -> int:
    lines = commands(readme)
    if not lines:
        print("readme_commands: no shell commands found in the README")
        return 1
    failed = 0
    with tempfile.TemporaryDirectory(prefix="sphereguard-readme-") as tmp:
        work = pathlib.Path(tmp)
        (work / "build").symlink_to(build.resolve())
        (work / "scenes").symlink_to((root / "scenes").resolve())
        for line in lines:
            start = time.monotonic()
            result = subprocess.run(["sh", "-c", line], cwd=work, capture_output=True, text=True,
                                    timeout=300)
            took = time.monotonic() - start
            print(f"[{'ok' if result.returncode == 0 else 'FAILED'}] exit {result.returncode} "
                  f"in {took:.1f} s: {line}")
            if result.returncode != 0:
                failed += 1
                print((result.stdout + result.stderr)[-2000:])
    print(f"readme_commands: {len(lines) - failed} of {len(lines)} commands exited 0")
    return 1 if failed else 0


def self_test() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / "scenes").mkdir()
        (root / "bin").mkdir()
        good = "```sh\nmake demo\ntrue   # fine\n```\n"
        bad = good + "text\n```sh\nbuild/true\nfalse  # must be refused\n```\n"
        (root / "bin" / "true").symlink_to("/bin/true")
        if commands(good) != ["true"] or commands(bad) != ["true", "build/true", "false"]:
            print("self-test: the README's shell lines were not extracted as expected")
            return 1
        if run_all(good, root, root / "bin") != 0:
            print("self-test: a README whose commands all succeed was refused")
            return 1
        if run_all(bad, root, root / "bin") == 0:
            print("self-test: a README with a failing command was accepted")
            return 1
    print("self-test: passed")
    return 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(self_test())
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    root = pathlib.Path(sys.argv[1])
    sys.exit(run_all((root / "README.md").read_text(), root, pathlib.Path(sys.argv[2])))
