"""What the fuzz tests (test_fuzz.py in process, test_fuzz_cli.py through hga_plan) share: the
clean-outcome checks, the runner of hga_plan under a timeout and an address-space limit, and the
hypothesis strategies of mutated documents and byte flips."""

from __future__ import annotations

import copy
import faulthandler
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import hgaplan
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from conftest import scaled_examples
from scenes import EXAMPLES, example

FUZZ_DATA = Path(__file__).resolve().parents[1] / "data" / "fuzz"
EXAMPLE_FILES = sorted(EXAMPLES.glob("*.json"))
EXAMPLE_BYTES = {p.name: p.read_bytes() for p in EXAMPLE_FILES}

# Fixed, derandomized runs: the same examples every time, nothing stored between runs.
_FUZZ = settings(
    derandomize=True,
    database=None,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


def fuzz(examples: int) -> settings:
    """examples for hypothesis' default of 100 per property, scaled as the profile says (conftest)."""
    return settings(_FUZZ, max_examples=scaled_examples(examples))


# Tiny planner budgets: a fuzzed plan must finish in well under a second when it runs at all.
PLAN_BUDGET = ["--max-generations", "3", "--population", "4", "--threads", "1", "--time-limit", "5", "-q"]
CLI_TIMEOUT = 60  # seconds; a hang is a failure, not a stuck test run
# Address-space cap of each hga_plan run (MiB; 0 = none, e.g. for a sanitizer build's hga_plan).
MEMORY_LIMIT_MB = int(os.environ.get("HGAPLAN_FUZZ_MEMORY_LIMIT_MB", "2048"))

# A clear error names where it is: '<field>: <problem>' (the field may be a user's own unknown key
# path such as 'colour' or '[0][0]'), or a command-line flag.
_FLAG = re.compile(r"^(--[a-z-]+\b|unknown option |planner\.[a-z_]+ )")


def names_a_field(message: str, path: str | None = None) -> bool:
    """True when the message starts with the place it is about (after the file name, if any)."""
    if path is not None and message.startswith(path + ": "):
        message = message[len(path) + 2 :]
    where, sep, what = message.partition(": ")
    return (bool(sep) and bool(where.strip()) and bool(what.strip())) or bool(_FLAG.match(message))


def hga_plan() -> str | None:
    exe = os.environ.get("HGA_PLAN") or shutil.which("hga_plan")
    if exe is None and (Path(sys.executable).parent / "hga_plan").exists():
        exe = str(Path(sys.executable).parent / "hga_plan")
    return exe


needs_cli = pytest.mark.skipif(hga_plan() is None, reason="hga_plan is not on PATH")


@pytest.fixture(autouse=True)
def _watchdog():
    """Autouse in the test modules that import it."""
    # An in-process hang inside the C++ core cannot be interrupted from Python: dump the stacks
    # and end the test run instead of waiting forever.
    faulthandler.dump_traceback_later(300, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


def _limit_memory():
    if MEMORY_LIMIT_MB > 0:
        limit = MEMORY_LIMIT_MB << 20
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def run_cli(*args: str) -> subprocess.CompletedProcess:
    try:
        return subprocess.run(
            [hga_plan(), *args],
            capture_output=True,
            timeout=CLI_TIMEOUT,
            preexec_fn=_limit_memory,
            check=False,
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"hga_plan {' '.join(args)} did not finish within {CLI_TIMEOUT} s (a hang)")


def check_cli_outcome(proc: subprocess.CompletedProcess, command: str, path: str) -> None:
    """Fails unless the run ended cleanly; see the module docstring."""
    err = proc.stderr.decode("utf-8", errors="replace")
    context = f"hga_plan {command} {path}: exit {proc.returncode}\nstderr: {err[-2000:]}"
    assert proc.returncode >= 0, f"killed by signal {-proc.returncode}: {context}"
    allowed = {0, 2} if command == "check" else {0, 1, 2}
    assert proc.returncode in allowed, context
    if proc.returncode == 2:
        lines = err.strip("\n").split("\n")
        assert len(lines) == 1, f"the error should be one line: {context}"
        assert lines[0].startswith("hga_plan: error: "), context
        assert names_a_field(lines[0][len("hga_plan: error: ") :], path), (
            f"the error names no field: {context}"
        )


def cli_all_commands(data: bytes) -> None:
    """check, and when the scenario is valid also decompose and plan (tiny budget)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "scenario.json")
        with open(path, "wb") as f:
            f.write(data)
        proc = run_cli("check", path)
        check_cli_outcome(proc, "check", path)
        if proc.returncode != 0:
            return
        check_cli_outcome(run_cli("decompose", path, "-o", os.path.join(tmp, "d.json")), "decompose", path)
        check_cli_outcome(
            run_cli("plan", path, "-o", os.path.join(tmp, "p.json"), *PLAN_BUDGET), "plan", path
        )


def load_cleanly(source, path: str | None = None):
    """load_scenario(source): a Scenario, or None after a ScenarioError that names a field."""
    try:
        return hgaplan.load_scenario(source)
    except hgaplan.ScenarioError as e:
        assert names_a_field(str(e), path), f"the error names no field: {e}"
        return None


def load_bytes(data: bytes):
    """Loads raw bytes through a file, so that the C++ reader sees them unchanged (broken UTF-8 too)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "scenario.json")
        with open(path, "wb") as f:
            f.write(data)
        return load_cleanly(path, path)


def decompose_if_valid(scenario) -> None:
    # A scenario the validator accepts must also decompose (or fail as a ScenarioError).
    if scenario is not None:
        try:
            hgaplan.plan_global_path(scenario)
        except hgaplan.ScenarioError as e:
            assert names_a_field(str(e)), str(e)


# ---------------------------------------------------------------------------------------------
# Strategies

INTERESTING_NUMBERS = [
    0,
    -0.0,
    1,
    -1,
    0.5,
    1e9,
    1e9 + 1,
    -1e9,
    1e10,
    1e308,
    -1e308,
    5e-324,
    1e-300,
    1e-12,
    2**31,
    2**32,
    2**53 + 1,
    2**63 - 1,
    2**63,
    2**64 - 1,
    2**64,
    -(2**63),
    10**30,
    math.pi,
    4 * math.pi,
    math.nan,
    math.inf,
    -math.inf,
]

json_leaves = (
    st.none()
    | st.booleans()
    | st.integers(min_value=-(2**70), max_value=2**70)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.sampled_from(INTERESTING_NUMBERS)
    | st.text(max_size=8)
    | st.sampled_from(["hga", "conventional", "motion", "midpoint", "\u0000", "\n"])
)
json_values = st.recursive(
    json_leaves,
    lambda children: (
        st.lists(children, max_size=5) | st.dictionaries(st.text(max_size=6), children, max_size=4)
    ),
    max_leaves=12,
)


def _paths(value, prefix=()):
    yield prefix
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _paths(item, prefix + (key,))
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from _paths(item, prefix + (i,))


EXAMPLE_DOC = example()
EXAMPLE_PATHS = [p for p in _paths(EXAMPLE_DOC) if p]
KEYS = [
    "name",
    "workspace",
    "bounds",
    "obstacles",
    "vertices",
    "robot",
    "base",
    "links",
    "width",
    "joint_limits",
    "self_collision",
    "start",
    "goal",
    "planner",
    "format",
    "seed",
    "population",
    "ig_spacing",
    "time_limit",
]


@st.composite
def mutated_documents(draw):
    """The example with 1-4 edits: a value replaced, a key removed, or a key (known or not) added."""
    doc = copy.deepcopy(EXAMPLE_DOC)
    for _ in range(draw(st.integers(1, 4))):
        path = draw(st.sampled_from(EXAMPLE_PATHS))
        parent = doc
        try:
            for key in path[:-1]:
                parent = parent[key]
            action = draw(st.sampled_from(["replace", "replace", "remove", "add"]))
            if action == "replace":
                parent[path[-1]] = draw(json_values)
            elif action == "remove":
                del parent[path[-1]]
            elif isinstance(parent, dict):
                parent[draw(st.sampled_from(KEYS) | st.text(max_size=6))] = draw(json_values)
            else:
                parent.insert(path[-1], draw(json_values))
        except (KeyError, IndexError, TypeError):
            pass  # an earlier edit removed or retyped the path
    return doc


random_documents = st.dictionaries(st.sampled_from(KEYS) | st.text(max_size=6), json_values, max_size=8)


@st.composite
def byte_flips(draw):
    name = draw(st.sampled_from(sorted(EXAMPLE_BYTES)))
    data = bytearray(EXAMPLE_BYTES[name])
    for _ in range(draw(st.integers(1, 8))):
        data[draw(st.integers(0, len(data) - 1))] = draw(st.integers(0, 255))
    return bytes(data)
