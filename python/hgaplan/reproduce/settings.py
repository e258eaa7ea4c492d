"""What a reproduction runs: the examples, the modes and checks, and the quick and full settings."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

PAPER_EXAMPLES = ("three_obstacles", "two_obstacles", "narrow_passage", "three_link_40")
OWN_EXAMPLES = ("hyper_redundant_20", "u_obstacle")
MODES = ("hga", "conventional")
CHECKS = ("configuration", "motion")

DESCRIPTIONS = {
    "three_obstacles": "6 links, three obstacles (paper Fig. 7); population 100, 600 generations, 10% inherited",
    "two_obstacles": "6 links, a small and a much larger obstacle the random GA reaches over (Figs. 10-13)",
    "narrow_passage": "6 links, crowded, through a 1.3-wide gap in a wall (Fig. 15)",
    "three_link_40": "3 links (3-gene chromosome), 40 IGs along the funnel-optimised route (Fig. 16, vs. a 120-gene chromosome in [33])",
    "hyper_redundant_20": "ours: 20 links of 0.3, joint limits +-0.8 rad, four obstacles",
    "u_obstacle": "ours: 6 links reaching 1.6 deep into the 1.6-wide cavity of a non-convex U-shaped obstacle",
}


@dataclass(frozen=True)
class Settings:
    """What one reproduction runs. ``FULL`` and ``QUICK`` below; the command line overrides seeds."""

    examples: tuple = PAPER_EXAMPLES + OWN_EXAMPLES
    seeds: int = 20
    #: examples whose motion-check runs are costly get at most this many seeds (0: no cap)
    heavy_seeds: int = 6
    heavy: tuple = ("hyper_redundant_20",)
    #: examples planned with the motion check too (all of them in a full run)
    motion_examples: Optional[tuple] = None
    population: Optional[int] = None  # None: each example's own (100)
    populations: tuple = (20, 50, 100, 200, 400)
    convergence_example: str = "three_obstacles"
    inherit_fractions: tuple = (0.0, 0.1, 0.5, 1.0)
    smoothness_weights: tuple = (0.0, 0.01, 0.1, 1.0)
    sweep_examples: tuple = ("three_obstacles", "two_obstacles")
    sweep_seeds: int = 10
    time_limit: float = 30.0
    gif_example: str = "three_obstacles"


FULL = Settings()
QUICK = Settings(
    examples=("three_obstacles", "two_obstacles", "three_link_40"),
    seeds=3,
    motion_examples=("three_obstacles",),
    population=50,
    populations=(20, 50, 100),
    inherit_fractions=(0.0, 0.1, 1.0),
    smoothness_weights=(0.0, 0.1),
    sweep_examples=("three_obstacles",),
    sweep_seeds=2,
    time_limit=10.0,
)


#: The paper's method exactly: IG_1 random, inherited chromosomes as they were, one greedy pass
#: along the whole route, the path as the chain planned it. Our extensions (seed_from_start,
#: shift_inherited, backtracks, direct connections, refinement; all on by default) are measured
#: in benchmarks/bench_planner.py, docs/benchmarks.md and docs/general_suite.md, not here.
PAPER_SEEDING = {"seed_from_start": False, "shift_inherited": False, "backtracks": 0, "body_guidance": False,
                 "goal_postures": 0, "stall_window": 0, "direct": False, "refine": False}
