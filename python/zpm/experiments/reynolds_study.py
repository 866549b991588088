"""The Reynolds study: how far from the Stokes limit do zero-perturbation swimming plans keep the base still?

The paper's first open question ("How viable are pfaffian constraint
approximations for systems that do not exist exactly in high or low Reynolds
domains?"), measured in MuJoCo. zpm plans the 13-link swimmer with the
viscous model, exact where inertia vanishes. Here its plans (ZPM-RRT
exact and hop, RRT; emplacement 1-3 and the obstacle-free scene) are timed
(:func:`zpm.time_parametrize`, joints at most :data:`JOINT_RATE` rad/s) and
executed by computed-torque servos on links that have mass, in the fluid's
resistive-force drag (:class:`zpm.Fluid`), over Reynolds-like numbers
:data:`REYNOLDS` (:meth:`zpm.Fluid.reynolds`: ``m U / (c l)``, a link's
velocity relaxation time over the time a joint takes to turn a radian);
exact plans also with the base-feedback :class:`zpm.Tracker`. ``zpm
reynolds`` writes ``reynolds.csv`` (every run), ``reynolds_cells.csv``,
``reynolds.json``, ``reynolds.md`` and ``reynolds.png``.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Sequence

import numpy as np

from ..manifold.robot import MEASURING_STEP
from .provenance import describe
from .._io import write_text
from . import _study
from ._study import load_rows
from .paper import METHODS
from .results import write_csv

SCENES = ("emplacement-1", "emplacement-2", "emplacement-3", "obstacle-free")
REYNOLDS = (1e-2, 1e-1, 1.0, 10.0)
SEEDS = 10
TIME_LIMIT = 10.0
JOINT_RATE = 2.0
JOINT_ACCELERATION = 8.0
"""The grid (scenes, Reynolds-like numbers, plans per scene and method, seconds per plan, one attempt) and the
timing's limits (rad/s, rad/s^2 per joint)."""

DRIFT = 1e-3
"""The drift (body lengths) the study locates: where the executed exact plans first exceed it."""


def scene(name: str):
    from .. import scenarios

    if name not in SCENES:
        raise ValueError(f"scene must be one of {SCENES}, got {name!r}")
    return scenarios.by_name(name)


def run_task(name: str, method: str, seed: int, reynolds: Sequence[float] = REYNOLDS,
             time_limit: float = TIME_LIMIT) -> list[dict]:
    """Plan once; execute at every Reynolds number (exact plans also with the tracker): a row per run."""
    from ..planning import plan
    from ..execution import Fluid, PDServo, SimulationDiverged, Tracker, simulate
    from ..execution.timing import time_parametrize

    scenario = scene(name)
    chain = scenario.model
    result = plan(scenario, seed=seed, time_limit=time_limit, attempts=1, **METHODS[method])
    base = {"scene": name, "method": method, "seed": seed, "solved": bool(result.solved),
            "planning_time": result.planning_time}
    if not result.solved:
        return [base]
    servo = PDServo(feedforward=True)
    controllers: dict[str, "PDServo | Tracker"] = {"servo": servo, "tracker": Tracker(servo=servo)} if method == "zpm-rrt" else {"servo": servo}
    rows = []
    for number in reynolds:
        fluid = Fluid.at_reynolds(chain, number, JOINT_RATE)
        relaxation = fluid.relaxation_time(chain)
        rate = max(1000.0, 1.0 / relaxation)
        substeps = 1 if rate * relaxation >= 2.0 else 2  # RK4 steps of at most half the relaxation time
        trajectory = time_parametrize(result.path, JOINT_RATE, JOINT_ACCELERATION, rate=rate)
        planned = chain.integrate_base(trajectory.q, max_step=MEASURING_STEP)[-1]
        for label, controller in controllers.items():
            row = {**base, "reynolds": number, "link_mass": fluid.link_mass, "controller": label,
                   "rate": rate, "duration": trajectory.duration,
                   "planned_displacement": float(np.hypot(*planned[:2])), "planned_rotation": abs(float(planned[2]))}
            start = time.perf_counter()
            try:
                run = simulate(scenario, trajectory, controller, fluid=fluid, substeps=substeps)
            except SimulationDiverged:
                rows.append({**row, "diverged": True})
                continue
            kinematic = chain.integrate_base(run.q, max_step=MEASURING_STEP)[-1]
            rows.append({**row, "diverged": False,
                         "final_displacement": run.final_displacement, "max_displacement": float(run.displacement.max()),
                         "final_rotation": run.final_rotation, "max_rotation": float(run.rotation.max()),
                         "kinematic_displacement": float(np.hypot(*kinematic[:2])),
                         "tracking_error": run.tracking_error, "simulation_seconds": time.perf_counter() - start})
    return rows


def _task(args):
    return run_task(*args)


def run_study(out: Path, scenes: Sequence[str] = SCENES, methods: Sequence[str] = tuple(METHODS),
              seeds: int = SEEDS, first_seed: int = 0, reynolds: Sequence[float] = REYNOLDS,
              time_limit: float = TIME_LIMIT, workers: int = 2, command: str = "") -> list[dict]:
    """Every (scene, method, seed) task on ``workers`` processes, then the report (:func:`write_report`)."""
    for name in scenes:
        scene(name)
    tasks = [(s, m, k, tuple(reynolds), time_limit) for s in scenes for m in methods
             for k in range(first_seed, first_seed + seeds)]
    return _study.run_study(out, "reynolds", _task, tasks, workers, command, write_report)


MEASURES = ("final_displacement", "max_displacement", "final_rotation", "max_rotation", "kinematic_displacement",
            "planned_displacement", "tracking_error", "duration")


def cells(rows: list[dict]) -> list[dict]:
    """Per (method, controller, Reynolds number), over every scene: runs, diverged runs, medians."""
    keys = sorted({(r["method"], r["controller"], r["reynolds"]) for r in rows if r["solved"]},
                  key=lambda k: (list(METHODS).index(k[0]), k[1], k[2]))
    table = []
    for method, controller, number in keys:
        every = [r for r in rows if r["solved"] and (r["method"], r["controller"], r["reynolds"]) ==
                 (method, controller, number)]
        runs = [r for r in every if not r["diverged"]]
        table.append({"method": method, "controller": controller, "reynolds": number, "runs": len(runs),
                      "diverged": len(every) - len(runs),
                      **{f"median_{m}": float(np.median([r[m] for r in runs])) if runs else math.nan
                         for m in MEASURES}})
    return table


def findings(table: list[dict]) -> dict:
    """Where the exact plans' median final drift first exceeds :data:`DRIFT`, with servos alone and with the
    tracker: the lowest Reynolds number above it, and the highest below it."""
    answer = {}
    for controller in ("servo", "tracker"):
        points = sorted((c["reynolds"], c["median_final_displacement"]) for c in table
                        if c["method"] == "zpm-rrt" and c["controller"] == controller)
        above = [number for number, drift in points if drift > DRIFT]
        below = [number for number, drift in points if drift <= DRIFT and (not above or number < min(above))]
        answer[controller] = {"first_above": min(above) if above else math.nan,
                              "last_below": max(below) if below else math.nan}
    return answer


def write_report(out: Path, rows: list[dict], meta: dict) -> list[Path]:
    """``reynolds.csv``, ``reynolds_cells.csv``, ``reynolds.json`` (what ran, and the findings), ``reynolds.md``
    and the figure ``reynolds.png``."""
    table = cells(rows)
    answer = findings(table)
    written = [write_csv(out / "reynolds.csv", rows), write_csv(out / "reynolds_cells.csv", table),
               write_text(out / "reynolds.json", json.dumps({**meta, "findings": answer}, indent=1))]
    written.append(write_text(out / "reynolds.md", markdown(table, answer, meta, rows)))
    written += figure(table, out / "reynolds.png")
    return written


def rewrite_report(out: Path) -> list[Path]:
    """The tables, findings and figure again from ``out/reynolds.csv``, keeping what ran (``reynolds.json``)."""
    meta = json.loads((Path(out) / "reynolds.json").read_text())
    meta.pop("findings", None)
    return write_report(Path(out), load_rows(Path(out) / "reynolds.csv"), meta)


def markdown(table: list[dict], answer: dict, meta: dict, rows: list[dict]) -> str:
    plans = {(r["scene"], r["method"], r["seed"]): r["solved"] for r in rows}
    solved = ", ".join(f"{m} {sum(v for (_, k, _), v in plans.items() if k == m)}/"
                       f"{sum(1 for (_, k, _) in plans if k == m)}" for m in METHODS)

    def number(value: float) -> str:
        return "none" if math.isnan(value) else f"{value:g}"

    lines = ["# Swimming plans at intermediate Reynolds numbers, in MuJoCo", "",
             f"{describe(meta)} {meta.get('wall_seconds')} s.", "",
             f"The 13-link swimmer's plans (scenes {', '.join(sorted({r['scene'] for r in rows}))}; one attempt "
             f"each; solved: {solved}) timed at {JOINT_RATE:g} rad/s and {JOINT_ACCELERATION:g} rad/s^2 per joint "
             "and executed in MuJoCo by computed-torque servos (10 Hz) on links of mass m in resistive-force drag "
             "(c per unit length along a link, 10 c across), at Reynolds-like numbers Re = m U / (c l) "
             f"(U = {JOINT_RATE:g} rad/s the joints' top rate, l the link length); exact plans also with the "
             "base-feedback tracker (base gain 5/s). Displacement in body lengths, rotation in rad, medians over "
             "every scene's plans; 'kinematic' is zpm's viscous model integrated along the executed joint "
             "path (what the base would do without inertia), 'planned' along the timed plan.", "",
             f"- Exact plans, servos alone: the median final drift first exceeds {DRIFT:g} body lengths at Re = "
             f"{number(answer['servo']['first_above'])} (last below: {number(answer['servo']['last_below'])}).",
             f"- With the tracker: first above at Re = {number(answer['tracker']['first_above'])} (last below: "
             f"{number(answer['tracker']['last_below'])}).", "",
             "| method | controller | Re | runs | final displacement | largest displacement | final rotation | "
             "largest rotation | kinematic | planned | tracking error |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for c in table:
        diverged = f" ({c['diverged']} diverged)" if c["diverged"] else ""
        lines.append(f"| {c['method']} | {c['controller']} | {c['reynolds']:g} | {c['runs']}{diverged} | "
                     f"{c['median_final_displacement']:.2g} | {c['median_max_displacement']:.2g} | "
                     f"{c['median_final_rotation']:.2g} | {c['median_max_rotation']:.2g} | "
                     f"{c['median_kinematic_displacement']:.2g} | {c['median_planned_displacement']:.2g} | "
                     f"{c['median_tracking_error']:.2g} |")
    return "\n".join(lines) + "\n"


def figure(table: list[dict], path: Path) -> list[Path]:
    """Median final base drift against the Reynolds-like number, per method (and the tracker)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for (method, controller), colour in zip([("zpm-rrt", "servo"), ("zpm-rrt", "tracker"), ("zpm-rrt-hop", "servo"),
                                             ("rrt", "servo")], ("C0", "C2", "C1", "C3")):
        cells_ = [c for c in table if (c["method"], c["controller"]) == (method, controller) and c["runs"]]
        if not cells_:
            continue
        x = [c["reynolds"] for c in cells_]
        label = method + (" + tracker" if controller == "tracker" else "")
        for ax, measure in zip(axes, ("median_final_displacement", "median_final_rotation")):
            ax.plot(x, np.maximum([c[measure] for c in cells_], 1e-12), "o-", color=colour, label=label)
    for ax, name in zip(axes, ("final base displacement (body lengths)", "final base rotation (rad)")):
        ax.set(xscale="log", yscale="log", xlabel="Reynolds-like number m U / (c l)", ylabel=name)
        ax.axhline(DRIFT, color="grey", lw=0.5, ls="--")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return [path]
