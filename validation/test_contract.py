"""The contract every registered contact model keeps (filters.models), over every model.

``validation`` imports ``fem``, so the finite-element model is registered here and runs
with the others, on a coarse mesh (resolution 2: two elements per contact semi-length,
chosen to keep its share of this file under half a minute; marked ``fem``).

Scene: circular contact, R = 0.46 m, P0 = 50 kN (a = 5.31 mm, delta0 = 61.2 um,
K = 1.22e9 N/m); profile sampled at dx = a/20 (40 samples per 2a) over +-32 a.

Tolerances per model, with their reasons, are in :data:`CONTRACT`: a model registered
without an entry there fails the tests until its contract numbers are written down.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import math
from dataclasses import dataclass

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters import Scene, models

SCENE = Scene(wheel_radius=0.46, load=50e3)
A = SCENE.semi_length
D0 = SCENE.approach
P0 = SCENE.load
K = SCENE.stiffness
DX = A / 20
X = np.arange(-640, 641) * DX
#: Wheel positions of the smooth and lifted rails (two samples, 2a apart).
POSITIONS = np.array([0.0, 2 * A])
#: Long-wavelength cosine of the sign test: lambda = 40 a (f_ND = 0.05), A_c = 5 um.
WAVELENGTH, AMPLITUDE = 40 * A, 5e-6


@dataclass(frozen=True)
class Contract:
    """A model's contract numbers (each tolerance with its reason in the table below).

    smooth_q : float
        |q| [in delta0] allowed on a smooth rail at constant load.
    smooth_f : float
        |F(delta0)/P0 - 1| allowed on a smooth rail.
    lift : float
        Uniform lift h of the rail [in delta0] for the lift tests.
    slope : float
        Expected (F(h) - F(0)) / (K h): 1 for a model that keeps the Hertz stiffness K.
    slope_rtol : float
        Relative tolerance on it.
    options : dict
        Keyword options of the contract runs.
    shift : float
        |q| [in delta0] and |F| [in P0] change allowed when roughness and positions move
        together by whole samples (rounding, 1e-12, for a model on the sample grid).
    """

    smooth_q: float
    smooth_f: float
    lift: float
    slope: float
    slope_rtol: float
    options: dict = dataclasses.field(default_factory=dict)
    shift: float = 1e-12


#: Contract numbers per registered model (loss of contact is one behaviour for all of
#: them, filters.models: exactly 0 N; tested below without a per-model entry).
CONTRACT: dict[str, Contract] = {
    # Linear, q = mean of r over 2a: exact on constant roughness (rounding only); F = P0 + K q.
    "window": Contract(1e-15, 1e-15, 1e-3, 1.0, 1e-12),
    # Linear filter |H|(k) with |H(0)| = 1: exact on constant roughness; F = P0 + K q.
    "remington": Contract(1e-15, 1e-15, 1e-3, 1.0, 1e-12),
    # Sampled Eq. 12: the smooth approach and load differ from delta0, P0 by a relative
    # O((dx/a)^2) (module docstring; 4.1e-4 and 6.3e-4 measured at dx = a/20: bound
    # (dx/a)^2 / 2 = 1.25e-3). The sampled force is piecewise linear, slope k dx N with N
    # the springs in contact, 2a/dx +- 1: |slope/K - 1| <= dx/(2a) = 0.025, plus the
    # approach offset's share (2e-4); h = 1e-3 delta0 stays on one linear piece.
    "mattress": Contract(1.25e-3, 1.25e-3, 1e-3, 1.0, 0.026),
    # 3-D Winkler bed matched to P0, delta0, a, b: a few parts in 1e4 of sampling offset
    # (module docstring; 7.8e-5 and 1.6e-4 measured; bound 1e-3). Its linearised
    # stiffness is 2 P0/delta0 = (4/3) K by construction (module docstring); the springs
    # inside the sampled ellipse differ in number from pi a b/(dx dy) by far less than
    # its perimeter in samples (3e-4 measured); 1 % keeps 4/3 apart from 1 by 30 tolerances.
    "dprs": Contract(1e-3, 1e-3, 1e-3, 4.0 / 3.0, 1e-2),
    # Pixelated half-space at resolution 32: load errs by 0.06/res^2 = 5.9e-5 and the
    # approach by 2/3 of that (module docstring; bound 1e-4). The stiffness of a
    # pixelated contact moves with the cells on its edge: one ring of cells, 1/res = 3.1 %
    # (9e-4 measured); h = 1e-3 delta0 adds a second-order 2.5e-4.
    "boussinesq": Contract(1e-4, 1e-4, 1e-3, 1.0, 1.0 / 32.0),
    # Strips of a/(N + 1/2), N = 8: the smooth load and approach err by O(N^-2) (module
    # docstring: 5.7e-4 in load, fitted order 1.98; 3.8e-4 delta0 and 5.7e-4 measured here;
    # bound 1e-3). The discrete load-approach law is Hertz's to the same relative order,
    # so its slope is K to about 1e-3 (0.99997 measured); h = 1e-3 delta0 as above.
    "elastic_line": Contract(1e-3, 1e-3, 1e-3, 1.0, 1e-3),
    # Coarse FE (resolution 2): measured 3.5e-3 delta0 in q and 5.1e-3 in F on the smooth
    # rail (the stored coarse references are finer); bound 1 %. With two elements per a
    # a node entering contact steps the slope, so the lift is 5 % delta0 (its second-order
    # term h/(4 delta0) = 1.25 %); measured slope 1.033, bound 5 %. Its mesh does not
    # move with the wheel, so a shift changes the discretisation: 2.0e-4 delta0 in q and
    # 5.6e-4 P0 in F measured on the shift test's profile; bound its smooth-rail 1 %.
    "fem": Contract(
        1e-2, 1e-2, 5e-2, 1.0, 5e-2, {"resolution": 2.0, "progress": False}, shift=1e-2
    ),
}


def _marks(name: str):
    return [pytest.mark.fem] if models.info(name).module.split(".")[0] == "fem" else []


ALL = [pytest.param(name, marks=_marks(name), id=name) for name in models.MODELS]


def contract(name: str) -> Contract:
    assert name in CONTRACT, f"model {name!r} is registered but has no contract numbers here"
    return CONTRACT[name]


@functools.cache
def answers(name: str) -> dict[str, np.ndarray]:
    """Both questions on the smooth and the lifted rail, and q on the cosine (cached)."""
    mod, c = models.get_model(name), contract(name)
    smooth, lifted = np.zeros(X.size), np.full(X.size, c.lift * D0)
    cosine = AMPLITUDE * np.cos(2 * np.pi * X / WAVELENGTH)

    def both(r):
        q = mod.equivalent_roughness(SCENE, X, r, positions=POSITIONS, **c.options)
        f = mod.blocked_force(SCENE, X, r, positions=POSITIONS, **c.options)
        return np.asarray(q, dtype=float), np.asarray(f, dtype=float)

    q0, f0 = both(smooth)
    qh, fh = both(lifted)
    qc = mod.equivalent_roughness(SCENE, X, cosine, positions=[0.0, WAVELENGTH / 2], **c.options)
    return {"q0": q0, "f0": f0, "qh": qh, "fh": fh, "qc": np.asarray(qc, dtype=float)}


# --- the registry entry and the module ---------------------------------------------------


@pytest.mark.parametrize("name", ALL)
def test_module_offers_the_interface_its_tags_promise(name):
    """Every registered model's module shall offer equivalent_roughness and blocked_force
    with keyword-only positions and lateral, transfer when tagged linear, and
    time_domain_law exactly when tagged time_domain."""
    entry, mod = models.info(name), models.get_model(name)
    for fn in (mod.equivalent_roughness, mod.blocked_force):
        params = inspect.signature(fn).parameters
        assert list(params)[:3] == ["scene", "x", "r"], fn
        for kw in ("positions", "lateral"):
            assert params[kw].kind is inspect.Parameter.KEYWORD_ONLY, (fn, kw)
            assert params[kw].default is None, (fn, kw)
    assert callable(getattr(mod, "transfer", None)) == entry.linear
    assert callable(getattr(mod, "time_domain_law", None)) == entry.time_domain


@pytest.mark.parametrize("name", ALL)
def test_options_record_is_exactly_the_keyword_options(name):
    """Every model's Options shall be a frozen dataclass whose fields are the keyword
    options of both calls with the same defaults (positions, lateral and a progress
    switch aside); filters.models.options shall build it and refuse an unknown option
    naming the known ones."""
    mod = models.get_model(name)
    assert isinstance(mod, models.ContactModel)
    assert dataclasses.is_dataclass(mod.Options) and mod.Options.__dataclass_params__.frozen
    fields = {f.name: f.default for f in dataclasses.fields(mod.Options)}
    for fn in (mod.equivalent_roughness, mod.blocked_force):
        params = inspect.signature(fn).parameters.values()
        if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params):
            continue  # options passed through **options: the record is their only list
        kw = {
            p.name: p.default
            for p in params
            if p.kind is inspect.Parameter.KEYWORD_ONLY
            and p.name not in ("positions", "lateral", "progress")
        }
        assert fields == kw, fn
    assert models.options(name) == mod.Options()
    with pytest.raises(ValueError, match="takes no option"):
        models.options(name, {"no_such_option": 1})


# --- the two questions on simple rails ---------------------------------------------------


@pytest.mark.parametrize("name", ALL)
def test_smooth_rail_q_is_zero_and_force_is_p0(name):
    """On a smooth rail a model shall give q ~ 0 at constant load and F(delta0) ~ P0,
    within its tolerance (CONTRACT)."""
    c, ans = contract(name), answers(name)
    assert_allclose(ans["q0"], 0.0, rtol=0, atol=c.smooth_q * D0, err_msg="q on a smooth rail")
    assert_allclose(ans["f0"], P0, rtol=c.smooth_f, atol=0, err_msg="F(delta0) on a smooth rail")


@pytest.mark.parametrize("name", ALL)
def test_uniform_lift_passes_whole(name):
    """A rail lifted uniformly by h shall raise q by exactly h (the wheel rides up by h at
    constant load: 1e-9 h, well above rounding and the iterative solvers' tolerances),
    and the blocked force by the model's stiffness times h (CONTRACT: slope, slope_rtol)."""
    c, ans = contract(name), answers(name)
    h = c.lift * D0
    assert_allclose(ans["qh"] - ans["q0"], h, rtol=1e-9, atol=0, err_msg="q(h) - q(0)")
    assert_allclose(
        (ans["fh"] - ans["f0"]) / (K * h), c.slope, rtol=c.slope_rtol, atol=0, err_msg="dF/(K h)"
    )


@pytest.mark.parametrize("name", ALL)
def test_sign_convention_q_follows_r_at_long_wavelength(name):
    """With the wheel on a crest of a long cosine (lambda = 40 a) q shall be positive and
    within 10 % of the amplitude, on a trough negative (q = delta0 - delta follows r;
    README, Definitions). The filter passes 0.996 of it there; the 10 % also holds the
    coarse FE's smooth-rail offset (0.04 A)."""
    q = answers(name)["qc"]
    assert q[0] > 0.9 * AMPLITUDE and q[1] < -0.9 * AMPLITUDE, q / AMPLITUDE


@pytest.mark.parametrize("name", ALL)
def test_moving_roughness_and_wheel_together_changes_nothing(name):
    """Roughness and wheel positions shifted together by 1, 7 and 200 samples (the FE, at
    8 s a shift: 7) shall give the same q and F (CONTRACT: shift): no model may depend on
    where the profile starts. The
    roughness (three cosines of 4.3 a to 11 a, 1 um) is tapered to zero beyond +-20 a, so
    the shift moves no roughness past the profile's ends (Remington's filter, whose
    kernel has no finite reach, moves by 1e-6 delta0 when it does)."""
    mod, c = models.get_model(name), contract(name)
    taper = np.where(np.abs(X) < 20 * A, np.cos(np.pi * X / (40 * A)) ** 2, 0.0)
    r = (
        1e-6
        * taper
        * (
            np.cos(2 * np.pi * X / (4.3 * A))
            + 0.7 * np.sin(2 * np.pi * X / (6.1 * A) + 0.4)
            + 0.5 * np.cos(2 * np.pi * X / (11 * A))
        )
    )
    pos = np.array([0.35]) * A if _marks(name) else np.array([-3.0, 0.35, 2.0]) * A
    for fn, scale in ((mod.equivalent_roughness, D0), (mod.blocked_force, P0)):
        here = np.asarray(fn(SCENE, X, r, positions=pos, **c.options))
        for shift in (7,) if _marks(name) else (1, 7, 200):
            there = fn(SCENE, X, np.roll(r, shift), positions=pos + shift * DX, **c.options)
            assert_allclose(
                np.asarray(there), here, rtol=0, atol=c.shift * scale, err_msg=f"{fn} {shift}"
            )


# --- bad input ---------------------------------------------------------------------------


def _bad_calls():
    zeros = np.zeros(X.size)
    nan_at = np.where(np.arange(X.size) == 300, np.nan, 0.0)
    inf_at = np.where(np.arange(X.size) == 300, -np.inf, 0.0)
    cases = {
        "nan-r": (SCENE, X, nan_at, [0.0], ValueError, "r must be finite"),
        "inf-r": (SCENE, X, inf_at, [0.0], ValueError, "r must be finite"),
        "nan-x": (SCENE, X + nan_at, zeros, [0.0], ValueError, "x must be finite"),
        "reversed-x": (SCENE, X[::-1].copy(), zeros, [0.0], ValueError, "strictly increasing"),
        "non-uniform-x": (SCENE, X + 1e-3 * X**2, zeros, [0.0], ValueError, "uniformly spaced"),
        "short-r": (SCENE, X, zeros[:-3], [0.0], ValueError, "same length"),
        "text-r": (SCENE, X, "rough", [0.0], TypeError, "r must be an array"),
        "outside": (SCENE, X, zeros, [X[-1] + A], ValueError, "positions"),
        "not-a-scene": ("scene", X, zeros, [0.0], TypeError, "scene"),
    }
    return [pytest.param(*v, id=k) for k, v in cases.items()]


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize(("scene", "x", "r", "positions", "exc", "match"), _bad_calls())
def test_bad_input_raises_naming_it(name, scene, x, r, positions, exc, match):
    """Non-finite roughness or grid, a reversed or non-uniform grid, roughness of another
    length or kind, a position outside the profile or a scene that is not a Scene shall
    raise (ValueError for a wrong value, TypeError for a wrong kind) naming the input,
    from both questions, before any solve."""
    mod, c = models.get_model(name), contract(name)
    for fn in (mod.equivalent_roughness, mod.blocked_force):
        with pytest.raises(exc, match=match):
            fn(scene, x, r, positions=positions, **c.options)


def test_zero_load_cannot_reach_a_model():
    """A scene with zero (or negative, or non-finite) load or approach shall not exist, so
    no model is ever called with one; a scene cannot be changed afterwards."""
    for kw in (dict(load=0.0), dict(load=-1.0), dict(approach=0.0), dict(load=math.nan)):
        with pytest.raises(ValueError, match=next(iter(kw))):
            Scene(**kw)
    with pytest.raises(dataclasses.FrozenInstanceError):
        SCENE.load = 0.0


# --- loss of contact ---------------------------------------------------------------------


@pytest.mark.parametrize("name", ALL)
def test_loss_of_contact_gives_exactly_zero_force(name):
    """With the rail 2 delta0 below the wheel held at delta0 (no contact anywhere; a
    linear filter's P0 + K q = -2 P0) the blocked force shall be exactly 0.0 N for every
    model (filters.models: a blocked force below zero is not a force), at a position on
    the grid and one between samples; and where only part of the profile drops away the
    force there is 0 while it stays positive where the wheel still touches."""
    mod, c = models.get_model(name), contract(name)
    r = np.full(X.size, -2.0 * D0)
    f = np.asarray(mod.blocked_force(SCENE, X, r, positions=[0.0, DX / 3], **c.options))
    assert f.tolist() == [0.0, 0.0], f
    assert not np.signbit(f).any(), "a loss of contact is +0.0 N, not -0.0"
    # a step down by 2 delta0 for x > 6 a: contact at -8 a, none at +8 a
    step = np.where(X > 6 * A, -2.0 * D0, 0.0)
    f = np.asarray(mod.blocked_force(SCENE, X, step, positions=[-8 * A, 8 * A], **c.options))
    assert f[1] == 0.0 and f[0] > 0.5 * P0, f / P0


@pytest.mark.parametrize("name", [n for n in models.MODELS if not _marks(n)])
def test_blocked_force_is_never_negative(name):
    """On a deep cosine (amplitude 1.5 delta0, wavelength 6a: the linear filters' P0 + K q
    goes below zero over the troughs) the blocked force shall be >= 0 everywhere, and
    exactly 0 where a linear filter's P0 + K q <= 0 (the FE, whose sweep would cost
    minutes, is held to the uniform drop above)."""
    mod, c = models.get_model(name), contract(name)
    r = 1.5 * D0 * np.cos(2 * np.pi * X / (6 * A))
    pos = X[(X > -6 * A) & (X < 6 * A)][::7]
    f = np.asarray(mod.blocked_force(SCENE, X, r, positions=pos, **c.options))
    assert np.all(f >= 0.0), f.min()
    if models.info(name).linear:
        q = mod.equivalent_roughness(SCENE, X, r, positions=pos, **c.options)
        lost = P0 + K * q <= 0
        assert lost.any() and np.all(f[lost] == 0.0)
        assert_allclose(f[~lost], (P0 + K * q)[~lost], rtol=1e-12, atol=0)
