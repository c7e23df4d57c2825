"""Render fields (validation/fields.py): stored with provenance, and physically sound."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters.scene import Scene
from validation import fields, store


def test_stored_fields_are_complete_and_unaltered():
    """Every render field shall be stored with a sidecar whose specification and checksum
    match the current scenes ("outdated": the solver sources changed since, which the
    report flags; re-solve with 'python -m validation.fields')."""
    status = fields.status()
    assert set(status) == {f"{n}/{k}" for n in fields.SCENES for k in ("fe", "boussinesq")}
    bad = {k: v for k, v in status.items() if v not in ("ok", "outdated")}
    assert not bad, bad
    assert store.check(directory=fields.FIELDS_DIR) == []
    for key in status:
        _, meta = fields.stored(*key.split("/"))
        for k in ("git_revision", "date_utc", "packages"):
            assert k in meta["provenance"], (key, k)
        assert meta["parameters"] == fields.SCENES[key.split("/")[0]].spec(), key


def test_boussinesq_smooth_field_carries_the_hertz_load():
    """The stored Boussinesq pressure map of the smooth rail shall integrate to the Hertz
    load at delta0 = 40 um (26.40 kN, the README's Definitions) within 0.2 % and peak at the Hertz
    pressure within 3 % (cell-centre sampling of the peak at 16 cells per semi-axis)."""
    import pyvista

    img = pyvista.read(fields.stored("smooth", "boussinesq")[0])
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

    grid = pyvista.read(fields.stored("smooth", "fe")[0])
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


@pytest.mark.slow
@pytest.mark.fem
def test_refresh_solves_a_missing_field(tmp_path):
    """Regenerating a missing field shall solve it and store it with a sidecar that
    field_status accepts, and its Boussinesq map shall carry the Hertz load 26.40 kN
    within 0.2 %."""
    import pyvista

    done = fields.generate(tmp_path, names=("smooth",), progress=False)
    assert done == {"smooth/fe": "written", "smooth/boussinesq": "written"}, done
    status = fields.status(tmp_path)
    assert status["smooth/fe"] == status["smooth/boussinesq"] == "ok"
    img = pyvista.read(tmp_path / "smooth__boussinesq.vti")
    dx, dy, _ = img.spacing
    assert_allclose(np.sum(img["contact_pressure"]) * dx * dy, 26.40e3, rtol=2e-3, err_msg="load")
    with pytest.raises(ValueError, match="names"):
        fields.generate(tmp_path, names=("nope",), progress=False)
