"""Seeded scene generators for benchmarks and experiments (scenario format v1 dicts), the only
place they are written: ``python -m hgaplan bench``, ``reproduce`` and ``benchmarks/*.py`` take
theirs from here.

Obstacles that would make the start pose invalid are redrawn, using hgaplan's own validator, so
every generated scene loads. :func:`decomposition_scene` gives bare obstacles (no arm) for
``hgaplan.decompose``. The modules: :mod:`.benchmark` (the benchmark's scaling, passage, horn
and collision scenes), :mod:`.suite` (the general suite's classes, ``SUITE_CLASSES``),
:mod:`.corridors` (its corridor classes), :mod:`.constructed` (a class with a known optimum),
:mod:`.long_arms` (200 to 1500 links, feasible by construction, ``LONG_ARM_CLASSES``).
"""

from ._common import l_shape, regular_polygon
from .benchmark import (cluttered_scene, collision_scene, decomposition_scene, horn_scene, passage_scene,
                        random_scene, start_perturbations)
from .constructed import door_optimum, door_scene
from .corridors import coiled_start_scene, s_bend_scene, teeth_scene
from .long_arms import LONG_ARM_CLASSES, long_arm_witness, long_corridor_scene, long_posts_scene
from .suite import (KNOWN_OPTIMA, SUITE_CLASSES, clutter_scene, gap_scene, general_suite, horn_suite_scene,
                    posts_scene, reach_behind_scene, wall_contact_scene, wrap_around_scene)

__all__ = [
    "KNOWN_OPTIMA",
    "LONG_ARM_CLASSES",
    "SUITE_CLASSES",
    "clutter_scene",
    "cluttered_scene",
    "coiled_start_scene",
    "collision_scene",
    "decomposition_scene",
    "door_optimum",
    "door_scene",
    "gap_scene",
    "general_suite",
    "horn_scene",
    "horn_suite_scene",
    "l_shape",
    "long_arm_witness",
    "long_corridor_scene",
    "long_posts_scene",
    "passage_scene",
    "posts_scene",
    "random_scene",
    "reach_behind_scene",
    "regular_polygon",
    "s_bend_scene",
    "start_perturbations",
    "teeth_scene",
    "wall_contact_scene",
    "wrap_around_scene",
]
