"""The general suite's path-quality tables: the total joint change (L1), the joint-space path
length (L2) and the end effector's path per class and planner, hga's path before refinement
beside it (the same runs' ``before_refinement``), the ratios against RRTConnect's simplified paths
and an optimising planner's on the runs both solved, the known optimum where a class has one,
and what refinement cost."""

from __future__ import annotations

import statistics
from typing import Optional

from ..experiments import fmt, quartiles
from .jobs import OPTIMISING_OMPL  # any of them may stand as "the optimising planner"

MEASURES = (("total_joint_change", "total joint change (L1, rad)"),
            ("joint_path_length", "joint-space path length (L2, rad)"),
            ("end_effector_path_length", "end-effector path length"))
CHAIN = "hga (as planned)"


def _quantiles(values: list[float]) -> str:
    """``median [lower quartile - upper quartile]`` (the spread over instances and seeds)."""
    if len(values) == 1:
        return fmt(values[0])
    low, mid, high = quartiles(values)
    return f"{fmt(mid)} [{fmt(low)}-{fmt(high)}]"


def _rows(runs: list[dict]) -> list[dict]:
    """The successful runs with their measures, and for hga's a second row of its path as planned."""
    out = []
    for r in runs:
        if not r.get("success") or not r.get("metrics"):
            continue
        label = r.get("label", r["planner"])
        out.append({**r, "label": label})
        before = r.get("before_refinement")
        if label == "hga" and before:
            out.append({**r, "label": CHAIN, "metrics": before})
    return out


def _paired_ratio(rows: list[dict], mine: str, other: str, key: str) -> Optional[list[float]]:
    """Per run that both planners solved (the same class, instance and seed): mine / other."""
    theirs = {(r["family"], r["size"], r["seed"]): r["metrics"].get(key) for r in rows if r["label"] == other}
    ratios = []
    for r in rows:
        if r["label"] != mine:
            continue
        t = theirs.get((r["family"], r["size"], r["seed"]))
        m = r["metrics"].get(key)
        if t and m is not None:
            ratios.append(m / t)
    return ratios or None


def quality_report(runs: list[dict], optima: Optional[dict] = None) -> list[str]:
    """Markdown tables, one per measure: per class the median and interquartile range of each
    planner's successful runs (hga also as planned, before refinement), then the medians of hga's
    ratio to RRTConnect and to the optimising planner on the runs both solved; `optima`: class ->
    function of the instance giving a known optimum of the L1 measure, reported as the median of
    each planner's ratio to it. Then the refinement's cost."""
    rows = _rows(runs)
    if not rows:
        return []
    classes = list(dict.fromkeys(r["family"] for r in runs))
    labels = [CHAIN] + [lab for lab in dict.fromkeys(r["label"] for r in rows) if lab != CHAIN]
    optimiser = next((p for p in OPTIMISING_OMPL if any(r["label"] == p for r in rows)), None)
    peers = [p for p in ("rrtconnect", optimiser) if p and any(r["label"] == p for r in rows)]
    lines: list[str] = []
    for key, title in MEASURES:
        lines += ["", f"**{title}**: median [interquartile range] over the successful runs of each planner"
                      + ("; hga / X: the median ratio on the runs both solved" if peers else ""), ""]
        head = ["class"] + labels + [f"hga / {p}" for p in peers]
        lines += ["| " + " | ".join(head) + " |", "| " + " | ".join("---" for _ in head) + " |"]
        for cls in classes:
            cells = [cls]
            mine = [r for r in rows if r["family"] == cls]
            for lab in labels:
                values = [r["metrics"][key] for r in mine if r["label"] == lab and r["metrics"].get(key) is not None]
                cells.append(_quantiles(values) if values else "-")
            for p in peers:
                ratios = _paired_ratio(mine, "hga", p, key)
                cells.append(f"{fmt(statistics.median(ratios))}x ({len(ratios)})" if ratios else "-")
            lines.append("| " + " | ".join(cells) + " |")
    if optima:
        known = [c for c in classes if c in optima]
        if known:
            lines += ["", "**Against the known optimum** (total joint change / the constructed motion's, median "
                          "[interquartile range]; below 1 where a point goal lets a planner end in another posture):",
                      "", "| class | " + " | ".join(labels) + " |", "| --- | " + " | ".join("---" for _ in labels) + " |"]
            for cls in known:
                cache: dict[int, float] = {}
                cells = [cls]
                for lab in labels:
                    ratios = []
                    for r in rows:
                        if r["family"] != cls or r["label"] != lab:
                            continue
                        if r["size"] not in cache:
                            cache[r["size"]] = optima[cls](int(r["size"]))
                        ratios.append(r["metrics"]["total_joint_change"] / cache[r["size"]])
                    cells.append(_quantiles(ratios) if ratios else "-")
                lines.append("| " + " | ".join(cells) + " |")
    lines += refinement_cost(runs)
    return lines


def refinement_cost(runs: list[dict]) -> list[str]:
    """Per class, of hga's successful runs: the median plan time, the median time of refinement and
    its median share of each plan's time, and how the paths were found (a direct connection from
    the start, the walk of the tip's route, the chain ended by a direct connection, the chain
    alone)."""
    ok = [r for r in runs if r.get("label", r["planner"]) == "hga" and r.get("success") and r.get("timings")]
    if not ok:
        return []
    lines = ["", "**Refinement's cost and how hga found its paths** (successful runs; the share is the median "
                 "over runs of refinement's seconds / the plan's seconds)", "",
             "| class | plan time | refinement | share | direct / walk / chain+direct / chain |", "| --- | --- | --- | --- | --- |"]
    for cls in dict.fromkeys(r["family"] for r in ok):
        mine = [r for r in ok if r["family"] == cls]
        total = [r["timings"].get("total_seconds", r["seconds"]) for r in mine]
        refine = [r["timings"].get("refine_seconds", 0.0) for r in mine]
        share = [f / t for f, t in zip(refine, total) if t > 0]
        methods = [r.get("method") or "chain" for r in mine]
        walks = sum(m.startswith("walk") for m in methods)
        counts = " / ".join(str(c) for c in (methods.count("direct"), walks, methods.count("chain+direct"), methods.count("chain")))
        lines.append(f"| {cls} | {fmt(statistics.median(total))} s | {fmt(statistics.median(refine))} s | "
                     f"{fmt(100 * statistics.median(share)) if share else '-'}% | {counts} |")
    return lines
