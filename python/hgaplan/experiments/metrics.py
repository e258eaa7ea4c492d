"""The quality of a trajectory, measured the same way for every planner (the benchmark's metrics).

The one Python copy of the definitions of hgaplan's PlanMetrics, kept here alone until the core's
trajectory measurement is bound to Python (issue 13) and replaces it.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def trajectory_metrics(scenario, configurations) -> dict:
    """Quality of a trajectory (rows = configurations, joined by straight joint-space motions),
    computed the same way for every planner: the definitions of hgaplan's PlanMetrics.

    Returns total and maximum joint change (radians), the average link variation (the paper's
    mean absolute change of the absolute link angles between contiguous configurations), the
    end-effector path length, the minimum clearance over the configurations (0 if one collides),
    the number of invalid configurations (re-checked with the collision checker) and of
    waypoints. Motion validity needs the certified check_motion, which the Python module does not
    expose: the runners take ``invalid_motions`` from each program's own re-check, which is the
    same C++ check_motion on both sides.
    """
    from .. import load_scenario

    s = load_scenario(scenario) if not hasattr(scenario, "collides_batch") else scenario
    Q = np.asarray(configurations, dtype=float).reshape(-1, s.dof)
    out: dict[str, Any] = {"waypoints": int(len(Q))}
    if len(Q) == 0:
        out.update(total_joint_change=None, max_joint_change=None, average_variation=None,
                   end_effector_path_length=None, min_clearance=None, invalid_configurations=0)
        return out
    collides = np.asarray(s.collides_batch(Q), dtype=bool)
    clearance = np.asarray(s.clearance_batch(Q), dtype=float)
    dq = np.abs(np.diff(Q, axis=0))
    dtheta = np.abs(np.diff(np.cumsum(Q, axis=1), axis=0))
    tips = np.asarray(s.forward_batch(Q))[:, -1, :]
    out["total_joint_change"] = float(dq.sum())
    out["max_joint_change"] = float(dq.max()) if dq.size else 0.0
    out["average_variation"] = float(dtheta.mean()) if dtheta.size else 0.0
    out["end_effector_path_length"] = float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())
    out["min_clearance"] = 0.0 if collides.any() else float(clearance.min())
    out["invalid_configurations"] = int(collides.sum())
    return out
