"""Contact fields of the report's render scenes: small solves, stored as VTK files.

For each scene of :data:`SCENES` two fields are solved and stored under
``validation/reference/fields/`` through the data layer (:func:`validation.store.write_file`:
atomic write, a sidecar per file with the scene specification, solver statistics,
provenance and SHA-256):

``<scene>__fe.vtu``
    Finite elements (:func:`fem.build_model`, :func:`fem.write_fields`): displacement [m]
    and contact pressure [Pa] at the points of the (symmetric part of the) block.
``<scene>__boussinesq.vti``
    Boussinesq half-space (:func:`filters.boussinesq.solve`): contact pressure [Pa] and
    surface displacement [m] on its cell grid.

Each file also carries the wheel position ``position_m`` [m] and the scene's Hertz
semi-length ``semi_length_m`` [m] as field data, so a reader can scale it to units of a.
These are pictures of converged solutions, not reference numbers (the reference cases
are :mod:`validation.cases`). Drawing them is the report's (:mod:`reports.renders`).

Run ``python -m validation.fields`` to solve the missing, stale or outdated fields
(``contact-filters report --refresh`` does the same before it draws).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from filters.scene import Scene

from . import cases, store

__all__ = [
    "FIELDS_DIR",
    "KINDS",
    "SOURCES",
    "FE_OPTIONS",
    "BOUSSINESQ_OPTIONS",
    "FieldScene",
    "SCENES",
    "file_name",
    "status",
    "stored",
    "generate",
]

#: Where the stored field files live.
FIELDS_DIR = store.REFERENCE_DIR / "fields"
#: Field kinds and their file suffixes.
KINDS: dict[str, str] = {"fe": ".vtu", "boussinesq": ".vti"}
#: Sources each kind of field depends on (a change makes the field "outdated").
SOURCES: dict[str, tuple[str, ...]] = {
    "fe": ("fem/*.py", "meshes/*.py"),
    "boussinesq": ("filters/boussinesq.py", "filters/_boussinesq_core.py"),
}
#: FE options of the render fields (small solves, P2 at resolution 4: force within about
#: 0.2 % of Hertz on the smooth rail, so the picture shows a converged solution).
FE_OPTIONS = {"resolution": 4.0, "degree": 2, "block_size": 12.0}
#: Boussinesq options of the render fields.
BOUSSINESQ_OPTIONS = {"resolution": 16.0}
#: Tool versions recorded beside the package versions (they write the VTK format).
_VTK_PACKAGES = ("pyvista", "vtk", "meshio")


@dataclass(frozen=True)
class FieldScene:
    """One rendered scene: wheel, roughness and position.

    Attributes
    ----------
    name, title, description : str
    scene : Scene
    mode : {"approach", "load"}
        Imposed approach delta0 (blocked force) or constant load P0.
    position : float
        Wheel-centre x_c [m].
    profile : callable or None
        ``profile(x) -> r`` [m]; None for a smooth rail.
    fe_options : dict
        FE options of this scene on top of :data:`FE_OPTIONS`.
    """

    name: str
    title: str
    scene: Scene
    mode: str
    position: float
    profile: Callable[[np.ndarray], np.ndarray] | None
    description: str
    fe_options: dict = field(default_factory=dict)

    def fe(self) -> dict:
        """FE options of this scene: :data:`FE_OPTIONS` updated by ``fe_options``."""
        return {**FE_OPTIONS, **self.fe_options}

    def grid(self) -> tuple[np.ndarray, np.ndarray] | tuple[None, None]:
        """Profile (x [m], r [m]) around the position, a/32 spacing, +-8 a; or Nones."""
        if self.profile is None:
            return None, None
        a = self.scene.semi_length
        dx = a / 32.0
        n = int(math.ceil(8.0 * a / dx))
        x = self.position + np.arange(-n, n + 1) * dx
        return x, self.profile(x)

    def spec(self) -> dict:
        """JSON description: the stored parameters of its fields (a change makes them
        "stale")."""
        return {
            "name": self.name,
            "description": self.description,
            "mode": self.mode,
            "position_m": self.position,
            "scene": cases.scene_record(self.scene),
            "fe_options": self.fe(),
            "boussinesq_options": BOUSSINESQ_OPTIONS,
        }


def _scenes() -> dict[str, FieldScene]:
    from filters import roughness

    s40 = Scene(wheel_radius=0.46, approach=40e-6)
    lam = 3.0 * s40.semi_length  # seed Fig. 5: wavelength 3a
    # A = 20 um (seed Fig. 5 spans 0-50 um): CR = 1/(A k^2 R) = 0.45 < 1, so on the
    # trough the wheel bridges it on two patches
    amp = 20e-6

    def cos(x):
        return roughness.cosine(x, wavelength=lam, amplitude=amp)

    def dip(x):
        return roughness.dipped_joint(x)

    out = [
        FieldScene(
            "smooth",
            "Smooth rail, delta0 = 40 um",
            s40,
            "approach",
            0.0,
            None,
            "smooth rail at the nominal approach 40 um (Hertz: 26.40 kN)",
        ),
        FieldScene(
            "cosine_peak",
            "Cosine 3a, A = 20 um, wheel on a peak",
            s40,
            "approach",
            0.0,
            cos,
            "cosine wavelength 3a, amplitude 20 um, delta0 = 40 um, "
            "wheel centred on a peak (seed Fig. 5 conditions)",
            # on the crest the patch is wider across than the zone estimate
            fe_options={"zone_margin": 1.4},
        ),
        FieldScene(
            "cosine_trough",
            "Cosine 3a, A = 20 um, wheel on a trough",
            s40,
            "approach",
            lam / 2.0,
            cos,
            "cosine wavelength 3a, amplitude 20 um, "
            "delta0 = 40 um, wheel centred on a trough (seed Fig. 5 conditions)",
        ),
        FieldScene(
            "dipped",
            "Dipped joint (Eq. 16), 50 kN, wheel at the cusp",
            Scene(wheel_radius=0.46, load=50e3),
            "load",
            0.0,
            dip,
            "dipped joint h = 3 mm, l = 0.5 m (seed Eq. 16) at constant load 50 kN, "
            "wheel centred on the cusp",
            # the contact spreads over both flanks of the cusp: a wider zone
            fe_options={"zone_margin": 1.5, "block_size": 24.0},
        ),
    ]
    return {f.name: f for f in out}


#: The rendered scenes.
SCENES: dict[str, FieldScene] = _scenes()


def file_name(name: str, kind: str) -> str:
    """Stored file name of the ``kind`` field of scene ``name`` (``smooth__fe.vtu``)."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {sorted(KINDS)}, got {kind!r}")
    return f"{name}__{kind}{KINDS[kind]}"


def _stem(name: str, kind: str) -> str:
    return Path(file_name(name, kind)).stem


def status(directory: Path = FIELDS_DIR) -> dict[str, str]:
    """Status of every field file (:func:`validation.store.status`).

    Keys are ``"<scene>/fe"`` and ``"<scene>/boussinesq"``; values ``"ok"``,
    ``"missing"``, ``"stale"`` (the stored specification or checksum differs from the
    current one) or ``"outdated"`` (the solver sources changed since it was made:
    ``python -m validation.fields`` re-solves it).
    """
    return {
        f"{name}/{kind}": store.status(_stem(name, kind), directory=directory, parameters=fs.spec())
        for name, fs in SCENES.items()
        for kind in KINDS
    }


def stored(name: str, kind: str, directory: Path = FIELDS_DIR) -> tuple[Path, dict]:
    """(path, sidecar) of a stored field after checking its checksum; ReferenceDataError
    naming the command when it is missing."""
    return store.read_file(
        _stem(name, kind), directory=directory, hint="python -m validation.fields"
    )


# --- VTK files (the vtk library; no rendering) -----------------------------------------
def _vtk_bytes(writer, data, fs: FieldScene) -> bytes:
    """``data`` with the scene's ``position_m`` and ``semi_length_m`` as field data,
    written by the XML ``writer`` to memory: binary (base64) with zlib, as pyvista saves."""
    _add_field_data(data, position_m=fs.position, semi_length_m=fs.scene.semi_length)
    writer.SetInputData(data)
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    writer.SetWriteToOutputString(True)
    if not writer.Write():
        raise OSError(f"{type(writer).__name__} failed")
    return writer.GetOutputString().encode("ascii")


def _add_field_data(data, **values: float) -> None:
    from vtkmodules.vtkCommonCore import vtkDoubleArray

    for key, v in values.items():
        arr = vtkDoubleArray()
        arr.SetName(key)
        arr.InsertNextValue(float(v))
        data.GetFieldData().AddArray(arr)


def _fe_field(fs: FieldScene, scratch: Path) -> tuple[bytes, dict]:
    import dolfinx_solver  # noqa: F401  (before dolfinx / petsc4py)
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter

    import fem

    x, r = fs.grid()
    model = fem.build_model(fs.scene, x, r, positions=[fs.position], **fs.fe())
    try:
        if fs.mode == "approach":
            res = model.solve_approach(fs.scene.approach, fs.position)
        else:
            res = model.solve_load(fs.scene.load, fs.position)
        written = Path(fem.write_fields(model, scratch))
        try:
            reader = vtkXMLUnstructuredGridReader()
            reader.SetFileName(str(written))
            reader.Update()
            grid = reader.GetOutput()
        finally:
            written.unlink(missing_ok=True)
        p = vtk_to_numpy(grid.GetPointData().GetArray("contact_pressure"))
        if float(np.max(p)) < 1e-6 * fs.scene.peak_pressure:
            raise ValueError(
                f"fem.write_fields wrote an empty contact_pressure for {fs.name} (max "
                f"{float(np.max(p)):.3g} Pa): field not stored"
            )
        stats = {
            "force_N": res.force,
            "approach_m": res.approach,
            "dofs": res.dofs,
            "newton_iterations": res.newton_iterations,
            "residual": res.residual,
            "symmetry": model.layout.symmetry,
            "points": grid.GetNumberOfPoints(),
            "cells": grid.GetNumberOfCells(),
            "pressure_source": "fem.write_fields contact_pressure",
        }
        return _vtk_bytes(vtkXMLUnstructuredGridWriter(), grid, fs), stats
    finally:
        model.close()


def _boussinesq_field(fs: FieldScene, scratch: Path) -> tuple[bytes, dict]:
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

    from filters import boussinesq

    x, r = fs.grid()
    sol = boussinesq.solve(fs.scene, x, r, position=fs.position, mode=fs.mode, **BOUSSINESQ_OPTIONS)
    img = vtkImageData()
    img.SetDimensions(sol.x.size, sol.y.size, 1)
    img.SetSpacing(float(sol.x[1] - sol.x[0]), float(sol.y[1] - sol.y[0]), 1.0)
    img.SetOrigin(float(sol.x[0]), float(sol.y[0]), 0.0)
    for key, values in (("contact_pressure", sol.pressure), ("displacement_z", sol.displacement)):
        arr = numpy_to_vtk(np.ascontiguousarray(np.asarray(values, dtype=float).ravel(order="F")))
        arr.SetName(key)
        img.GetPointData().AddArray(arr)
    stats = {
        "force_N": sol.load,
        "approach_m": sol.approach,
        "iterations": sol.iterations,
        "residual": sol.residual,
        "message": sol.message,
        "cells": int(sol.pressure.size),
    }
    return _vtk_bytes(vtkXMLImageDataWriter(), img, fs), stats


_SOLVERS = {"fe": _fe_field, "boussinesq": _boussinesq_field}


def generate(
    directory: Path = FIELDS_DIR,
    *,
    only_stale: bool = True,
    kinds: tuple[str, ...] = tuple(KINDS),
    names: tuple[str, ...] | None = None,
    progress: bool = True,
) -> dict[str, str]:
    """Solve the render scenes and store their fields with provenance.

    Parameters
    ----------
    directory : path
        Target directory (created).
    only_stale : bool
        Solve only fields that are not "ok" (:func:`status`).
    kinds : tuple of {"fe", "boussinesq"}
        Which solvers to run.
    names : tuple of str or None
        Scenes of :data:`SCENES` to solve; None: all.
    progress : bool
        tqdm progress bar on stderr.

    Returns
    -------
    dict
        ``"<scene>/<kind>"`` -> ``"written"``, ``"ok"`` (kept) or ``"failed: <reason>"``
        (a failed solve is reported, the others go on).
    """
    from tqdm import tqdm

    unknown = sorted(set(names or ()) - set(SCENES))
    if unknown:
        raise ValueError(f"names must be scenes of {sorted(SCENES)}, got {unknown}")
    bad = sorted(set(kinds) - set(KINDS))
    if bad:
        raise ValueError(f"kinds must be of {sorted(KINDS)}, got {bad}")
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    current = status(directory)
    jobs = [
        (n, k)
        for n in (names or SCENES)
        for k in kinds
        if not only_stale or current[f"{n}/{k}"] != "ok"
    ]
    done = {k: "ok" for k, s in current.items() if s == "ok"}
    for name, kind in tqdm(jobs, desc="render fields", disable=not progress, file=sys.stderr):
        fs = SCENES[name]
        scratch = directory / f".{_stem(name, kind)}.scratch{KINDS[kind]}"
        t0 = time.perf_counter()
        try:
            data, stats = _SOLVERS[kind](fs, scratch)
        except Exception as exc:  # noqa: BLE001 - one failed scene must not stop the rest
            done[f"{name}/{kind}"] = f"failed: {type(exc).__name__}: {exc}"
            continue
        store.write_file(
            file_name(name, kind),
            data,
            description=f"{kind} field of the render scene {name}: {fs.description} "
            "(a picture, not a reference number)",
            parameters=fs.spec(),
            statistics=stats,
            wall_time_s=time.perf_counter() - t0,
            directory=directory,
            sources=SOURCES[kind],
            packages=_VTK_PACKAGES,
        )
        done[f"{name}/{kind}"] = "written"
    return done


def main(argv=None) -> int:
    """``python -m validation.fields [--out DIR]``: solve the stale render fields and
    store them in ``DIR`` (default :data:`FIELDS_DIR`)."""
    from ._main import output_dir, parser

    p = parser("validation.fields", __doc__, out=FIELDS_DIR)
    out = output_dir(p, p.parse_args(argv).out)
    for key, result in generate(out).items():
        print(f"{key}: {result}")
    print(f"fields in {out}; draw them with 'contact-filters report'")
    return 0


if __name__ == "__main__":
    sys.exit(main())
