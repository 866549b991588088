"""The ``zpm`` command line."""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from . import __version__, benchmark, scenarios
from ._io import write_json, write_text
from .figures import displacement_figure, layouts_figure, snapshot_figure
from .metrics import execute, hand_error
from .planning import PLANNERS, plan


class CommandError(Exception):
    """A failure reported to the user in one line, without a traceback."""


def git_revision() -> str:
    """The source tree's git revision, or "unknown" outside a checkout."""
    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=Path(__file__).parent, capture_output=True, text=True, timeout=5
        )
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def output_dir(value: str) -> Path:
    path = Path(value)
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = tempfile.TemporaryFile(dir=path)
        probe.close()
    except OSError as error:
        raise CommandError(f"cannot write to output directory {path}: {error.strerror or error}") from error
    return path


def positive_int(value: str) -> int:
    number = int(value)
    if number < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {value}")
    return number


def positive_float(value: str) -> float:
    number = float(value)
    if not number > 0 or not np.isfinite(number):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {value}")
    return number


def trial_record(scenario, result) -> tuple[dict, object]:
    """One trial's data (and its execution, if solved)."""
    record = {
        "planner": result.planner,
        "seed": result.seed,
        "solved": result.solved,
        "attempts": result.attempts,
        "planning_time": result.planning_time,
        "tree_size": result.tree_size,
        "message": result.message,
    }
    if not result.solved:
        return record, None
    execution = execute(scenario.model, result.path, result.zpm_entry)
    after_d, after_psi = execution.drift_after_entry
    final_d, final_psi = execution.final_drift
    record.update(
        start_index=result.start_index,
        zpm_entry=result.zpm_entry,
        path_states=len(result.path),
        path_length=float(np.linalg.norm(np.diff(result.path, axis=0), axis=1).sum()),
        drift_after_entry=after_d,
        rotation_after_entry=after_psi,
        final_drift=final_d,
        final_rotation=final_psi,
        hand_error=hand_error(scenario.model, execution, scenario.targets),
    )
    return record, execution


def print_table(records: list[dict]) -> None:
    header = f"{'planner':8} {'seed':>4} {'solved':>6} {'time s':>7} {'drift after entry':>19} {'final drift':>17} {'hand err':>9}"
    print(header)
    print("-" * len(header))
    for r in records:
        if r["solved"]:
            print(
                f"{r['planner']:8} {r['seed']:>4} {'yes':>6} {r['planning_time']:>7.3f} "
                f"{r['drift_after_entry']:>9.1e} {r['rotation_after_entry']:>9.1e} "
                f"{r['final_drift']:>8.1e} {r['final_rotation']:>8.1e} {r['hand_error']:>9.1e}"
            )
        else:
            print(f"{r['planner']:8} {r['seed']:>4} {'no':>6} {r['planning_time']:>7.3f}  {r['message']}")
    print("(drift: base displacement in body lengths, then rotation in rad; hand error in body lengths, world frame)")


def run_demo(args) -> int:
    out = output_dir(args.out)
    scenario = scenarios.emplacement(3)
    records, executions = [], {name: [] for name in PLANNERS}
    for planner in PLANNERS:
        for seed in range(args.seed, args.seed + args.trials):
            result = plan(scenario, planner=planner, seed=seed, time_limit=args.time_limit, attempts=args.attempts)
            record, execution = trial_record(scenario, result)
            records.append(record)
            if execution is not None:
                executions[planner].append(execution)
    print(f"zpm {__version__}: {scenario.name}, {len(scenario.starts)} start shapes, {args.trials} seeds per planner")
    print_table(records)
    written = [
        write_json(
            out / "demo.json",
            {
                "experiment": "demo",
                "scenario": scenario.name,
                "zpm_version": __version__,
                "git_revision": git_revision(),
                "numpy_version": np.__version__,
                "seeds": list(range(args.seed, args.seed + args.trials)),
                "time_limit": args.time_limit,
                "attempts": args.attempts,
                "trials": records,
            },
        )
    ]
    first = {name: runs[0] for name, runs in executions.items() if runs}
    if first:
        written += snapshot_figure(scenario, {n: first[n] for n in ("rrt", "zpm-rrt") if n in first},
                                   out / "demo_snapshots", title=f"{scenario.name}, seed {args.seed}")
        written += displacement_figure([(f"{len(scenario.obstacles)} obstacles", executions)], out / "demo_displacement")
    print("wrote " + ", ".join(str(p) for p in written))
    return 0 if all(r["solved"] for r in records if r["planner"] == "zpm-rrt") else 1


def run_layouts(args) -> int:
    out = output_dir(args.out)
    scenes = [scenarios.emplacement(k) for k in scenarios.EMPLACEMENT_LAYOUTS]
    written = layouts_figure(scenes, out / "emplacement_layouts")
    print("wrote " + ", ".join(str(p) for p in written))
    return 0


def run_bench(args) -> int:
    out = output_dir(args.out)
    try:
        results = benchmark.run(out, args.binary, args.seeds, args.time_limit, args.min_time, args.repetitions,
                                benchmark.default_command(args.argv), git_revision())
    except FileNotFoundError as error:
        raise CommandError(str(error)) from error
    table = benchmark.markdown(results)
    print(table)
    readme = out.parent / "README.md"
    if readme.exists():
        text = readme.read_text()
        begin, end = "<!-- latest results -->", "<!-- end of latest results -->"
        if begin in text and end in text:
            head, rest = text.split(begin, 1)
            write_text(readme, head + begin + "\n" + table + end + rest.split(end, 1)[1])
    print(f"wrote {out / 'latest.json'}, {out / 'latest.md'}")
    return 0 if all(t["met"] for t in results["targets"]) else 1


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="zpm", description="Motion planning on zero-perturbation manifolds.")
    parser.add_argument("--version", action="version", version=f"zpm {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    demo = commands.add_parser("demo", help="ZPM-RRT and RRT on the 3-obstacle emplacement: table and figures")
    demo.add_argument("--out", default="zpm-out", help="output directory (default: zpm-out)")
    demo.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    demo.add_argument("--trials", type=positive_int, default=3, help="seeds per planner (default 3)")
    demo.add_argument("--time-limit", type=positive_float, default=10.0, help="seconds per attempt (default 10)")
    demo.add_argument("--attempts", type=positive_int, default=5, help="attempts per trial (default 5)")
    demo.set_defaults(run=run_demo)

    layouts = commands.add_parser("layouts", help="picture of the emplacement layouts (goal, starts, obstacles)")
    layouts.add_argument("--out", default="zpm-out", help="output directory (default: zpm-out)")
    layouts.set_defaults(run=run_layouts)

    bench = commands.add_parser("bench", help="zpm_bench kernels, numpy comparison, planning trials; writes latest.json")
    bench.add_argument("--out", default="bench/results", help="output directory (default: bench/results)")
    bench.add_argument("--binary", help="path of zpm_bench (default: the installed copy, else build/ctest/zpm_bench)")
    bench.add_argument("--seeds", type=int, default=30, help="planning seeds per scenario and planner (default 30; 0 skips)")
    bench.add_argument("--time-limit", type=positive_float, default=10.0, help="seconds per planning attempt (default 10)")
    bench.add_argument("--min-time", type=positive_float, default=0.5, help="seconds per kernel repetition (default 0.5)")
    bench.add_argument("--repetitions", type=positive_int, default=5, help="repetitions per kernel (default 5)")
    bench.set_defaults(run=run_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else argv
    args = parser.parse_args(argv)
    args.argv = argv
    try:
        return args.run(args)
    except CommandError as error:
        print(f"zpm {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"zpm {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
