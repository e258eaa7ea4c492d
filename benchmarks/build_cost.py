"""Where a build's compile time goes (issue 24): the seconds each translation unit took in a ninja
build tree's log (its last build of each output), the most costly first, and their sum. These are
wall seconds of each compile: where two builds share the cores (the test command's release and
sanitizer builds), each compile takes up to twice its CPU time.

    .venv/bin/python benchmarks/build_cost.py build/dev build/sanitize --most 10
"""

from __future__ import annotations

import argparse
from pathlib import Path


def costs(tree: Path) -> dict[str, float]:
    """Output -> seconds, from .ninja_log (v5: start ms, end ms, mtime, output, hash); a later line
    for an output replaces an earlier one."""
    out: dict[str, float] = {}
    for line in (tree / ".ninja_log").read_text().splitlines()[1:]:
        start, end, _, output, *_ = line.split("\t")
        if output.endswith(".o"):
            out[output] = (int(end) - int(start)) / 1000.0
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trees", nargs="+", type=Path)
    parser.add_argument("--most", type=int, default=10)
    args = parser.parse_args()
    for tree in args.trees:
        c = costs(tree)
        print(f"{tree}: {len(c)} translation units, {sum(c.values()):.0f} s in all")
        for output, seconds in sorted(c.items(), key=lambda kv: -kv[1])[: args.most]:
            print(f"  {seconds:7.1f} s  {output}")


if __name__ == "__main__":
    main()
