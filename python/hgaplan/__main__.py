"""python -m hgaplan <command>: demo, reproduce (the paper's experiments), bench (the suite)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Optional


def demo(argv: list[str]) -> int:
    """Plan a built-in example and write the result JSON, a picture and an animated GIF."""
    parser = argparse.ArgumentParser(prog="python -m hgaplan demo", description=demo.__doc__)
    parser.add_argument("--example", default="three_obstacles", help="built-in example name (default: three_obstacles)")
    parser.add_argument("--out", type=Path, default=Path("out"), help="output folder (default: ./out)")
    parser.add_argument("--seed", type=int, default=None, help="override the example's seed")
    parser.add_argument("--mode", choices=["hga", "conventional"], default=None)
    args = parser.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import hgaplan
    from hgaplan import plotting

    options = {k: v for k, v in (("seed", args.seed), ("mode", args.mode)) if v is not None}
    scenario = hgaplan.load_scenario(hgaplan.example_path(args.example), **options)
    progress = _IGProgress()
    try:
        plan = hgaplan.plan(scenario, progress=progress)
    finally:
        progress.close()
    args.out.mkdir(parents=True, exist_ok=True)
    result = args.out / f"{args.example}.json"
    result.write_text(plan.to_json())
    picture = args.out / f"{args.example}.png"
    plotting.save_plan_figure(scenario, plan, picture)
    animation = args.out / f"{args.example}.gif"
    plotting.save_plan_animation(scenario, plan, animation)
    m = plan.metrics
    print(f"{args.example}: {'success' if plan.success else 'FAILED: ' + plan.reason}")
    print(f"  {len(plan.configurations)} configurations along {len(plan.intermediate_goals)} intermediate goals, "
          f"average link variation {m['average_variation']:.4f} rad, min clearance {m['min_clearance']:.3g}, "
          f"{plan.timings['total_seconds'] * 1000:.0f} ms")
    print(f"  result:    {result}")
    print(f"  picture:   {picture}")
    print(f"  animation: {animation}")
    return 0 if plan.success else 1


class _IGProgress:
    """The plan's progress over its IGs on stderr (see hgaplan.runner.ProgressBar: redrawn on a
    terminal, a few plain lines otherwise)."""

    def __init__(self) -> None:
        self.bar = None

    def __call__(self, event: dict) -> None:
        if event.get("event") != "goal_finished":
            return
        if self.bar is None:
            from hgaplan.runner import progress_bar

            self.bar = progress_bar("planning", event["goal_count"], unit="IGs")
        # Backtracking can step back: the bar shows the furthest IG solved so far.
        self.bar(max(self.bar.done, event["goal_index"] + 1), event["goal_count"])

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


COMMANDS = {
    "demo": "plan a built-in example, write JSON, PNG and GIF",
    "reproduce": "run the paper's experiments and write the report",
    "bench": "run the benchmark suite (hgaplan vs OMPL) and write the report",
}


def main(argv: Optional[list[str]] = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print("usage: python -m hgaplan <command> [options]\n\ncommands:")
        for name, text in COMMANDS.items():
            print(f"  {name:<10} {text}")
        return 0 if argv else 2
    command, rest = argv[0], argv[1:]
    from hgaplan import ScenarioError

    try:
        if command == "demo":
            return demo(rest)
        if command == "reproduce":
            from hgaplan import reproduce

            return reproduce.main(rest)
        if command == "bench":
            from hgaplan import bench

            return bench.main(rest)
    except ScenarioError as e:
        print(f"hgaplan: error: {e}", file=sys.stderr)
        return 2
    print(f"hgaplan: error: unknown command {command!r} (try --help)", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
