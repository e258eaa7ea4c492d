"""Instruction counts under valgrind's callgrind, for the benchmarks' ``--callgrind`` modes
(instructions, not seconds: the same on any load)."""

from __future__ import annotations

import os
import re
import subprocess
import tempfile


def callgrind_inclusive(command: list[str], toggle: str) -> tuple[str, list[tuple[int, str]]]:
    """Runs ``command`` under callgrind, counting only inside the functions ``toggle`` names (a
    ``--toggle-collect`` pattern, such as ``hgaplan::Planner::plan*``). Returns the command's
    standard output and, per function, its inclusive instruction count and symbol, the largest
    first. Raises SystemExit with valgrind's error output when it fails (a command-line tool's
    end, as the benchmarks are)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        run = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                              f"--toggle-collect={toggle}", *command], capture_output=True, text=True)
        if run.returncode != 0:
            raise SystemExit(f"valgrind failed: {run.stderr[-2000:]}")
        listing = subprocess.run(["callgrind_annotate", "--inclusive=yes", out], capture_output=True, text=True).stdout
    rows = []
    for line in listing.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+\S*?:(.*)", line)
        if m:
            rows.append((int(m.group(1).replace(",", "")), m.group(2)))
    return run.stdout, rows


def count_of(rows: list[tuple[int, str]], prefix: str) -> int:
    """The count of the first (largest) function whose symbol starts with ``prefix``; 0 if none."""
    return next((n for n, symbol in rows if symbol.startswith(prefix)), 0)
