"""Storage of the Fig. 9 analogue (validation/fig9_interaction.py) through the data layer."""

import numpy as np
from numpy.testing import assert_array_equal

from validation import fig9_interaction as f9
from validation import store


def _fake(n: int = 3) -> dict:
    rng = np.random.default_rng(0)
    out = {}
    for label, *_ in f9.CASES[:2]:
        d = {k: rng.normal(size=n) for k in ("quasi_static", "force", "rail", "wheel")}
        d["frequency"] = np.array([100.0, 125.0, 160.0][:n])
        d.update(loss_of_contact_a=0.0, loss_of_contact_b=0.25, max_force_a=3e4)
        out[label] = d
    return out


def test_store_and_load_round_trip(tmp_path):
    """Stored results shall read back bit for bit with their scalars, in order, each case
    with a sound sidecar; a shorter run shall remove the tables of a longer one."""
    res = _fake()
    paths = f9.store(res, wall_time_s=2.0, directory=tmp_path)
    assert [p.name for p in paths] == ["case0.csv", "case1.csv"]
    back = f9.load(tmp_path)
    assert list(back) == list(res)
    for label, d in res.items():
        for k, v in d.items():
            assert_array_equal(back[label][k], v, err_msg=f"{label} {k}")
    assert store.check(directory=tmp_path) == []
    assert f9.status(tmp_path) == "ok"
    f9.store(dict(list(res.items())[:1]), wall_time_s=1.0, directory=tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case0.csv", "case0.json"]
    assert f9.status(tmp_path / "none") == "missing"


def test_stored_results_are_sound():
    """The stored Fig. 9 analogue shall hold every case of CASES, each file matching its
    sidecar's checksum, made from the current interaction sources or flagged outdated."""
    assert store.check(directory=f9.DIRECTORY) == []
    assert list(f9.load()) == [c[0] for c in f9.CASES]
    assert f9.status() in ("ok", "outdated")


def test_corrugated_profile_refuses_a_wavelength_that_breaks_periodicity():
    """A corrugation wavelength that does not divide the profile length shall be refused
    (the band analysis needs a periodic profile), naming the parameter."""
    import pytest

    with pytest.raises(ValueError, match="wavelength must divide"):
        f9.corrugated_profile(0.03, 25.0)


def test_corrugated_profile_changes_only_the_cosine():
    """The study's profile at another wavelength and level shall differ from the case's
    by the two cosines only: the case's corrugation removed, the new one added."""
    from filters.interaction.cases import CORRUGATION_LEVEL, CORRUGATION_WAVELENGTH

    x, r0 = f9.corrugated_profile(CORRUGATION_WAVELENGTH, CORRUGATION_LEVEL)
    _, r1 = f9.corrugated_profile(0.02, 30.0)
    a0 = np.sqrt(2) * 1e-6 * 10 ** (CORRUGATION_LEVEL / 20)
    a1 = np.sqrt(2) * 1e-6 * 10 ** (30.0 / 20)
    expect = a1 * np.cos(2 * np.pi * x / 0.02) - a0 * np.cos(2 * np.pi * x / CORRUGATION_WAVELENGTH)
    np.testing.assert_allclose(r1 - r0, expect, rtol=0, atol=1e-18)


def test_stored_corrugation_study_is_sound():
    """The stored corrugation study shall match its sidecar and hold every (wavelength,
    level) of the study, each row either computed or flagged as failed."""
    s = f9.load_study()
    assert s["level_dB"].size == len(f9.STUDY_WAVELENGTHS) * len(f9.STUDY_LEVELS)
    ok = s["failed"] == 0
    assert np.all(np.isfinite(s["max_deviation_rail_dB"][ok]))
    assert np.all(np.isnan(s["max_deviation_rail_dB"][~ok]))
