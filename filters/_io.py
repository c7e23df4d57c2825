"""Small file helpers: atomic writes, CSV with comment headers."""

from __future__ import annotations

import csv
import io
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .scene import Scene

__all__ = ["write_atomic", "write_csv", "scene_comment"]


def write_atomic(path: Path, data: bytes | str) -> Path:
    """Write ``data`` to ``path`` atomically: a temporary file in the same folder, fsync,
    mode 0644, rename. An interrupted write leaves the old file (or none), never a torn one.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode() if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)  # mkstemp creates 0600
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def write_csv(
    path: Path,
    header: Sequence[str],
    columns: Sequence[np.ndarray],
    comments: Sequence[str] = (),
    *,
    digits: int = 10,
    lineterminator: str = "\r\n",
) -> Path:
    """Write equal-length columns to ``path`` atomically (temporary file, fsync, rename).

    The one CSV writer of the package. ``comments`` become ``# `` lines (ending in LF)
    above the header; values use ``digits`` significant digits; rows end in
    ``lineterminator`` (the :mod:`csv` default CRLF unless given; the measured-data
    table uses LF).
    """
    path = Path(path)
    if len(header) != len(columns):
        raise ValueError(f"header has {len(header)} names but {len(columns)} columns were given")
    buf = io.StringIO(newline="")
    for c in comments:
        buf.write(f"# {c}\n")
    w = csv.writer(buf, lineterminator=lineterminator)
    w.writerow(header)
    for row in zip(*columns, strict=True):
        w.writerow([f"{float(vv):.{digits}g}" for vv in row])
    return write_atomic(path, buf.getvalue())


def scene_comment(scene: Scene) -> str:
    """One line describing a scene, for file headers."""
    return (
        f"scene: R={scene.wheel_radius} m, R_t={scene.rail_radius} m, "
        f"E={scene.youngs_modulus:g} Pa, nu={scene.poisson_ratio}, P0={scene.load:.6g} N, "
        f"delta0={scene.approach:.6g} m, a={scene.semi_length:.6g} m, "
        f"b={scene.semi_width:.6g} m, K={scene.stiffness:.6g} N/m"
    )
