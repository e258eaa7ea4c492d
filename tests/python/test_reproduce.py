"""The paper-reproduction command end to end on its quick settings (fixed seeds)."""

from __future__ import annotations

import json
import statistics

import pytest

pytest.importorskip("matplotlib")
pytest.importorskip("PIL")

from hgaplan import reproduce  # noqa: E402


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce") / "reproduction"
    assert reproduce.main(["--quick", "--out", str(out), "--workers", "2",
                           "--report", str(out.parent / "docs" / "reproduction.md")]) == 0
    return out


def test_report_and_figures_exist(quick_run):
    out = quick_run
    # Everything inside --out: nothing written beside it but what --report asked for.
    assert sorted(p.name for p in out.parent.iterdir()) == ["docs", "reproduction"]
    report = (out / "report.md").read_text()
    assert report.startswith("# Reproducing the paper's experiments")
    assert "| claim (paper) | measured | verdict |" in report
    for name in ("global_three_obstacles.png", "convergence.png", "trajectories_three_obstacles_motion.png",
                 "variation_three_obstacles_configuration.png", "generations_three_obstacles_configuration.png",
                 "plan_three_obstacles.gif"):
        path = out / name
        assert path.is_file() and path.stat().st_size > 1000, name
    # every image each report links to was written, linked relative to that report
    copy = out.parent / "docs" / "reproduction.md"
    for where, text in ((out, report), (copy.parent, copy.read_text())):
        links = [line[line.index("](") + 2 : -1] for line in text.splitlines() if line.startswith("![")]
        assert links
        for target in links:
            assert (where / target).is_file(), (where, target)


def test_hga_joint_variation_below_conventional(quick_run):
    runs = json.loads((quick_run / "results.json").read_text())["runs"]
    compared = 0
    for example in reproduce.QUICK.examples:
        for check in ("configuration", "motion"):
            rows = [r for r in runs if r["experiment"] == "comparison" and r["example"] == example and r["check"] == check]
            if not rows:
                continue
            hga = [r["average_variation"] for r in rows if r["mode"] == "hga"]
            conventional = [r["average_variation"] for r in rows if r["mode"] == "conventional"]
            assert len(hga) == len(conventional) == reproduce.QUICK.seeds
            assert statistics.median(hga) < statistics.median(conventional), (example, check)
            change = {mode: [r["total_joint_change"] for r in rows if r["mode"] == mode] for mode in ("hga", "conventional")}
            assert statistics.median(change["hga"]) < statistics.median(change["conventional"]), (example, check)
            compared += 1
    assert compared >= 3
