"""python -m hgaplan <command>: demo, view (the HTML plan viewer), retime (a timed trajectory),
reproduce (the paper's experiments), bench (the suite)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Optional


def demo(argv: list[str]) -> int:
    """Plan a built-in example and write the result JSON, a picture, an animated GIF and the HTML viewer."""
    parser = argparse.ArgumentParser(prog="python -m hgaplan demo", description=demo.__doc__)
    parser.add_argument("--example", default="three_obstacles", help="built-in example name (default: three_obstacles)")
    parser.add_argument("--out", type=Path, default=Path("out"), help="output folder (default: ./out)")
    parser.add_argument("--seed", type=int, default=None, help="override the example's seed")
    parser.add_argument("--mode", choices=["hga", "conventional"], default=None)
    args = parser.parse_args(argv)

    import hgaplan
    from hgaplan import plotting

    plotting.require_matplotlib("python -m hgaplan demo").use("Agg")
    from hgaplan.experiments import PlanProgress

    options = {k: v for k, v in (("seed", args.seed), ("mode", args.mode)) if v is not None}
    scenario = hgaplan.load_scenario(hgaplan.example_path(args.example), **options)
    progress = PlanProgress()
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
    page = args.out / f"{args.example}.html"
    plotting.save_plan_html(scenario, plan, page)
    m = plan.metrics
    print(f"{args.example}: {'success' if plan.success else 'FAILED: ' + plan.reason}")
    print(f"  {len(plan.configurations)} configurations along {len(plan.intermediate_goals)} intermediate goals, "
          f"average link variation {m['average_variation']:.4f} rad, min clearance {m['min_clearance']:.3g}, "
          f"{plan.timings['total_seconds'] * 1000:.0f} ms")
    print(f"  result:    {result}")
    print(f"  picture:   {picture}")
    print(f"  animation: {animation}")
    print(f"  viewer:    {page}")
    return 0 if plan.success else 1


def view(argv: list[str]) -> int:
    """Write the plan viewer: one self-contained HTML page (no network) of one or more plans of a
    scenario side by side, with a slider and a play button over the configurations."""
    parser = argparse.ArgumentParser(prog="python -m hgaplan view", description=view.__doc__)
    parser.add_argument("scenario", help="the scenario JSON file (or a built-in example's name)")
    parser.add_argument("plans", nargs="+", help="result JSON files of hga_plan plan -o (or the demo)")
    parser.add_argument("-o", "--output", type=Path, required=True, help="the HTML file to write")
    parser.add_argument("--label", action="append", default=None,
                        help="a panel's title, once per plan in order (default: file name, mode and seed)")
    parser.add_argument("--title", default=None, help="the page's title")
    args = parser.parse_args(argv)

    import hgaplan
    from hgaplan import ScenarioError
    from hgaplan.viewer import save_plan_html

    source = args.scenario
    if not Path(source).exists() and source in hgaplan.examples():
        source = hgaplan.example_path(source)
    if args.label is not None and len(args.label) != len(args.plans):
        raise ScenarioError(f"--label: {len(args.label)} labels for {len(args.plans)} plans")
    if args.output.suffix.lower() not in (".html", ".htm"):
        raise ScenarioError(f"-o {args.output}: the viewer is an HTML page: name it *.html")
    path = save_plan_html(source, args.plans, args.output, labels=args.label, title=args.title)
    print(f"viewer: {path} ({len(args.plans)} plan{'s' if len(args.plans) != 1 else ''}); open it in a browser")
    return 0


def retime(argv: list[str]) -> int:
    """Time a plan (or any path of configurations) under joint velocity and acceleration limits
    by TOPP-RA and write the timed trajectory: times, positions, velocities and accelerations,
    sampled every --sample-period seconds, each chord between two samples certified by the
    motion check. Needs toppra: pip install 'hgaplan[timing]'."""
    from hgaplan.timing import DEFAULT_SAMPLE_PERIOD

    parser = argparse.ArgumentParser(prog="python -m hgaplan retime", description=retime.__doc__)
    parser.add_argument("scenario", help="the scenario JSON file (or a built-in example's name)")
    parser.add_argument("plan", help="a result JSON file of hga_plan plan -o (or the demo), or a JSON file with "
                                     "\"configurations\": rows of joint angles")
    parser.add_argument("-o", "--output", type=Path, required=True, help="the timed trajectory JSON file to write")
    parser.add_argument("--max-velocity", type=float, nargs="+", default=None, metavar="RAD_PER_S",
                        help="joint velocity limit: one value or one per joint (default: the robot's max_velocity)")
    parser.add_argument("--max-acceleration", type=float, nargs="+", default=None, metavar="RAD_PER_S2",
                        help="joint acceleration limit: one value or one per joint (default: the robot's "
                             "max_acceleration)")
    parser.add_argument("--sample-period", type=float, default=DEFAULT_SAMPLE_PERIOD, metavar="SECONDS",
                        help=f"seconds between samples (default {DEFAULT_SAMPLE_PERIOD:g}, "
                             f"{1 / DEFAULT_SAMPLE_PERIOD:g} Hz)")
    args = parser.parse_args(argv)

    import hgaplan
    from hgaplan.timing import retime as retime_path
    from hgaplan.viewer import load_path_document

    source = args.scenario
    if not Path(source).exists() and source in hgaplan.examples():
        source = hgaplan.example_path(source)
    scenario = hgaplan.load_scenario(source)
    doc = load_path_document(args.plan)
    one = lambda values: values[0] if values is not None and len(values) == 1 else values  # noqa: E731
    timed = retime_path(scenario, doc["configurations"], max_velocity=one(args.max_velocity),
                        max_acceleration=one(args.max_acceleration), sample_period=args.sample_period,
                        plan=doc if "per_goal" in doc else None)
    args.output.write_text(timed.to_json(), encoding="utf-8")
    stops = f", stops at configurations {', '.join(str(i + 1) for i in timed.stops)}" if timed.stops else ""
    print(f"timed: {timed.duration:.3f} s, {timed.samples} samples every {timed.sample_period:g} s; "
          f"{timed.blended} of {timed.corners} corners blended ({timed.tightened} tightened){stops}; "
          f"{timed.chords} chords certified; {timed.seconds * 1000:.0f} ms")
    print(f"  written: {args.output}")
    return 0


COMMANDS = {
    "demo": "plan a built-in example, write JSON, PNG, GIF and the HTML viewer",
    "view": "write the HTML plan viewer for a scenario and its plans (or timed trajectories)",
    "retime": "time a plan under joint velocity and acceleration limits (TOPP-RA), certified",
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
    from hgaplan._extras import MissingExtra
    from hgaplan.timing import TimingFailed

    try:
        if command == "demo":
            return demo(rest)
        if command == "view":
            return view(rest)
        if command == "retime":
            return retime(rest)
        if command == "reproduce":
            from hgaplan import reproduce

            return reproduce.main(rest)
        if command == "bench":
            from hgaplan import bench

            return bench.main(rest)
    except (ScenarioError, MissingExtra) as e:
        print(f"hgaplan: error: {e}", file=sys.stderr)
        return 2
    except TimingFailed as e:
        print(f"hgaplan: error: {e}", file=sys.stderr)
        return 1
    print(f"hgaplan: error: unknown command {command!r} (try --help)", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
