"""The finite-element coverage declared for the issue-13 generation (validation/cases.py,
``CONTACT_FILTERS_FEM_COVERAGE=full``): every point of every case, at levels whose meshes
resolve every Fig. 6 wavelength.

The declarations are read in a fresh interpreter with the switch set (the import-time
default is the stored coverage, which the stored files match).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from filters.errors import ResolutionError

_PROBE = r"""
import json, math
import numpy as np
from validation import cases
from filters import analysis, roughness
from fem._profile import shortest_wavelength
from meshes.block import block_layout

out = {"coverage": cases.FEM_COVERAGE, "unconverged": cases.UNCONVERGED_BANDS, "cases": {}}
out["all_keys"] = {name: list(c.keys) for name, c in cases.CASES.items()}
out["per_case"] = {name: cases.fem_coverage(name) for name in cases.CASES}
out["options"] = {name: cases.level_options(name, "fem", "fine") for name in cases.CASES}
for name, c in cases.CASES.items():
    out["cases"][name] = {
        level: sorted(set(c.keys) - set(c.keys_for("fem", level))) for level in cases.LEVELS["fem"]
    }
f = cases.fig6_f_nd()[-1]
s = cases.S40
lam = 2 * s.semi_length / f
x, r = analysis.cosine_profile(s, wavelength=lam, amplitude=1e-8)
out["per_wavelength"] = {}
for level in cases.LEVELS["fem"]:
    opts = cases.level_options("fig6_cr10", "fem", level)
    keep = ("resolution", "per_wavelength", "wave_depth", "growth")
    lay = block_layout(s, shortest_wavelength=shortest_wavelength(x, r),
                       **{k: v for k, v in opts.items() if k in keep})
    out["per_wavelength"][level] = [lam / lay.h_contact, lay.wave_depth / lam]
print(json.dumps(out))
"""


def _declarations(coverage: str) -> dict:
    env = {**os.environ, "CONTACT_FILTERS_FEM_COVERAGE": coverage}
    run = subprocess.run(
        [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, check=False
    )
    assert run.returncode == 0, run.stderr[-2000:]
    return json.loads(run.stdout)


@pytest.fixture(scope="module")
def full():
    return _declarations("full")


def test_full_coverage_takes_every_point_of_every_case(full):
    """With the full coverage the finite elements shall compute every key of every case at
    the fine and coarse levels (every Fig. 6 f_ND up to 5.62, every dipped-joint
    position), and declare no band unconverged."""
    assert full["coverage"] == "full"
    missing = {
        case: {lv: keys for lv, keys in by.items() if keys and lv != "finer"}
        for case, by in full["cases"].items()
    }
    assert not any(missing.values()), missing
    assert full["unconverged"] == {"fem": {}}
    assert set(full["per_case"].values()) == {"full"}
    # the cases of issue 13 at the full levels; Hertz and Fig. 5 (every point stored) keep theirs
    for case, o in full["options"].items():
        assert (o.get("per_wavelength") == 8.0) == case.startswith(("fig6", "dipped")), (case, o)
    # the finer level: at CR 10 the 8 keys of the 0.63 and 1.0 bands (edges 0.562-1.122),
    # as in the stored coverage; not stored at CR 1 and 0.3 (cases.NOT_STORED)
    kept = sorted(set(full["all_keys"]["fig6_cr10"]) - set(full["cases"]["fig6_cr10"]["finer"]))
    assert len(kept) == 8 and 0.56 < float(kept[0]) and float(kept[-1]) < 1.13, kept


def test_full_levels_resolve_the_shortest_fig6_wavelength(full):
    """At f_ND = 5.62 (wavelength 0.36 a) every declared level shall put at least 6
    elements per wavelength on the contact face, down to half a wavelength."""
    for level, (per_lam, depth) in full["per_wavelength"].items():
        assert per_lam >= 6.0 * 0.99, (level, per_lam)  # the estimated wavelength: 1 %
        assert depth == pytest.approx(0.5, rel=1e-2), (level, depth)


#: The cases whose full finite-element files are stored (validation/reference): every
#: Fig. 6 and dipped-joint case.
STORED_FULL = [
    "dipped_100kN",
    "dipped_25kN",
    "dipped_50kN",
    "fig6_cr0p3",
    "fig6_cr1",
    "fig6_cr10",
]


def test_stored_coverage_is_the_default():
    """Without the switch the declarations shall be those of the stored files: the full
    coverage for every Fig. 6 and dipped-joint case (FULL_FEM_CASES; Fig. 6 at CR 10, 1
    and 0.3: every key, no unconverged band; the dipped joint at 25, 50 and 100 kN: every
    position)."""
    env = {k: v for k, v in os.environ.items() if k != "CONTACT_FILTERS_FEM_COVERAGE"}
    probe = (
        "import json; from validation import cases; "
        "names = [n for n in cases.CASES if n.startswith(('fig6', 'dipped'))]; "
        "print(json.dumps({'coverage': cases.FEM_COVERAGE, "
        "'full': sorted(cases.FULL_FEM_CASES), 'unconverged': cases.UNCONVERGED_BANDS, "
        "'cases': {n: [cases.fem_coverage(n), len(cases.CASES[n].keys_for('fem')), "
        "len(cases.CASES[n].keys)] for n in names}}))"
    )
    run = subprocess.run(
        [sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=True
    )
    got = json.loads(run.stdout)
    assert got["coverage"] == "stored" and got["unconverged"] == {"fem": {}}, got
    assert got["full"] == STORED_FULL, got["full"]
    assert sorted(got["cases"]) == STORED_FULL, sorted(got["cases"])
    for name, (coverage, fem_keys, keys) in got["cases"].items():
        assert (coverage, fem_keys) == ("full", keys), (name, coverage, fem_keys, keys)


def test_unknown_coverage_raises_naming_the_switch():
    """An unknown coverage shall raise ValueError naming the environment variable."""
    env = {**os.environ, "CONTACT_FILTERS_FEM_COVERAGE": "most"}
    run = subprocess.run(
        [sys.executable, "-c", "import validation.cases"], env=env, capture_output=True, text=True
    )
    assert run.returncode != 0 and "CONTACT_FILTERS_FEM_COVERAGE" in run.stderr


def test_a_level_too_coarse_for_the_wavelength_raises():
    """A level with fewer than 4 elements per wavelength shall be refused with a
    ResolutionError naming per_wavelength (the mesh would not resolve the cosine)."""
    import fem

    with pytest.raises(ResolutionError, match="per_wavelength"):
        fem.Options(resolution=8.0, per_wavelength=3.0)
