"""Reliability measurements for docs/reliability.md.

    .venv/bin/python bench/reliability.py [--soak 10000] [--out bench/results/reliability.json]

Time-limit overshoot (zpm.plan against its time_limit), Ctrl-C latency (a
SIGINT sent during planning until KeyboardInterrupt), thread scaling (plans
per second with 1 and 2 threads, and whether threads reproduce single-thread
paths), and a soak: many consecutive small plans in one process with the
resident memory sampled.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import textwrap
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

import zpm
from zpm.scenarios import emplacement, small
from zpm.experiments.provenance import provenance


def resident_kib() -> int:
    with open(f"/proc/{os.getpid()}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def time_limits() -> dict:
    scene = emplacement(3)
    rows = []
    # ZPM-RRT in its default exact mode: the limit must hold through connection attempts too.
    for planner, params in (("zpm-rrt", {}), ("rrt", {})):
        for limit in (0.01, 0.05, 0.2, 1.0):
            for seed in range(5):
                begin = time.monotonic()
                result = zpm.plan(scene, planner=planner, seed=seed, time_limit=limit, attempts=1, **params)
                elapsed = time.monotonic() - begin
                rows.append({"planner": planner, "limit": limit, "solved": result.solved,
                             "overshoot_s": elapsed - limit, "bound_s": 0.05 * limit + 0.02})
    timed_out = [r for r in rows if not r["solved"]]
    over = np.array([r["overshoot_s"] for r in timed_out])
    return {"runs": len(rows), "timed_out": len(timed_out), "overshoot_median_ms": float(np.median(over) * 1e3),
            "overshoot_max_ms": float(over.max() * 1e3),
            "within_bound": all(r["overshoot_s"] <= r["bound_s"] for r in rows)}


INTERRUPTED_PLANS = {
    "hop": 'zpm.plan(zpm.scenarios.emplacement(3), time_limit=30.0, attempts=1, connection="hop", alpha=0.01)',
    "exact": "zpm.plan(zpm.scenarios.swimmer_3d(8), time_limit=30.0, attempts=1)",
}
"""Plans that run to their 30 s limit: the hop within a tiny alpha never connects; exact mode, on the 3D
swimmer, keeps calling the connector (the dof-study solved none of these in 10 s)."""


def interrupt_latency(repeats: int = 5, connection: str = "hop") -> dict:
    script = textwrap.dedent(
        """
        import os, signal, threading, time, zpm
        signal.signal(signal.SIGINT, signal.default_int_handler)  # even if started with SIGINT ignored
        sent = []
        def fire():
            time.sleep(0.3)
            sent.append(time.monotonic())
            os.kill(os.getpid(), signal.SIGINT)
        threading.Thread(target=fire).start()
        try:
            PLAN
        except KeyboardInterrupt:
            print(time.monotonic() - sent[0])
        print(zpm.plan(zpm.scenarios.emplacement(3), seed=0).solved)
        """
    ).replace("PLAN", INTERRUPTED_PLANS[connection])
    latencies, usable = [], True
    for _ in range(repeats):
        out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60).stdout.split()
        latencies.append(float(out[0]))
        usable &= out[-1] == "True"
    return {"connection": connection, "repeats": repeats, "latency_median_ms": float(np.median(latencies) * 1e3),
            "latency_max_ms": float(max(latencies) * 1e3), "usable_after": usable}


def threads(plans: int = 40) -> dict:
    scene = emplacement(2)
    seeds = list(range(plans))
    begin = time.monotonic()
    alone = [zpm.plan(scene, seed=s).path for s in seeds]
    one = time.monotonic() - begin
    begin = time.monotonic()
    with ThreadPoolExecutor(max_workers=2) as pool:
        together = list(pool.map(lambda s: zpm.plan(scene, seed=s).path, seeds))
    two = time.monotonic() - begin
    same = all(np.array_equal(a, b) for a, b in zip(alone, together))
    return {"plans": plans, "one_thread_per_s": plans / one, "two_threads_per_s": plans / two,
            "speedup": one / two, "identical_paths": same, "cores": os.cpu_count()}


def soak(plans: int) -> dict:
    scene = small()
    samples = []
    begin = time.monotonic()
    for seed in range(plans):
        zpm.plan(scene, seed=seed, time_limit=2.0)
        if seed % max(1, plans // 50) == 0:
            samples.append((seed, resident_kib()))
    elapsed = time.monotonic() - begin
    warm = [kib for seed, kib in samples if seed >= plans // 10]
    return {"plans": plans, "seconds": elapsed, "rss_kib_after_warmup_first": warm[0], "rss_kib_last": warm[-1],
            "rss_kib_max": max(warm), "growth_after_warmup": (max(warm) - warm[0]) / warm[0], "samples": samples}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--soak", type=int, default=10_000, help="plans in the soak run (default 10000)")
    parser.add_argument("--out", default="bench/results/reliability.json")
    args = parser.parse_args()
    results = {**provenance(), "time_limits": time_limits(), "interrupt": interrupt_latency(),
               "interrupt_exact": interrupt_latency(connection="exact"), "threads": threads(),
               "soak": soak(args.soak)}
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(results, indent=1))
    print(json.dumps({k: {kk: vv for kk, vv in v.items() if kk != "samples"} if isinstance(v, dict) else v
                      for k, v in results.items()}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
