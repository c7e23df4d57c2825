"""The elastic line as the time-domain contact law (filters/_elastic_line_law.py).

The law continues each force evaluation from the previous one (linear predictor,
simplified Newton corrections on a kept factorisation, cached coefficients) and is
checked to ``force_tol`` P0. These tests hold it against independent solutions: the
exact imposed-approach solve of the same strips from a cold start
(:func:`filters._elastic_line_kernels.force_at` with no previous state: the Newton
solver with line search and active-set updates, to 1e-8 delta0) at every force
evaluation of short interaction runs of the seed's Fig. 9 scenes, and the Hertz law on a
smooth rail.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest
from numba import njit

from filters import Scene, elastic_line
from filters import _elastic_line_kernels as kernels
from filters import _elastic_line_law as law_kernels
from filters._time_domain import LAW_SIGNATURE, TimeDomainLaw
from filters.errors import ConvergenceError
from filters.interaction import InteractionOptions, case_profile

simulate_module = importlib.import_module("filters.interaction.simulate")


@njit(LAW_SIGNATURE)
def _recording(xc, delta, grid, params, work):
    """The elastic line law on grid[:nr] with params[2:] (params[:2] = capacity, nr),
    logging (x_c, delta, F, flag) of every evaluation and the law's counters in the rest
    of ``grid``: [count, capacity x 4 entries, the first 32 floats of work]."""
    cap = int(params[0])
    nr = int(params[1])
    f, flag = law_kernels.elastic_line_force(xc, delta, grid[:nr], params[2:], work)
    log = grid[nr:]
    m = int(log[0])
    if m < cap:
        log[1 + 4 * m] = xc
        log[2 + 4 * m] = delta
        log[3 + 4 * m] = f
        log[4 + 4 * m] = flag
        log[0] = m + 1
    log[1 + 4 * cap : 1 + 4 * cap + 32] = work[:32]
    return f, flag


def _run_logged(monkeypatch, case: str, steps: int):
    """An interaction run of ``case`` (its speed and load) with the elastic line law in
    the loop, 40 kHz, ``steps`` steps; returns (scene, log rows (x_c, delta, F, flag) of
    every evaluation, the law, the result, the law's counters)."""
    c = case_profile(case, duration=steps / 40e3 + 0.02)
    scene = Scene(load=c.load)
    cap = 4 * steps + 1000  # the static bisection's evaluations come first
    box = {}
    original = simulate_module.contact_law

    def logged(*args, **kwargs):
        law = original(*args, **kwargs)
        nr = law.grid.size
        grid = np.concatenate([law.grid, np.zeros(1 + 4 * cap + 32)])
        box["law"], box["grid"], box["nr"] = law, grid, nr
        return TimeDomainLaw(
            name=law.name,
            kernel=_recording,
            grid=grid,
            params=np.concatenate([[float(cap), float(nr)], law.params]),
            grid_start=law.grid_start,
            dx=law.dx,
            work_size=law.work_size,
            input_position=law.input_position,
            input_roughness=law.input_roughness,
        )

    monkeypatch.setattr(simulate_module, "contact_law", logged)
    opts = InteractionOptions(contact="elastic_line", duration=steps / 40e3)
    res = simulate_module.simulate(scene, c.x, c.r, speed=c.speed, options=opts)
    log = box["grid"][box["nr"] :]
    m = int(log[0])
    counts = law_kernels.counters(log[1 + 4 * cap :])
    return scene, log[1 : 1 + 4 * m].reshape(m, 4).copy(), box["law"], res, counts


def _exact(scene, law, xc, delta):
    """Force [N] and flags of the exact imposed-approach solve of the law's strips from a
    cold start (no previous state)."""
    par = elastic_line.parameters(scene)
    n = int(law.params[law_kernels.P_N])
    w = np.zeros(n)
    kap = np.full(n, par.kappa)
    return kernels.force_at(
        law.grid,
        law.dx,
        xc,
        delta,
        int(law.params[law_kernels.P_J]),
        w,
        kap,
        elastic_line._geometry(scene, par),
        *elastic_line._kernel_tables(),
        1e-8,
        60,
        kernels.workspace(n),
    )


@pytest.mark.parametrize(("case", "steps"), [("block_braked", 600), ("corrugated", 600)])
def test_every_force_evaluation_is_the_exact_solve(monkeypatch, case, steps):
    """Every force the law returns in an interaction run (seed Fig. 9a: block-braked wheel
    roughness at 100 km/h; Fig. 9b: corrugated rail at 140 km/h; 25 kN, 40 kHz, four
    evaluations per RK4 step, the contact in three to seven patches) shall be the exact
    imposed-approach solve at the same (x_c, delta) within the law's check, force_tol P0
    = 1e-5 P0 (the exact solve's own error, 1e-8 delta0 in the residual, is about 1e-8
    P0). The run shall exercise the fall-backs and active-set changes it is meant for."""
    scene, log, law, res, counts = _run_logged(monkeypatch, case, steps)
    # the static bisection's evaluations, then four stages per step and the last record
    run = log[-(4 * steps + 1) :]
    assert 4 * steps + 1 < log.shape[0] < 4 * steps + 1000
    assert np.all(log[:, 3] == 0)
    exact = np.array([_exact(scene, law, xc, d) for xc, d, _, _ in log])
    assert np.all(exact[:, 1].astype(int) & (kernels.FLAG_CAP | kernels.FLAG_STALL) == 0)
    err = np.abs(log[:, 2] - exact[:, 0]) / scene.load
    assert err.max() <= elastic_line.DEFAULT_FORCE_TOL, (err.max(), int(np.argmax(err)))
    # the logged forces are the run's (the first stage of each step is stored)
    assert np.array_equal(res.contact_force, run[::4, 2])
    assert counts["evaluations"] == run.shape[0] and counts["failures"] == 0
    assert counts["active-set changes"] > 0 and counts["exact solves"] > 0


def test_smooth_rail_is_the_hertz_law():
    """On a smooth rail the law shall give the Hertz load-approach law F = P0 (delta /
    delta0)^(3/2) (Johnson 1985, Eq. 4.23) at any approach, evaluated one after the other
    (each continues from the previous state, jumps of up to 2.1 delta0), within the
    discretisation error 0.04 / N_a^2 of the module (N_a = (N + 1/2) a / a0 - 1/2 strips
    per actual semi-length, a / a0 = (delta / delta0)^(1/2)); F = 0 at delta <= 0."""
    s = Scene(load=25e3)
    a = s.semi_length
    x = np.arange(4000) * a / 20
    law = elastic_line.time_domain_law(s, x, np.zeros(x.size), half_window=4 * a)
    work = np.zeros(law.work_size)
    xc = 2000 * a / 20
    for k in (1.0, 0.3, 0.5, 0.8, 1.3, 2.0, 2.5, 1.0, 0.4, -0.1, 0.9, 1.0 + 1e-6):
        f = law.force(xc, k * s.approach, work)
        if k <= 0:
            assert f == 0.0
            continue
        n_a = (elastic_line.DEFAULT_RESOLUTION + 0.5) * math.sqrt(k) - 0.5
        assert abs(f / (s.load * k**1.5) - 1) < 0.04 / n_a**2, k
    assert law_kernels.counters(work)["failures"] == 0


def test_interaction_on_a_smooth_rail_keeps_the_static_load():
    """`contact-filters interaction --contact elastic_line` runs the law: on a smooth rail
    the static approach carries P0 and nothing moves: F = P0 within the law's check
    force_tol P0 (the static approach is found on the law, the run starts from an exact
    solve)."""
    x = np.arange(3000) * 2e-4
    opts = InteractionOptions(contact="elastic_line", duration=0.005)
    res = simulate_module.simulate(Scene(load=25e3), x, np.zeros(x.size), speed=27.8, options=opts)
    assert np.allclose(res.contact_force, 25e3, rtol=elastic_line.DEFAULT_FORCE_TOL, atol=0)
    assert res.contact == "elastic_line"


@njit(LAW_SIGNATURE)
def _failing(xc, delta, grid, params, work):
    return params[0], 2


def test_a_law_that_finds_no_solution_stops_the_run(monkeypatch):
    """A law that flags bit 2 (no solution) shall raise ConvergenceError naming it, not
    return its number."""
    x = np.arange(3000) * 2e-4
    r = np.zeros(x.size)
    s = Scene(load=25e3)

    def bad(*args, **kwargs):
        return TimeDomainLaw(
            name="bad",
            kernel=_failing,
            grid=r,
            params=np.array([s.load]),
            grid_start=0.0,
            dx=2e-4,
            work_size=1,
            input_position=x,
            input_roughness=r,
        )

    monkeypatch.setattr(simulate_module, "contact_law", bad)
    monkeypatch.setattr(simulate_module, "_initial_approach", lambda *a: s.approach)
    with pytest.raises(ConvergenceError, match="found no solution"):
        simulate_module.simulate(
            s, x, r, speed=20.0, options=InteractionOptions(contact="mattress", duration=0.002)
        )


def test_bad_options_are_named():
    s = Scene(load=25e3)
    x = np.arange(3000) * 2e-4
    with pytest.raises(ValueError, match="half_window"):
        elastic_line.time_domain_law(s, x, np.zeros(x.size), half_window=s.semi_length)
    with pytest.raises(ValueError, match="force_tol"):
        elastic_line.time_domain_law(
            s, x, np.zeros(x.size), half_window=4 * s.semi_length, force_tol=0.1
        )
