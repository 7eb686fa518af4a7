#!/usr/bin/env python3
"""The README's C++ block is the marked region of examples/distance_collide.cpp, as written.

Usage: readme_snippet.py ROOT        compares ROOT/README.md's ```cpp block after the link to
                                     examples/distance_collide.cpp with the lines between the
                                     file's two `// [readme]` marks (one indent level less)
       readme_snippet.py --self-test a README whose block differs by one line must be refused
                                     (negative control)
"""
import pathlib
import re
import sys

EXAMPLE = "examples/distance_collide.cpp"
MARK = "// [readme]"


def region(source: str) -> str:
    """The lines between the two marks, their common two-space indent removed."""
    parts = source.split(MARK)
    if len(parts) != 3:
        raise ValueError(f"{EXAMPLE}: expected two '{MARK}' marks, found {len(parts) - 1}")
    lines = parts[1].split("\n")[1:-1]  # from after the first mark's line to before the second's
    return "".join(line[2:] + "\n" if line.startswith("  ") else line + "\n" for line in lines)


def readme_block(readme: str) -> str:
    """The first ```cpp block after the README's link to the example."""
    found = re.search(re.escape(f"]({EXAMPLE})") + r".*?^```cpp\n(.*?)^```", readme, re.M | re.S)
    if not found:
        raise ValueError(f"README.md: no ```cpp block after a link to {EXAMPLE}")
    return found.group(1)


def mismatch(readme: str, source: str) -> str:
    """'' when the README shows the region as written, else what differs."""
    want, got = region(source), readme_block(readme)
    if want == got:
        return ""
    for k, (a, b) in enumerate(zip(want.splitlines(), got.splitlines())):
        if a != b:
            return f"line {k + 1} of the block: README has\n  {b}\n{EXAMPLE} has\n  {a}"
    return f"the block has {len(got.splitlines())} lines, the region {len(want.splitlines())}"


def main(argv):
    root = pathlib.Path(__file__).resolve().parents[2] if argv[1:] == ["--self-test"] else \
        pathlib.Path(argv[1])
    readme = (root / "README.md").read_text()
    source = (root / EXAMPLE).read_text()
    if argv[1:] == ["--self-test"]:
        first = region(source).splitlines()[0]
        changed = readme.replace(first, first + " // changed", 1)
        if changed == readme or not mismatch(changed, source):
            print("readme_snippet: a changed README block was not seen")
            return 1
        print("readme_snippet: a changed block is refused:", mismatch(changed, source).split("\n")[0])
        return 0
    problem = mismatch(readme, source)
    if problem:
        print(f"readme_snippet: README.md's C++ block is not {EXAMPLE}'s marked region: {problem}")
        return 1
    print(f"readme_snippet: README.md shows {EXAMPLE}'s marked region "
          f"({len(region(source).splitlines())} lines) as written")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
