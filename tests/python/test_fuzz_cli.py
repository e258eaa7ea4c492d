"""Fuzzing hga_plan as a subprocess (check, decompose, plan): mutated documents, byte flips,
truncations, hostile documents and flags. The outcomes allowed are those of test_fuzz.py: exit 0,
exit 1 (plan and decompose) or exit 2 with one stderr line naming the field; never a signal, a
hang (a timeout) or unbounded memory (an address-space limit)."""

from __future__ import annotations

import json
import os
import subprocess
import tempfile
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzing import (  # noqa: F401 (_watchdog: an autouse fixture)
    CLI_TIMEOUT,
    EXAMPLES,
    EXAMPLE_BYTES,
    PLAN_BUDGET,
    _watchdog,
    byte_flips,
    check_cli_outcome,
    cli_all_commands,
    fuzz,
    hga_plan,
    mutated_documents,
    needs_cli,
    run_cli,
)

# ---------------------------------------------------------------------------------------------
# Subprocesses: hga_plan check / decompose / plan


@needs_cli
@fuzz(40)
@given(mutated_documents())
def test_cli_mutated_documents(doc):
    cli_all_commands(json.dumps(doc, allow_nan=True).encode())


@needs_cli
@fuzz(40)
@given(byte_flips())
def test_cli_byte_flipped_examples(data):
    cli_all_commands(data)


@needs_cli
@fuzz(25)
@given(st.data())
def test_cli_truncated_examples(data):
    raw = EXAMPLE_BYTES[data.draw(st.sampled_from(sorted(EXAMPLE_BYTES)))]
    cli_all_commands(raw[: data.draw(st.integers(0, len(raw) - 1))])


@needs_cli
@pytest.mark.parametrize("kind", ["deep", "links", "64MiB", "utf8", "nan"])
def test_cli_hostile_documents(kind):
    raw = EXAMPLE_BYTES["three_obstacles.json"]
    data = {
        "deep": raw.replace(b'"three_obstacles"', b"[" * 200_000 + b"]" * 200_000, 1),
        "links": raw.replace(b'"three_obstacles"', b'"x"', 1).replace(
            b'"links": [', b'"links": [' + b"1," * 300_000, 1
        ),
        "64MiB": raw.replace(b'"three_obstacles"', b'"' + b"x" * (65 << 20) + b'"', 1),
        "utf8": raw.replace(b'"three_obstacles"', b'"\xc3\x28"', 1),
        "nan": raw.replace(b"-7.0", b"NaN", 1),
    }[kind]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "scenario.json")
        Path(path).write_bytes(data)
        for command in (["check"], ["decompose"], ["plan", *PLAN_BUDGET]):
            proc = run_cli(*command, path)
            assert proc.returncode == 2, proc.stderr
            check_cli_outcome(proc, command[0], path)


@needs_cli
@pytest.mark.parametrize(
    "args",
    [
        ["--max-generations", "18446744073709551616"],
        ["--seed", "18446744073709551616"],
        ["--population", "1e400"],
        ["--time-limit", "NaN"],
        ["--time-limit", "-0"],
        ["--threads", "-1"],
        ["--seed", ""],
        ["--mode", "\u00ff"],
        ["--seed", "[1]"],
        ["--ig-spacing", "1e-300"],
        ["--seed", "1", "--seed"],
        ["--no-such-flag"],
    ],
)
def test_cli_hostile_options(args):
    path = str(EXAMPLES / "three_obstacles.json")
    proc = run_cli("plan", path, "-q", "--max-generations", "3", "--population", "4", *args)
    assert proc.returncode == 2, proc.stderr
    check_cli_outcome(proc, "plan", path)


@needs_cli
@pytest.mark.parametrize("command", [["plan", "--mode"], ["decompose", "--route"]], ids=["plan", "decompose"])
def test_cli_text_option_with_invalid_utf8(command):
    path = str(EXAMPLES / "three_obstacles.json")
    proc = subprocess.run(
        [hga_plan(), command[0], path, command[1], b"\xff"],
        capture_output=True,
        timeout=CLI_TIMEOUT,
        check=False,
    )
    check_cli_outcome(proc, command[0], path)
    assert proc.returncode == 2
