"""The quality of a trajectory, measured the same way for every planner (the benchmark's metrics).

The numbers come from the core's measure_trajectory, the planner's own re-check, so hga's plans
and OMPL's paths are measured by one piece of C++.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._core import measure_trajectory


def trajectory_metrics(scenario, configurations) -> dict:
    """Quality of a trajectory (rows = configurations, joined by straight joint-space motions),
    by the core's measure_trajectory: the definitions of hgaplan's PlanMetrics.

    Returns total and maximum joint change (radians; the total is the L1 length of the path in
    joint space), the joint-space path length (L2), the average link variation (the paper's
    mean absolute change of the absolute link angles between contiguous configurations), the
    length of the end effector's curve along the motions, the minimum clearance over the
    configurations (0 if one collides),
    the number of invalid configurations and motions (motions certified by check_motion), and
    of waypoints.
    """
    from .. import load_scenario

    s = load_scenario(scenario) if not hasattr(scenario, "collides_batch") else scenario
    Q = np.asarray(configurations, dtype=float).reshape(-1, s.dof)
    out: dict[str, Any] = {"waypoints": int(len(Q))}
    if len(Q) == 0:
        out.update(total_joint_change=None, joint_path_length=None, max_joint_change=None, average_variation=None,
                   end_effector_path_length=None, min_clearance=None, invalid_configurations=0,
                   invalid_motions=0)
        return out
    m = measure_trajectory(s, Q)
    for key in ("total_joint_change", "joint_path_length", "max_joint_change", "average_variation",
                "end_effector_path_length", "min_clearance"):
        out[key] = float(m[key])
    out["invalid_configurations"] = int(m["invalid_configurations"])
    out["invalid_motions"] = int(m["invalid_motions"])
    return out
