"""The plan viewer (hgaplan.viewer, python -m hgaplan view): the page's data and its checks in
Python, then the page itself in a real headless Chromium: the script runs, the screenshot is not
blank, and the slider's last frame shows the plan's final configuration (the page's own forward
kinematics against numpy's)."""

from __future__ import annotations

import html
import json
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from reference import forward

import hgaplan
from hgaplan import plotting, viewer


@pytest.fixture(scope="module")
def plans(plan, failed):  # conftest's: a success and a failure on three_obstacles
    return plan, failed


def test_page_is_one_self_contained_file(scene, plans, tmp_path):
    path = plotting.save_plan_html(scene, list(plans), tmp_path / "plan.html")
    text = path.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>")
    # No network: nothing is loaded from anywhere; the only URL is the SVG namespace name.
    assert re.findall(r"https?://[^\s\"']+", text) == ["http://www.w3.org/2000/svg"]
    assert not re.search(r"<(link|img|iframe)\b|\bsrc=|\bhref=|@import|fetch\(|XMLHttpRequest", text)
    data = json.loads(re.search(r'<script type="application/json" id="plan-data">(.*?)</script>', text, re.S).group(1))
    assert [p["success"] for p in data["panels"]] == [True, False]
    assert len(data["panels"][0]["configurations"]) == len(plans[0].configurations)


def test_a_name_cannot_break_out_of_the_script(scene, plans, tmp_path):
    doc = json.loads(scene.to_json())
    doc["name"] = "</script><script>alert(1)</script>"
    odd = hgaplan.load_scenario(doc)
    text = viewer.plan_html(odd, plans[0])
    assert "</script><script>alert(1)" not in text
    assert html.escape(doc["name"]) in text  # the title, escaped


def test_stopped_at_names_the_first_ig_not_reached(plans):
    ok, failed = (json.loads(p.to_json()) for p in plans)
    assert viewer.stopped_at(ok) is None
    first = next(i for i, g in enumerate(failed["per_goal"]) if not g["reached"]) + 1
    assert viewer.stopped_at(failed) == first
    assert viewer.stopped_at({"per_goal": [], "intermediate_goals": []}) == 1  # no route: before IG 1
    partial = {"per_goal": [{"reached": True}], "intermediate_goals": [[0, 0], [1, 1], [2, 2]]}
    assert viewer.stopped_at(partial) == 2  # a time limit after IG 1


def test_bad_plans_are_refused_naming_the_problem(scene, plans, tmp_path):
    with pytest.raises(hgaplan.ScenarioError, match=r"plans\[0\]: not a plan result .*missing .*configurations"):
        viewer.plan_html(scene, {"success": True})
    other = hgaplan.load_scenario(hgaplan.example_path("three_link_40"))
    with pytest.raises(hgaplan.ScenarioError, match=r"configurations: expected rows of 6 numbers"):
        viewer.plan_html(scene, hgaplan.plan(other, seed=2))
    moved = json.loads(plans[0].to_json())
    moved["configurations"][0][0] += 0.5
    with pytest.raises(hgaplan.ScenarioError, match=r"configurations\[0\] is not the scenario's start"):
        viewer.plan_html(scene, moved)
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    with pytest.raises(hgaplan.ScenarioError, match=r"broken.json: malformed JSON at line 1"):
        viewer.plan_html(scene, broken)
    with pytest.raises(hgaplan.ScenarioError, match=r"missing.json: cannot read the plan"):
        viewer.plan_html(scene, tmp_path / "missing.json")
    with pytest.raises(hgaplan.ScenarioError, match=r"labels: 1 labels for 2 plans"):
        viewer.plan_html(scene, list(plans), labels=["one"])


def test_view_command_writes_the_page(scene, plans, tmp_path):
    files = []
    for name, p in zip(("hga.json", "conventional.json"), plans):
        (tmp_path / name).write_text(p.to_json())
        files.append(str(tmp_path / name))
    out = tmp_path / "view.html"
    r = subprocess.run([sys.executable, "-m", "hgaplan", "view", str(hgaplan.example_path("three_obstacles")), *files,
                        "-o", str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "hga.json: hga, seed 1" in out.read_text() and "conventional.json: conventional, seed 1" in out.read_text()
    r = subprocess.run([sys.executable, "-m", "hgaplan", "view", "three_obstacles", str(tmp_path / "nope.json"),
                        "-o", str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr.strip() == f"hgaplan: error: {tmp_path / 'nope.json'}: cannot read the plan (No such file or directory)"


# --- in a real browser ---------------------------------------------------------------------------

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="chromium is not installed (bash scripts/dev.sh test installs Debian's chromium)")


def _chromium(tmp_path, *args: str) -> subprocess.CompletedProcess:
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-extensions", "--no-first-run",
           "--hide-scrollbars", f"--user-data-dir={tmp_path / 'profile'}", *args]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr[-2000:]
    return r


def _state(dom: str, index: int) -> dict:
    m = re.search(rf'<pre class="state" id="state-{index}" data-frame="([^"]*)">(.*?)</pre>', dom, re.S)
    assert m, f"panel {index} wrote no state: did the script run?"
    return json.loads(html.unescape(m.group(2)))


@needs_chromium
def test_in_chromium_the_last_frame_is_the_final_configuration(scene, plans, tmp_path):
    page = plotting.save_plan_html(scene, list(plans), tmp_path / "plan.html", labels=["hga", "conventional"])
    dom = _chromium(tmp_path, "--dump-dom", page.resolve().as_uri() + "#frame=last").stdout
    status = re.search(r'<div id="status" data-frames-drawn="(\d+)" data-panels="(\d+)" data-ready="1">', dom)
    assert status, "the page's script did not finish"
    assert int(status.group(2)) == 2 and int(status.group(1)) >= 2
    for i, p in enumerate(plans):
        state = _state(dom, i)
        final = np.asarray(p.configurations)[-1]
        assert state["frame"] == len(p.configurations) - 1
        np.testing.assert_allclose(state["configuration"], final, rtol=0, atol=1e-12)
        np.testing.assert_allclose(state["joints"], forward(scene.base, scene.links, final), rtol=0, atol=1e-9)
    # The failed plan's banner names its reason and the IG it stopped at; the good one says success.
    banner = re.search(r'<div class="banner" id="banner-1">(.*?)</div>', dom, re.S).group(1)
    failed = json.loads(plans[1].to_json())
    assert html.unescape(banner) == (f"FAILED: {failed['reason']}. Stopped at IG {viewer.stopped_at(failed)} of "
                                     f"{len(failed['intermediate_goals'])}.")
    assert "success: " in re.search(r'id="banner-0">(.*?)</div>', dom, re.S).group(1)
    # Per-IG figures for the hover: the first IG's generations and clearance.
    g = plans[0].per_goal[0]
    info = html.unescape(re.search(r'class="ig"[^>]*data-info="([^"]*)"', dom).group(1))
    assert info.startswith("IG 1 of ") and f"generations: {g['generations']}" in info and "clearance: " in info

    # Frame 1.5: halfway along the certified straight motion from configuration 1 to 2.
    state = _state(_chromium(tmp_path, "--dump-dom", page.resolve().as_uri() + "#frame=1.5").stdout, 0)
    q = np.asarray(plans[0].configurations)
    np.testing.assert_allclose(state["configuration"], 0.5 * (q[1] + q[2]), rtol=0, atol=1e-12)


def _screenshot(tmp_path, page, fragment: str, name: str) -> np.ndarray:
    from PIL import Image

    shot = tmp_path / name
    _chromium(tmp_path, "--window-size=900,760", f"--screenshot={shot}", page.resolve().as_uri() + fragment)
    with Image.open(shot) as im:
        return np.asarray(im.convert("RGB")).astype(int)


def _pixels(rgb: np.ndarray, part: str) -> int:
    """Pixels within 12 levels of the palette's colour of ``part``."""
    colour = plotting.PALETTE[part]
    target = np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)])
    return int((np.abs(rgb - target).max(axis=2) <= 12).sum())


@needs_chromium
def test_in_chromium_the_screenshot_shows_the_scene(scene, plans, tmp_path):
    page = plotting.save_plan_html(scene, plans[0], tmp_path / "plan.html")
    plain = _screenshot(tmp_path, page, "#frame=last", "plain.png")
    assert plain.shape[:2] == (760, 900)
    not_white = (plain < 235).any(axis=2).mean()
    assert not_white > 0.03, f"the screenshot is nearly blank ({100 * not_white:.1f}% of pixels drawn)"
    # Each part is drawn in the palette's colour, well beyond its legend swatch (about 54 pixels).
    for part, least in (("obstacle_face", 5000), ("final", 500), ("ig", 500), ("goal", 100)):
        assert _pixels(plain, part) > least, f"{part} ({plotting.PALETTE[part]}) is missing from the screenshot"
    # The free links are off by default (only their legend swatch) and drawn with the toggle on.
    links = _screenshot(tmp_path, page, "#frame=last&free_links=1", "links.png")
    assert _pixels(links, "free_link") > 10 * max(1, _pixels(plain, "free_link"))


# --- timed plans and the free regions --------------------------------------------------------


@pytest.fixture(scope="module")
def timed(scene, plans):
    pytest.importorskip("toppra", reason="toppra is not installed (pip install 'hgaplan[timing]')")
    return plans[0].timed(scene, max_velocity=1.0, max_acceleration=[2.0, 2.0, 3.0, 3.0, 4.0, 4.0])


def test_a_timed_plan_brings_its_samples_and_a_bare_timed_path_a_panel_of_its_own(scene, plans, timed):
    data = viewer.page_data(scene, [timed, {**json.loads(plans[0].to_json()), "timed": timed.to_dict()}])
    for panel in data["panels"]:
        assert panel["timed"]["times"] == timed.times.tolist()
        assert panel["timed"]["velocities"] == timed.velocities.tolist()
        assert panel["timed"]["max_velocity"] == [1.0] * 6
        assert panel["configurations"] == np.asarray(plans[0].configurations).tolist()  # the plan came along
        assert panel["success"] is True and panel["route"]
    from hgaplan.timing import retime

    bare = retime(scene, plans[0].configurations[:3], 1.0, 2.0)
    panel = viewer.page_data(scene, bare)["panels"][0]
    assert panel["plan"] is False and panel["label"] == "timed path 1" and panel["route"] == []
    assert viewer.page_data(scene, plans[0])["panels"][0]["timed"] is None
    bad = {**timed.to_dict(), "velocities": timed.velocities[:, :3].tolist()}
    with pytest.raises(hgaplan.ScenarioError, match=r"plans\[0\]: velocities: expected rows of 6 numbers"):
        viewer.page_data(scene, bad)


def test_the_page_carries_the_free_regions_of_the_decomposition(scene, plans):
    from shapely.geometry import Polygon, box
    from shapely.ops import unary_union

    regions = viewer.page_data(scene, plans[0])["scene"]["regions"]
    assert len(regions) == hgaplan.decompose(scene).region_count
    # Independent check: the regions tile the free space (shapely: the bounds minus the obstacles).
    free = box(*scene.bounds).difference(unary_union([Polygon(o) for o in scene.obstacles]))
    tiles = [Polygon(r) for r in regions]
    assert all(t.is_valid and t.area > 0 for t in tiles)
    assert abs(sum(t.area for t in tiles) - free.area) < 1e-9 * free.area
    assert unary_union(tiles).symmetric_difference(free).area < 1e-9 * free.area


def test_view_command_takes_a_timed_trajectory_file(scene, timed, tmp_path):
    path = tmp_path / "timed.json"
    path.write_text(timed.to_json())
    out = tmp_path / "view.html"
    r = subprocess.run([sys.executable, "-m", "hgaplan", "view", "three_obstacles", str(path), "-o", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "timed.json: hga, seed 1" in out.read_text()


def _dom_state(tmp_path, page, fragment, *extra):
    dom = _chromium(tmp_path, *extra, "--dump-dom", page.resolve().as_uri() + fragment).stdout
    assert re.search(r'<div id="status" [^>]*data-ready="1">', dom), "the page's script did not finish"
    return dom


@needs_chromium
def test_in_chromium_a_timed_plan_is_shown_at_its_time_with_a_velocity_plot(scene, plans, timed, tmp_path):
    page = plotting.save_plan_html(scene, [timed, plans[0]], tmp_path / "timed.html", labels=["timed", "plan"])
    at = 1.5
    dom = _dom_state(tmp_path, page, f"#time={at}")
    state = _state(dom, 0)
    assert state["timeline"] == "time" and state["time"] == at and state["duration"] == timed.duration
    # What a controller does between samples: linear interpolation (numpy's, per joint).
    expected = np.array([np.interp(at, timed.times, timed.positions[:, j]) for j in range(6)])
    np.testing.assert_allclose(state["configuration"], expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(state["joints"], forward(scene.base, scene.links, expected), rtol=0, atol=1e-9)
    assert _state(dom, 1)["timeline"] == "frames" and _state(dom, 1)["frame"] == 0  # the untimed panel
    plot = re.search(r'<svg [^>]*id="velocity-plot-0".*?</svg>', dom, re.S).group(0)
    assert len(re.findall(r'class="velocity-line"', plot)) == 6
    assert len(re.findall(r'class="velocity-limit"', plot)) == 2  # +-1 rad/s, dashed
    assert "velocity-plot-1" not in dom
    summary = html.unescape(re.search(r'id="timed-summary-0">(.*?)</div>', dom, re.S).group(1))
    assert summary.startswith(f"timed: {timed.duration:.4g} s, {timed.samples} samples every 0.01 s")
    # The end: #frame=last opens a timed panel at its duration too.
    state = _state(_dom_state(tmp_path, page, "#frame=last"), 0)
    assert state["time"] == timed.duration
    np.testing.assert_array_equal(state["configuration"], timed.positions[-1])


@needs_chromium
def test_in_chromium_a_timed_plan_plays_in_real_time(scene, timed, tmp_path):
    page = plotting.save_plan_html(scene, timed, tmp_path / "play.html")
    # Headless chromium makes animation frames on the wall clock, while the virtual budget can
    # pass sooner: on a loaded machine a page can be dumped before its second frame. Playing
    # starts at once (the state says so); the frames' timing is checked on the first try that got
    # frames, with longer budgets, all within the trajectory's 7.6 s.
    for budget in (1500, 3000, 6000):
        state = _state(_dom_state(tmp_path, page, "#time=0&play=1", f"--virtual-time-budget={budget}"), 0)
        assert state["playing"] is True and state["time"] < timed.duration
        if state.get("played_for", 0) > 0:
            break
    else:
        pytest.fail("three page loads drew no animation frame after play began")
    # Played for a while on the page's clock, one second of the trajectory per second of it.
    assert abs(state["time"] - state["played_from"] - state["played_for"]) < 1e-9
    expected = np.array([np.interp(state["time"], timed.times, timed.positions[:, j]) for j in range(6)])
    np.testing.assert_allclose(state["configuration"], expected, rtol=0, atol=1e-12)


@needs_chromium
def test_in_chromium_the_regions_toggle_shows_the_free_regions(scene, plans, tmp_path):
    page = plotting.save_plan_html(scene, plans[0], tmp_path / "regions.html")
    n = hgaplan.decompose(scene).region_count
    dom = _dom_state(tmp_path, page, "#frame=last&regions=1")
    group = re.search(r'<g class="regions" display="([a-z]+)">(.*?)</g>', dom, re.S)
    assert group.group(1) == "inline" and len(re.findall(r'class="region"', group.group(2))) == n
    assert re.search(r'<g class="regions" display="none">', _dom_state(tmp_path, page, "#frame=last"))
    # The screenshot: the regions' translucent green (#2ca02c at 16% on white) only with the toggle on.
    plain = _screenshot(tmp_path, page, "#frame=last", "plain.png")
    shown = _screenshot(tmp_path, page, "#frame=last&regions=1", "regions.png")
    tint = np.array([221, 240, 221])
    count = lambda rgb: int((np.abs(rgb - tint).max(axis=2) <= 3).sum())  # noqa: E731  (the banner is 6 off)
    assert count(shown) > 20000 and count(plain) < 100, (count(shown), count(plain))


def test_a_refined_plan_is_shown_by_its_waypoints_not_as_answers_to_the_igs(scene):
    refined = hgaplan.plan(scene, seed=1, direct=False)
    chain = hgaplan.plan(scene, seed=1, direct=False, refine=False)
    assert refined.refinement["ran"] and len(refined.configurations) < len(refined.chain_configurations)
    a, b = viewer.page_data(scene, [refined, chain])["panels"]
    assert not a["by_ig"] and b["by_ig"]
    assert a["method"] == b["method"] == "chain"
    assert a["before_refinement"]["waypoints"] == len(refined.chain_configurations)
    assert a["before_refinement"]["total_joint_change"] == pytest.approx(
        refined.metrics["before_refinement"]["total_joint_change"])
    assert b["before_refinement"] is None
