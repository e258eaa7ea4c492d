"""Fuzzing the input path: mutated and random scenario documents, in process and through hga_plan.

The only acceptable outcomes are a valid scenario or a clear error: hgaplan.ScenarioError naming the
field in Python; for the CLI exit 0, exit 1 (planning failed / no route, plan and decompose only) or
exit 2 with ONE stderr line naming the field. Never a signal, an internal error, a hang (every
subprocess has a timeout) or unbounded memory (every subprocess runs under an address-space limit).

Hypothesis runs derandomized with modest example counts so the file takes well under a minute.
Inputs that found bugs are kept in tests/data/fuzz/ and replayed by test_regression_corpus.
"""

from __future__ import annotations

import copy
import faulthandler
import json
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
from hypothesis import HealthCheck, given, settings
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


# ---------------------------------------------------------------------------------------------
# In process: hgaplan.load_scenario


@fuzz(120)
@given(mutated_documents())
def test_mutated_dicts_load_or_raise_scenario_error(doc):
    decompose_if_valid(load_cleanly(doc))


@fuzz(120)
@given(mutated_documents())
def test_mutated_texts_load_or_raise_scenario_error(doc):
    # allow_nan: NaN and Infinity literals reach the C++ parser instead of Python's own check.
    decompose_if_valid(load_cleanly(json.dumps(doc, allow_nan=True)))


@fuzz(60)
@given(random_documents)
def test_random_documents_raise_scenario_error(doc):
    load_cleanly(json.dumps(doc, allow_nan=True))
    load_cleanly(doc)


@fuzz(150)
@given(byte_flips())
def test_byte_flipped_example_files(data):
    decompose_if_valid(load_bytes(data))


@fuzz(60)
@given(st.data())
def test_truncated_example_files(data):
    raw = EXAMPLE_BYTES[data.draw(st.sampled_from(sorted(EXAMPLE_BYTES)))].rstrip()
    cut = data.draw(st.integers(0, len(raw) - 1))
    assert load_bytes(raw[:cut]) is None  # every proper prefix of a JSON object is malformed


@pytest.mark.parametrize(
    "literal",
    [
        "NaN",
        "-NaN",
        "nan",
        "Infinity",
        "-Infinity",
        "inf",
        "1e999",
        "-1e999",
        "0x10",
        "01",
        "+1",
        ".5",
        "1.",
        "1e",
        "--1",
        "1_000",
        "true1",
        "null",
    ],
)
def test_non_json_number_literals(literal):
    text = EXAMPLE_BYTES["three_obstacles.json"].decode().replace("-7.0", literal, 1)
    assert load_cleanly(text) is None
    assert load_bytes(text.encode()) is None


@pytest.mark.parametrize(
    "value", [1e308, -1e308, 1e9 + 1, 1e-300, 5e-324, -0.0, 0.0, 2**64, 2**70, -(2**63) - 1]
)
@pytest.mark.parametrize(
    "field",
    [
        "workspace.bounds.2",
        "robot.links.0",
        "robot.width",
        "robot.base.0",
        "start.1",
        "goal.0",
        "obstacles.0.vertices.1.0",
        "robot.joint_limits.0.1",
        "planner.population",
        "planner.seed",
        "planner.time_limit",
        "planner.ig_spacing",
        "planner.goal_tolerance",
        "planner.threads",
    ],
)
def test_huge_and_tiny_numbers(field, value):
    doc = copy.deepcopy(EXAMPLE_DOC)
    doc["robot"].setdefault("joint_limits", [[-math.pi, math.pi]])
    *parents, last = [int(k) if k.isdigit() else k for k in field.split(".")]
    target = doc
    for key in parents:
        target = target[key]
    target[last] = value
    for source in (doc, json.dumps(doc)):
        scenario = load_cleanly(source)
        if scenario is not None and field.startswith("planner."):
            # Accepted options must read back as given: no silent wrap-around or truncation.
            options = json.loads(scenario.options_json)
            assert options[last] == value, f"{field} = {value!r} read back as {options[last]!r}"


@pytest.mark.parametrize("depth", [3, 31, 32, 33, 1000, 100_000])
@pytest.mark.parametrize("where", ["name", "planner", "obstacles", "start"])
def test_deep_nesting(where, depth):
    text = EXAMPLE_BYTES["three_obstacles.json"].decode()
    doc = json.loads(text)
    doc[where] = "@@"
    nested = "[" * depth + "]" * depth
    assert load_cleanly(json.dumps(doc).replace('"@@"', nested)) is None


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d["robot"].update(links=[0.001] * 100_000), r"robot.links: has 100000 entries"),
        (lambda d: d.update(start=[0.0] * 100_000), r"start: has 100000 entries"),
        (lambda d: d["workspace"].update(bounds=[0.0] * 100_000), r"workspace.bounds: has 100000 entries"),
        (
            lambda d: d["robot"].update(joint_limits=[[-1, 1]] * 200_000),
            r"robot.joint_limits: has 200000 entries",
        ),
        (
            lambda d: d.update(obstacles=[{"vertices": [[0, 5], [1, 5], [1, 6]]}] * 20_000),
            r"obstacles: has 20000",
        ),
        (
            lambda d: d["obstacles"][0].update(vertices=[[3.3, 5.1]] * 100_000),
            r"vertices: has 100000 vertices",
        ),
        (
            lambda d: d.update(obstacles=[{"vertices": [[3.3, 5.1]] * 4000}] * 30),
            r"obstacles: more than 100000",
        ),
        (lambda d: d.update(name="x" * 70_000_000), r"larger than the 64 MiB limit"),
    ],
    ids=["links", "start", "bounds", "joint-limits", "obstacles", "vertices", "total-vertices", "64MiB"],
)
def test_enormous_arrays_are_refused(change, message):
    doc = copy.deepcopy(EXAMPLE_DOC)
    change(doc)
    with pytest.raises(hgaplan.ScenarioError, match=message):
        hgaplan.load_scenario(json.dumps(doc))


BROKEN_UTF8 = [
    b"\xff",
    b"\xfe\xff",
    b"\xc3\x28",
    b"\xc0\xaf",
    b"\xe0\x80\xaf",
    b"\xed\xa0\x80",
    b"\xf4\x90\x80\x80",
    b"\xf8\x88\x80\x80\x80",
    b"\x80",
    b"\xe2\x82",
]


@pytest.mark.parametrize("bad", BROKEN_UTF8, ids=[b.hex() for b in BROKEN_UTF8])
def test_broken_utf8(bad):
    raw = EXAMPLE_BYTES["three_obstacles.json"]
    in_string = raw.replace(b'"three_obstacles"', b'"three' + bad + b'"', 1)
    in_key = raw.replace(b'"name"', b'"na' + bad + b'me"', 1)
    for data in (in_string, in_key, bad + raw, raw[:-2] + bad):
        assert load_bytes(data) is None


def test_utf8_bom_and_valid_unicode():
    raw = EXAMPLE_BYTES["three_obstacles.json"]
    load_bytes(b"\xef\xbb\xbf" + raw)  # either accepted or a clean error
    doc = copy.deepcopy(EXAMPLE_DOC)
    doc["name"] = "\u00e9\u4e2d\U0001f600\u0000\n"
    assert load_cleanly(doc).name == doc["name"]


def test_odd_sources():
    for source in (None, 1, 1.5, b"{}", [], ["a"], "", " ", "{", "}", "{}", "[]", "null", "\x00", "/", "."):
        with pytest.raises(hgaplan.ScenarioError):
            hgaplan.load_scenario(source)


def test_seed_two_to_the_64_is_refused_not_wrapped_to_zero():
    # Found by test_huge_and_tiny_numbers: 2^64 passed the `x <= double(UINT64_MAX)` check and the
    # undefined cast to uint64 made it seed 0.
    for text in (
        (FUZZ_DATA / "seed_2pow64.json").read_text(),
        (FUZZ_DATA / "seed_2pow64.json").read_text().replace("18446744073709551616", "1.8446744073709552e19"),
    ):
        with pytest.raises(
            hgaplan.ScenarioError, match=r"planner.seed: must be at most 18446744073709551615"
        ):
            hgaplan.load_scenario(text)
    doc = json.loads((FUZZ_DATA / "seed_2pow64.json").read_text())
    doc["planner"]["seed"] = 2**64 - 1
    assert json.loads(hgaplan.load_scenario(doc).options_json)["seed"] == 2**64 - 1


def test_control_characters_in_keys_names_and_values_are_escaped_in_messages():
    # Found by test_random_documents: a NUL in a key cut the Python message short (it was empty),
    # and a newline split it over two lines.
    cases = [
        (lambda d: d.update({"\u0000": None}), r"^\\u0000: unknown key"),
        (lambda d: d["robot"].update({"a\nb": 1}), r"^robot\.a\\u000ab: unknown key"),
        (
            lambda d: d["planner"].update(mode="x\u0000y"),
            r'^planner\.mode: expected "hga" or "conventional", got "x\\u0000y"$',
        ),
        (
            lambda d: d["obstacles"][0].update(
                name="A\u0000\nB", vertices=[[100, 100], [4.4, 5.0], [4.4, 6.2]]
            ),
            r'^obstacles\[0\] \("A\\u0000\\u000aB"\)\.vertices\[0\]: vertex',
        ),
    ]
    for change, message in cases:
        doc = copy.deepcopy(EXAMPLE_DOC)
        change(doc)
        with pytest.raises(hgaplan.ScenarioError, match=message) as e:
            hgaplan.load_scenario(doc)
        assert "\n" not in str(e.value)


# Found by fuzzing: hgaplan.load_scenario (python/hgaplan/scenario.py) let TypeError, RecursionError
# and ValueError out for these (fixed in 540a873).


def test_text_with_lone_surrogates():
    text = EXAMPLE_BYTES["three_obstacles.json"].decode().replace("three_obstacles", "three\udcff", 1)
    with pytest.raises(hgaplan.ScenarioError):
        hgaplan.load_scenario(text)


def test_deeply_nested_dict():
    nested: list = []
    for _ in range(100_000):
        nested = [nested]
    doc = copy.deepcopy(EXAMPLE_DOC)
    doc["name"] = nested
    with pytest.raises(hgaplan.ScenarioError, match="name"):
        hgaplan.load_scenario(doc)


def test_dict_with_a_non_json_value():
    doc = copy.deepcopy(EXAMPLE_DOC)
    doc["robot"]["links"] = {1.0, 2.0}
    with pytest.raises(hgaplan.ScenarioError, match="robot.links"):
        hgaplan.load_scenario(doc)


def test_path_with_nul_byte_and_options():
    try:
        hgaplan.load_scenario("scene\x00.json", population=10)
    except hgaplan.ScenarioError:
        return
    pytest.fail("no error for a path with a NUL byte")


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


# ---------------------------------------------------------------------------------------------
# The corpus of inputs that found bugs (tests/data/fuzz/*.json): every one ends cleanly.

CORPUS = sorted(FUZZ_DATA.glob("*.json"))


@pytest.mark.parametrize("path", CORPUS, ids=[p.name for p in CORPUS])
def test_regression_corpus(path):
    decompose_if_valid(load_bytes(path.read_bytes()))
    if hga_plan() is not None:
        cli_all_commands(path.read_bytes())
