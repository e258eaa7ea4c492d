"""The command-line conventions: hga_plan check on many files, plan's JSON on stdout without -o,
progress redrawn with '\\r' only on a terminal (hga_plan and the Python progress bars)."""

from __future__ import annotations

import io
import json
import re
import os
import pty
import select
import shutil
import subprocess
import sys

import pytest

import hgaplan
from hgaplan.experiments import ProgressBar, Runner, text_progress

BAD = os.path.join(os.path.dirname(__file__), "..", "data", "bad_self_intersecting.json")


def hga_plan() -> str:
    exe = os.environ.get("HGA_PLAN") or shutil.which("hga_plan")
    if exe is None:
        pytest.skip("hga_plan is not on PATH")
    return exe


def test_check_many_files_one_line_each_and_the_worst_exit_code(tmp_path):
    good = [str(hgaplan.example_path(n)) for n in ("three_obstacles", "u_obstacle")]
    r = subprocess.run([hga_plan(), "check", *good], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert [line.split(": valid: ")[0] for line in lines] == good
    assert r.stderr == ""

    r = subprocess.run([hga_plan(), "check", good[0], BAD, str(tmp_path / "missing.json"), good[1]],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert [line.split(": valid: ")[0] for line in r.stdout.splitlines()] == good  # the files after a bad one too
    errors = r.stderr.splitlines()
    assert len(errors) == 2
    assert errors[0].startswith("hga_plan: error: ") and "bad_self_intersecting.json: obstacles[1]" in errors[0]
    assert errors[1] == f"hga_plan: error: {tmp_path / 'missing.json'}: cannot open the file"


def test_plan_without_output_writes_the_json_to_stdout():
    path = hgaplan.example_path("three_link_40")
    r = subprocess.run([hga_plan(), "plan", str(path), "--seed", "2", "--threads", "1"], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)  # nothing but the document
    assert doc["success"] is True and doc["options"]["seed"] == 2
    assert "plan: success" in r.stderr and "IG 1 of" in r.stderr


def _run_on_a_terminal(args: list[str]) -> tuple[int, bytes]:
    """Runs args with stderr on a pseudo-terminal (stdout to /dev/null); returns (exit code, stderr)."""
    try:
        leader, follower = pty.openpty()
    except OSError as e:  # a sandbox without /dev/ptmx
        pytest.skip(f"no pseudo-terminal to run hga_plan on: {e}")
    with open(os.devnull, "wb") as null:
        proc = subprocess.Popen(args, stdout=null, stderr=follower, stdin=subprocess.DEVNULL)
    os.close(follower)
    chunks = []
    try:
        while True:
            ready, _, _ = select.select([leader], [], [], 120)
            if not ready:
                proc.kill()
                pytest.fail("hga_plan printed nothing for 120 s")
            try:
                chunk = os.read(leader, 65536)
            except OSError:  # EIO: the child closed the terminal
                break
            if not chunk:
                break
            chunks.append(chunk)
    finally:
        os.close(leader)
        code = proc.wait(timeout=60)
    return code, b"".join(chunks)


def test_plan_progress_redraws_on_a_terminal_only():
    # The conventional GA (a random population for every IG) runs generations, so that the status
    # line is redrawn; whether the plan succeeds does not matter here (exit 0 or 1).
    args = [hga_plan(), "plan", str(hgaplan.example_path("two_obstacles")), "--seed", "1", "--threads", "1",
            "--mode", "conventional", "--max-generations", "200", "--backtracks", "0"]
    r = subprocess.run(args, capture_output=True, timeout=120)
    assert r.returncode in (0, 1), r.stderr
    assert b"\r" not in r.stderr
    finished = r.stderr.count(b": reached after ") + r.stderr.count(b": NOT reached after ")
    assert finished == len(json.loads(r.stdout)["per_goal"]) > 0  # one plain line per IG the GA searched
    # A direct connection that ends the chain has a line of its own, the last one.
    assert r.stderr.count(b": reached by a direct connection") <= 1

    code, terminal = _run_on_a_terminal(args)
    assert code == r.returncode
    assert b"\r" in terminal.replace(b"\r\n", b"")  # the terminal's own newlines aside: redrawn lines
    assert b"plan: " in terminal


def _negate(x: int) -> int:
    return -x


def test_progress_bar_prints_plain_lines_off_a_terminal():
    out = io.StringIO()
    bar = ProgressBar("planning", stream=out)
    with Runner(workers=0) as runner:
        assert runner.map(_negate, [{"x": i} for i in range(25)], progress=bar) == [-i for i in range(25)]
    text = out.getvalue()
    assert "\r" not in text
    lines = text.splitlines()
    assert lines[0].startswith("planning: 3/25 jobs, ")  # one line per tenth, not one per job
    assert [int(line.split()[1].split("/")[0]) for line in lines] == [3, 5, 8, 10, 13, 15, 18, 20, 23, 25]


def test_the_former_text_progress_is_the_same_bar():
    out = io.StringIO()
    bar = text_progress("collision", stream=out)
    assert isinstance(bar, ProgressBar)
    for done in range(1, 4):
        bar(done, 3)
    lines = [line.rsplit(", ", 1)[0] for line in out.getvalue().splitlines()]  # the elapsed time aside
    assert lines == ["collision: 1/3 jobs", "collision: 2/3 jobs", "collision: 3/3 jobs"]


class _FakeTerminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_bar_is_a_tqdm_bar_on_a_terminal():
    out = _FakeTerminal()
    bar = ProgressBar("planning", stream=out)
    for done in range(1, 6):
        bar(done, 5)
    text = out.getvalue()
    assert "\r" in text and "planning" in text and "5/5" in text
    assert bar._bar is not None and bar._bar.n == 5


def test_demo_progress_has_no_carriage_return_in_a_log(capsys):
    from hgaplan.experiments import PlanProgress

    progress = PlanProgress()
    plan = hgaplan.plan(hgaplan.example_path("three_link_40"), progress=progress, seed=2)
    progress.close()
    err = capsys.readouterr().err
    assert "\r" not in err
    # Complete at the end, also when a direct connection ended the chain before its last IG.
    assert plan.success
    assert re.match(r"planning: (\d+)/\1 IGs", err.splitlines()[-1])


def test_plan_goals_equal_separate_plans_and_bad_goals_are_named(tmp_path):
    s = hgaplan.load_scenario(hgaplan.example_path("three_link_40"))
    doc = json.loads(hgaplan.example_path("three_link_40").read_text())
    goals = [list(s.goal), {"goal": list(s.goal + [0.2, -0.1])}]
    goals_file = tmp_path / "goals.json"
    goals_file.write_text(json.dumps(goals))
    out = tmp_path / "many.json"
    flags = ["--seed", "2", "--threads", "2", "-q"]
    r = subprocess.run([hga_plan(), "plan", str(hgaplan.example_path("three_link_40")), "--goals", str(goals_file),
                        "-o", str(out), *flags], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    many = json.loads(out.read_text())
    assert isinstance(many, list) and len(many) == 2
    for i, goal in enumerate(goals):
        one = tmp_path / f"goal{i}.json"
        one.write_text(json.dumps({**doc, "goal": goal if isinstance(goal, list) else goal["goal"]}))
        single = subprocess.run([hga_plan(), "plan", str(one), *flags], capture_output=True, text=True, timeout=120)
        assert single.returncode == 0, single.stderr
        separate = json.loads(single.stdout)
        assert many[i]["success"] and many[i]["configurations"] == separate["configurations"]
        assert set(many[i]) == set(separate)

    for bad, named in (([[1e6, 1e6]], "goals[0]: goal"), ([list(s.goal), [1, "x"]], "goals[1]: expected a point"),
                       ([{"goal": list(s.goal), "colour": 1}], "goals[0]: unknown key \"colour\""), ({"goal": [1, 2]}, "a JSON list"),
                       ([{"goal": list(s.goal), "goal_configuration": [0, None]}], "goals[0].goal_configuration[1]")):
        goals_file.write_text(json.dumps(bad))
        r = subprocess.run([hga_plan(), "plan", str(hgaplan.example_path("three_link_40")), "--goals", str(goals_file),
                            *flags], capture_output=True, text=True, timeout=60)
        assert r.returncode == 2 and named in r.stderr, (bad, r.stderr)
        assert r.stderr.startswith("hga_plan: error: ") and len(r.stderr.splitlines()) == 1
