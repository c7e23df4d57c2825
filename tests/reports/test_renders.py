"""Renders (reports/renders.py): stored fields, regression against stored images."""

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters.scene import Scene
from reports import renders

#: Largest mean absolute pixel difference [0-255 levels, RGB] a render may have from its
#: stored baseline. Re-renders on one machine differ by ~0; two different scenes (the
#: FE cosine on a peak and on a trough, the closest pair) differ by ~2.1, so 1.0 catches
#: a changed field, camera or theme while tolerating anti-aliasing differences between
#: OpenGL implementations.
MEAN_ABS_BOUND = 1.0


def _rgb(path):
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"), dtype=float)


def mean_abs_difference(a, b) -> float:
    """Mean absolute RGB difference of two same-size images [levels]."""
    ia, ib = _rgb(a), _rgb(b)
    assert ia.shape == ib.shape, f"image sizes differ: {ia.shape} vs {ib.shape}"
    return float(np.mean(np.abs(ia - ib)))


def test_offscreen_rendering_works():
    """Off-screen pyvista rendering shall produce a non-blank image on this machine."""
    assert renders.offscreen_works()


def test_stored_fields_are_complete_and_unaltered():
    """Every render field shall be stored with a sidecar whose specification and checksum
    match the current scenes ("outdated": the solver sources changed since, which the
    report flags; re-solve with 'contact-filters report --refresh')."""
    status = renders.field_status()
    assert set(status) == {f"{n}/{k}" for n in renders.SCENES for k in ("fe", "boussinesq")}
    bad = {k: v for k, v in status.items() if v not in ("ok", "outdated")}
    assert not bad, bad
    meta = json.loads((renders.FIELDS_DIR / renders.SIDECAR).read_text())
    for key, m in meta["fields"].items():
        for k in ("git_revision", "date_utc", "packages"):
            assert k in m["provenance"], (key, k)


def test_boussinesq_smooth_field_carries_the_hertz_load():
    """The stored Boussinesq pressure map of the smooth rail shall integrate to the Hertz
    load at delta0 = 40 um (26.40 kN, the README's Definitions) within 0.2 % and peak at the Hertz
    pressure within 3 % (cell-centre sampling of the peak at 16 cells per semi-axis)."""
    import pyvista

    img = pyvista.read(renders.FIELDS_DIR / "smooth__boussinesq.vti")
    dx, dy, _ = img.spacing
    p = np.asarray(img["contact_pressure"])
    hertz = Scene(wheel_radius=0.46, approach=40e-6)
    assert_allclose(p.sum() * dx * dy, 26.40e3, rtol=2e-3, err_msg="load")
    assert_allclose(p.max(), hertz.peak_pressure, rtol=3e-2, err_msg="peak pressure")


def test_fe_smooth_field_carries_the_hertz_load():
    """The stored FE pressure of the smooth rail, integrated over the contact face of the
    quarter block, shall give the Hertz load 26.40 kN within 10 % (a picture-grade P1
    mesh, 5 elements per semi-length: ~5 % load error, plus the lumped face area)."""
    import pyvista

    grid = pyvista.read(renders.FIELDS_DIR / "smooth__fe.vtu")
    surf = grid.extract_surface(algorithm=None).triangulate()
    on_top = np.abs(surf.points[:, 2]) < 1e-12
    faces = surf.faces.reshape(-1, 4)[:, 1:]
    tri = faces[np.all(on_top[faces], axis=1)]
    p = np.asarray(surf["contact_pressure"])
    x = surf.points
    area = 0.5 * np.linalg.norm(
        np.cross(x[tri[:, 1]] - x[tri[:, 0]], x[tri[:, 2]] - x[tri[:, 0]]), axis=1
    )
    force = 4.0 * float(np.sum(area * p[tri].mean(axis=1)))  # quarter block
    assert_allclose(force, 26.40e3, rtol=0.10, err_msg="FE smooth load from the field")


@pytest.mark.parametrize("name", sorted(renders.RENDERS))
def test_render_matches_baseline(built_report, name):
    """Each render drawn by the report from the stored fields shall match its stored
    baseline image to a mean absolute difference of at most MEAN_ABS_BOUND levels."""
    new = built_report.parent / name
    base = renders.BASELINE_DIR / name
    assert base.exists(), f"no baseline {base}: run 'python -m reports.renders baseline'"
    assert new.exists(), f"the report did not draw {name}"
    d = mean_abs_difference(new, base)
    assert d <= MEAN_ABS_BOUND, f"{name}: mean |difference| {d:.3f} > {MEAN_ABS_BOUND}"


def test_image_metric_tells_neighbouring_scenes_apart():
    """The regression metric shall reject the closest pair of different renders (FE
    cosine on a peak against on a trough), so the baseline test can fail."""
    b = renders.BASELINE_DIR
    d = mean_abs_difference(b / "fe_cosine_peak.png", b / "fe_cosine_trough.png")
    assert d > MEAN_ABS_BOUND, d


@pytest.mark.slow
@pytest.mark.fem
def test_refresh_solves_a_missing_field(tmp_path):
    """Regenerating a missing field shall solve it and store it with a sidecar that
    field_status accepts, and its Boussinesq map shall carry the Hertz load 26.40 kN
    within 0.2 %."""
    import pyvista

    done = renders.generate_fields(tmp_path, names=("smooth",), progress=False)
    assert done == {"smooth/fe": "written", "smooth/boussinesq": "written"}, done
    status = renders.field_status(tmp_path)
    assert status["smooth/fe"] == status["smooth/boussinesq"] == "ok"
    img = pyvista.read(tmp_path / "smooth__boussinesq.vti")
    dx, dy, _ = img.spacing
    assert_allclose(np.sum(img["contact_pressure"]) * dx * dy, 26.40e3, rtol=2e-3, err_msg="load")
    with pytest.raises(ValueError, match="names"):
        renders.generate_fields(tmp_path, names=("nope",), progress=False)
