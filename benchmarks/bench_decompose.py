"""MAKLINK decomposition time for 10, 100 and 1000 obstacle vertices on seeded random scenes.

    python benchmarks/bench_decompose.py [--repeat N] [--max-vertices V]

Scenes (hgaplan.scenes.decomposition_scene) mix convex and star-shaped (non-convex) polygons of 5 to
10 vertices; "spread" keeps them apart, "cluttered" packs them so that many touch or overlap (they
are merged first). The workspace grows with the vertex count so the obstacle density stays the same. Prints the median
time of --repeat runs (one thread: decompose() is single-threaded) with the numbers of free
links and regions. Target (issue 3): 1000 vertices in under 1 s.
"""

from __future__ import annotations

import argparse
import statistics
import time

import hgaplan
from hgaplan.scenes import decomposition_scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5, help="runs per scene (median reported)")
    parser.add_argument("--max-vertices", type=int, default=1000, help="largest scene (10x steps from 10)")
    args = parser.parse_args()

    sizes = [10]
    while sizes[-1] * 10 <= args.max_vertices:
        sizes.append(sizes[-1] * 10)
    print(f"hgaplan {hgaplan.__version__}: decompose(), median of {args.repeat} runs, single thread")
    print(f"{'scene':>10} {'vertices':>9} {'obstacles':>9} {'time ms':>9} {'links':>7} {'regions':>8}")
    for cluttered in (False, True):
        for n in sizes:
            for seed in (1, 2):
                bounds, obstacles, total = decomposition_scene(seed + n, n, cluttered)
                times = []
                for _ in range(args.repeat):
                    t0 = time.perf_counter()
                    d = hgaplan.decompose(bounds, obstacles)
                    times.append(time.perf_counter() - t0)
                ms = 1000 * statistics.median(times)
                name = "cluttered" if cluttered else "spread"
                print(f"{name:>10} {total:>9} {len(obstacles):>9} {ms:>9.2f} {d.link_count:>7} {d.region_count:>8}")


if __name__ == "__main__":
    main()
