"""The finite-element options record (fem/options.py) and the input checks (fem/checks.py)."""

import dataclasses

import numpy as np
import pytest

import fem
from fem.checks import profile_inputs, target
from filters import Scene
from filters.errors import ContactEdgeError, ResolutionError
from filters.models import options


def test_defaults_are_the_documented_ones():
    """Options() shall hold the documented defaults: those of the FE calls before the
    options record, except the method, now the condensed solver (tests/fem/test_condensed.py
    shows it solves the active-set path's problem)."""
    expected = {
        "method": "condensed",
        "resolution": 6.0,
        "per_wavelength": None,
        "wave_depth": None,
        "block_size": 20.0,
        "symmetry": "auto",
        "geometry": "flat",
        "penalty": 1e3,
        "growth": None,
        "zone_margin": 1.15,
        "element_size": None,
        "degree": 2,
        "petsc_options": None,
        "far_field": "boussinesq",
        "comm": None,
        "group_span": 0.5,
        "load_rtol": 1e-6,
        "smooth_offset": False,
    }
    assert dataclasses.asdict(fem.Options()) == expected


def test_registry_builds_the_record_from_the_validation_options():
    """filters.models.options('fem', ...) shall build fem.Options from the options the
    validation cases pass, and refuse an option the FE does not take."""
    opts = options("fem", {"resolution": 6.0, "smooth_offset": True, "load_rtol": 1e-7})
    assert isinstance(opts, fem.Options)
    assert (opts.resolution, opts.smooth_offset, opts.load_rtol) == (6.0, True, 1e-7)
    assert options("fem", {"group_span": 1.0}).group_span == 1.0
    with pytest.raises(ValueError, match="bogus"):
        options("fem", {"bogus": 1})


@pytest.mark.parametrize(
    ("kwargs", "exc", "match"),
    [
        ({"method": "lagrange"}, ValueError, "method"),
        ({"symmetry": "octant"}, ValueError, "symmetry"),
        ({"geometry": "wavy"}, ValueError, "geometry"),
        ({"far_field": "free"}, ValueError, "far_field"),
        ({"resolution": 1.0}, ResolutionError, "resolution"),
        ({"resolution": -1.0}, ValueError, "resolution"),
        ({"per_wavelength": 3.0}, ResolutionError, "per_wavelength"),
        ({"per_wavelength": -8.0}, ValueError, "per_wavelength"),
        ({"wave_depth": 0.0}, ValueError, "wave_depth"),
        ({"block_size": 2.0}, ContactEdgeError, "block_size"),
        ({"penalty": 0.0}, ValueError, "penalty"),
        ({"growth": 1.5}, ValueError, "growth"),
        ({"zone_margin": 0.9}, ValueError, "zone_margin"),
        ({"element_size": -1e-3}, ValueError, "element_size"),
        ({"degree": 3}, ValueError, "degree"),
        ({"degree": 2.0}, TypeError, "degree"),
        ({"group_span": 0.0}, ValueError, "group_span"),
        ({"load_rtol": 0.5}, ValueError, "load_rtol"),
        ({"smooth_offset": 1}, TypeError, "smooth_offset"),
        ({"smooth_offset": True, "geometry": "rough"}, ValueError, "smooth_offset"),
        ({"petsc_options": ["snes_max_it", 1]}, TypeError, "petsc_options"),
        ({"comm": "world"}, TypeError, "comm"),
    ],
)
def test_bad_options_raise_naming_the_parameter(kwargs, exc, match):
    """Every bad option value shall raise before any work, naming the parameter."""
    with pytest.raises(exc, match=match):
        fem.Options(**kwargs)


def test_growth_default_follows_the_resolution():
    """Without an explicit growth the rate is 1.2 / resolution clipped to [0.05, 0.6]."""
    assert fem.Options(resolution=6).mesh_growth == pytest.approx(0.2)
    assert fem.Options(resolution=2).mesh_growth == 0.6
    assert fem.Options(resolution=40).mesh_growth == 0.05
    assert fem.Options(growth=0.3).mesh_growth == 0.3


def test_checks_of_profile_and_target():
    """A smooth surface defaults to x_c = 0; the target defaults to the scene's P0 and delta0;
    a bad mode or half a profile raises."""
    s = Scene(load=50e3)
    p = profile_inputs(s, None, None, None, None)
    assert p.x is None and p.positions.tolist() == [0.0]
    t = target(s, "load", None, None)
    assert (t.load, t.approach) == (s.load, s.approach)
    with pytest.raises(ValueError, match="mode"):
        target(s, "force", None, None)
    with pytest.raises(ValueError, match="both"):
        profile_inputs(s, np.linspace(-0.05, 0.05, 101), None, None, None)
