"""Scenario loading from files, strings and dicts; one test per class of bad input."""

import copy
import json
import math

import pytest
from scenes import EXAMPLES, example

import hgaplan


def load_with(change):
    doc = copy.deepcopy(example())
    change(doc)
    return hgaplan.load_scenario(doc)


def test_loads_from_path_text_dict_and_builtin_example():
    path = EXAMPLES / "three_obstacles.json"
    for source in (path, str(path), path.read_text(), json.loads(path.read_text()), hgaplan.example_path()):
        s = hgaplan.load_scenario(source)
        assert s.name == "three_obstacles" and s.dof == 6 and s.reach == 6.0
    assert "three_obstacles" in hgaplan.examples()


def test_keyword_options_override_the_planner_block():
    s = hgaplan.load_scenario(hgaplan.example_path(), population=40, mode="conventional")
    options = json.loads(s.options_json)
    assert options["population"] == 40 and options["mode"] == "conventional"
    assert options["seed"] == 1  # from the file


def test_scenario_error_is_a_value_error():
    assert issubclass(hgaplan.ScenarioError, ValueError)


def test_malformed_json_names_line_and_column():
    text = hgaplan.example_path().read_text().replace('"goal"', '"goal" 1', 1)
    with pytest.raises(hgaplan.ScenarioError, match=r"malformed JSON at line \d+, column \d+"):
        hgaplan.load_scenario(text)


def test_unreadable_file():
    with pytest.raises(hgaplan.ScenarioError, match="cannot open the file"):
        hgaplan.load_scenario("/nonexistent/scene.json")


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d.pop("goal"), r"goal: missing required key"),
        (lambda d: d.update(colour="red"), r"colour: unknown key"),
        (lambda d: d["robot"].update(lenghts=[1]), r"robot.lenghts: unknown key"),
        (lambda d: d["planner"].update(populaton=3), r"planner.populaton: unknown key"),
        (lambda d: d["robot"].update(links="six"), r"robot.links: expected an array of numbers, got a string"),
        (lambda d: d.update(start=[0.1] * 5 + ["x"]), r"start\[5\]: expected a number, got a string"),
        (lambda d: d["planner"].update(population=2.5), r"planner.population: expected a whole number"),
        (lambda d: d["robot"].update(self_collision="yes"), r"robot.self_collision: expected true or false"),
    ],
    ids=["missing", "unknown", "unknown-nested", "unknown-option", "mistyped", "mistyped-item", "not-whole", "not-bool"],
)
def test_missing_unknown_and_mistyped_fields(change, message):
    with pytest.raises(hgaplan.ScenarioError, match=message):
        load_with(change)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_numbers_are_named(value):
    with pytest.raises(hgaplan.ScenarioError, match=r"robot.links\[2\]: must be a finite number"):
        load_with(lambda d: d["robot"]["links"].__setitem__(2, value))


def test_huge_numbers():
    with pytest.raises(hgaplan.ScenarioError, match=r"workspace.bounds\[2\]: magnitude .* too large"):
        load_with(lambda d: d["workspace"].update(bounds=[-7, -1, 1e300, 7]))
    text = json.dumps(example()).replace("[-7.0, -1.0, 7.0, 7.0]", "[-7.0, -1.0, 7.0, 1e999]", 1)
    assert "1e999" in text
    with pytest.raises(hgaplan.ScenarioError, match="number overflow"):
        hgaplan.load_scenario(text)


def test_degenerate_bounds():
    with pytest.raises(hgaplan.ScenarioError, match=r"workspace.bounds: xmax \(-7\) must be greater than xmin"):
        load_with(lambda d: d["workspace"].update(bounds=[-7, -1, -7, 7]))


def set_vertices(index, vertices):
    return lambda d: d["obstacles"][index].update(vertices=vertices)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (set_vertices(1, [[0, 3], [1, 3]]), r'obstacles\[1\] \("B"\): needs at least 3 distinct'),
        (set_vertices(1, [[0, 3], [1, 3], [1, 3], [0, 3]]), r'obstacles\[1\] \("B"\): needs at least 3 distinct'),
        (set_vertices(1, [[0, 3], [1, 3], [2, 3]]), r"needs at least 3 distinct, non-collinear vertices"),
        (set_vertices(2, [[-3, 1], [-2, 2], [-2, 1], [-3, 2]]), r'obstacles\[2\] \("C"\): is self-intersecting: the edge vertices\[0\]-\[1\] .* crosses the edge vertices\[2\]-\[3\]'),
        (set_vertices(0, [[3, 5], [9, 5], [4, 6]]), r'obstacles\[0\] \("A"\).vertices\[1\]: vertex \[9, 5\] is outside the workspace'),
        (set_vertices(0, [[3, 5], [4, 5], [4]]), r"obstacles\[0\] \(\"A\"\).vertices\[2\]: expected a point"),
    ],
    ids=["too-few", "repeated", "zero-area", "self-intersecting", "outside-bounds", "bad-point"],
)
def test_bad_polygons(change, message):
    with pytest.raises(hgaplan.ScenarioError, match=message):
        load_with(change)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda d: d["robot"]["links"].__setitem__(3, 0), r"robot.links\[3\]: the length of link 4 must be > 0, got 0"),
        (lambda d: d["robot"]["links"].__setitem__(3, -1), r"robot.links\[3\]: the length of link 4 must be > 0"),
        (lambda d: d["robot"].update(links=[1] * 5), r"start: has 6 joint angles, the robot has 5 joints"),
        (lambda d: d["robot"].update(joint_limits=[[-1, 1]] * 4), r"robot.joint_limits: has 4 entries"),
        (lambda d: d["robot"].update(joint_limits=[[1, -1]]), r"robot.joint_limits\[0\]: joint 1's lo \(1\) is greater than its hi \(-1\)"),
        (lambda d: d["start"].__setitem__(2, 3.5), r"start\[2\]: joint 3's angle 3.5 is outside its limits robot.joint_limits\[2\]"),
        (lambda d: d["robot"].update(base=[0, -3]), r"robot.base: \[0, -3\] is outside the workspace bounds"),
        (lambda d: d["robot"].update(base=[1.0, 3.7]), r'robot.base: \[1, 3.7\] is inside obstacles\[1\] \("B"\)'),
        (lambda d: d["robot"].update(width=-0.1), r"robot.width: must be >= 0"),
        (lambda d: d.update(start=[1.2, 0, 0, 0, 0, 0]), r'start: the start configuration is in collision: link \d hits obstacles\[1\] \("B"\)'),
        (lambda d: d.update(start=[0.3, 3.0, 3.0, 0, 0, 0]), r"start: the start configuration is in collision: link 1 crosses link 3"),
        (lambda d: d.update(goal=[0, 9]), r"goal: \[0, 9\] is outside the workspace bounds"),
        (lambda d: d.update(goal=[1.0, 3.7]), r'goal: \[1, 3.7\] is inside or on the boundary of obstacles\[1\] \("B"\)'),
        (lambda d: d.update(goal=[-6.5, 3]), r"goal: \[-6.5, 3\] is beyond reach: 7.1589\d* from the base, the links reach 6"),
        (lambda d: d["planner"].update(mode="fast"), r'planner.mode: expected "hga" or "conventional"'),
    ],
    ids=["zero-link", "negative-link", "joint-count", "limit-count", "lo-above-hi", "start-outside-limits",
         "base-outside", "base-in-obstacle", "negative-width", "start-hits-obstacle", "start-self-collision",
         "goal-outside", "goal-in-obstacle", "goal-beyond-reach", "bad-option"],
)
def test_robot_start_and_goal_errors(change, message):
    with pytest.raises(hgaplan.ScenarioError, match=message):
        load_with(change)


def test_size_limits_are_errors_not_memory_exhaustion():
    with pytest.raises(hgaplan.ScenarioError, match=r"robot.links: has 5000 entries, at most 2000"):
        load_with(lambda d: d["robot"].update(links=[0.001] * 5000))
    with pytest.raises(hgaplan.ScenarioError, match=r"vertices: has 5000 vertices, at most 4096"):
        load_with(set_vertices(0, [[3 + 1e-4 * i, 5] for i in range(5000)]))


def test_wrong_source_type():
    with pytest.raises(hgaplan.ScenarioError, match="expected a path, a JSON string, a dict"):
        hgaplan.load_scenario(42)


def test_repr_names_the_scenario_its_links_and_obstacles():
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    assert repr(s) == "Scenario('three_obstacles', 6 links (reach 6), 3 obstacles, goal [-3.5, 4])"
    one = load_with(lambda d: d.update(name='a "quoted"\nname', obstacles=d["obstacles"][:1]))
    assert repr(one).startswith("Scenario('a \"quoted\"\\nname', 6 links (reach 6), 1 obstacle, ")


# --- the robot's joint velocity and acceleration limits (optional; hgaplan.timing uses them) ------


def test_joint_rate_limits_are_optional_and_expanded_to_every_joint():
    s = hgaplan.load_scenario(example())
    assert s.max_velocity is None and s.max_acceleration is None
    s = load_with(lambda d: d["robot"].update(max_velocity=1.5, max_acceleration=[2.0]))
    assert s.max_velocity.tolist() == [1.5] * 6 and s.max_acceleration.tolist() == [2.0] * 6
    each = [0.5, 1, 1.5, 2, 2.5, 3]
    s = load_with(lambda d: d["robot"].update(max_velocity=each, max_acceleration=each[::-1]))
    assert s.max_velocity.tolist() == each and s.max_acceleration.tolist() == each[::-1]
    # The scenario writer writes them back (one per joint), and they read back the same.
    again = hgaplan.load_scenario(s.to_json())
    assert again.max_velocity.tolist() == each and again.max_acceleration.tolist() == each[::-1]
    assert json.loads(s.to_json())["robot"]["max_velocity"] == each


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"max_velocity": [1, 1, 0, 1, 1, 1]}, r"robot.max_velocity\[2\]: joint 3's velocity limit must be a finite number > 0, got 0$"),
        ({"max_velocity": [1, -0.5, 1, 1, 1, 1]}, r"robot.max_velocity\[1\]: joint 2's velocity limit must be a finite number > 0, got -0.5$"),
        ({"max_acceleration": 0}, r"robot.max_acceleration: the acceleration limit of every joint must be a finite number > 0, got 0$"),
        ({"max_acceleration": [-1]}, r"robot.max_acceleration\[0\]: joint 1's acceleration limit must be a finite number > 0, got -1$"),
        ({"max_acceleration": [1, 1, 1, 1]}, r"robot.max_acceleration: expected 1 or 6 values, got 4$"),
        ({"max_velocity": [1, 1, math.nan, 1, 1, 1]}, r"robot.max_velocity\[2\]: must be a finite number, got nan"),
        ({"max_velocity": math.inf}, r"robot.max_velocity: must be a finite number, got inf"),
        ({"max_velocity": [1, 1, 1, 1, "fast", 1]}, r"robot.max_velocity\[4\]: expected a number, got a string"),
        ({"max_velocity": {"all": 1}}, r"robot.max_velocity: expected a number or an array of numbers"),
        ({"max_velocity": True}, r"robot.max_velocity: expected a number or an array of numbers .*got a boolean"),
    ],
    ids=["zero", "negative", "zero-for-all", "negative-single", "wrong-count", "nan", "infinity", "wrong-type-item",
         "wrong-type", "boolean"],
)
def test_bad_joint_rate_limits_are_refused_naming_the_field(change, message):
    with pytest.raises(hgaplan.ScenarioError, match=message):
        load_with(lambda d: d["robot"].update(change))


def test_non_finite_joint_rate_limits_in_json_text_are_refused():
    text = json.dumps({**example(), "robot": {**example()["robot"], "max_velocity": 1}}).replace(
        '"max_velocity": 1', '"max_velocity": [1, 1, 1, 1, 1e999, 1]')
    with pytest.raises(hgaplan.ScenarioError, match="number overflow"):
        hgaplan.load_scenario(text)
