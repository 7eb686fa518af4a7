#!/usr/bin/env python3
"""Checks that the commands in README.md and docs/*.md work as written.

Usage: doc_commands.py ROOT BUILD   runs every line of the ```sh blocks of ROOT/README.md and
                                    ROOT/docs/*.md (each file in its own fresh directory where
                                    `build` is BUILD and `scenes` is ROOT/scenes, in the file's
                                    order), and checks every inline `sphereguard SUB --option` span
                                    of the prose against `SUB --help`
       doc_commands.py --self-test  negative controls: a failing command, an unknown option in
                                    prose and a stale entry of the tables below must be refused
A line is run as written, except:
  - `make ...` lines: `make demo` and `make test` already run them (the quick start);
  - the lines of LISTED: the micro-benchmark runs take minutes, so they are run with
    --benchmark_list_tests=true appended, which still fails on a bad filter or option (and on a
    filter that selects nothing);
  - the lines of SKIPPED, each for the reason given there. Every LISTED and SKIPPED entry must
    match a line of the docs, so that these tables cannot outlive the text they describe.
"""
import pathlib
import re
import subprocess
import sys
import tempfile
import time

BLOCK = re.compile(r"^```sh\n(.*?)^```", re.M | re.S)
INLINE = re.compile(r"`((?:\./)?(?:build/)?sphereguard [^`]*)`")
OPTION = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*)")

LISTED = ("sphereguard_micro_bench",)
SKIPPED = {
    "sphereguard bench --json build/bench.json --svg": "the full benchmark (a minute, 5 GB); its "
    "--quick line below is run",
    ".venv/bin/pip install": "builds the whole project again in a temporary directory (minutes); "
    "the python_installed test installs the package",
    "/usr/bin/python3 -m venv": "only needed for the pip lines after it",
}


def shell_lines(text: str):
    """The shell lines of a Markdown file's ```sh blocks (continuations joined, comments removed,
    `make` lines left out)."""
    out = []
    for block in BLOCK.findall(text):
        for line in re.sub(r"\s*\\\n\s*", " ", block).splitlines():
            line = re.sub(r"\s+#.*$", "", line).strip()
            if line and not line.startswith("#") and not line.startswith("make "):
                out.append(line)
    return out


def inline_commands(text: str):
    """The `sphereguard SUB ...` spans of the prose (a span may wrap a line)."""
    prose = BLOCK.sub("", text)
    return [" ".join(m.split()) for m in INLINE.findall(prose)]


def unknown_options(span: str, help_of) -> list:
    """The --options of an inline span that `sphereguard SUB --help` does not list."""
    words = span.split()
    sub = words[1] if len(words) > 1 and not words[1].startswith("-") else None
    text = help_of(sub)
    if text is None:
        return [f"unknown subcommand {sub!r}"]
    return [o for o in OPTION.findall(span) if not re.search(re.escape(o) + r"\b", text)]


def run_line(line: str, work: pathlib.Path) -> subprocess.CompletedProcess:
    if any(key in line for key in LISTED):
        line += " --benchmark_list_tests=true"
    result = subprocess.run(["sh", "-c", line], cwd=work, capture_output=True, text=True,
                            timeout=300)
    if "--benchmark_list_tests" in line and result.returncode == 0 and not result.stdout.strip():
        result.returncode = 1  # a filter that selects no benchmark
    return result


def run_file(name: str, text: str, root: pathlib.Path, build: pathlib.Path, used: set) -> int:
    """Runs one file's shell lines in a fresh directory; returns the number that failed."""
    failed = 0
    with tempfile.TemporaryDirectory(prefix="sphereguard-docs-") as tmp:
        work = pathlib.Path(tmp)
        (work / "build").symlink_to(build.resolve())
        (work / "scenes").symlink_to((root / "scenes").resolve())
        for sub in ("bench/data", "docs"):  # outputs the docs write into the tree stay here
            (work / sub).mkdir(parents=True)
        for line in shell_lines(text):
            skip = [key for key in SKIPPED if key in line]
            used.update(skip + [key for key in LISTED if key in line])
            if skip:
                print(f"[skipped] {name}: {line}  ({SKIPPED[skip[0]]})")
                continue
            start = time.monotonic()
            result = run_line(line, work)
            ok = result.returncode == 0
            print(f"[{'ok' if ok else 'FAILED'}] {name}: exit {result.returncode} in "
                  f"{time.monotonic() - start:.1f} s: {line}")
            if not ok:
                failed += 1
                print((result.stdout + result.stderr)[-2000:])
    return failed


def check_all(files: dict, root: pathlib.Path, build: pathlib.Path) -> int:
    """files: name -> Markdown text. 0 when every command and inline option checks out."""
    used, failed, total, spans = set(), 0, 0, 0
    helps = {}

    def help_of(sub):
        if sub not in helps:
            cmd = [str(build / "sphereguard")] + ([sub] if sub else []) + ["--help"]
            r = subprocess.run(cmd, capture_output=True, text=True)
            helps[sub] = r.stdout if r.returncode == 0 else None
        return helps[sub]

    for name, text in files.items():
        total += len(shell_lines(text))
        failed += run_file(name, text, root, build, used)
        for span in inline_commands(text):
            spans += 1
            bad = unknown_options(span, help_of)
            if bad:
                failed += 1
                print(f"[FAILED] {name}: `{span}`: not in its --help: {', '.join(bad)}")
    for key in set(LISTED) | set(SKIPPED):
        if key not in used:
            failed += 1
            print(f"[FAILED] the table entry {key!r} matches no line of the docs: remove it")
    if total == 0:
        print("doc_commands: no shell commands found")
        return 1
    print(f"doc_commands: {total} shell lines and {spans} inline commands, {failed} failed")
    return 1 if failed else 0


def markdown_files(root: pathlib.Path) -> dict:
    paths = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    return {str(p.relative_to(root)): p.read_text() for p in paths}


def self_test() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / "scenes").mkdir()
        build = root / "bin"
        build.mkdir()
        tool = build / "sphereguard"
        tool.write_text("#!/bin/sh\necho 'Options: --scene --out'\n")
        tool.chmod(0o755)
        used_all = "```sh\n.venv/bin/pip install x\n/usr/bin/python3 -m venv v\n" \
                   "build/sphereguard --x \\\n  --y  # a comment\n" \
                   "echo sphereguard_micro_bench\nsphereguard bench --json build/bench.json --svg\n```\n"
        good = "```sh\nmake demo\ntrue   # fine\n```\nRun `sphereguard bridge\n--scene S`.\n" + used_all
        cases = {
            "a failing command": good + "```sh\nfalse\n```\n",
            "an unknown option in prose": good + "Or `sphereguard bridge --scen S`.\n",
            "a stale table entry": "```sh\ntrue\n```\n",
        }
        if [shell_lines(good)[i] for i in (0, 3)] != ["true", "build/sphereguard --x --y"]:
            print("self-test: the shell lines were not extracted as expected:", shell_lines(good))
            return 1
        if inline_commands(good) != ["sphereguard bridge --scene S"]:
            print("self-test: the inline commands were not extracted as expected")
            return 1
        if check_all({"good.md": good}, root, build) != 0:
            print("self-test: docs whose commands all succeed were refused")
            return 1
        for what, text in cases.items():
            if check_all({"bad.md": text}, root, build) == 0:
                print(f"self-test: docs with {what} were accepted")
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
    sys.exit(check_all(markdown_files(root), root, pathlib.Path(sys.argv[2])))
