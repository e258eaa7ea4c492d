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

// A timed trajectory as a controller follows it: linear between consecutive samples.
function sampleAt(times, t) {
  let lo = 0, hi = times.length - 1;
  if (t >= times[hi]) return hi;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (times[mid] <= t) lo = mid; else hi = mid; }
  return lo + (t - times[lo]) / (times[lo + 1] - times[lo]);
}
function timedConfigurationAt(timed, t) { return configurationAt(timed.positions, sampleAt(timed.times, t)); }

// Joint velocity against time, inline SVG: one line per joint, the limits dashed, a cursor at t.
function velocityPlot(timed, index, parent) {
  const PW = W, PH = 190, L = 52, R = 10, T = 10, B = 30;
  const k = timed.velocities.length ? timed.velocities[0].length : 0;
  const limit = Math.max(...timed.max_velocity, 1e-12);
  const top = 1.08 * Math.max(limit, ...timed.velocities.map(v => Math.max(...v.map(Math.abs))));
  const duration = Math.max(timed.duration, 1e-12);
  const px = t => L + t / duration * (PW - L - R);
  const py = v => T + (top - v) / (2 * top) * (PH - T - B);
  const svg = el("svg", {viewBox: "0 0 " + PW + " " + PH, class: "velocity-plot", id: "velocity-plot-" + index,
                         role: "img", "aria-label": "joint velocity against time"});
  parent.appendChild(svg);
  el("rect", {x: L, y: T, width: PW - L - R, height: PH - T - B, fill: "none", stroke: "#888", "stroke-width": 0.8}, svg);
  el("line", {x1: L, y1: py(0), x2: PW - R, y2: py(0), stroke: "#bbb", "stroke-width": 0.8}, svg);
  const limits = [...new Set(timed.max_velocity)].sort((a, b) => b - a).slice(0, 3);
  for (const v of limits) for (const sgn of [1, -1]) {
    el("line", {x1: L, y1: py(sgn * v), x2: PW - R, y2: py(sgn * v), stroke: "#d62728", "stroke-width": 0.8,
                "stroke-dasharray": "5 3", class: "velocity-limit"}, svg);
  }
  const text = (x, y, s, anchor) => { el("text", {x: x, y: y, "font-size": 10, "text-anchor": anchor || "middle", fill: "#333"}, svg).textContent = s; };
  text(L - 4, py(limit) + 3, "+" + fmt(limit, 3), "end");
  text(L - 4, py(-limit) + 3, "-" + fmt(limit, 3), "end");
  text(L - 4, py(0) + 3, "0", "end");
  text(L, PH - B + 12, "0 s");
  text(PW - R, PH - B + 12, fmt(timed.duration, 4) + " s", "end");
  text((L + PW - R) / 2, PH - 4, "time (s); joint velocity (rad/s), limits dashed");
  const stride = Math.max(1, Math.ceil(timed.times.length / 1500));
  for (let j = 0; j < k; j++) {
    const pts = [];
    for (let i = 0; i < timed.times.length; i += stride) pts.push(px(timed.times[i]).toFixed(1) + "," + py(timed.velocities[i][j]).toFixed(1));
    const last = timed.times.length - 1;
    if (last % stride) pts.push(px(timed.times[last]).toFixed(1) + "," + py(timed.velocities[last][j]).toFixed(1));
    const line = el("polyline", {points: pts.join(" "), fill: "none", stroke: DATA.joint_colours[j % DATA.joint_colours.length],
                                 "stroke-width": 1.1, class: "velocity-line"}, svg);
    el("title", {}, line).textContent = "joint " + (j + 1);
  }
  const cursor = el("line", {y1: T, y2: PH - B, stroke: "#000", "stroke-width": 1, id: "velocity-cursor-" + index}, svg);
  const key = document.createElement("div");
  key.className = "legend velocity-legend";
  for (let j = 0; j < Math.min(k, 12); j++) {
    const s = document.createElement("span");
    s.style.setProperty("--c", DATA.joint_colours[j % DATA.joint_colours.length]);
    s.textContent = "joint " + (j + 1);
    key.appendChild(s);
  }
  if (k > 12) key.appendChild(document.createTextNode("... joint " + k + " (the colours repeat)"));
  parent.appendChild(key);
  return {set(t) { cursor.setAttribute("x1", px(t).toFixed(2)); cursor.setAttribute("x2", px(t).toFixed(2)); }};
}

const legend = document.getElementById("legend");
for (const [label, colour] of [["start pose", C.start], ["arm / final pose", C.final], ["route", C.route],
                               ["intermediate goals (IGs)", C.ig], ["end-effector trace", C.trace],
                               ["goal", C.goal], ["free links", C.free_link], ["free regions", C.region]]) {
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
  const timed = panel.timed;
  if (panel.plan === false) {
    banner.className = "banner ok";
    banner.textContent = "timed path: " + panel.configurations.length + " waypoints, " + fmt(timed.duration, 4) + " s";
  } else if (panel.success) {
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
  if (panel.plan !== false) {
    const b = panel.before_refinement;
    summary.textContent = panel.configurations.length + " configurations (found by " + panel.method + "), " +
      fmt(m.goals_reached, 6) + " of " + n + " IGs reached, " + fmt(m.total_generations, 8) +
      " generations, joint change " + fmt(m.total_joint_change) + " rad" +
      (b ? " (refined from " + fmt(b.total_joint_change) + " rad, " + fmt(b.waypoints, 6) + " configurations)" : "") +
      ", average link variation " + fmt(m.average_variation) + " rad, min clearance " + fmt(m.min_clearance) + ", " +
      (panel.seconds === null ? "time n/a" : fmt(panel.seconds * 1000, 3) + " ms");
  }
  root.appendChild(summary);
  if (timed) {
    const info = document.createElement("div");
    info.className = "summary timed-summary";
    info.id = "timed-summary-" + index;
    info.textContent = "timed: " + fmt(timed.duration, 4) + " s, " + timed.times.length + " samples every " +
      fmt(timed.sample_period, 3) + " s; " + timed.blended + " of " + timed.corners + " corners blended (" +
      timed.tightened + " tightened), " + timed.stops.length + " stops; all " + timed.chords +
      " chords between samples certified by the motion check";
    root.appendChild(info);
  }

  const svg = el("svg", {viewBox: "0 0 " + W + " " + H, role: "img", "aria-label": "workspace of " + panel.label});
  root.appendChild(svg);
  el("rect", {x: sx(xmin), y: sy(ymax), width: (xmax - xmin) * scale, height: (ymax - ymin) * scale,
              fill: "none", stroke: "#000", "stroke-width": 1.5}, svg);
  const regions = el("g", {class: "regions", display: "none"}, svg);
  scene.regions.forEach((r, i) => {
    el("title", {}, el("polygon", {points: pointsAttr(r), class: "region", fill: C.region, "fill-opacity": 0.16,
                                   stroke: C.region, "stroke-opacity": 0.7, "stroke-width": 0.8}, regions)).textContent =
      "free region V" + (i + 1);
  });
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
    c.addEventListener("click", () => { if (!panel.by_ig || i + 1 < panel.configurations.length) jumpTo(i + 1); });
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
  const end = timed ? timed.duration : panel.configurations.length - 1;
  slider.min = 0;
  slider.max = end;
  slider.step = timed ? timed.sample_period / 4 : 1 / SUB;
  slider.value = 0;
  slider.setAttribute("aria-label", (timed ? "time of " : "frame of ") + panel.label);
  controls.appendChild(play);
  controls.appendChild(slider);
  root.appendChild(controls);
  const label = document.createElement("div");
  label.className = "frame-label";
  root.appendChild(label);
  const plot = timed ? velocityPlot(timed, index, root) : null;
  const state = document.createElement("pre");
  state.className = "state";
  state.id = "state-" + index;
  root.appendChild(state);
  document.getElementById("panels").appendChild(root);

  const tip = q => { const f = forward(q); return f[f.length - 1]; };
  const ee = (timed ? timed.positions : panel.configurations).map(tip);
  let t = 0, playing = false, last = null, began = null, from = 0;

  function frameText() {
    const i = Math.floor(t);
    const n = panel.intermediate_goals.length;
    if (t === i) {
      const g = panel.per_goal[i - 1];
      const last = i + 1 === panel.configurations.length;
      // A refined path's rows are waypoints, not the answers to the IGs.
      const what = i === 0 ? " (the start)" : !panel.by_ig ? (last ? " (on the goal)" : "")
        : ": the answer to IG " + i + " of " + n + (g && !g.reached ? " (not reached)" : "");
      return "configuration " + (i + 1) + " of " + panel.configurations.length + what +
        ", clearance " + fmt(panel.clearance[i]);
    }
    return "motion from configuration " + (i + 1) + " to " + (i + 2) + " (" + Math.round((t - i) * 100) + "%)";
  }
  function timeText(sample) {
    const i = Math.min(Math.round(sample), timed.times.length - 1);
    const v = timed.velocities[i];
    const share = Math.max(...v.map((x, j) => Math.abs(x) / timed.max_velocity[j]));
    return "t = " + t.toFixed(2) + " s of " + timed.duration.toFixed(2) + " s, sample " + (i + 1) + " of " +
      timed.times.length + ", fastest joint at " + Math.round(100 * share) + "% of its velocity limit";
  }
  function draw() {
    const sample = timed ? sampleAt(timed.times, t) : t;
    const q = timed ? configurationAt(timed.positions, sample) : configurationAt(panel.configurations, t);
    const pts = forward(q);
    arm.setAttribute("points", pointsAttr(pts));
    pts.forEach((p, j) => { jointDots[j].setAttribute("cx", sx(p[0])); jointDots[j].setAttribute("cy", sy(p[1])); });
    const i = Math.floor(sample);
    const tr = ee.slice(0, i + 1);
    if (sample > i) tr.push(pts[pts.length - 1]);
    trace.setAttribute("points", pointsAttr(tr));
    label.textContent = timed ? timeText(sample) : frameText();
    if (!timed && panel.by_ig) igDots.forEach((d, j) => d.setAttribute("r", j + 1 === Math.round(t) && t > 0 ? 6.5 : 4.5));
    if (plot) plot.set(t);
    // played_for: seconds of the page's animation clock since play began (with from, the time it
    // began at, it shows the rate: a timed panel plays in real time).
    const s = timed ? {timeline: "time", time: t, duration: timed.duration, sample: sample}
                    : {timeline: "frames", frame: t};
    s.playing = playing;
    if (began !== null) { s.played_for = (last - began) / 1000; s.played_from = from; }
    s.configuration = q;
    s.joints = pts;
    state.textContent = JSON.stringify(s);
    state.setAttribute("data-frame", String(t));
    framesDrawn += 1;
    status.setAttribute("data-frames-drawn", String(framesDrawn));
  }
  function setFrame(value) {
    t = Math.max(0, Math.min(end, value));
    slider.value = t;
    draw();
  }
  // Clicking IG i: its configuration (on a refined path, the one whose tip is nearest the IG),
  // or in a timed panel the sample nearest to it.
  function jumpTo(row) {
    if (!panel.by_ig) {
      const ig = panel.intermediate_goals[row - 1];
      let near = 0, nearD = Infinity;
      panel.configurations.forEach((q, r) => {
        const p = tip(q), d = (p[0] - ig[0]) * (p[0] - ig[0]) + (p[1] - ig[1]) * (p[1] - ig[1]);
        if (d < nearD) { nearD = d; near = r; }
      });
      row = near;
    }
    if (!timed) { setFrame(row); return; }
    const target = panel.configurations[row];
    let best = 0, bestD = Infinity;
    timed.positions.forEach((q, s) => {
      const d = q.reduce((acc, x, j) => acc + (x - target[j]) * (x - target[j]), 0);
      if (d < bestD) { bestD = d; best = s; }
    });
    setFrame(timed.times[best]);
  }
  function step(now) {
    if (!playing) return;
    if (last === null) {
      began = now; from = t;
    } else {
      // Timed: real time, one second a second; otherwise four configurations a second.
      const next = t + (now - last) / 1000 * (timed ? 1 : 4);
      last = now;
      if (next >= end) { playing = false; setFrame(end); stop(); return; }
      t = next;
      slider.value = t;
      draw();
    }
    last = now;
    requestAnimationFrame(step);
  }
  function start() {
    if (end <= 0) return;
    if (t >= end) setFrame(0);
    playing = true; last = null; began = null; play.textContent = "pause";
    draw();  // the state says "playing" at once, before the first animation frame comes
    requestAnimationFrame(step);
  }
  function stop() { playing = false; play.textContent = "play"; }
  play.addEventListener("click", () => (playing ? stop() : start()));
  slider.addEventListener("input", () => { stop(); t = Number(slider.value); draw(); });
  const api = {setFrame, start, stop, freeLinks, regions, routeGroup, trace, startPose, timed: Boolean(timed),
               get last() { return end; }};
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
toggle("show-regions", p => p.regions);
toggle("show-route", p => p.routeGroup);
toggle("show-trace", p => p.trace);
toggle("show-start", p => p.startPose);
document.getElementById("play-all").addEventListener("click", () => panels.forEach(p => p.start()));

function hashValue(name) {
  const m = new RegExp("(?:^#|&)" + name + "=([^&]+)").exec(location.hash);
  return m ? m[1] : null;
}
function fromHash() {
  for (const [name, id] of [["free_links", "show-free-links"], ["regions", "show-regions"]]) {
    const v = hashValue(name);
    if (v === "0" || v === "1") {
      const box = document.getElementById(id);
      box.checked = v === "1";
      box.dispatchEvent(new Event("change"));
    }
  }
  // frame= (configurations, from 0) for plans, time= (seconds) for timed panels; "last" for the end.
  const frame = hashValue("frame"), time = hashValue("time");
  panels.forEach(p => {
    const given = p.timed ? (time !== null ? time : (frame === "last" ? "last" : null)) : frame;
    if (given === null) { p.setFrame(0); return; }
    const v = given === "last" ? p.last : Number(given);
    p.setFrame(Number.isFinite(v) ? v : 0);
  });
  if (hashValue("play") === "1") panels.forEach(p => p.start());
}
window.addEventListener("hashchange", fromHash);
fromHash();
status.setAttribute("data-panels", String(panels.length));
status.setAttribute("data-ready", "1");
})();
