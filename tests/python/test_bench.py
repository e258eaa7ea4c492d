"""The benchmark suite and its runner: structure of the outputs only, never timings."""

import json
import math

import numpy as np
import pytest
from reference import forward

import hgaplan
from hgaplan import bench
from hgaplan.experiments import JobError, Runner


def _square(x: int) -> int:
    return x * x


def _fail(x: int) -> int:
    if x % 2:
        raise ValueError(f"bad {x}")
    return x


def test_runner_inline_and_processes_keep_job_order():
    jobs = [{"x": i} for i in range(7)]
    with Runner(workers=0) as inline:
        assert inline.kind == "inline"
        assert inline.map(_square, jobs) == [i * i for i in range(7)]
    seen = []
    with Runner(workers=2) as pool:
        assert pool.kind == "processes"
        assert pool.map(_square, jobs, progress=lambda done, total: seen.append((done, total))) == [i * i for i in range(7)]
    assert seen[-1] == (7, 7) and len(seen) == 7


def test_runner_reports_the_failing_job():
    with Runner(workers=0) as runner, pytest.raises(JobError, match="job 1 .*ValueError: bad 1"):
        runner.map(_fail, [{"x": 0}, {"x": 1}, {"x": 2}])
    with pytest.raises(ValueError, match="workers"):
        Runner(workers=-1)


def test_trajectory_metrics_match_a_direct_computation():
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    Q = np.vstack([s.start, s.start + 0.05, s.start + np.array([0.1, 0, 0, 0, 0, -0.1])])
    m = bench.trajectory_metrics(s, Q)
    dq = np.abs(np.diff(Q, axis=0))
    assert m["waypoints"] == 3
    assert math.isclose(m["total_joint_change"], dq.sum(), rel_tol=1e-12)
    assert math.isclose(m["max_joint_change"], dq.max(), rel_tol=1e-12)
    # The end effector's curve along the motions, sampled finely here (numpy's own forward
    # kinematics); the chord through the waypoints' tips is shorter.
    dense = np.vstack([a + t * (b - a) for a, b in zip(Q[:-1], Q[1:]) for t in np.linspace(0, 1, 2001)[:-1]] + [Q[-1]])
    tips = np.array([forward(s.base, s.links, q)[-1] for q in dense])
    curve = np.linalg.norm(np.diff(tips, axis=0), axis=1).sum()
    assert math.isclose(m["end_effector_path_length"], curve, rel_tol=1e-3)
    chord = np.linalg.norm(np.diff([s.forward(q)[-1] for q in Q], axis=0), axis=1).sum()
    assert m["end_effector_path_length"] >= chord * (1 - 1e-12)
    assert math.isclose(m["joint_path_length"], np.linalg.norm(np.diff(Q, axis=0), axis=1).sum(), rel_tol=1e-12)
    assert m["invalid_configurations"] == 0
    assert math.isclose(m["min_clearance"], min(s.clearance(q) for q in Q), rel_tol=1e-12)
    empty = bench.trajectory_metrics(s, [])
    assert empty["waypoints"] == 0 and empty["total_joint_change"] is None


@pytest.mark.parametrize("links", [6, 15, 30])
def test_horn_scene_is_ompls_and_valid(links):
    doc = bench.horn_scene(links)
    s = hgaplan.load_scenario(doc)
    assert s.dof == links and math.isclose(s.reach, 1.0)
    assert len(doc["obstacles"]) == 2 * (links - 1)
    assert not s.collides(s.start)
    goal_q = np.zeros(links)
    goal_q[0] = math.pi - 0.001
    assert np.allclose(s.forward(goal_q)[-1], s.goal, atol=1e-8)
    assert not s.collides(goal_q)


@pytest.mark.parametrize("scene", [bench.cluttered_scene(6), bench.cluttered_scene(50, 300), bench.passage_scene(25, 0.25)])
def test_generated_scenes_load_with_the_same_arm_length(scene):
    s = hgaplan.load_scenario(scene)
    assert math.isclose(s.reach, 4.0)
    assert not s.collides(s.start)


def _check_outputs(out, expect_ompl):
    doc = json.loads((out / "runs.json").read_text())
    assert set(doc) >= {"machine", "settings", "runner", "ompl", "collision", "runs"}
    assert doc["ompl"] is expect_ompl
    assert doc["machine"]["nproc"] >= 1
    report = (out / "benchmarks.md").read_text()
    assert "## Machine" in report and "## Targets" in report
    for row in doc["collision"]:
        assert row["ours_per_second"] > 0 and row["reference_per_second"] > 0
    planners = {r["planner"] for r in doc["runs"]}
    for r in doc["runs"]:
        assert {"suite", "scene", "planner", "seed", "success", "time_limit"} <= set(r)
        if "error" not in r:
            assert {"seconds", "metrics", "configurations", "timings"} <= set(r)
            assert r["metrics"]["waypoints"] == len(r["configurations"])
    return doc, report, planners


def test_quick_suite_writes_json_tables_and_plots(tmp_path):
    out = tmp_path / "bench"
    assert bench.main(["--out", str(out), "--quick"]) == 0
    have_ompl = bench.find_tool("hga_ompl") is not None
    doc, report, planners = _check_outputs(out, have_ompl)
    assert {r["suite"] for r in doc["runs"]} == {"examples", "scaling", "horn", "threads"}
    assert {"hga", "conventional"} <= planners
    assert len(doc["collision"]) == 4
    for png in ("collision.png", "cluttered.png", "passage.png", "horn.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"]({png})" in report
    if have_ompl:
        assert set(bench.OMPL) <= planners
        assert "through `hga_ompl`" in report
    else:
        assert "OMPL planners not run" in report


def test_suite_without_ompl_says_so(tmp_path):
    out = tmp_path / "bench"
    assert bench.main(["--out", str(out), "--quick", "--no-ompl", "--suites", "threads", "--workers", "0"]) == 0
    doc, report, planners = _check_outputs(out, False)
    assert planners == {"hga"}
    assert "OMPL planners not run" in report
    assert "## 5. Threads" in report


def test_general_suite_writes_its_report(tmp_path):
    out = tmp_path / "bench"
    args = ["--out", str(out), "--suite", "general", "--quick", "--classes", "wall-contact,gap", "--workers", "0",
            "--planners", "hga,hga-tip,rrtconnect"]
    assert bench.main(args) == 0
    doc = json.loads((out / "general.json").read_text())
    have_ompl = bench.find_tool("hga_ompl") is not None
    assert {(r["family"], r["label"]) for r in doc["runs"]} == {
        (c, p) for c in ("wall-contact", "gap") for p in ("hga", "hga-tip") + (("rrtconnect",) if have_ompl else ())}
    assert all(r.get("error") is None for r in doc["runs"]), [r.get("error") for r in doc["runs"]]
    report = (out / "general.md").read_text()
    assert "| wall-contact | 1 (" in report and "| gap | 1 (" in report
    assert report.splitlines()[4].startswith("| class | instances (solved by any) | hga | hga-tip")
    # A merged document says where its runs came from, after the header.
    doc["note"] = "The rrtconnect runs come from an earlier run."
    (out / "merged.json").write_text(json.dumps(doc))
    assert bench.main(["--suite", "general", "--report-from", str(out / "merged.json"),
                       "--report", str(out / "merged.md")]) == 0
    assert (out / "merged.md").read_text().splitlines()[4] == doc["note"]


def test_general_report_says_how_soon_failures_end():
    from hgaplan.bench.general import general_report

    def run(success, seconds, reason=""):
        return {"family": "gap", "size": 0, "planner": "hga", "success": success, "seconds": seconds,
                "reason": reason, "metrics": {"total_joint_change": 1.0}}

    runs = [run(True, 0.5), run(False, 1.0, "3 of 9 IGs not reached"), run(False, 4.0, "time limit of 10 s reached"),
            run(False, 2.0, "3 of 9 IGs not reached")]
    lines = general_report(runs, 10.0)
    assert "- gap: 2 IGs not reached, 1 time limit of 10 s reached" in lines
    assert lines[-1] == "hga's 3 failed runs ended after a median 2 s (the slowest 4 s; each run had 10 s)."
    # Without failures there is no such line.
    assert not any("failed runs ended" in line for line in general_report([run(True, 0.5)], 10.0))


def test_quality_report_compares_paired_runs_and_the_known_optimum():
    from hgaplan.bench.quality import CHAIN, quality_report

    def run(planner, size, seed, l1, before=None, ok=True):
        r = {"family": "door", "size": size, "seed": seed, "planner": planner, "success": ok, "seconds": 0.1,
             "metrics": {"total_joint_change": l1, "joint_path_length": l1 / 2, "end_effector_path_length": 1.0}}
        if planner == "hga":
            r["before_refinement"] = {"total_joint_change": before, "joint_path_length": before / 2,
                                      "end_effector_path_length": 2.0}
            r["timings"] = {"total_seconds": 0.1, "refine_seconds": 0.01}
            r["method"] = "chain"
        return r

    runs = [run("hga", 0, 1, 2.0, 8.0), run("hga", 1, 1, 3.0, 9.0), run("rrtconnect", 0, 1, 4.0),
            run("rrtconnect", 1, 1, 6.0, ok=False), run("bitstar", 0, 1, 2.5), run("bitstar", 1, 1, 2.0)]
    lines = quality_report(runs, {"door": lambda instance: 2.0})
    table = lines[lines.index(next(x for x in lines if x.startswith("| class |"))):]
    assert table[0] == f"| class | {CHAIN} | hga | rrtconnect | bitstar | hga / rrtconnect | hga / bitstar |"
    # Medians with quartiles; the ratios only on runs both solved: 2/4 against RRTConnect (one
    # paired run), median(2/2.5, 3/2) against BIT*.
    assert table[2] == "| door | 8.5 [8.25-8.75] | 2.5 [2.25-2.75] | 4 | 2.25 [2.12-2.38] | 0.5x (1) | 1.15x (2) |"
    optimum = lines[lines.index(next(x for x in lines if x.startswith("**Against the known optimum**"))) + 4]
    assert optimum == "| door | 4.25 [4.12-4.38] | 1.25 [1.12-1.38] | 2 | 1.12 [1.06-1.19] |"
    assert "| door | 0.1 s | 0.01 s | 10% | 0 / 0 / 0 / 2 |" in lines


def test_bad_suite_is_an_error(capsys):
    with pytest.raises(SystemExit):
        bench.main(["--suites", "nonsense"])
    assert "unknown suite" in capsys.readouterr().err


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_dask_path_runs_jobs_on_a_local_cluster():
    distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed (pip install 'dask[distributed]')")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None) as cluster:
        with Runner(scheduler=cluster.scheduler_address) as runner:
            assert runner.kind == "dask"
            assert "Dask cluster" in runner.describe()
            assert runner.map(_square, [{"x": i} for i in range(5)]) == [0, 1, 4, 9, 16]
            rows = runner.map(bench.collision_rate, [{"links": 6, "obstacles": 3, "evaluations": 200, "repeats": 1}])
            assert rows[0]["links"] == 6 and rows[0]["ours_per_second"] > 0
            run = runner.map(bench.run_planner, [{"scene": json.loads(hgaplan.example_path().read_text()), "planner": "hga",
                                                  "seed": 1, "time_limit": 0.5, "options": {"population": 10,
                                                                                             "max_generations": 5},
                                                  "suite": "dask"}])[0]
            assert run["suite"] == "dask" and "success" in run
            with pytest.raises(JobError, match="ValueError"):
                runner.map(_fail, [{"x": 3}])


def _hga_ompl():
    tool = bench.find_tool("hga_ompl")
    if tool is None:
        pytest.skip("hga_ompl is not built (CMake did not find OMPL)")
    return tool


@pytest.mark.parametrize("planner", bench.OMPL + bench.OPTIMISING_OMPL)
def test_hga_ompl_plans_the_default_example_and_rechecks(planner, tmp_path):
    import subprocess

    out = tmp_path / "r.json"
    # The optimising planners use their whole time limit: a short one keeps the test short.
    limit = "3" if planner in bench.OPTIMISING_OMPL else "20"
    proc = subprocess.run([_hga_ompl(), str(hgaplan.example_path()), "--planner", planner, "--time-limit", limit, "--seed",
                           "3", "-o", str(out), "-q"], capture_output=True, text=True, timeout=120)
    doc = json.loads(out.read_text())
    assert set(doc) >= {"success", "reason", "planner", "configurations", "metrics", "timings", "counts", "options"}
    assert proc.returncode == (0 if doc["success"] else 1)
    assert doc["planner"] == planner and doc["options"]["seed"] == 3
    t = doc["timings"]
    assert t["total_seconds"] >= t["solve_seconds"] and t["ik_seconds"] >= 0
    if doc["success"]:
        s = hgaplan.load_scenario(hgaplan.example_path())
        Q = np.array(doc["configurations"])
        assert np.allclose(Q[0], s.start)
        assert np.linalg.norm(s.forward(Q[-1])[-1] - s.goal) <= doc["goal_tolerance"] * (1 + 1e-9)
        assert not s.collides_batch(Q).any()
        assert doc["metrics"]["invalid_motions"] == 0 and doc["metrics"]["waypoints"] == len(Q)
        ours = bench.trajectory_metrics(s, Q)
        assert math.isclose(ours["total_joint_change"], doc["metrics"]["total_joint_change"], rel_tol=1e-9)
        assert math.isclose(ours["end_effector_path_length"], doc["metrics"]["end_effector_path_length"], rel_tol=1e-9)


def test_hga_ompl_rejects_bad_arguments(tmp_path):
    import subprocess

    tool = _hga_ompl()
    for args, message in ((["--planner", "rrt"], "--planner must be one of"), (["--time-limit", "x"], "non-negative number"),
                          ([], "no scenario")):
        scenario = [] if message == "no scenario" else [str(hgaplan.example_path())]
        proc = subprocess.run([tool, *scenario, *args], capture_output=True, text=True, timeout=60)
        assert proc.returncode == 2 and message in proc.stderr


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_bench_command_with_scheduler(tmp_path):
    distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed (pip install 'dask[distributed]')")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        out = tmp_path / "bench"
        assert bench.main(["--out", str(out), "--quick", "--suites", "collision,threads", "--no-ompl",
                           "--scheduler", cluster.scheduler_address]) == 0
    doc = json.loads((out / "runs.json").read_text())
    assert doc["runner"].startswith("Dask cluster at ")
    assert len(doc["collision"]) == 4 and {r["suite"] for r in doc["runs"]} == {"threads"}
    assert "Dask cluster" in (out / "benchmarks.md").read_text()
