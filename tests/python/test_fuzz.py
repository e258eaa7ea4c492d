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
import json
import math

import hgaplan
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzing import (  # noqa: F401 (_watchdog: an autouse fixture)
    EXAMPLES,
    EXAMPLE_BYTES,
    EXAMPLE_DOC,
    FUZZ_DATA,
    _watchdog,
    byte_flips,
    cli_all_commands,
    decompose_if_valid,
    fuzz,
    hga_plan,
    load_bytes,
    load_cleanly,
    mutated_documents,
    random_documents,
)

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
# The corpus of inputs that found bugs (tests/data/fuzz/*.json): every one ends cleanly.

CORPUS = sorted(FUZZ_DATA.glob("*.json"))


@pytest.mark.parametrize("path", CORPUS, ids=[p.name for p in CORPUS])
def test_regression_corpus(path):
    decompose_if_valid(load_bytes(path.read_bytes()))
    if hga_plan() is not None:
        cli_all_commands(path.read_bytes())
