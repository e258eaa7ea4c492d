#!/usr/bin/env bash
# Prints a hash of each plan of a fixed set, with fixed seeds: every example and two suite scenes
# through hga_plan (the CLI) and through the Python module (the bindings), plan_many's plans, and
# every example and the first instances of eight suite classes at threads 1 and 2 (the plan's
# configurations and its chain). A refactoring that keeps behaviour keeps every line: run it
# before and after and diff the outputs. A plan stopped by its time limit depends on the
# machine's speed: it is marked "timed out", its hash not comparable.
#   bash scripts/plan_hashes.sh [PYTHON]   (default: the repository's .venv/bin/python)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON="${1:-$ROOT/.venv/bin/python}"
PATH="$(dirname "$PYTHON"):$PATH" "$PYTHON" - "$ROOT" <<'PY'
import hashlib, json, subprocess, sys, tempfile
from pathlib import Path

import numpy as np
import hgaplan
from hgaplan.scenes import SUITE_CLASSES
from hgaplan.scenes.benchmark import cluttered_scene
from hgaplan.scenes.suite import clutter_scene

root = Path(sys.argv[1])
tmp = Path(tempfile.mkdtemp())
scenes = {p.stem: p for p in sorted((root / "examples").glob("*.json"))}
for name, doc in (("clutter-0-6", clutter_scene(0, 6)), ("cluttered-8-1", cluttered_scene(8, seed=1))):
    scenes[name] = tmp / f"{name}.json"
    scenes[name].write_text(json.dumps(doc))


def digest(*arrays) -> str:
    h = hashlib.sha256()
    for rows in arrays:
        a = np.ascontiguousarray(np.asarray(rows, dtype=np.float64))
        h.update(a.tobytes() + str(a.shape).encode())
    return h.hexdigest()[:16]


for name, path in scenes.items():
    for seed in (1, 2):
        out = tmp / f"{name}-{seed}.json"
        proc = subprocess.run(["hga_plan", "plan", str(path), "--seed", str(seed), "-q", "-o", str(out)],
                              capture_output=True, text=True)
        doc = json.loads(out.read_text()) if out.exists() else {}
        print(f"cli    {name:24} seed {seed}: exit {proc.returncode} {doc.get('status')} {digest(doc.get('configurations', []))}")
        p = hgaplan.plan(hgaplan.load_scenario(path), seed=seed)
        print(f"python {name:24} seed {seed}: {p.status} {digest(p.configurations)}")

s = hgaplan.load_scenario(scenes["three_obstacles"])
goals = [s.goal, s.goal + np.array([0.3, -0.2]), s.goal + np.array([-0.4, 0.1])]
for i, p in enumerate(hgaplan.plan_many(s, goals, seed=1)):
    print(f"many   three_obstacles goal {i}: {p.status} {digest(p.configurations)}")

# The thread count must not change a plan: each example and suite instance at 1 and 2 threads.
suite = [(name, hgaplan.load_scenario(hgaplan.example_path(name))) for name in hgaplan.examples()]
for c in ("clutter-6", "clutter-16", "wall-contact", "s-bend", "teeth-comb", "posts-100", "gap", "door"):
    suite += [(f"{c}:{i}", hgaplan.load_scenario(SUITE_CLASSES[c](i))) for i in range(2)]
for name, s in suite:
    for seed in (1, 2):
        for threads in (1, 2):
            p = hgaplan.plan(s, seed=seed, threads=threads, time_limit=60.0)
            note = " timed out" if p.status == hgaplan.PlanStatus.time_limit else ""
            print(f"suite  {name:24} seed {seed} threads {threads}: {p.status} "
                  f"{digest(p.configurations, p.chain_configurations)}{note}", flush=True)
PY
