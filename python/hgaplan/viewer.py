"""The plan viewer: one self-contained HTML page (inline SVG and JavaScript, no network access)
showing one or more plans of one scenario side by side.

    python -m hgaplan view SCENARIO.json PLAN.json [PLAN2.json ...] -o plan.html

or ``hgaplan.plotting.save_plan_html(scenario, [plan_a, plan_b], "plan.html")``. A plan is a
``hgaplan.Plan``, the dict of a result JSON file (``hga_plan plan -o``), or a path to one.

The page draws the workspace, the obstacles, the MAKLINK free links (a toggle), the route and
the intermediate goals (IGs); a slider and a play button move the arm along the configurations
(between two configurations along the straight joint-space motion the planner certified). Hovering
over an IG shows its figures from the plan's ``per_goal`` (generations, evaluations, fitness,
distance, seconds) and the clearance of its configuration. A failed plan gets a banner with its
reason and the IG it stopped at.

The page reports what it drew, for tests and scripts: ``#status`` carries ``data-frames-drawn``
and ``data-panels``; each panel's ``#state-<i>`` holds, as JSON text, the frame shown and the
joint positions the page computed for it (its own forward kinematics, base first). The URL hash
``#frame=last`` (or ``#frame=12.5``, configurations counted from 0) opens every panel at that
frame; ``&free_links=1`` turns the free links on.
"""

from __future__ import annotations

import html
import json
import math
import os
from pathlib import Path
from typing import Any, Optional, Sequence, Union

import numpy as np

from ._core import ScenarioError
from .scenario import ScenarioSource, load_scenario

PlanSource = Union[dict, str, "os.PathLike[str]", Any]

__all__ = ["plan_html", "save_plan_html", "load_plan_document"]

#: Keys of a result document the viewer needs (the rest is optional).
_REQUIRED = ("success", "reason", "configurations", "intermediate_goals", "route", "free_links", "per_goal")


def load_plan_document(plan: PlanSource, where: str = "plan") -> dict:
    """The result document of ``plan``: a Plan (its ``to_json()``), a dict, or a path to a JSON
    file. Raises ScenarioError naming the file and the missing or malformed key."""
    if isinstance(plan, dict):
        doc = plan
    elif hasattr(plan, "to_json") and hasattr(plan, "configurations"):
        doc = json.loads(plan.to_json())
    elif isinstance(plan, (str, os.PathLike)):
        path = Path(plan)
        where = str(path)
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise ScenarioError(f"{where}: cannot read the plan ({getattr(e, 'strerror', None) or e})") from None
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as e:
            raise ScenarioError(f"{where}: malformed JSON at line {e.lineno}, column {e.colno}: {e.msg}") from None
    else:
        raise ScenarioError(f"{where}: expected a Plan, a result dict or a path, got {type(plan).__name__}")
    if not isinstance(doc, dict):
        raise ScenarioError(f"{where}: a plan result is a JSON object, got {type(doc).__name__}")
    missing = [k for k in _REQUIRED if k not in doc]
    if missing:
        raise ScenarioError(f"{where}: not a plan result (hga_plan plan -o): missing {', '.join(missing)}")
    return doc


def _points(value: Any, where: str, width: int = 2) -> list:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError(f"{where}: expected numbers") from None
    if a.size == 0:
        return []
    if a.ndim != 2 or a.shape[1] != width:
        raise ScenarioError(f"{where}: expected rows of {width} numbers, got shape {list(a.shape)}")
    if not np.isfinite(a).all():
        raise ScenarioError(f"{where}: has a value that is not a finite number")
    return a.tolist()


def _number(x: Any) -> Optional[float]:
    """A JSON-safe number: None for missing or non-finite values."""
    if isinstance(x, bool) or x is None:
        return None
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def stopped_at(doc: dict) -> Optional[int]:
    """The 1-based IG a failed plan stopped at: the first IG not reached, else the IG after the
    last one planned; None when every IG was reached (a failure of the re-check, or success)."""
    per_goal = doc.get("per_goal") or []
    for i, g in enumerate(per_goal):
        if not g.get("reached", False):
            return i + 1
    n = len(doc.get("intermediate_goals") or [])
    if len(per_goal) < n or n == 0:
        return len(per_goal) + 1
    return None


def _label(doc: dict, index: int) -> str:
    opts = doc.get("options") or {}
    parts = [str(opts["mode"])] if "mode" in opts else []
    if "seed" in opts:
        parts.append(f"seed {opts['seed']}")
    return ", ".join(parts) or f"plan {index + 1}"


def _panel_data(scenario, doc: dict, where: str, label: str) -> dict:
    k = int(scenario.dof)
    configs = _points(doc["configurations"], f"{where}: configurations", width=k) if doc["configurations"] else []
    if not configs:
        raise ScenarioError(f"{where}: configurations: the plan has no configuration (not even the start)")
    if not np.allclose(configs[0], np.asarray(scenario.start), rtol=0, atol=1e-9):
        raise ScenarioError(f"{where}: configurations[0] is not the scenario's start: is this a plan of another scenario?")
    per_goal = doc["per_goal"]
    if not isinstance(per_goal, list) or not all(isinstance(g, dict) for g in per_goal):
        raise ScenarioError(f"{where}: per_goal: expected a list of objects")
    clearance = np.asarray(scenario.clearance_batch(np.asarray(configs, dtype=float)), dtype=float)
    goals = []
    for g in per_goal:
        goals.append({key: (_number(g.get(key)) if key not in ("reached", "valid") else bool(g.get(key)))
                      for key in ("generations", "evaluations", "best_fitness", "distance", "seconds", "reached", "valid")})
    metrics = doc.get("metrics") or {}
    timings = doc.get("timings") or {}
    opts = doc.get("options") or {}
    return {
        "label": label,
        "success": bool(doc["success"]),
        "reason": str(doc.get("reason") or ""),
        "stopped_at": None if doc["success"] else stopped_at(doc),
        "configurations": configs,
        "clearance": [_number(c) for c in clearance],
        "intermediate_goals": _points(doc["intermediate_goals"], f"{where}: intermediate_goals"),
        "route": _points(doc["route"], f"{where}: route"),
        "free_links": [_points(link, f"{where}: free_links[{i}]") for i, link in enumerate(doc["free_links"] or [])],
        "per_goal": goals,
        "seconds": _number(timings.get("total_seconds")),
        "metrics": {key: _number(metrics.get(key)) for key in ("average_variation", "total_joint_change", "min_clearance",
                                                               "goals_reached", "total_generations", "backtracks")},
        "options": {key: opts[key] for key in ("mode", "seed", "collision_check", "route") if key in opts},
    }


def page_data(scenario: ScenarioSource, plans: Union[PlanSource, Sequence[PlanSource]],
              labels: Optional[Sequence[str]] = None) -> dict:
    """The data the page embeds: the scene and one panel per plan (checked against the scene)."""
    s = load_scenario(scenario)
    if isinstance(plans, (dict, str, os.PathLike)) or hasattr(plans, "to_json"):
        plans = [plans]
    plans = list(plans)
    if not plans:
        raise ScenarioError("plans: give at least one plan")
    if labels is not None and len(labels) != len(plans):
        raise ScenarioError(f"labels: {len(labels)} labels for {len(plans)} plans")
    panels = []
    for i, p in enumerate(plans):
        where = str(p) if isinstance(p, (str, os.PathLike)) else f"plans[{i}]"
        doc = load_plan_document(p, where)
        label = labels[i] if labels is not None else _label(doc, i)
        if isinstance(p, (str, os.PathLike)) and labels is None:
            label = f"{Path(p).name}: {label}"
        panels.append(_panel_data(s, doc, where, label))
    return {
        "scene": {
            "name": s.name,
            "bounds": list(s.bounds),
            "obstacles": [np.asarray(o, dtype=float).tolist() for o in s.obstacles],
            "obstacle_names": list(s.obstacle_names),
            "base": np.asarray(s.base, dtype=float).tolist(),
            "links": np.asarray(s.links, dtype=float).tolist(),
            "width": float(s.width),
            "goal": np.asarray(s.goal, dtype=float).tolist(),
        },
        "panels": panels,
    }


def _script_json(data: dict) -> str:
    # Inside <script>, "</script>" or "<!--" in a name would end or confuse the element: escape '<'.
    return json.dumps(data, allow_nan=False, separators=(",", ":")).replace("<", "\\u003c")


def plan_html(scenario: ScenarioSource, plans: Union[PlanSource, Sequence[PlanSource]], *,
              labels: Optional[Sequence[str]] = None, title: Optional[str] = None) -> str:
    """The viewer page as text (see the module docstring)."""
    from .plotting import PALETTE

    data = page_data(scenario, plans, labels)
    name = data["scene"]["name"] or "plan"
    title = title or f"hgaplan: {name}"
    css_vars = "".join(f"--{k.replace('_', '-')}:{v};" for k, v in PALETTE.items())
    return (_PAGE.replace("{{TITLE}}", html.escape(title))
            .replace("{{CSS_VARS}}", css_vars)
            .replace("{{PALETTE}}", json.dumps(PALETTE))
            .replace("{{DATA}}", _script_json(data)))


def save_plan_html(scenario: ScenarioSource, plans: Union[PlanSource, Sequence[PlanSource]], path, *,
                   labels: Optional[Sequence[str]] = None, title: Optional[str] = None) -> Path:
    """Writes plan_html(...) to ``path`` (UTF-8); returns the path."""
    path = Path(path)
    text = plan_html(scenario, plans, labels=labels, title=title)
    path.write_text(text, encoding="utf-8")
    return path


_PAGE = r"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{{TITLE}}</title>
<style>
:root{ {{CSS_VARS}} }
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:12px;color:#222;background:#fff}
h1{font-size:18px;margin:0 0 6px}
#toolbar{display:flex;gap:14px;align-items:center;flex-wrap:wrap;font-size:13px;margin-bottom:8px}
#panels{display:flex;flex-wrap:wrap;gap:12px}
.panel{border:1px solid #ccc;border-radius:6px;padding:8px;flex:1 1 420px;max-width:900px}
.panel h2{font-size:14px;margin:0 0 4px}
.summary{font-size:12px;color:#444;margin-bottom:4px}
.banner{background:#fde2e1;border:1px solid #d62728;color:#7a1010;border-radius:4px;padding:6px 8px;font-size:13px;margin-bottom:6px}
.banner.ok{background:#e3f4e1;border-color:#2ca02c;color:#155d14}
svg{width:100%;height:auto;display:block;background:#fff}
.controls{display:flex;gap:8px;align-items:center;font-size:12px;margin-top:4px}
.controls input[type=range]{flex:1}
.frame-label{font-size:12px;color:#333;min-height:1.3em}
.ig{cursor:pointer}
.ig:hover{stroke-width:2.5}
#tooltip{position:fixed;pointer-events:none;background:rgba(255,255,255,.96);border:1px solid #888;border-radius:4px;
 padding:5px 7px;font-size:12px;display:none;white-space:pre;box-shadow:0 1px 4px rgba(0,0,0,.2)}
pre.state{display:none}
.legend{font-size:12px;display:flex;gap:12px;flex-wrap:wrap;margin:4px 0 8px}
.legend span::before{content:"";display:inline-block;width:18px;height:3px;vertical-align:middle;margin-right:4px;background:var(--c)}
</style>
</head>
<body>
<h1>{{TITLE}}</h1>
<div id="toolbar">
 <label><input type="checkbox" id="show-free-links"> free links (MAKLINK decomposition)</label>
 <label><input type="checkbox" id="show-route" checked> route and IGs</label>
 <label><input type="checkbox" id="show-trace" checked> end-effector trace</label>
 <label><input type="checkbox" id="show-start" checked> start pose</label>
 <button id="play-all" type="button">play all</button>
</div>
<div class="legend" id="legend"></div>
<noscript>This page draws the plans with JavaScript: enable it to see them.</noscript>
<div id="panels"></div>
<div id="tooltip"></div>
<div id="status" data-frames-drawn="0" data-panels="0" data-ready="0"></div>
<script type="application/json" id="plan-data">{{DATA}}</script>
<script>
"use strict";
(function () {
const DATA = JSON.parse(document.getElementById("plan-data").textContent);
const C = {{PALETTE}};
const SVGNS = "http://www.w3.org/2000/svg";
const scene = DATA.scene;
const [xmin, ymin, xmax, ymax] = scene.bounds;
const W = 640, PAD = 12;
const scale = (W - 2 * PAD) / (xmax - xmin);
const H = Math.round((ymax - ymin) * scale + 2 * PAD);
const SUB = 8;  // slider steps between two configurations
const status = document.getElementById("status");
const tooltip = document.getElementById("tooltip");
let framesDrawn = 0;

function sx(x) { return PAD + (x - xmin) * scale; }
function sy(y) { return PAD + (ymax - y) * scale; }
function el(name, attrs, parent) {
  const e = document.createElementNS(SVGNS, name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}
function pointsAttr(pts) { return pts.map(p => sx(p[0]).toFixed(2) + "," + sy(p[1]).toFixed(2)).join(" "); }
function fmt(x, digits) {
  if (x === null || x === undefined) return "n/a";
  return Number(x).toPrecision(digits || 4).replace(/\.?0+(e|$)/, "$1");
}
// Forward kinematics: relative joint angles, joint 1 from +x, each link from the previous one's direction.
function forward(q) {
  let x = scene.base[0], y = scene.base[1], h = 0;
  const pts = [[x, y]];
  for (let i = 0; i < q.length; i++) {
    h += q[i];
    x += scene.links[i] * Math.cos(h);
    y += scene.links[i] * Math.sin(h);
    pts.push([x, y]);
  }
  return pts;
}
function configurationAt(configs, t) {
  const i = Math.min(Math.floor(t), configs.length - 1);
  const f = t - i;
  if (f <= 0 || i + 1 >= configs.length) return configs[i].slice();
  const a = configs[i], b = configs[i + 1];
  return a.map((v, j) => v + f * (b[j] - v));
}

const legend = document.getElementById("legend");
for (const [label, colour] of [["start pose", C.start], ["arm / final pose", C.final], ["route", C.route],
                               ["intermediate goals (IGs)", C.ig], ["end-effector trace", C.trace],
                               ["goal", C.goal], ["free links", C.free_link]]) {
  const s = document.createElement("span");
  s.style.setProperty("--c", colour);
  s.textContent = label;
  legend.appendChild(s);
}

function showTooltip(evt, text) {
  tooltip.textContent = text;
  tooltip.style.display = "block";
  tooltip.style.left = (evt.clientX + 14) + "px";
  tooltip.style.top = (evt.clientY + 10) + "px";
}
function hideTooltip() { tooltip.style.display = "none"; }

function igText(panel, i) {
  const g = panel.per_goal[i];
  const n = panel.intermediate_goals.length;
  const lines = ["IG " + (i + 1) + " of " + n + (i + 1 === n ? " (the goal)" : "")];
  if (!g) {
    lines.push("not planned (the plan stopped before it)");
  } else {
    lines.push((g.reached ? "reached" : "NOT reached") + (g.valid ? "" : ", configuration invalid"));
    lines.push("generations: " + fmt(g.generations, 6));
    lines.push("evaluations: " + fmt(g.evaluations, 8));
    lines.push("best fitness: " + fmt(g.best_fitness));
    lines.push("distance to the IG: " + fmt(g.distance));
    lines.push("clearance: " + fmt(panel.clearance[i + 1]));
    lines.push("time: " + fmt(g.seconds * 1000, 3) + " ms");
  }
  return lines.join("\n");
}

const panels = [];

function makePanel(panel, index) {
  const root = document.createElement("section");
  root.className = "panel";
  root.id = "panel-" + index;
  const h2 = document.createElement("h2");
  h2.textContent = panel.label;
  root.appendChild(h2);
  const banner = document.createElement("div");
  const n = panel.intermediate_goals.length;
  if (panel.success) {
    banner.className = "banner ok";
    banner.textContent = "success: " + n + " of " + n + " IGs reached";
  } else {
    banner.className = "banner";
    let where;
    if (panel.stopped_at === null) where = "All " + n + " IGs were reached; the re-check failed.";
    else if (n === 0) where = "Stopped before IG 1: there are no IGs.";
    else where = "Stopped at IG " + panel.stopped_at + " of " + n + ".";
    banner.textContent = "FAILED: " + panel.reason + ". " + where;
  }
  banner.id = "banner-" + index;
  root.appendChild(banner);
  const summary = document.createElement("div");
  summary.className = "summary";
  const m = panel.metrics;
  summary.textContent = panel.configurations.length + " configurations, " + fmt(m.goals_reached, 6) + " of " + n +
    " IGs reached, " + fmt(m.total_generations, 8) + " generations, average link variation " +
    fmt(m.average_variation) + " rad, min clearance " + fmt(m.min_clearance) + ", " +
    (panel.seconds === null ? "time n/a" : fmt(panel.seconds * 1000, 3) + " ms");
  root.appendChild(summary);

  const svg = el("svg", {viewBox: "0 0 " + W + " " + H, role: "img", "aria-label": "workspace of " + panel.label});
  root.appendChild(svg);
  el("rect", {x: sx(xmin), y: sy(ymax), width: (xmax - xmin) * scale, height: (ymax - ymin) * scale,
              fill: "none", stroke: "#000", "stroke-width": 1.5}, svg);
  scene.obstacles.forEach((o, i) => {
    const p = el("polygon", {points: pointsAttr(o), fill: C.obstacle_face, stroke: C.obstacle_edge, "stroke-width": 1}, svg);
    el("title", {}, p).textContent = "obstacles[" + i + "]" + (scene.obstacle_names[i] ? " (\"" + scene.obstacle_names[i] + "\")" : "");
  });
  const freeLinks = el("g", {class: "free-links", display: "none"}, svg);
  panel.free_links.forEach(l => {
    if (l.length === 2) el("line", {x1: sx(l[0][0]), y1: sy(l[0][1]), x2: sx(l[1][0]), y2: sy(l[1][1]),
                                    stroke: C.free_link, "stroke-width": 1}, freeLinks);
  });
  const startPose = el("polyline", {points: pointsAttr(forward(panel.configurations[0])), fill: "none",
                                    stroke: C.start, "stroke-width": 1.6, "stroke-opacity": 0.6}, svg);
  const routeGroup = el("g", {class: "route"}, svg);
  if (panel.route.length) el("polyline", {points: pointsAttr(panel.route), fill: "none", stroke: C.route,
                                           "stroke-width": 1.8, "stroke-dasharray": "6 4"}, routeGroup);
  const trace = el("polyline", {fill: "none", stroke: C.trace, "stroke-width": 1.2, "stroke-opacity": 0.9}, svg);
  const arm = el("polyline", {fill: "none", stroke: C.final, "stroke-width": 3, "stroke-linejoin": "round",
                              "stroke-linecap": "round"}, svg);
  const joints = el("g", {}, svg);
  const k = scene.links.length;
  const jointDots = [];
  for (let j = 0; j <= k; j++) {
    jointDots.push(el("circle", {r: j === k ? 3.5 : 2.5, fill: j === 0 ? "#000" : C.final}, joints));
  }
  const igDots = [];
  panel.intermediate_goals.forEach((p, i) => {
    const g = panel.per_goal[i];
    const c = el("circle", {cx: sx(p[0]), cy: sy(p[1]), r: 4.5, class: "ig",
                            fill: g ? (g.reached ? C.ig : "#fff") : "#ddd",
                            stroke: g && !g.reached ? "#d62728" : "#000", "stroke-width": g && !g.reached ? 2 : 0.8}, routeGroup);
    c.setAttribute("data-info", igText(panel, i));
    c.addEventListener("mouseenter", e => showTooltip(e, igText(panel, i)));
    c.addEventListener("mousemove", e => showTooltip(e, igText(panel, i)));
    c.addEventListener("mouseleave", hideTooltip);
    c.addEventListener("click", () => { if (i + 1 < panel.configurations.length) setFrame(i + 1); });
    igDots.push(c);
  });
  const gx = sx(scene.goal[0]), gy = sy(scene.goal[1]);
  const star = [];
  for (let s = 0; s < 10; s++) {
    const r = s % 2 ? 4 : 10, a = -Math.PI / 2 + s * Math.PI / 5;
    star.push((gx + r * Math.cos(a)).toFixed(2) + "," + (gy + r * Math.sin(a)).toFixed(2));
  }
  el("title", {}, el("polygon", {points: star.join(" "), fill: C.goal, stroke: "#000", "stroke-width": 0.8}, svg)).textContent =
    "goal [" + scene.goal.join(", ") + "]";

  const controls = document.createElement("div");
  controls.className = "controls";
  const play = document.createElement("button");
  play.type = "button";
  play.textContent = "play";
  const slider = document.createElement("input");
  slider.type = "range";
  slider.min = 0;
  slider.max = panel.configurations.length - 1;
  slider.step = 1 / SUB;
  slider.value = 0;
  slider.setAttribute("aria-label", "frame of " + panel.label);
  controls.appendChild(play);
  controls.appendChild(slider);
  root.appendChild(controls);
  const label = document.createElement("div");
  label.className = "frame-label";
  root.appendChild(label);
  const state = document.createElement("pre");
  state.className = "state";
  state.id = "state-" + index;
  root.appendChild(state);
  document.getElementById("panels").appendChild(root);

  const ee = panel.configurations.map(q => { const f = forward(q); return f[f.length - 1]; });
  let t = 0, playing = false, last = null;

  function draw() {
    const q = configurationAt(panel.configurations, t);
    const pts = forward(q);
    arm.setAttribute("points", pointsAttr(pts));
    pts.forEach((p, j) => { jointDots[j].setAttribute("cx", sx(p[0])); jointDots[j].setAttribute("cy", sy(p[1])); });
    const i = Math.floor(t);
    const tr = ee.slice(0, i + 1);
    if (t > i) tr.push(pts[pts.length - 1]);
    trace.setAttribute("points", pointsAttr(tr));
    const n = panel.intermediate_goals.length;
    let text;
    if (t === i) {
      const g = panel.per_goal[i - 1];
      text = "configuration " + (i + 1) + " of " + panel.configurations.length +
        (i === 0 ? " (the start)" : ": the answer to IG " + i + " of " + n + (g && !g.reached ? " (not reached)" : "")) +
        ", clearance " + fmt(panel.clearance[i]);
    } else {
      text = "motion from configuration " + (i + 1) + " to " + (i + 2) + " (" + Math.round((t - i) * 100) + "%)";
    }
    label.textContent = text;
    igDots.forEach((d, j) => d.setAttribute("r", j + 1 === Math.round(t) && t > 0 ? 6.5 : 4.5));
    state.textContent = JSON.stringify({frame: t, configuration: q, joints: pts});
    state.setAttribute("data-frame", String(t));
    framesDrawn += 1;
    status.setAttribute("data-frames-drawn", String(framesDrawn));
  }
  function setFrame(value) {
    t = Math.max(0, Math.min(panel.configurations.length - 1, value));
    slider.value = t;
    draw();
  }
  function step(now) {
    if (!playing) return;
    if (last !== null) {
      const next = t + (now - last) / 1000 * 4;  // four configurations per second
      if (next >= panel.configurations.length - 1) { setFrame(panel.configurations.length - 1); stop(); return; }
      t = next;
      slider.value = t;
      draw();
    }
    last = now;
    requestAnimationFrame(step);
  }
  function start() {
    if (panel.configurations.length < 2) return;
    if (t >= panel.configurations.length - 1) setFrame(0);
    playing = true; last = null; play.textContent = "pause";
    requestAnimationFrame(step);
  }
  function stop() { playing = false; play.textContent = "play"; }
  play.addEventListener("click", () => (playing ? stop() : start()));
  slider.addEventListener("input", () => { stop(); t = Number(slider.value); draw(); });
  const api = {setFrame, start, stop, freeLinks, routeGroup, trace, startPose,
               get last() { return panel.configurations.length - 1; }};
  panels.push(api);
  return api;
}

DATA.panels.forEach(makePanel);

function toggle(id, pick) {
  const box = document.getElementById(id);
  const apply = () => panels.forEach(p => pick(p).setAttribute("display", box.checked ? "inline" : "none"));
  box.addEventListener("change", apply);
  apply();
}
toggle("show-free-links", p => p.freeLinks);
toggle("show-route", p => p.routeGroup);
toggle("show-trace", p => p.trace);
toggle("show-start", p => p.startPose);
document.getElementById("play-all").addEventListener("click", () => panels.forEach(p => p.start()));

function fromHash() {
  const links = /(?:^#|&)free_links=([01])/.exec(location.hash);
  if (links) {
    const box = document.getElementById("show-free-links");
    box.checked = links[1] === "1";
    box.dispatchEvent(new Event("change"));
  }
  const m = /(?:^#|&)frame=([^&]+)/.exec(location.hash);
  panels.forEach(p => {
    if (!m) { p.setFrame(0); return; }
    const v = m[1] === "last" ? p.last : Number(m[1]);
    p.setFrame(Number.isFinite(v) ? v : 0);
  });
}
window.addEventListener("hashchange", fromHash);
fromHash();
status.setAttribute("data-panels", String(panels.length));
status.setAttribute("data-ready", "1");
})();
</script>
</body>
</html>
"""
