"""The plan viewer: one self-contained HTML page (inline SVG and JavaScript, no network access)
showing one or more plans of one scenario side by side.

    python -m hgaplan view SCENARIO.json PLAN.json [PLAN2.json ...] -o plan.html

or ``hgaplan.plotting.save_plan_html(scenario, [plan_a, plan_b], "plan.html")``. A plan is a
``hgaplan.Plan``, the dict of a result JSON file (``hga_plan plan -o``), or a path to one; or a
timed trajectory (a ``hgaplan.timing.TimedTrajectory``, its document as ``python -m hgaplan
retime`` writes it, or a plan result with that document attached under "timed").

The page draws the workspace, the obstacles, the MAKLINK free links and the free regions of the
decomposition (toggles), the route and the intermediate goals (IGs); a slider and a play button
move the arm along the configurations (between two configurations along the straight joint-space
motion the planner certified). A timed panel plays in real time instead, the arm moving linearly
between the samples as a controller would, with the time shown and a plot of joint velocity
against time. Hovering over an IG shows its figures from the plan's ``per_goal`` (generations,
evaluations, fitness, distance, seconds) and the clearance of its configuration. A failed plan
gets a banner with its reason and the IG it stopped at.

The page reports what it drew, for tests and scripts: ``#status`` carries ``data-frames-drawn``
and ``data-panels``; each panel's ``#state-<i>`` holds, as JSON text, the frame (or, timed, the
time in seconds) shown, the configuration and the joint positions the page computed for it (its
own forward kinematics, base first), and whether it is playing. The URL hash ``#frame=last`` (or
``#frame=12.5``, configurations counted from 0) opens every panel at that frame, ``#time=1.5``
every timed panel at that time; ``&free_links=1`` and ``&regions=1`` turn the toggles on and
``&play=1`` starts playing.
"""

from __future__ import annotations

from .documents import PlanSource, load_path_document, load_plan_document, stopped_at
from .page import plan_html, save_plan_html
from .panels import page_data

__all__ = ["PlanSource", "load_path_document", "load_plan_document", "page_data", "plan_html", "save_plan_html", "stopped_at"]
