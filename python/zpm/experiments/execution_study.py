"""The execution study: do zero-perturbation plans keep the base still once servos execute them?

The paper's open question ("How easy is it to execute trajectories along
this manifold with conventional hardware?"), measured in MuJoCo. Per robot
(:func:`zpm.scenarios.satellite_arm`, :func:`zpm.scenarios.free_floating_arm`
with 7 and 10 joints), method (ZPM-RRT exact and hop, RRT) and seed, the plan is
timed by :func:`zpm.time_parametrize` and executed by :func:`zpm.simulate`
under each condition of :data:`CONDITIONS`: one factor at a time around the
default (PD servos at :data:`~zpm.execution.DEFAULT_BANDWIDTH`, the
time-optimal timing, exact sensors, no delay). ``zpm execute`` runs it and
writes ``execution.csv`` (every run), ``execution_cells.csv`` (medians per
robot, method and condition), ``execution.md`` and ``execution.png``.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..manifold.robot import MEASURING_STEP
from ..execution import DEFAULT_BANDWIDTH, REST_WINDOW
from .provenance import describe
from .._io import write_text
from . import _study
from ._study import load_rows
from .paper import METHODS
from .results import write_csv

MEASURES = ("final_rotation", "max_rotation", "final_displacement", "max_displacement", "tracking_error",
            "final_joint_error", "hold", "simulation_seconds")
"""What each run measures (NaN where the simulation diverged)."""

HOLD = 5.0
REST_SPEED = 1e-5
"""Each run holds the goal until the arm is at rest (every joint below ``REST_SPEED`` rad/s for
:data:`~zpm.execution.REST_WINDOW`), ``HOLD`` seconds at most: its final pose is where the base stopped.
Fixed-gain servos on the rod arms still ring half a second after the trajectory."""

TUMBLE_MARGIN = 1.0
"""How far (rad) beyond the plan's own largest turn a run's base must turn to count as tumbled."""

SEEDS = 10
TIME_LIMIT = 20.0
"""Plans per robot and method, and seconds per plan (one attempt)."""

PANDA_ACCELERATION = (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)
"""The Panda's joint acceleration limits (rad/s^2, Franka's datasheet); its velocity limits come from the URDF."""

ARM_JOINTS = (7, 10)
"""Joint counts of the rod arms studied."""

ROBOTS = ("satellite-arm", *(f"free-floating-arm-{n}" for n in ARM_JOINTS))
"""The robots: the Panda on a 100 kg bus (attitude and, by its starts, position unchanged), and rod arms of 7
and 10 joints on a base of ten link masses (attitude held), joint rates 2 rad/s and accelerations 10 rad/s^2
at most."""


@dataclass(frozen=True)
class Condition:
    """One way of executing a plan."""

    name: str
    controller: str = "pd"  # "pd", "pd+ff" (computed torque) or "tracker" (on pd+ff servos)
    bandwidth: float = DEFAULT_BANDWIDTH
    slowdown: float = 1.0
    noise: float = 0.0
    delay: int = 0
    base_gain: float = 5.0
    scheduled: bool = False  # PD gains from the inertia at the measured shape


CONDITIONS = (
    *(Condition(f"pd-{b:g}hz", bandwidth=b) for b in (0.2, 0.5, 2.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0)),
    *(Condition(f"pd-scheduled-{b:g}hz", bandwidth=b, scheduled=True) for b in (10.0, 20.0, 30.0, 40.0, 50.0)),
    Condition("pd-slow2", slowdown=2.0), Condition("pd-slow5", slowdown=5.0),
    Condition("pd-noise", noise=1e-4), Condition("pd-delay", delay=1), Condition("pd-noise-delay", noise=1e-4, delay=1),
    Condition("pd+ff", controller="pd+ff"), Condition("pd+ff-noise-delay", controller="pd+ff", noise=1e-4, delay=1),
    Condition("tracker", controller="tracker"),
    *(Condition(f"tracker-noise-delay-k{k:g}", controller="tracker", noise=1e-4, delay=1, base_gain=k)
      for k in (1.0, 5.0, 20.0)),
)
"""The conditions every plan is executed under; noise in rad, delay in control periods."""


def bandwidth_sweep(scheduled: bool = False) -> list[Condition]:
    """The conditions that vary only the PD servos' bandwidth (with fixed or scheduled gains)."""
    return [c for c in CONDITIONS if c.controller == "pd" and c.scheduled == scheduled and c.slowdown == 1.0
            and c.noise == 0.0 and c.delay == 0]


def scene(robot: str, seed: int):
    """The scenario and its joint (velocity, acceleration) limits."""
    from .. import scenarios

    if robot == "satellite-arm":
        satellite = scenarios.satellite_arm()
        return satellite, satellite.model.urdf_velocity_limits, np.array(PANDA_ACCELERATION)
    for n in ARM_JOINTS:
        if robot == f"free-floating-arm-{n}":
            return scenarios.free_floating_arm(n, seed=seed), np.full(n, 2.0), np.full(n, 10.0)
    raise ValueError(f"robot must be one of {ROBOTS}, got {robot!r}")


def _controller(condition: Condition):
    from ..execution import PDServo, Tracker

    servo = PDServo(bandwidth=condition.bandwidth, feedforward=condition.controller != "pd",
                    scheduled=condition.scheduled)
    return Tracker(servo=servo, base_gain=condition.base_gain) if condition.controller == "tracker" else servo


def run_task(robot: str, method: str, seed: int, conditions: Sequence[Condition] = CONDITIONS,
             time_limit: float = TIME_LIMIT) -> list[dict]:
    """Plan once, time the plan, execute it under every condition: one row per condition (one row with
    ``solved`` False if the plan failed)."""
    from ..planning import plan
    from ..execution import SimulationDiverged, simulate
    from ..poses import turned_angles
    from ..execution.timing import time_parametrize

    scenario, velocity, acceleration = scene(robot, seed)
    result = plan(scenario, seed=seed, time_limit=time_limit, attempts=1, **METHODS[method])
    base = {"robot": robot, "method": method, "seed": seed, "solved": bool(result.solved),
            "planning_time": result.planning_time}
    if not result.solved:
        return [base]
    robot_model = scenario.model
    try:
        trajectory = time_parametrize(result.path, velocity, acceleration, joint_names=robot_model.joint_names)
    except ValueError as error:  # a plan that cannot be timed is a finding, not the end of the study
        return [{**base, "timing_error": str(error)}]
    plan_rotation = float(np.linalg.norm(result.base_displacement[3:]))
    promised = turned_angles(robot_model.integrate_base(trajectory.q, max_step=MEASURING_STEP))
    rows = []
    for condition in conditions:
        # Limits divided by s and s^2 time the same path s times slower, uniformly.
        timed = trajectory if condition.slowdown == 1.0 else time_parametrize(
            result.path, velocity / condition.slowdown, acceleration / condition.slowdown**2,
            joint_names=robot_model.joint_names)
        start = time.perf_counter()
        row = {**base, "condition": condition.name, "controller": condition.controller,
               "bandwidth": condition.bandwidth, "slowdown": condition.slowdown, "noise": condition.noise,
               "delay": condition.delay, "base_gain": condition.base_gain, "duration": timed.duration,
               "plan_rotation": plan_rotation, "promised_rotation": float(promised[-1]),
               "promised_max_rotation": float(promised.max())}
        try:
            run = simulate(scenario, timed, _controller(condition), noise=condition.noise, delay=condition.delay,
                           settle=HOLD, rest=REST_SPEED, seed=seed)
        except SimulationDiverged:
            rows.append({**row, "diverged": True, **{m: math.nan for m in MEASURES}})
            continue
        rows.append({**row, "diverged": False, "final_rotation": run.final_rotation, "max_rotation": float(run.rotation.max()),
                     "final_displacement": run.final_displacement, "max_displacement": float(run.displacement.max()),
                     "tracking_error": run.tracking_error,
                     "final_joint_error": float(np.linalg.norm(run.q[-1] - run.reference[-1])),
                     "hold": float(run.t[-1] - timed.t[-1]),
                     "simulation_seconds": time.perf_counter() - start})
    return rows


def tumbled(row: dict) -> bool:
    """Whether an executed run turned the base more than :data:`TUMBLE_MARGIN` beyond the largest turn of
    the timed plan itself: the servos lost the path, where a run of a plan that swings the base (RRT's) may
    well turn far beyond where it ends. Angles are at most pi: a plan turning by more than pi - 1 rad itself
    cannot count."""
    return bool(row["max_rotation"] > row["promised_max_rotation"] + TUMBLE_MARGIN)


def _executed(row: dict) -> bool:
    """Whether the row is a run: of a solved plan that could be timed (else it has no condition)."""
    return bool(row["solved"]) and row.get("condition") is not None


def _task(args):
    return run_task(*args)


def run_study(out: Path, robots: Sequence[str] = ROBOTS, methods: Sequence[str] = tuple(METHODS),
              seeds: int = SEEDS, first_seed: int = 0, time_limit: float = TIME_LIMIT,
              conditions: Sequence[Condition] = CONDITIONS, workers: int = 2, command: str = "") -> list[dict]:
    """Every (robot, method, seed) task on ``workers`` processes, then the report (:func:`write_report`)."""
    tasks = [(r, m, s, tuple(conditions), time_limit) for r in robots for m in methods
             for s in range(first_seed, first_seed + seeds)]
    return _study.run_study(out, "execution", _task, tasks, workers, command, write_report)


def cells(rows: list[dict]) -> list[dict]:
    """Per (robot, method, condition): runs, and medians over them of the measures."""
    measures = (*(m for m in MEASURES if m != "simulation_seconds"), "promised_rotation", "promised_max_rotation",
                "plan_rotation", "duration")
    table = []
    rows = [r for r in rows if _executed(r)]
    keys = sorted({(r["robot"], r["method"], r["condition"]) for r in rows},
                  key=lambda k: (k[0], list(METHODS).index(k[1]), [c.name for c in CONDITIONS].index(k[2])
                                 if k[2] in [c.name for c in CONDITIONS] else 99))
    for robot, method, condition in keys:
        every = [r for r in rows if (r["robot"], r["method"], r["condition"]) == (robot, method,
                                                                                                  condition)]
        runs = [r for r in every if not r["diverged"]]
        ratios = [r["final_rotation"] / r["promised_rotation"] for r in runs if r["promised_rotation"] > 0]
        table.append({"robot": robot, "method": method, "condition": condition, "runs": len(runs),
                      "diverged": len(every) - len(runs), "tumbled": sum(tumbled(r) for r in runs),
                      **{f"median_{m}": float(np.median([r[m] for r in runs])) if runs else math.nan
                         for m in measures},
                      "median_ratio_to_promised": float(np.median(ratios)) if ratios else math.nan})
    return table


def findings(table: list[dict], robots: Sequence[str] = ()) -> dict:
    """The numbers the issue asks for, per robot: exact against RRT at the default, the bandwidth at which
    the exact plans' median final rotation falls to 1e-3 rad (and the lowest, from the default up, at which
    any of them diverged or tumbled), and the tracker under noise and delay; for every robot of the table or
    of ``robots`` (NaN where nothing ran)."""
    answer = {}
    for robot in sorted({c["robot"] for c in table} | set(robots)):
        cell = {(c["method"], c["condition"]): c for c in table if c["robot"] == robot}
        default = f"pd-{DEFAULT_BANDWIDTH:g}hz"
        exact, rrt = cell.get(("zpm-rrt", default)), cell.get(("rrt", default))
        reach: dict[str, float] = {}
        for scheduled in (False, True):
            sweep = sorted(((c.bandwidth, cell[("zpm-rrt", c.name)]) for c in bandwidth_sweep(scheduled)
                            if ("zpm-rrt", c.name) in cell), key=lambda point: point[0])
            reached = [(b, c) for b, c in sweep if c["median_final_rotation"] <= 1e-3]
            lowest, first = reached[0] if reached else (math.nan, None)
            # Servos softer than the default lose the path by lagging; stiffer ones, by instability.
            unstable = [b for b, c in sweep if b >= DEFAULT_BANDWIDTH and c["diverged"] + c["tumbled"] > 0]
            suffix = "_scheduled" if scheduled else ""
            reach |= {f"bandwidth_for_1e-3{suffix}": lowest,
                      f"unstable_from{suffix}": unstable[0] if unstable else math.nan,
                      f"diverged_at_1e-3{suffix}": first["diverged"] if first else 0,
                      f"tumbled_at_1e-3{suffix}": first["tumbled"] if first else 0,
                      f"runs_at_1e-3{suffix}": first["runs"] + first["diverged"] if first else 0}
        trackers = [cell[key] for key in cell if key[0] == "zpm-rrt" and key[1].startswith("tracker-noise-delay")]
        tracker = min(trackers, key=lambda c: c["median_final_rotation"], default=None)
        pd_noisy = cell.get(("zpm-rrt", "pd-noise-delay"))
        answer[robot] = {
            "exact_default": exact["median_final_rotation"] if exact else math.nan,
            "rrt_default": rrt["median_final_rotation"] if rrt else math.nan,
            "rrt_over_exact": (rrt["median_final_rotation"] / exact["median_final_rotation"]) if exact and rrt
            else math.nan,
            **reach,
            "tracker_noise_delay": tracker["median_final_rotation"] if tracker else math.nan,
            "tracker_condition": tracker["condition"] if tracker else "",
            "pd_noise_delay": pd_noisy["median_final_rotation"] if pd_noisy else math.nan,
        }
    return answer


def rewrite_report(out: Path) -> list[Path]:
    """The tables, findings and figure again from ``out/execution.csv``, keeping what ran (``execution.json``)."""
    meta = json.loads((Path(out) / "execution.json").read_text())
    meta.pop("findings", None)
    return write_report(Path(out), load_rows(Path(out) / "execution.csv"), meta)


def write_report(out: Path, rows: list[dict], meta: dict) -> list[Path]:
    """``execution.csv``, ``execution_cells.csv``, ``execution.json`` (what ran, and the findings),
    ``execution.md`` and the figure ``execution.png``."""
    table = cells(rows)
    answer = findings(table, [r["robot"] for r in rows])
    for robot in answer:
        plans = {(r["method"], r["seed"]): r["solved"] for r in rows if r["robot"] == robot}
        answer[robot]["solved"] = {m: f"{sum(v for (k, _), v in plans.items() if k == m)}/"
                                      f"{sum(1 for (k, _) in plans if k == m)}" for m in METHODS}
        answer[robot]["untimed"] = sorted({f"{r['method']} seed {r['seed']}" for r in rows
                                           if r["robot"] == robot and r.get("timing_error")})
    written = [write_csv(out / "execution.csv", rows), write_csv(out / "execution_cells.csv", table),
               write_text(out / "execution.json", json.dumps({**meta, "findings": answer}, indent=1))]
    written.append(write_text(out / "execution.md", markdown(table, answer, meta)))
    written += figure(rows, out / "execution")
    return written


def markdown(table: list[dict], answer: dict, meta: dict) -> str:
    lines = ["# Executing plans in MuJoCo", "",
             f"{describe(meta)} {meta.get('wall_seconds')} s.",
             "",
             "Each plan (one attempt) is timed by `zpm.time_parametrize` (TOPP-RA, time-optimal, tolerance "
             "1e-5 rad) and executed in MuJoCo by `zpm.simulate` (1 kHz control, four RK4 steps per period, "
             f"the goal held until every joint stays below {REST_SPEED:g} rad/s for {REST_WINDOW:g} s, {HOLD:g} s "
             "at most), under one condition at a time: PD servos of 0.2 to 50 Hz bandwidth "
             "(`pd-<f>hz`; the default is 10 Hz; gains fixed at the start shape, or scheduled on the inertia at the "
             "measured shape, `pd-scheduled-<f>hz`, 10 to 50 Hz), the time-optimal timing 2x and 5x slower (`pd-slow<s>`), "
             "1e-4 rad joint-sensor noise (`noise`) and a one-period delay (`delay`), computed-torque servos "
             "(`pd+ff`) and the base-feedback tracker on them (`tracker`, base gain `k<g>` per second). "
             "`satellite-arm`: the Panda on a 100 kg bus, URDF velocity limits, Franka's acceleration limits; "
             "`free-floating-arm-<n>`: n rods of 1/n m and 1 kg on a 10 kg base, 2 rad/s and 10 rad/s^2.",
             ""]
    for robot, found in answer.items():
        solved = ", ".join(f"{m} {k}" for m, k in found["solved"].items())
        untimed = f" Not timed (TOPP-RA's spline tolerance not met): {', '.join(found['untimed'])}." \
            if found.get("untimed") else ""
        lines += [f"## {robot}", "", f"Plans solved: {solved}.{untimed}", "",
                  f"- Default PD servos (10 Hz): exact {found['exact_default']:.2g} rad, RRT "
                  f"{found['rrt_default']:.2g} rad ({found['rrt_over_exact']:.3g}x).",
                  "- Lowest bandwidth at which the exact plans' median falls to 1e-3 rad: "
                  f"{_reach(found, '')} with fixed gains, {_reach(found, '_scheduled')} with scheduled gains.",
                  f"- Under 1e-4 rad noise and a one-period delay: PD {found['pd_noise_delay']:.2g} rad, "
                  f"tracker at its best gain ({found['tracker_condition']}) {found['tracker_noise_delay']:.2g} "
                  "rad.", "",
                  "| condition | method | runs | final rotation | largest rotation | final displacement | "
                  "tracking error | final joint error | held | final / promised |",
                  "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for condition in CONDITIONS:
            for method in METHODS:
                c = next((c for c in table if (c["robot"], c["method"], c["condition"]) == (robot, method,
                                                                                            condition.name)), None)
                if c is None:
                    continue
                lost = ", ".join(f"{c[k]} {k}" for k in ("diverged", "tumbled") if c[k])
                lines.append(f"| {condition.name} | {method} | {c['runs']}{f' ({lost})' if lost else ''} | "
                             f"{c['median_final_rotation']:.2g} | {c['median_max_rotation']:.2g} | "
                             f"{c['median_final_displacement']:.2g} | {c['median_tracking_error']:.2g} | "
                             f"{c['median_final_joint_error']:.2g} | {c['median_hold']:.2g} | "
                             f"{c['median_ratio_to_promised']:.3g} |")
        lines += ["", "Medians over the plans of each cell: rotation in rad, displacement in reach units, joint "
                  "errors in rad (largest along the run, and at its end); 'held': seconds the goal was held "
                  f"until the arm came to rest ({HOLD:g}: not at rest by then); 'promised' is the rotation zpm "
                  "integrates along the timed trajectory itself. Runs: those that did not diverge (MuJoCo's state "
                  f"turned NaN); of them, 'tumbled' turned the base more than {TUMBLE_MARGIN:g} rad beyond the "
                  "largest turn of the timed plan itself, and count in the medians.", ""]
    return "\n".join(lines)


def _reach(found: dict, suffix: str) -> str:
    bandwidth = found[f"bandwidth_for_1e-3{suffix}"]
    if math.isnan(bandwidth):
        return "none of the bandwidths swept"
    diverged, tumbled_there = found[f"diverged_at_1e-3{suffix}"], found[f"tumbled_at_1e-3{suffix}"]
    runs = found[f"runs_at_1e-3{suffix}"]
    lost = [f"{diverged} of {runs} diverged there"] if diverged else []
    lost += [f"{tumbled_there} of {runs} tumbled there"] if tumbled_there else []
    median = "the median of the runs that did not diverge: " if diverged else ""
    return f"{bandwidth:g} Hz" + (f" ({median}{'; '.join(lost)})" if lost else "")


def figure(rows: list[dict], stem: Path) -> list[Path]:
    """Final rotation against servo bandwidth, per robot and method (medians and every run; the exact plans
    with scheduled gains dashed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in rows if _executed(r)]
    robots = sorted({r["robot"] for r in rows})
    fig, axes = plt.subplots(1, max(1, len(robots)), figsize=(5.5 * max(1, len(robots)), 4), squeeze=False)
    lines = [(method, colour, bandwidth_sweep(), "-", method) for method, colour in zip(METHODS, ("C0", "C1", "C3"))]
    lines.append(("zpm-rrt", "C0", bandwidth_sweep(scheduled=True), "--", "zpm-rrt, scheduled gains"))
    for ax, robot in zip(axes[0], robots):
        for method, colour, sweep, style, label in lines:
            points = [(c.bandwidth, r["final_rotation"]) for c in sweep for r in rows
                      if not r["diverged"] and r["robot"] == robot and r["method"] == method and r["condition"] == c.name]
            if not points:
                continue
            b, value = np.array(points).T
            ax.scatter(b, np.maximum(value, 1e-12), s=6, color=colour, alpha=0.3, marker="o" if style == "-" else "x")
            medians = [np.median(value[b == x]) for x in sorted(set(b))]
            ax.plot(sorted(set(b)), np.maximum(medians, 1e-12), color=colour, ls=style, label=label)
        ax.set(xscale="log", yscale="log", xlabel="servo bandwidth (Hz)", ylabel="final base rotation (rad)",
               title=robot)
        ax.axhline(1e-3, color="grey", lw=0.5, ls="--")
        ax.legend()
    fig.tight_layout()
    written = []
    for suffix in (".png",):
        fig.savefig(stem.with_suffix(suffix), dpi=120)
        written.append(stem.with_suffix(suffix))
    plt.close(fig)
    return written
