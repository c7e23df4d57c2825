"""Benchmark and studies of the finite-element reference (issue 4).

Each ``study_*`` function computes and returns its numbers (a list of dict rows);
``main`` prints them as tables with the baseline ratios. Run with

    .venv/bin/python -m validation.benchmarks.bench_fem [study ...]

Studies: hertz, load, mesh, block, penalty, cosine, dipped, condensed (condensed solver
against the SNES VI baseline in the same run, with the ratios), hertz_warm, costs4,
costs6, costs8 (condensed per-position costs; one per process for the peak memory),
pilots (the issue-13 levels at chosen Fig. 6 keys and dipped chunks, one process each;
about 1 h on one core) (default: all but pilots). ``bench_fem pilot CASE INDEX LEVEL``
runs one.
Times are wall and CPU seconds of this process; the machine is shared, so CPU
time is the better measure of cost.
"""

from __future__ import annotations

import functools
import sys
import time

import numpy as np

from filters import Scene

#: Target of the issue: mesh + set-up + solve of the smooth case [s].
TARGET_SECONDS = 10.0


def _timed(fn):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - t0, time.process_time() - c0


def _against_hertz(sc: Scene, **options) -> tuple[dict, object]:
    """Time ``fem.solve(sc, **options)`` (smooth surface); return the columns the Hertz
    studies share (DOFs, element size, force and semi-length errors, cost) and the result."""
    import fem

    res, wall, cpu = _timed(lambda: fem.solve(sc, **options))
    h = sc.hertz
    row = {
        "dofs": res.dofs,
        "h_mm": res.mesh.h_contact * 1e3,
        "force_err": res.force / h.load - 1.0,
        "a_err": res.patch.semi_length / h.semi_length - 1.0,
        "newton": res.solver.newton_iterations,
        "solves": res.solver.solves,
        "wall_s": wall,
        "cpu_s": cpu,
    }
    return row, res


def study_hertz(resolution: float = 6.0) -> list[dict]:
    """Smooth half-space at delta = 40 um: force and semi-length against Hertz, timed."""
    sc = Scene(approach=40e-6)
    row, res = _against_hertz(sc, resolution=resolution)
    extra = {"force_N": res.force, "hertz_N": sc.hertz.load, "a_mm": res.patch.semi_length * 1e3}
    return [
        {"case": "approach 40 um", **extra, **row, "ratio_to_10s": row["wall_s"] / TARGET_SECONDS}
    ]


def study_load(resolution: float = 6.0, load: float = 50e3) -> list[dict]:
    """Constant load 50 kN: contact semi-length against Hertz (5.307 mm)."""
    sc = Scene(load=load)
    row, res = _against_hertz(sc, mode="load", resolution=resolution)
    extra = {
        "force_N": res.force,
        "approach_um": res.approach * 1e6,
        "approach_err": res.approach / sc.hertz.approach - 1.0,
        "a_mm": res.patch.semi_length * 1e3,
    }
    return [{"case": f"load {load / 1e3:g} kN", **extra, **row}]


def study_mesh(resolutions=(3.0, 4.0, 6.0, 8.0), method: str = "active-set") -> list[dict]:
    """Observed-order mesh study against Hertz at delta = 40 um (quarter model)."""
    sc = Scene(approach=40e-6)
    rows = [
        {"resolution": n, **_against_hertz(sc, resolution=n, method=method)[0]} for n in resolutions
    ]
    hs = np.array([r["h_mm"] for r in rows])
    e = np.abs([r["force_err"] for r in rows])
    order = np.polyfit(np.log(hs), np.log(np.maximum(e, 1e-12)), 1)[0]
    for r in rows:
        r["observed_order"] = order
    return rows


def study_block(sizes=(5.0, 10.0, 20.0, 40.0), resolution: float = 4.0) -> list[dict]:
    """Block-size study: Boussinesq far field against a fixed far field."""
    sc = Scene(approach=40e-6)
    return [
        {
            "far_field": far,
            "block_size_a": size,
            **_against_hertz(sc, resolution=resolution, block_size=size, far_field=far)[0],
        }
        for far in ("boussinesq", "fixed")
        for size in sizes
    ]


def study_penalty(factors=(1e1, 1e2, 1e3, 1e4), resolution: float = 6.0) -> list[dict]:
    """Penalty study against Hertz and against the active-set solution on the same mesh."""
    sc = Scene(approach=40e-6)
    _, ref = _against_hertz(sc, resolution=resolution, method="active-set")
    rows = []
    for k in factors:
        row, res = _against_hertz(sc, resolution=resolution, method="penalty", penalty=k)
        rows.append({"penalty": k, "vs_active_set": res.force / ref.force - 1.0, **row})
    return rows


def cosine_profile(wavelength: float, amplitude: float, *, half_length: float = 0.06):
    """r = A cos(2 pi x / lambda) on a grid of lambda/64 [m]."""
    n = int(round(2 * half_length / (wavelength / 64)))
    x = np.linspace(-half_length, half_length, n + 1)
    return x, amplitude * np.cos(2 * np.pi * x / wavelength)


def study_cosine(
    amplitudes=(5e-6, 10e-6, 25e-6),
    resolutions=(6.0, 8.0),
    wavelengths=(15.92e-3, None),
    rough: bool = True,
) -> list[dict]:
    """Cosine ridges uniform in y at delta = 40 um from the mean plane, crest and trough.

    Active-set flat-gap forces on the two finest meshes; penalty and meshed-rough-surface
    forces on the coarser of them, each against the active-set flat-gap force on that mesh;
    the finest against the Boussinesq solver (resolution 32). ``wavelengths`` [m] (None:
    3a); the amplitudes [m] and resolutions (elements per a) as given; ``rough=False``
    skips the meshed-rough-surface solves.
    """
    import fem

    sc = Scene(approach=40e-6)
    a = sc.semi_length
    rows = []
    try:
        from filters import boussinesq
    except ImportError:
        boussinesq = None
    for lam in wavelengths:
        lam = 3 * a if lam is None else lam  # None: 3a
        for amp in amplitudes:
            x, r = cosine_profile(lam, amp)
            for where, xc in (("crest", 0.0), ("trough", lam / 2)):
                row = {"wavelength_mm": lam * 1e3, "amplitude_um": amp * 1e6, "wheel": where}
                forces = []
                for n in resolutions:
                    res, wall, cpu = _timed(
                        lambda n=n, x=x, r=r, xc=xc: fem.solve(sc, x, r, position=xc, resolution=n)
                    )
                    forces.append(res.force)
                    row[f"F_res{n:g}_N"] = res.force
                    row[f"cpu_res{n:g}_s"] = cpu
                    row["dofs"] = res.dofs
                if len(forces) >= 2:
                    row["mesh_diff"] = forces[-1] / forces[-2] - 1.0
                # penalty and meshed rough surface on the coarser mesh, against the
                # active-set flat-gap solution on that same mesh
                n0 = resolutions[0]
                pen = fem.solve(sc, x, r, position=xc, resolution=n0, method="penalty")
                row["penalty_vs_active"] = pen.force / forces[0] - 1.0
                if rough:
                    rs = fem.solve(sc, x, r, position=xc, resolution=n0, geometry="rough")
                    row["rough_vs_flat"] = rs.force / forces[0] - 1.0
                if boussinesq is not None:
                    try:
                        fb = boussinesq.blocked_force(sc, x, r, positions=[xc])[0]
                        row["fe_vs_boussinesq"] = forces[-1] / fb - 1.0
                    except Exception as exc:  # report, do not hide
                        row["fe_vs_boussinesq"] = f"error: {exc}"
                rows.append(row)
                print(row, file=sys.stderr, flush=True)
    return rows


def dipped_profile(*, height: float = 3e-3, half_length: float = 0.5, span: float = 0.1):
    """Dipped joint, seed Eq. (16): r = 2h|x|/l - h (x/l)^2 (|x| <= l), sampled at 0.1 mm."""
    x = np.linspace(-span, span, int(round(2 * span / 1e-4)) + 1)
    ax = np.minimum(np.abs(x), half_length)
    return x, 2 * height * ax / half_length - height * (ax / half_length) ** 2


def study_dipped(
    n_positions: int = 21,
    extent: float = 15e-3,
    resolution: float = 6.0,
    independent_every: int = 5,
    group_span: float = 1.0,
) -> list[dict]:
    """Equivalent roughness across the cusp at 50 kN in one sweep, against independent solves.

    The sweep builds one mesh per ``group_span`` contact semi-lengths of positions and
    warm-starts each position from the previous one (approach predicted, contact stiffness
    carried over).

    The independent solves (fresh mesh, set-up and cold start each, zone sized for one
    position) are run at every ``independent_every``-th position; their mean cost times
    the number of positions estimates the sum of independent solves.
    """
    import fem

    sc = Scene(load=50e3)
    x, r = dipped_profile()
    pos = np.linspace(-extent, extent, n_positions)
    sw, wall, cpu = _timed(
        lambda: fem.sweep(
            sc, x, r, positions=pos, mode="load", resolution=resolution, group_span=group_span
        )
    )
    q = sc.approach - sw.approach
    rows = [
        {
            "x_mm": p * 1e3,
            "r_um": float(np.interp(p, x, r)) * 1e6,
            "q_um": qq * 1e6,
            "force_N": res.force,
            "newton": res.solver.newton_iterations,
            "solves": res.solver.solves,
            "cpu_s": res.solver.cpu_time,
        }
        for p, qq, res in zip(pos, q, sw.results, strict=True)
    ]
    ind_wall, ind_cpu, ind_q = [], [], []
    for i in range(0, n_positions, independent_every):
        res, w, c = _timed(
            lambda i=i: fem.solve(sc, x, r, position=pos[i], mode="load", resolution=resolution)
        )
        ind_wall.append(w)
        ind_cpu.append(c)
        ind_q.append((i, sc.approach - res.approach))
    summary = {
        "positions": n_positions,
        "meshes": sw.meshes,
        "dofs": sw.dofs,
        "sweep_wall_s": wall,
        "sweep_cpu_s": cpu,
        "independent_wall_s_est": float(np.mean(ind_wall)) * n_positions,
        "independent_cpu_s_est": float(np.mean(ind_cpu)) * n_positions,
        "independent_solved": len(ind_wall),
        "max_q_diff_um": max(abs(q[i] - qi) for i, qi in ind_q) * 1e6,
    }
    summary["speedup_cpu"] = summary["independent_cpu_s_est"] / cpu
    rows.append(summary)
    return rows


def _cr10_point(f_nd: float = 1.04):
    """Scene and profile of the Fig. 6 point at curvature ratio 10 (validation/cases.py)."""
    from filters import analysis, roughness

    sc = Scene(wheel_radius=0.46, approach=40e-6)
    lam = 2 * sc.semi_length / f_nd
    amp = roughness.amplitude_for_curvature_ratio(
        wavelength=lam, curvature_ratio=10.0, wheel_radius=sc.wheel_radius
    )
    x, r = analysis.cosine_profile(sc, wavelength=lam, amplitude=amp)
    return sc, lam, x, r


#: The options of the Fig. 6 reference points (validation/cases.py).
FIG6_OPTIONS = {"smooth_offset": True, "load_rtol": 1e-7, "progress": False}


def study_condensed(resolution: float = 6.0, f_nd: float = 1.04) -> list[dict]:
    """Condensed solver against the SNES VI baseline, measured in the same run.

    One position of the Fig. 6 case at curvature ratio 10 (the crest at f_ND = 1.04, its
    options: smooth offset, load_rtol 1e-7): the whole cost of the position (mesh, set-up,
    smooth and rough solves) with each method on its own mesh, the same mesh for both; then
    the condensed crest and trough in one sweep (one translated quarter mesh), whose second
    position costs its rough solve only (the smooth solve is the crest's).
    """
    import fem

    sc, lam, x, r = _cr10_point(f_nd)
    rows, q = [], {}
    for method in ("active-set", "condensed"):
        sw, wall, cpu = _timed(
            lambda m=method: fem.sweep(
                sc, x, r, positions=[0.0], resolution=resolution, method=m, **FIG6_OPTIONS
            )
        )
        q[method] = sc.approach - sw.approach[0]
        res = [*sw.results, *sw.smooth]
        st = fem.statistics(method=method, resolution=resolution, **FIG6_OPTIONS)
        rows.append(
            {
                "case": f"CR 10 crest, f_ND {f_nd:g}",
                "method": method,
                "dofs": sw.dofs,
                "q_nm": q[method] * 1e9,
                "wall_s": wall,
                "cpu_s": cpu,
                "setup_s": sw.setup_time,
                "solves_s": sw.wall_time,
                "factorisations": st.get("factorisations", 0)
                + sum(z.solver.factorisations for z in res),
                "rhs_solves": st.get("rhs_solves", 0),
            }
        )
    vi, co = rows
    rows.append(
        {
            "case": "ratio (VI / condensed)",
            "wall_s": vi["wall_s"] / co["wall_s"],
            "cpu_s": vi["cpu_s"] / co["cpu_s"],
            "q_nm": (q["condensed"] - q["active-set"]) * 1e9,
        }
    )
    sw, wall, cpu = _timed(
        lambda: fem.sweep(sc, x, r, positions=[0.0, lam / 2], resolution=resolution, **FIG6_OPTIONS)
    )
    second = sw.results[1].solver
    rows.append(
        {
            "case": "condensed crest + trough, one mesh",
            "method": "condensed",
            "dofs": sw.dofs,
            "q_nm": (sc.approach - sw.approach[1]) * 1e9,
            "wall_s": wall,
            "cpu_s": cpu,
            "setup_s": sw.setup_time,
            "solves_s": sw.wall_time,
            "second_position_wall_s": second.wall_time,
            "second_position_cpu_s": second.cpu_time,
        }
    )
    return rows


def study_hertz_warm(resolutions=(5.0, 6.0)) -> list[dict]:
    """Smooth Hertz at delta = 40 um with the form cache warm (each solve run twice, the
    second timed): force error and wall time, condensed and the SNES VI baseline."""
    import fem

    sc = Scene(approach=40e-6)
    rows = []
    for n in resolutions:
        for method in ("active-set", "condensed"):
            fem.solve(sc, resolution=n, method=method)  # warm the form cache
            row, _ = _against_hertz(sc, resolution=n, method=method)
            rows.append({"resolution": n, "method": method, **row})
    return rows


def study_costs(resolution: float = 6.0) -> list[dict]:
    """Per-position cost of the condensed solver at one resolution (for sizing the reference
    generation): a Fig. 6 point at CR 10 (crest and trough, one translated quarter mesh,
    smooth offset) and a dipped-joint chunk at 50 kN (5 positions every a/4, one half mesh),
    with the factorisation statistics and the peak resident memory of this process."""
    import resource

    import fem
    from validation import cases

    sc, lam, x, r = _cr10_point()
    rows = []
    fem.statistics(resolution=resolution, **FIG6_OPTIONS)  # forget earlier runs
    sw, wall, cpu = _timed(
        lambda: fem.sweep(sc, x, r, positions=[0.0, lam / 2], resolution=resolution, **FIG6_OPTIONS)
    )
    st = fem.statistics(resolution=resolution, **FIG6_OPTIONS)
    rows.append(_cost_row("fig6 CR 10 f_ND 1.04 (crest + trough)", sw, wall, cpu, st))
    dip = Scene(wheel_radius=0.46, load=50e3)
    xd, rd, _ = cases.dipped_profile(dip)
    pos = cases.dipped_fem_positions(dip)[:5]
    opts = {"group_span": 1.0, "progress": False}
    fem.statistics(resolution=resolution, **opts)
    sw, wall, cpu = _timed(
        lambda: fem.sweep(dip, xd, rd, positions=pos, resolution=resolution, **opts)
    )
    st = fem.statistics(resolution=resolution, **opts)
    rows.append(_cost_row("dipped 50 kN, 5 positions", sw, wall, cpu, st))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    for row in rows:
        row["resolution"] = resolution
        row["peak_rss_mb"] = peak  # of the process so far: run one resolution per process
    return rows


def _cost_row(case: str, sw, wall: float, cpu: float, st: dict) -> dict:
    n = sw.positions.size
    return {
        "case": case,
        "positions": n,
        "dofs": sw.dofs,
        "zone_dofs": st.get("zone_dofs"),
        "wall_s": wall,
        "cpu_s": cpu,
        "wall_per_position_s": wall / n,
        "cpu_per_position_s": cpu / n,
        "setup_s": sw.setup_time,
        "factor_time_s": st.get("factor_time_s"),
        "factor_nnz": st.get("factor_nnz"),
        "factor_memory_mb": st.get("factor_memory_mb"),
        "factorisations": st.get("factorisations"),
        "rhs_solves": st.get("rhs_solves"),
    }


#: The issue-13 pilots, (case, key index, level) of the "full" finite-element coverage
#: (validation/cases.py): the CR 10 notch band (keys 30-33) at the three levels, the 5
#: band (keys 51-54) at fine and coarse, f_ND = 5.62 at CR 1 and 0.3, and two dipped-joint
#: chunks of 40 positions at 50 kN (key 0 on the flat beyond the joint, 20 across the cusp).
PILOTS: tuple[tuple[str, int, str], ...] = (
    *(("fig6_cr10", k, lv) for k in (30, 31, 32, 33) for lv in ("coarse", "fine", "finer")),
    *(("fig6_cr10", k, lv) for k in (51, 52, 53, 54) for lv in ("coarse", "fine")),
    *((c, 54, lv) for c in ("fig6_cr1", "fig6_cr0p3") for lv in ("coarse", "fine")),
    *(("dipped_50kN", k, lv) for k in (0, 20) for lv in ("coarse", "fine")),
)


def pilot_point(case: str, index: int, level: str) -> dict:
    """One key of ``case`` (by index) at a finite-element level, computed as the reference
    generator does (the case's FE options, then the level's): its row, wall and CPU time
    [s], peak resident memory [MB] and the factorisation statistics. Run it with
    ``CONTACT_FILTERS_FEM_COVERAGE=full`` for the issue-13 levels."""
    import resource

    import fem
    from validation import cases

    c = cases.CASES[case]
    key = c.keys[index]
    options = {**c.model_options.get("fem", {}), **cases.level_options(case, "fem", level)}
    options["progress"] = False
    fem.statistics(**options)  # forget earlier runs
    row, wall, cpu = _timed(lambda: c.compute("fem", options, key))
    st = fem.statistics(**options)
    return {
        "case": case,
        "key": key,
        "level": level,
        "coverage": cases.FEM_COVERAGE,
        "wall_s": wall,
        "cpu_s": cpu,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        **{k: st.get(k) for k in ("dofs", "zone_dofs", "factor_time_s", "factor_memory_mb")},
        "row": row,
    }


def study_pilots(points=PILOTS) -> list[dict]:
    """The pilots, each in its own process (its peak memory; one core: BLAS and OpenMP
    threads at 1) with the full coverage: H (Fig. 6) or the largest |q| difference to the
    Boussinesq fine reference (dipped), cost and memory per point."""
    import json
    import os
    import subprocess

    env = {
        **os.environ,
        "CONTACT_FILTERS_FEM_COVERAGE": "full",
        **dict.fromkeys(("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"), "1"),
    }
    rows = []
    for case, index, level in points:
        cmd = [sys.executable, "-m", "validation.benchmarks.bench_fem", "pilot", case]
        run = subprocess.run(
            [*cmd, str(index), level], env=env, capture_output=True, text=True, check=True
        )
        out = json.loads(run.stdout.strip().splitlines()[-1])
        row = out.pop("row")
        if "H" in row:
            out["H"] = row["H"]
        else:
            from validation import cases

            bq, _ = cases.load(case, "boussinesq", "fine")
            i0 = cases.DIPPED_CHUNK * index
            ref = bq["q_m"][i0 : i0 + len(row["q_m"])]
            out["max_dq_boussinesq_um"] = 1e6 * float(np.max(np.abs(np.array(row["q_m"]) - ref)))
        rows.append(out)
    return rows


STUDIES = {
    "hertz": study_hertz,
    "load": study_load,
    "mesh": study_mesh,
    "block": study_block,
    "penalty": study_penalty,
    "cosine": study_cosine,
    "dipped": study_dipped,
    "condensed": study_condensed,
    "hertz_warm": study_hertz_warm,
    "costs4": functools.partial(study_costs, 4.0),
    "costs6": functools.partial(study_costs, 6.0),
    "costs8": functools.partial(study_costs, 8.0),
    "pilots": study_pilots,
}


def _fmt(v):
    if isinstance(v, float):
        if v != 0 and (abs(v) < 1e-2 or abs(v) >= 1e5):
            return f"{v:.4e}"
        return f"{v:.4f}"
    return str(v)


def print_table(name: str, rows: list[dict]) -> None:
    print(f"\n## {name}")
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    print("| " + " | ".join(keys) + " |")
    print("|" + "---|" * len(keys))
    for r in rows:
        print("| " + " | ".join(_fmt(r.get(k, "")) for k in keys) + " |")
    sys.stdout.flush()


def main(names: list[str] | None = None) -> dict:
    """Run the named studies (default all), print their tables, return the rows."""
    names = [n for n in STUDIES if n != "pilots"] if not names else names
    out = {}
    for name in names:
        rows, wall, cpu = _timed(STUDIES[name])
        out[name] = rows
        print_table(name, rows)
        print(f"(study {name}: wall {wall:.1f} s, cpu {cpu:.1f} s)")
    if "hertz" in out:
        r = out["hertz"][0]
        print(
            f"\nhertz: wall {r['wall_s']:.2f} s = {r['ratio_to_10s']:.2f} x the 10 s target "
            f"(cpu {r['cpu_s']:.2f} s); force error {r['force_err'] * 100:.4f} %, "
            f"a error {r['a_err'] * 100:.4f} %"
        )
    if "condensed" in out:
        ratio, two = out["condensed"][2], out["condensed"][3]
        print(
            f"\ncondensed vs SNES VI per position: {ratio['wall_s']:.2f}x wall, "
            f"{ratio['cpu_s']:.2f}x cpu (target >= 5x); q difference {ratio['q_nm']:.2e} nm "
            f"(target <= 1e-3 nm); second position on the same mesh "
            f"{two['second_position_wall_s']:.3f} s wall (target <= 1 s)"
        )
    return out


if __name__ == "__main__":
    if sys.argv[1:2] == ["pilot"]:  # one pilot point (study_pilots runs each this way)
        import json

        case, index, level = sys.argv[2], int(sys.argv[3]), sys.argv[4]
        print(json.dumps(pilot_point(case, index, level), default=float))
    else:
        main(sys.argv[1:])
