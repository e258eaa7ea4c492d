#!/usr/bin/env bash
# Prints a hash of the configurations of each plan of a fixed set: every example and a few suite
# scenes, with fixed seeds, through hga_plan (the CLI) and through the Python module (the
# bindings), and plan_many's plans. A refactoring that keeps behaviour keeps every line: run it
# before and after and diff the outputs.
#   bash scripts/plan_hashes.sh [PYTHON]   (default: the repository's .venv/bin/python)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON="${1:-$ROOT/.venv/bin/python}"
PATH="$(dirname "$PYTHON"):$PATH" "$PYTHON" - "$ROOT" <<'PY'
import hashlib, json, subprocess, sys, tempfile
from pathlib import Path

import numpy as np
import hgaplan
from hgaplan.scenes.benchmark import cluttered_scene
from hgaplan.scenes.suite import clutter_scene

root = Path(sys.argv[1])
tmp = Path(tempfile.mkdtemp())
scenes = {p.stem: p for p in sorted((root / "examples").glob("*.json"))}
for name, doc in (("clutter-0-6", clutter_scene(0, 6)), ("cluttered-8-1", cluttered_scene(8, seed=1))):
    scenes[name] = tmp / f"{name}.json"
    scenes[name].write_text(json.dumps(doc))


def digest(rows) -> str:
    a = np.ascontiguousarray(np.asarray(rows, dtype=np.float64))
    return hashlib.sha256(a.tobytes() + str(a.shape).encode()).hexdigest()[:16]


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
PY
