"""Timed trajectories: a path of waypoints timed under joint velocity and acceleration limits by
TOPP-RA (the optional extra ``pip install hgaplan[timing]``; ``import hgaplan`` never imports
toppra), sampled densely, and certified: every chord between two consecutive samples passes the
certified motion check.

    timed = hgaplan.timing.retime(scenario, configurations, max_velocity=1.0, max_acceleration=2.0)
    timed = plan.timed(scenario)                 # the same for a Plan, limits from the robot's fields
    python -m hgaplan retime SCENARIO PLAN -o timed.json

See retime() for what is guaranteed.
"""

from .limits import joint_limits, resolve_limits
from .profile import TimingFailed
from .certify import DEFAULT_SAMPLE_PERIOD, retime
from .trajectory import FORMAT, TimedTrajectory, from_dict, is_timed_document

__all__ = ["DEFAULT_SAMPLE_PERIOD", "FORMAT", "TimedTrajectory", "TimingFailed", "from_dict", "is_timed_document",
           "joint_limits", "resolve_limits", "retime"]
