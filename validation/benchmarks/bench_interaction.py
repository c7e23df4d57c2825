"""Benchmark of the time-domain interaction model (issue 8, seed section 5.3).

1 s of running at 100 km/h, time step 1/40 kHz (resolves 5 kHz), block-braked wheel
roughness at 25 kN, on one core: run (a) (Hertz fed with the quasi-statically
mattress-filtered roughness) is the baseline, run (b) (mattress evaluated at every
RK4 stage, i.e. four times per step) and the window law in the loop (c) are timed in
the same process; numba compilation is timed separately (first call).

Run: ``python -m validation.benchmarks.bench_interaction``.
"""

from __future__ import annotations

import time

__all__ = ["run", "cold_compile_seconds"]

_COLD = """
import time
import numpy as np
t = time.perf_counter()
from filters import Scene
from filters.interaction import InteractionOptions, simulate
x = np.arange(3000) * 2e-4
r = 1e-6 * np.cos(2 * np.pi * x / 0.03)
for c in ("hertz", "mattress", "window"):
    opts = InteractionOptions(contact=c, duration=0.005)
    simulate(Scene(load=25e3), x, r, speed=20.0, options=opts)
print(time.perf_counter() - t)
"""


def cold_compile_seconds() -> float:
    """Import + numba compilation of the three contact laws from an empty cache [s].

    Runs a tiny simulation in a fresh interpreter with ``NUMBA_CACHE_DIR`` pointing at an
    empty temporary folder, so nothing is loaded from the on-disk cache.
    """
    import os
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d)
        out = subprocess.run(
            [sys.executable, "-c", _COLD],
            cwd=root,
            env=env,
            check=True,
            capture_output=True,
            text=True,
        )
    return float(out.stdout.strip().splitlines()[-1])


def boussinesq_seconds_per_solve(*, positions: int = 6) -> float:
    """Wall time of one Boussinesq blocked-force solve at 25 kN (warm grid) [s].

    Times :func:`filters.boussinesq.blocked_force` over ``positions`` consecutive
    wheel-centre positions of the block-braked roughness (after one warm-up call that
    builds the grid and kernel), default resolution and window: the cost one force
    evaluation would have inside the time loop.
    """
    from filters import boussinesq
    from filters.interaction import case_profile
    from filters.scene import Scene

    c = case_profile("block_braked", duration=0.02)
    s = Scene(load=c.load)
    i0 = c.x.size // 2
    boussinesq.blocked_force(s, c.x, c.r, positions=c.x[i0 : i0 + 1])
    pos = c.x[i0 + 1 : i0 + 1 + 3 * positions : 3]
    t = time.perf_counter()
    boussinesq.blocked_force(s, c.x, c.r, positions=pos)
    return (time.perf_counter() - t) / pos.size


def run(
    *,
    duration: float = 1.0,
    sample_rate: float = 40e3,
    repeats: int = 3,
    cold: bool = True,
    boussinesq: bool = True,
) -> dict:
    """Time the interaction runs; return the numbers (wall times in s, ratios).

    Parameters
    ----------
    duration : float
        Simulated running time [s], > 0.
    sample_rate : float
        1 / dt [Hz].
    repeats : int
        Timed repetitions (best kept), >= 1.
    cold : bool
        Also time a cold compile in a fresh interpreter (:func:`cold_compile_seconds`).
    boussinesq : bool
        Also time Boussinesq solves and extrapolate the cost of Boussinesq in the loop
        (4 solves per RK4 step).

    Returns
    -------
    dict
        ``cold_compile_s`` (import + JIT from an empty cache, NaN if not run),
        ``compile_s`` (first-call overhead in this process: JIT or cache load), ``prefilter_s``
        (quasi-static mattress over the profile, part of run (a)), ``a_step_s``,
        ``a_total_s``, ``b_s``, ``c_s`` (best stepping wall times), ``b_over_a`` (stepping
        only), ``b_over_a_total`` (against (a) including its prefilter), ``real_time_b``
        (simulated s per wall s of run (b)), steps.
    """
    from filters import mattress
    from filters.interaction import InteractionOptions, case_profile, simulate
    from filters.scene import Scene

    c = case_profile("block_braked", duration=duration + 0.02)
    scene = Scene(load=c.load)
    opts = dict(sample_rate=sample_rate, duration=duration)
    t0 = time.perf_counter()
    small = case_profile("block_braked", duration=0.02)
    for contact in ("hertz", "mattress", "window"):
        tiny = InteractionOptions(contact=contact, duration=0.005)
        simulate(Scene(load=small.load), small.x, small.r, speed=small.speed, options=tiny)
    compile_s = time.perf_counter() - t0

    def best(fn):
        out = None
        for _ in range(repeats):
            res = fn()
            out = res if out is None or res[0] < out[0] else out
        return out

    def prefilter():
        t = time.perf_counter()
        mattress.equivalent_roughness(scene, c.x, c.r)
        return (time.perf_counter() - t,)

    pre = best(prefilter)[0]

    def sim(contact, **kw):
        options = InteractionOptions(contact=contact, **opts, **kw)
        return simulate(scene, c.x, c.r, speed=c.speed, options=options)

    def run_a():
        t = time.perf_counter()
        res = sim("hertz", prefilter="mattress")
        return (res.wall_time, time.perf_counter() - t, res)

    def run_b():
        res = sim("mattress")
        return (res.wall_time, res)

    def run_c():
        res = sim("window")
        return (res.wall_time, res)

    import os

    cpus = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {min(cpus)})  # one core
    try:
        a = best(run_a)
        b = best(run_b)
        cc = best(run_c)
        bq = boussinesq_seconds_per_solve() if boussinesq else float("nan")
    finally:
        os.sched_setaffinity(0, cpus)
    steps = b[1].time.size - 1
    return {
        "cold_compile_s": cold_compile_seconds() if cold else float("nan"),
        "duration_s": duration,
        "sample_rate_Hz": sample_rate,
        "steps": steps,
        "compile_s": compile_s,
        "prefilter_s": pre,
        "a_step_s": a[0],
        "a_total_s": a[1],
        "b_s": b[0],
        "c_s": cc[0],
        "b_over_a": b[0] / a[0],
        "b_over_a_total": b[0] / a[1],
        "real_time_b": duration / b[0],
        "boussinesq_solve_s": bq,
        "boussinesq_loop_estimate_s": 4 * steps * bq,
    }


if __name__ == "__main__":
    r = run()
    print(
        f"interaction benchmark: {r['duration_s']:g} s at 100 km/h, "
        f"dt = 1/{r['sample_rate_Hz']:g} s "
        f"({r['steps']} RK4 steps, 4 force evaluations each), one core"
    )
    print(f"  numba compile from an empty cache (import included): {r['cold_compile_s']:.2f} s")
    print(f"  first calls in this process (cache load): {r['compile_s']:.2f} s")
    print(
        f"  (a) Hertz, prefiltered: stepping {r['a_step_s']:.4f} s; with the quasi-static "
        f"mattress prefilter {r['a_total_s']:.4f} s (prefilter alone {r['prefilter_s']:.4f} s)"
    )
    print(f"  (b) mattress every step: {r['b_s']:.4f} s  -> {r['real_time_b']:.1f}x real time")
    print(f"  (c) window every step:   {r['c_s']:.4f} s")
    print(
        f"  Boussinesq in the loop (not run): {r['boussinesq_solve_s']:.3f} s per solve x 4 x "
        f"{r['steps']} steps = {r['boussinesq_loop_estimate_s'] / 3600:.1f} h per simulated s"
    )
    print(
        f"  ratio (b)/(a) stepping only: {r['b_over_a']:.2f}; (b)/(a incl. prefilter): "
        f"{r['b_over_a_total']:.2f}"
    )
