"""The option table seen from Python: hgaplan.planner_options() lists every option, its names are
the keyword arguments and the planner block's keys, and unknown keywords are errors naming them."""

from __future__ import annotations

import json

import pytest

import hgaplan


def test_the_table_lists_every_option_of_the_planner_block():
    table = hgaplan.planner_options()
    names = [o["name"] for o in table]
    assert len(names) == len(set(names))
    defaults = json.loads(hgaplan.load_scenario(hgaplan.example_path("three_obstacles")).options_json)
    assert set(names) == set(defaults)
    by_name = {o["name"]: o for o in table}
    assert by_name["population"]["default"] == 100 and by_name["population"]["type"] == "int"
    assert by_name["population"]["range"] == "2 .. 100000"
    assert by_name["max_generations"]["flag"] == "--max-generations"
    assert by_name["route"]["choices"] == ["midpoint", "optimised"]
    assert by_name["time_limit"]["optional"] and by_name["time_limit"]["default"] is None
    assert all(o["summary"] and o["description"] for o in table)


def test_every_option_is_a_keyword_argument_with_its_default():
    table = hgaplan.planner_options()
    kwargs = {o["name"]: o["default"] for o in table}
    scenario = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"), **kwargs)
    options = json.loads(scenario.options_json)
    for o in table:
        assert options[o["name"]] == o["default"], o["name"]


def test_an_unknown_keyword_names_itself_and_the_known_ones():
    with pytest.raises(hgaplan.ScenarioError, match=r"planner\.populaton: unknown key \(expected one of: .*population"):
        hgaplan.plan(hgaplan.example_path("three_obstacles"), populaton=30)
