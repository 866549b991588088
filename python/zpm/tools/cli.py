"""The ``zpm`` command line: the demo, each experiment of the paper, figures and benchmarks."""

from __future__ import annotations

import argparse
import inspect
import json
import os
import shlex
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

try:
    import matplotlib  # noqa: F401
    import tqdm  # noqa: F401
except ImportError as missing:
    raise SystemExit(f"zpm: the command line needs the [experiments] extra ({missing.name} is not installed): "
                     "pip install 'zpm[experiments]'") from None

from .. import __version__, scenarios

from ..experiments import (benchmark, dof_study, execution_study, goals_study, paper, reynolds_study, satellite_reach,
                           scaling, sweeps, tvlqr)
from ..experiments.drawing import draw
from ..experiments.protocol import SHAPE_TOLERANCE
from ..experiments.summary import one_line
from ..experiments.provenance import provenance
from ..planning import plan


def invoked(args) -> str:
    """The command line that ran this command, as the results files record it."""
    return shlex.join(["zpm", *args.argv])


class CommandError(Exception):
    """A failure reported to the user in one line, without a traceback."""


class Parser(argparse.ArgumentParser):
    """argparse, reporting bad usage in one line (``zpm demo: error: ...``) and exit status 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def output_dir(value: str) -> Path:
    path = Path(value)
    try:
        path.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError as error:
        raise CommandError(f"cannot write to output directory {path}: {error.strerror or error}") from error
    return path


def positive_int(value: str) -> int:
    try:
        number = int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {value!r}") from None
    if number < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {value}")
    return number


def non_negative_int(value: str) -> int:
    number = int(value) if value.lstrip("-").isdigit() else -1
    if number < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {value!r}")
    return number


def positive_float(value: str) -> float:
    try:
        number = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive number, got {value!r}") from None
    if not number > 0 or not np.isfinite(number):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {value}")
    return number


def obstacle_count(value: str) -> int:
    number = positive_int(value)
    if number not in scenarios.EMPLACEMENT_LAYOUTS:
        raise argparse.ArgumentTypeError(f"must be one of {scenarios.EMPLACEMENT_LAYOUTS}, got {value}")
    return number


def print_table(rows: list[dict]) -> None:
    header = (f"{'method':11} {'obst':>4} {'seed':>4} {'success':>7} {'time s':>7} {'arc rad':>7} "
              f"{'final displ':>11} {'final rot':>9} {'max displ':>9} {'hand err':>9}")
    print(header)
    print("-" * len(header))
    for r in rows:
        lead = f"{r['method']:11} {r.get('obstacles', '-'):>4} {r['seed']:>4}"
        time_spent = r.get("planning_time") or float("nan")
        if "final_displacement" in r:
            print(f"{lead} {'yes' if r['success'] else 'no':>7} {time_spent:>7.3f} {r['arc_length']:>7.2f} "
                  f"{r['final_displacement']:>11.1e} {r['final_rotation']:>9.1e} {r['max_displacement']:>9.1e} "
                  f"{r['hand_error']:>9.1e}")
        else:
            print(f"{lead} {'no':>7} {time_spent:>7.3f}  {r.get('message', '')}")
    print("(base displacement in body lengths and rotation in rad, simulated along the whole path, nothing regulated;"
          " hand error in body lengths, world frame; success: final shape within "
          f"{SHAPE_TOLERANCE:g} rad, collision-free)")


def finish(out: Path, lines: list[str]) -> int:
    written = draw(out)
    for line in lines:
        print(line)
    print(f"wrote {len(written)} figure, animation and summary files to {out}/")
    return 0


def run_demo(args) -> int:
    out = output_dir(args.out)
    data = paper.run_emplacement(out, obstacles=(3,), trials=args.trials, seed=args.seed,
                                       time_limit=args.time_limit, attempts=args.attempts, jobs=args.jobs)
    print(f"zpm {__version__}: emplacement-3, ZPM-RRT (exact connection, and the paper's hop) and RRT, seeds {args.seed}..{args.seed + args.trials - 1}")
    print_table(data["trials"])
    finish(out, [one_line("emplacement", data)])
    return 0 if all(t["success"] for t in data["trials"] if t["method"] == "zpm-rrt") else 1


def run_emplacement(args) -> int:
    out = output_dir(args.out)
    data = paper.run_emplacement(out, obstacles=tuple(args.obstacles), trials=args.trials, seed=args.seed,
                                       time_limit=args.time_limit, attempts=args.attempts, jobs=args.jobs)
    return finish(out, [one_line("emplacement", data)])


def run_tvlqr(args) -> int:
    out = output_dir(args.out)
    data = paper.run_tvlqr(out, trials=args.trials, seed=args.seed, time_limit=args.time_limit,
                                 attempts=args.attempts, iterations=args.iterations, samples=args.samples,
                                 sweep_seeds=args.sweep_seeds, jobs=args.jobs)
    return finish(out, [one_line("tvlqr", data)])


def run_tracking(args) -> int:
    out = output_dir(args.out)
    data = paper.run_tracking(out)
    return finish(out, [one_line("tracking", data)])


def run_figures(args) -> int:
    out = Path(args.out)
    if not out.is_dir():
        raise CommandError(f"no results directory {out}")
    try:
        written = draw(out)
    except ValueError as error:
        raise CommandError(str(error)) from error
    if not written:
        raise CommandError(f"no results in {out} (run zpm tracking, emplacement or tvlqr first)")
    print(f"wrote {len(written)} files to {out}/")
    return 0


def run_all(args) -> int:
    out = output_dir(args.out)
    begin = time.monotonic()
    lines = [one_line("tracking", paper.run_tracking(out))]
    lines.append(one_line("emplacement", paper.run_emplacement(
        out, obstacles=tuple(args.obstacles), trials=args.trials, seed=args.seed, time_limit=args.time_limit, attempts=args.attempts, jobs=args.jobs)))
    lines.append(one_line("tvlqr", paper.run_tvlqr(
        out, trials=args.trials, seed=args.seed, time_limit=args.time_limit, attempts=args.attempts,
        iterations=args.iterations, samples=args.samples, sweep_seeds=args.sweep_seeds, jobs=args.jobs)))
    finish(out, lines)
    print(f"all experiments in {time.monotonic() - begin:.0f} s")
    return 0


def run_layouts(args) -> int:
    from ..visualization.figures import layouts_figure

    out = output_dir(args.out)
    written = layouts_figure([scenarios.emplacement(k) for k in scenarios.EMPLACEMENT_LAYOUTS], out / "emplacement_layouts")
    print("wrote " + ", ".join(str(p) for p in written))
    return 0


def run_bench(args) -> int:
    out = output_dir(args.out)
    try:
        results = benchmark.run(out, args.binary, args.planning_seeds, args.time_limit, args.min_time,
                                args.repetitions, invoked(args), args.connection_pairs, args.sweep_plans)
    except FileNotFoundError as error:
        raise CommandError(str(error)) from error
    print(benchmark.markdown(results))
    print(f"wrote {out / 'latest.json'}, {out / 'latest.md'}")
    return 0 if all(t["met"] for t in results["targets"]) else 1


def assignment(value: str) -> tuple[str, list[str]]:
    name, sep, values = value.partition("=")
    if not sep or not name or not values:
        raise argparse.ArgumentTypeError(f"must be NAME=VALUE[,VALUE...], got {value!r}")
    return name, values.split(",")


def scene_option(value: str) -> tuple[str, object]:
    name, values = assignment(value)
    try:
        numbers = [float(v) for v in values]
    except ValueError:
        raise argparse.ArgumentTypeError(f"scene options are numbers, got {value!r}") from None
    if name == "max_tries":
        numbers = [int(v) for v in numbers]
    return name, numbers[0] if len(numbers) == 1 else tuple(numbers)


def run_sweep(args) -> int:
    try:
        tasks = sweeps.grid(methods=args.methods, n_links=args.links, n_obstacles=args.obstacles,
                            seeds=range(args.seed, args.seed + args.seeds), parameters=dict(args.param),
                            model=args.model, time_limit=args.time_limit, attempts=args.attempts,
                            scene_options=dict(args.scene_option))
        report = sweeps.sweep(args.out, tasks, scheduler=args.scheduler, workers=args.workers)
    except ValueError as error:
        raise CommandError(str(error)) from error
    print(f"{report.ran} tasks run, {report.skipped} already in {report.path}, {report.failed} failed; "
          f"{report.elapsed:.1f} s on {report.workers} workers")
    for cell in scaling.cell_statistics(report.rows):
        print(f"{cell['method']:12} links {cell['n_links']:>3} obstacles {cell['n_obstacles']:>2}: "
              f"{cell['success']}/{cell['tasks']} solved, median {cell['median_time']:.3g} s, "
              f"p90 {cell['p90_time']:.3g} s" + (f", {cell['failed']} failed" if cell["failed"] else ""))
    return 0


def run_scaling(args) -> int:
    out = output_dir(args.out)
    try:
        report = scaling.run_study(out, links=args.links, obstacles=args.obstacles, seeds=args.seeds, first_seed=args.seed,
                           time_limit=args.time_limit, scheduler=args.scheduler, workers=args.workers)
    except ValueError as error:
        raise CommandError(str(error)) from error
    print(f"{report.ran} tasks run, {report.skipped} resumed, {report.failed} failed; wrote {out}/scaling.md, "
          f"scaling.csv, scaling.png, scaling.pdf")
    return 0


def run_execute(args) -> int:
    return _study_command(args, execution_study, "execution", robots=args.robots, seeds=args.seeds,
                          first_seed=args.seed, time_limit=args.time_limit)


def run_reynolds(args) -> int:
    return _study_command(args, reynolds_study, "reynolds", scenes=args.scenes, seeds=args.seeds,
                          first_seed=args.seed, reynolds=args.reynolds, time_limit=args.time_limit)


def run_satellite_reach(args) -> int:
    return _study_command(args, satellite_reach, "reach", turn=args.turn, seeds=args.seeds, first_seed=args.seed,
                          time_limit=args.time_limit)


def run_goals(args) -> int:
    return _study_command(args, goals_study, "goals", scenes=args.scenes, seeds=args.seeds, first_seed=args.seed,
                          time_limit=args.time_limit)


def _study_command(args, study, name: str, **options) -> int:
    """Run ``study`` into ``args.out``, or with ``--report`` only redraw its report from the CSV there."""
    out = output_dir(args.out)
    try:
        if args.report:
            written = study.rewrite_report(out)
        else:
            rows = study.run_study(out, **options, workers=args.workers, command=invoked(args))
            print(f"{len(rows)} runs")
            written = sorted(out.glob(f"{name}*"))
    except (OSError, ValueError, ImportError) as error:
        raise CommandError(str(error)) from error
    print("wrote " + ", ".join(str(path) for path in written))
    return 0


def run_dof_study(args) -> int:
    out = output_dir(args.out)
    try:
        rows = dof_study.run_study(out, joints=args.joints, seeds=args.seeds, first_seed=args.seed,
                                   time_limit=args.time_limit, robots=args.robots, scheduler=args.scheduler,
                                   workers=args.workers)
    except ValueError as error:
        raise CommandError(str(error)) from error
    print(f"{len(rows)} tasks; wrote {out}/dof.md, dof.csv, dof.png, dof.pdf")
    return 0


def shown_motion(args):
    """The scene and the path ``zpm view`` and ``zpm render`` show, read from ``--path`` or planned by ``--plan``,
    and what a planned path is (method, rows, base motion; None for a path read or no path)."""
    from ..execution.timing import Trajectory

    try:
        scene = scenarios.by_name(args.scene, seed=args.seed)
    except (OSError, ValueError) as error:
        raise CommandError(str(error)) from error
    if args.path and args.plan:
        raise CommandError("give --path or --plan, not both")
    if args.plan:
        result = plan(scene, seed=args.seed, time_limit=args.time_limit, attempts=1, **paper.METHODS[args.plan])
        if not result.solved:
            raise CommandError(f"{args.plan} found no plan for {args.scene} in {args.time_limit:g} s (seed {args.seed})")
        planned = {"method": args.plan, "rows": len(result.path),
                   "base_moved": float(np.linalg.norm(result.base_displacement))}
        print(f"{args.plan}: {planned['rows']} rows, base moved by {planned['base_moved']:.3g}")
        return scene, result.path, planned
    if not args.path:
        return scene, None, None
    path = Path(args.path)
    try:
        if path.suffix == ".json":
            return scene, Trajectory.from_json(path), None
        if path.suffix == ".csv":
            return scene, Trajectory.from_csv(path), None
        if path.suffix == ".npy":
            return scene, np.load(path, allow_pickle=False), None
    except (OSError, ValueError, KeyError) as error:
        raise CommandError(f"--path {path}: {error}") from error
    raise CommandError(f"--path must be a trajectory (.json, .csv, from zpm.Trajectory) or rows (.npy), got {path}")


def run_view(args) -> int:
    from ..visualization.viewer import view

    scene, path, _ = shown_motion(args)
    try:
        viewer = view(scene, path, port=args.port)
    except (ImportError, ValueError) as error:
        raise CommandError(str(error)) from error
    with viewer:
        print(f"zpm view: {args.scene} at {viewer.url} ({viewer.n_frames} frames); Ctrl-C stops", flush=True)
        if args.seconds is None:
            while True:
                time.sleep(3600)
        time.sleep(args.seconds)
    return 0


def run_render(args) -> int:
    from ..visualization.rendering import render

    scene, path, planned = shown_motion(args)
    frames = args.frames
    if frames is not None and len(frames) == 1 and float(frames[0]).is_integer() and frames[0] > 1:
        frames = int(frames[0])
    try:
        written = render(scene, path, args.file, frames=frames)
    except ValueError as error:
        raise CommandError(str(error)) from error
    # What made the figure, beside it: the docs quote the plan's numbers from this file.
    made = {**provenance(invoked(args)), "scene": args.scene, "seed": args.seed, "path": args.path,
            "plan": planned}
    record = Path(f"{written}.json")
    record.write_text(json.dumps(made, indent=1) + "\n")
    print(f"wrote {written} and {record}")
    return 0


def motion_options(sub: argparse.ArgumentParser) -> None:
    """The options zpm view and zpm render share: the scene, and the path from a file or planned now."""
    sub.add_argument("scene", help=f"a scene: {', '.join(scenarios.NAMED)}")
    sub.add_argument("--path", metavar="FILE", help="a saved result to show: a zpm.Trajectory (.json or .csv) "
                     "or an array of joint rows (.npy)")
    sub.add_argument("--plan", choices=list(paper.METHODS), help="plan the path now with this method")
    sub.add_argument("--seed", type=non_negative_int, default=0, help="seed of the scene and the plan (default 0)")
    sub.add_argument("--time-limit", type=positive_float, default=20.0, help="seconds to plan, one attempt (default 20)")


def grid_options(sub: argparse.ArgumentParser, links, obstacles, seeds: int, time_limit: float, per: str) -> None:
    """The options a sweep and the scaling study share: the grid's counts and seeds, the time limit, the cluster."""
    sub.add_argument("--links", type=positive_int, nargs="+", default=list(links),
                     help=f"link counts (default {' '.join(map(str, links))})")
    sub.add_argument("--obstacles", type=non_negative_int, nargs="+", default=list(obstacles),
                     help=f"obstacle counts (default {' '.join(map(str, obstacles))})")
    sub.add_argument("--seeds", type=positive_int, default=seeds, help=f"scenes per cell (default {seeds})")
    sub.add_argument("--seed", type=non_negative_int, default=0, help="first seed (default 0)")
    sub.add_argument("--time-limit", type=positive_float, default=time_limit,
                     help=f"seconds per {per} (default {time_limit:g})")
    sub.add_argument("--scheduler", metavar="ADDRESS",
                     help="address of a running Dask scheduler (default: a local cluster on this machine)")
    sub.add_argument("--workers", type=positive_int,
                     help="worker processes of the local cluster (default: all cores)")


def tvlqr_options(sub: argparse.ArgumentParser) -> None:
    sub.add_argument("--iterations", type=positive_int, default=100, help="TVLQR iterations at most (default 100)")
    sub.add_argument("--samples", type=positive_int, default=tvlqr.SAMPLES,
                     help=f"TVLQR trajectory samples (default {tvlqr.SAMPLES})")
    sub.add_argument("--sweep-seeds", type=non_negative_int, default=10,
                     help="seeds of TVLQR's base-weight sweep (default 10; 0 skips)")


def study_options(parser, study, name: str, cell: str) -> None:
    """The options the studies on a process pool (execution, Reynolds, satellite reach) share."""
    parser.add_argument("--seeds", type=positive_int, default=study.SEEDS,
                        help=f"plans per {cell} (default {study.SEEDS})")
    parser.add_argument("--seed", type=non_negative_int, default=0, help="first seed (default 0)")
    parser.add_argument("--time-limit", type=positive_float, default=study.TIME_LIMIT,
                        help=f"seconds per plan, one attempt (default {study.TIME_LIMIT:g})")
    parser.add_argument("--workers", type=positive_int, default=2, help="processes (default 2)")
    parser.add_argument("--report", action="store_true", help=f"only redraw the tables and figure from OUT/{name}.csv")


PLAN_DEFAULTS = {name: p.default for name, p in inspect.signature(plan).parameters.items()}
"""zpm.plan's defaults, which the commands that plan take as theirs."""


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="zpm", description="Motion planning on zero-perturbation manifolds.")
    parser.add_argument("--version", action="version", version=f"zpm {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    def command(name: str, help: str, run, trials: int | None = None, planning: bool = False):
        sub = commands.add_parser(name, help=help, description=help)
        sub.add_argument("--out", default="zpm-out", help="output directory (default: zpm-out)")
        sub.add_argument("--seed", type=non_negative_int, default=0, help="first seed (default 0)")
        sub.add_argument("--jobs", type=positive_int, default=os.cpu_count() or 1,
                         help="trials in parallel (default: all cores)")
        if trials is not None:
            sub.add_argument("--trials", type=positive_int, default=trials, help=f"seeds per method (default {trials})")
        if planning:  # zpm.plan's own defaults: the paper's replanning policy
            limit, attempts = PLAN_DEFAULTS["time_limit"], PLAN_DEFAULTS["attempts"]
            sub.add_argument("--time-limit", type=positive_float, default=limit,
                             help=f"seconds per attempt (default {limit:g})")
            sub.add_argument("--attempts", type=positive_int, default=attempts,
                             help=f"attempts per trial (default {attempts})")
        sub.set_defaults(run=run)
        return sub

    command("demo", "ZPM-RRT and RRT on the 3-obstacle emplacement: table, data, figures", run_demo, trials=3,
            planning=True)
    command("tracking", "Section IV / Fig. 1: hand tracking with pinv(J) and with pinv([J; P])", run_tracking)
    def layouts_option(sub: argparse.ArgumentParser) -> None:
        sub.add_argument("--obstacles", type=obstacle_count, nargs="+", default=[1, 2, 3],
                         help="emplacement obstacle layouts (default: 1 2 3)")

    layouts_option(command("emplacement", "Section VI / Figs. 2-3: ZPM-RRT and RRT emplacement trials",
                           run_emplacement, trials=30, planning=True))
    tvlqr_command = command("tvlqr", "Section VI / Figs. 4-6: iterative TVLQR against ZPM-RRT, no obstacles, and TVLQR's "
                            "base-weight sweep", run_tvlqr, trials=30, planning=True)
    tvlqr_options(tvlqr_command)
    figures = commands.add_parser("figures", help="redraw every figure and animation from saved results")
    figures.add_argument("--out", default="zpm-out", help="results directory (default: zpm-out)")
    figures.set_defaults(run=run_figures)
    every = command("all", "every experiment at the paper's size", run_all, trials=30, planning=True)
    layouts_option(every)
    tvlqr_options(every)
    layouts = commands.add_parser("layouts", help="picture of the emplacement layouts (goal, starts, obstacles)")
    layouts.add_argument("--out", default="zpm-out", help="output directory (default: zpm-out)")
    layouts.set_defaults(run=run_layouts)

    sweeping = commands.add_parser("sweep", help="a grid of plans on random scenes, on Dask, to Parquet or CSV",
                                   description="Plan on random scenes (zpm.scenarios.random_scene) for every "
                                   "combination of the options, as Dask tasks; one row per task streams to OUT, "
                                   "and a rerun skips the tasks OUT holds.")
    sweeping.add_argument("--out", default="sweep.parquet", help="results file, .parquet or .csv (default: sweep.parquet)")
    sweeping.add_argument("--methods", nargs="+", choices=list(paper.METHODS), default=list(paper.METHODS),
                          help="methods (default: all)")
    sweeping.add_argument("--param", type=assignment, action="append", default=[], metavar="NAME=V1,V2",
                          help="a planner parameter to sweep (repeatable), for the methods whose planner declares it")
    sweeping.add_argument("--scene-option", type=scene_option, action="append", default=[], metavar="NAME=VALUE",
                          help=f"a random_scene option for every scene (repeatable): {', '.join(sweeps.SCENE_OPTIONS)}")
    sweeping.add_argument("--model", choices=list(sweeps.MODELS), default="viscous",
                          help="chain model of the random planar scenes, or a 3D scene (default viscous)")
    sweeping.add_argument("--attempts", type=positive_int, default=1, help="attempts per plan (default 1)")
    grid_options(sweeping, (7, 13), (0, 2), 10, 10.0, "attempt")
    sweeping.set_defaults(run=run_sweep)

    study = commands.add_parser("scaling", help="the scaling study: cost against link count and obstacles",
                                description="ZPM-RRT (exact, hop) and RRT on random scenes over link and obstacle "
                                "counts (a sweep, resumed if OUT/scaling.parquet exists), with tables, fitted "
                                "exponents and a figure.")
    study.add_argument("--out", default="zpm-out/scaling", help="output directory (default: zpm-out/scaling)")
    grid_options(study, scaling.LINKS, scaling.OBSTACLES, scaling.SEEDS, scaling.TIME_LIMIT, "plan, one attempt")
    study.set_defaults(run=run_scaling)

    dof = commands.add_parser("dof-study", help="the degrees-of-freedom study: 3D swimmers and free-floating arms",
                              description="ZPM-RRT (exact, hop) and RRT on 3D swimmers (all six base components "
                              "held) and free-floating arms (attitude held) over joint counts (a sweep per robot, "
                              "resumed if OUT/dof-<robot>.parquet exists), with tables and a figure.")
    dof.add_argument("--out", default="zpm-out/dof", help="output directory (default: zpm-out/dof)")
    dof.add_argument("--joints", type=positive_int, nargs="+", default=list(dof_study.JOINTS),
                     help=f"joint counts (default {' '.join(map(str, dof_study.JOINTS))})")
    dof.add_argument("--robots", nargs="+", choices=list(dof_study.ROBOTS), default=list(dof_study.ROBOTS),
                     help="robot kinds (default: both)")
    dof.add_argument("--seeds", type=positive_int, default=dof_study.SEEDS,
                     help=f"scenes per cell (default {dof_study.SEEDS})")
    dof.add_argument("--seed", type=non_negative_int, default=0, help="first seed (default 0)")
    dof.add_argument("--time-limit", type=positive_float, default=dof_study.TIME_LIMIT,
                     help=f"seconds per plan, one attempt (default {dof_study.TIME_LIMIT:g})")
    dof.add_argument("--scheduler", metavar="ADDRESS",
                     help="address of a running Dask scheduler (default: a local cluster on this machine)")
    dof.add_argument("--workers", type=positive_int, help="local cluster workers (default: one per core)")
    dof.set_defaults(run=run_dof_study)

    execute = commands.add_parser("execute", help="the execution study: plans timed and executed by servos in MuJoCo",
                                  description="Exact, hop and RRT plans of the satellite arm and a 10-joint "
                                  "free-floating arm, timed by TOPP-RA and executed in MuJoCo under servo "
                                  "bandwidths, timings, sensor noise, delay and the base-feedback tracker.")
    execute.add_argument("--out", default="zpm-out/execution", help="output directory (default: zpm-out/execution)")
    execute.add_argument("--robots", nargs="+", default=list(execution_study.ROBOTS),
                         choices=list(execution_study.ROBOTS), help="robots (default: all)")
    study_options(execute, execution_study, "execution", "robot and method")
    execute.set_defaults(run=run_execute)

    reynolds = commands.add_parser("reynolds", help="the Reynolds study: swimming plans executed in MuJoCo with inertia",
                                   description="Exact, hop and RRT plans of the 13-link swimmer (emplacement 1-3, "
                                   "the obstacle-free scene), executed in MuJoCo by computed-torque servos on links "
                                   "with mass in resistive-force drag, over Reynolds-like numbers; exact plans also "
                                   "with the base-feedback tracker.")
    reynolds.add_argument("--out", default="zpm-out/reynolds", help="output directory (default: zpm-out/reynolds)")
    reynolds.add_argument("--scenes", nargs="+", default=list(reynolds_study.SCENES),
                          choices=list(reynolds_study.SCENES), help="scenes (default: all four)")
    reynolds.add_argument("--reynolds", type=positive_float, nargs="+", default=list(reynolds_study.REYNOLDS),
                          help=f"Reynolds-like numbers (default {' '.join(f'{r:g}' for r in reynolds_study.REYNOLDS)})")
    study_options(reynolds, reynolds_study, "reynolds", "scene and method")
    reynolds.set_defaults(run=run_reynolds)

    reach = commands.add_parser("satellite-reach", help="exact plans of the satellite arm to a goal that turns "
                                "the shoulder", description="ZPM-RRT in exact mode on the satellite arm, to its goal "
                                "with the shoulder (panda_joint1) turned, one attempt per seed: success, time, arc "
                                "and the bus's attitude change.")
    reach.add_argument("--out", default="zpm-out/satellite", help="output directory (default: zpm-out/satellite)")
    reach.add_argument("--turn", type=float, default=satellite_reach.TURN,
                       help=f"the shoulder's turn, rad (default {satellite_reach.TURN:g})")
    study_options(reach, satellite_reach, "reach", "turn")
    reach.set_defaults(run=run_satellite_reach)

    goals = commands.add_parser("goals", help="the goals study: plans to hand goals, beside the stipulated shape "
                                "and reaction null-space steering")
    goals.add_argument("--out", default="zpm-out/goals", help="output directory (default: zpm-out/goals)")
    goals.add_argument("--scenes", nargs="+", choices=goals_study.SCENES, default=list(goals_study.SCENES),
                       help="scenes (default: all)")
    study_options(goals, goals_study, "goals", "scene and method")
    goals.set_defaults(run=run_goals)

    viewing = commands.add_parser("view", help="show a scene and a path in the browser (viser)",
                                  description="Serve an interactive 3D view of a scene playing a saved or newly "
                                  "planned path, with play, pause and a time slider, until Ctrl-C.")
    motion_options(viewing)
    viewing.add_argument("--port", type=positive_int, help="the server's port (default: a free one)")
    viewing.add_argument("--seconds", type=positive_float, help="stop after this many seconds (default: at Ctrl-C)")
    viewing.set_defaults(run=run_view)
    rendering = commands.add_parser("render", help="draw a scene and a path to PNG snapshots or an animated GIF",
                                    description="Draw a scene moving along a saved or newly planned path: snapshots "
                                    "side by side (.png, .pdf, .svg) or an animation (.gif).")
    motion_options(rendering)
    rendering.add_argument("file", help="the file to write (.png, .pdf, .svg or .gif)")
    rendering.add_argument("--frames", type=float, nargs="+", metavar="F",
                           help="fractions of the motion in [0, 1] to show, or one frame count (default: 0 0.5 1 "
                           "for snapshots, 60 for a GIF)")
    rendering.set_defaults(run=run_render)

    bench = commands.add_parser("bench", help="zpm_bench kernels, numpy comparison, planning trials")
    bench.add_argument("--out", default="bench/results", help="output directory (default: bench/results)")
    bench.add_argument("--binary", help="path of zpm_bench (default: the installed copy, else build/release/zpm_bench)")
    bench.add_argument("--planning-seeds", type=non_negative_int, default=30,
                       help="planning seeds per scenario and planner (default 30; 0 skips)")
    bench.add_argument("--time-limit", type=positive_float, default=10.0, help="seconds per planning attempt (default 10)")
    bench.add_argument("--min-time", type=positive_float, default=0.5, help="seconds per kernel repetition (default 0.5)")
    bench.add_argument("--repetitions", type=positive_int, default=5, help="repetitions per kernel (default 5)")
    bench.add_argument("--connection-pairs", type=non_negative_int, default=1000,
                       help="random shape pairs 0.3 rad apart for the connector trials (default 1000; 0 skips)")
    bench.add_argument("--sweep-plans", type=non_negative_int, default=400,
                       help="small plans swept on 1 and on 2 Dask workers for the throughput targets (default 400; 0 skips)")
    bench.set_defaults(run=run_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = build_parser()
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
