"""hgaplan.experiments: the plan run's two back-ends agree, and the shared statistics and formats."""

import json
import math

import pytest

import hgaplan
from hgaplan.experiments import duration, fmt, fmt_exp, median, quartiles, run_plan


def _example() -> dict:
    return json.loads(hgaplan.example_path("three_obstacles").read_text())


def test_both_backends_give_the_same_plan():
    options = {"seed": 3, "threads": 1, "population": 40, "mode": "hga", "body_guidance": False}
    inside = run_plan(_example(), options, backend="in-process")
    program = run_plan(_example(), options, backend="program")
    assert inside.error is None and program.error is None, (inside.error, program.error)
    assert inside.wall_seconds > 0 and program.wall_seconds > 0
    assert program.document["options"]["body_guidance"] is False  # a bool became the flag's "false"
    for key in ("success", "reason", "configurations", "intermediate_goals", "options"):
        assert inside.document[key] == program.document[key], key


def test_bad_input_is_an_error_in_both_backends():
    doc = _example()
    doc["robot"]["links"][2] = 0
    for backend in ("in-process", "program"):
        run = run_plan(doc, {"seed": 1}, backend=backend)
        assert run.document is None
        assert "robot.links[2]" in run.error, (backend, run.error)


def test_run_plan_rejects_what_it_cannot_run():
    with pytest.raises(ValueError, match="backend must be one of"):
        run_plan(_example(), backend="thread")
    with pytest.raises(ValueError, match="hga_ompl program"):
        run_plan(_example(), ompl_planner="rrtconnect")


def test_quartiles_and_median_leave_out_missing_values():
    assert quartiles([4.0, None, 1.0, float("nan"), 3.0, 2.0]) == (1.75, 2.5, 3.25)
    assert all(math.isnan(q) for q in quartiles([None, float("nan")]))
    assert median([3, None, 1, float("inf"), 2]) == 2
    assert math.isnan(median([]))


def test_formats():
    assert [fmt(None), fmt(float("nan")), fmt(0.0), fmt(12345.6), fmt(0.012345), fmt(7)] == [
        "–", "–", "0", "12,346", "0.0123", "7"]
    assert [fmt_exp(None), fmt_exp(0.0), fmt_exp(12345.6), fmt_exp(0.00025), fmt_exp(1.23456, 2)] == [
        "–", "0", "1.23e+04", "2.50e-04", "1.2"]
    assert [duration(4.4), duration(185), duration(float("nan"))] == ["4s", "3m05s", "?"]
