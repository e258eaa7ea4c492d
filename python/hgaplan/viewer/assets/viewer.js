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
