"""Reference data files: one CSV per case with a JSON sidecar of provenance.

Layout (``validation/reference/``)::

    <case>.csv    data; ``#`` comment lines, then one header row of column names with
                  units (``amplitude_m``, ``F_crest_N``, ...), then rows
    <case>.json   sidecar: case, description, parameters, scene, resolution, columns,
                  mesh/solver statistics, package versions, git revision, date, wall time,
                  and the SHA-256 of the CSV

Files are written atomically (temporary file, fsync, rename), sidecar after data, so an
interrupted write never leaves a corrupt pair: a CSV whose checksum does not match its
sidecar is reported by :func:`check`. Long generations checkpoint each computed point to
``.partial/<case>.jsonl`` (appended and fsynced) and resume from it
(:class:`Checkpoint`).
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import io
import json
import os
import platform
import subprocess
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np

from filters._io import write_atomic

__all__ = [
    "REFERENCE_DIR",
    "SCHEMA_VERSION",
    "provenance",
    "write",
    "read",
    "check",
    "Checkpoint",
    "fingerprint",
    "ReferenceDataError",
]

#: Where the stored reference data live.
REFERENCE_DIR = Path(__file__).resolve().parent / "reference"
#: Version of the sidecar layout.
SCHEMA_VERSION = 1
#: Keys every sidecar must carry.
REQUIRED_KEYS = (
    "schema",
    "case",
    "description",
    "parameters",
    "columns",
    "rows",
    "sha256",
    "provenance",
    "wall_time_s",
)

_PACKAGES = (
    "numpy",
    "scipy",
    "numba",
    "fenics-dolfinx",
    "dolfinx-solver-real",
    "petsc4py",
    "gmsh",
    "wheel-rail-contact-filters",
)


class ReferenceDataError(ValueError):
    """A stored reference file is missing, corrupt or does not match its sidecar."""


def _git_revision() -> str:
    root = Path(__file__).resolve().parents[1]
    try:
        rev = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        ).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def source_hash() -> str:
    """SHA-256 over the model and case sources (filters/, fem/, meshes/, validation/cases.py):
    the code version of a result even when the work tree differs from the git revision."""
    root = Path(__file__).resolve().parents[1]
    files = sorted(
        [
            *root.glob("filters/**/*.py"),
            *root.glob("fem/**/*.py"),
            *root.glob("meshes/**/*.py"),
            root / "validation" / "cases.py",
        ]
    )
    h = hashlib.sha256()
    for f in files:
        h.update(str(f.relative_to(root)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def provenance() -> dict:
    """Versions of the packages that make reference data, git revision, source hash, date
    and host."""
    versions = {}
    for name in _PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return {
        "git_revision": _git_revision(),
        "source_sha256": source_hash(),
        "date_utc": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "python": platform.python_version(),
        "machine": f"{platform.machine()} {os.cpu_count()} cores",
        "packages": versions,
    }


def _csv_bytes(columns: Mapping[str, np.ndarray], comments: Iterable[str]) -> bytes:
    names = list(columns)
    cols = [np.asarray(columns[n], dtype=float).ravel() for n in names]
    n = {c.size for c in cols}
    if len(n) != 1:
        raise ValueError(f"columns must have equal lengths, got {[c.size for c in cols]}")
    buf = io.StringIO()
    for c in comments:
        buf.write(f"# {c}\n")
    buf.write(",".join(names) + "\n")
    for row in zip(*cols, strict=True):
        buf.write(",".join(repr(float(v)) for v in row) + "\n")
    return buf.getvalue().encode()


def write(
    case: str,
    columns: Mapping[str, np.ndarray],
    *,
    description: str,
    parameters: Mapping,
    statistics: Mapping | None = None,
    wall_time_s: float,
    directory: Path = REFERENCE_DIR,
) -> Path:
    """Write ``<case>.csv`` and ``<case>.json`` atomically; return the CSV path.

    Column names must carry their unit (``_m``, ``_N``, ``_dB``, ``_s``, or a
    dimensionless name such as ``f_nd``). Values are written with full float precision.
    """
    if not case or "/" in case:
        raise ValueError(f"case must be a plain file stem, got {case!r}")
    data = _csv_bytes(
        columns, [f"reference case {case}: {description}", "see the .json sidecar for provenance"]
    )
    directory = Path(directory)
    csv_path = directory / f"{case}.csv"
    meta = {
        "schema": SCHEMA_VERSION,
        "case": case,
        "description": description,
        "parameters": dict(parameters),
        "columns": list(columns),
        "rows": int(np.asarray(next(iter(columns.values()))).size),
        "statistics": dict(statistics or {}),
        "wall_time_s": float(wall_time_s),
        "provenance": provenance(),
        "sha256": hashlib.sha256(data).hexdigest(),
    }
    write_atomic(csv_path, data)
    write_atomic(
        directory / f"{case}.json",
        (json.dumps(meta, indent=1, sort_keys=True, default=_json_default) + "\n").encode(),
    )
    return csv_path


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def read(
    case: str, *, directory: Path = REFERENCE_DIR, verify: bool = True
) -> tuple[dict[str, np.ndarray], dict]:
    """Read a stored case: (columns name -> array, sidecar dict). Verifies the checksum."""
    directory = Path(directory)
    csv_path, json_path = directory / f"{case}.csv", directory / f"{case}.json"
    if not csv_path.exists() or not json_path.exists():
        parts = case.split("__")
        args = (
            f"--case {parts[0]} --model {parts[1]} --level {parts[2]}"
            if len(parts) == 3
            else f"--case {case}"
        )
        raise ReferenceDataError(
            f"reference case {case!r} is missing in {directory}: regenerate it with "
            f"'contact-filters reference generate {args}'"
        )
    raw = csv_path.read_bytes()
    meta = json.loads(json_path.read_text())
    if verify and hashlib.sha256(raw).hexdigest() != meta.get("sha256"):
        raise ReferenceDataError(f"{csv_path} does not match the checksum in its sidecar")
    lines = [ln for ln in raw.decode().splitlines() if ln and not ln.startswith("#")]
    head = lines[0].split(",")
    arr = np.array([[float(t) for t in ln.split(",")] for ln in lines[1:]], dtype=float).reshape(
        -1, len(head)
    )
    return {h: arr[:, i] for i, h in enumerate(head)}, meta


def check(
    cases: Iterable[str] | None = None,
    *,
    directory: Path = REFERENCE_DIR,
    schemas: Mapping[str, Iterable[str]] | None = None,
) -> list[str]:
    """Verify stored files: sidecar keys, checksum, columns against the sidecar (and the
    expected ``schemas`` when given), row count and finiteness. Returns the problems found
    (an empty list when everything is sound)."""
    directory = Path(directory)
    if cases is None:
        cases = sorted(p.stem for p in directory.glob("*.json"))
    problems = []
    for case in cases:
        try:
            cols, meta = read(case, directory=directory)
        except (ReferenceDataError, json.JSONDecodeError, ValueError, IndexError) as exc:
            problems.append(f"{case}: {exc}")
            continue
        missing = [k for k in REQUIRED_KEYS if k not in meta]
        if missing:
            problems.append(f"{case}: sidecar lacks {missing}")
        if list(cols) != meta.get("columns"):
            problems.append(
                f"{case}: columns {list(cols)} differ from sidecar {meta.get('columns')}"
            )
        if schemas is not None and case in schemas and list(cols) != list(schemas[case]):
            problems.append(
                f"{case}: columns {list(cols)} differ from the schema {list(schemas[case])}"
            )
        n = {c.size for c in cols.values()}
        if n != {meta.get("rows")}:
            problems.append(f"{case}: {n} rows, sidecar says {meta.get('rows')}")
        bad = [k for k, c in cols.items() if not np.all(np.isfinite(c))]
        if bad:
            problems.append(f"{case}: non-finite values in {bad}")
    return problems


@dataclass
class Checkpoint:
    """Append-only record of computed points, so an interrupted generation resumes.

    Each :meth:`record` appends one JSON line and fsyncs it; a torn last line (the
    process killed mid-write) is ignored on reload. The file is keyed by case and by a
    fingerprint of the parameters, so changed parameters start afresh.
    """

    case: str
    fingerprint: str
    directory: Path = REFERENCE_DIR / ".partial"

    def __post_init__(self) -> None:
        self.directory = Path(self.directory)
        self.path = self.directory / f"{self.case}.{self.fingerprint[:12]}.jsonl"
        self._done: dict[str, dict] = {}
        if self.path.exists():
            for line in self.path.read_text().splitlines():
                try:
                    rec = json.loads(line)
                except json.JSONDecodeError:
                    continue  # torn write of the last line
                self._done[rec["key"]] = rec["value"]

    def __contains__(self, key: str) -> bool:
        return key in self._done

    def __getitem__(self, key: str) -> dict:
        return self._done[key]

    def __len__(self) -> int:
        return len(self._done)

    def record(self, key: str, value: Mapping) -> None:
        """Store one computed point (JSON-serialisable mapping) durably."""
        self.directory.mkdir(parents=True, exist_ok=True)
        line = json.dumps({"key": key, "value": dict(value)}, default=_json_default)
        with self.path.open("a") as fh:
            fh.write(line + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        self._done[key] = dict(value)

    def discard(self) -> None:
        """Remove the checkpoint file once the case has been written."""
        self.path.unlink(missing_ok=True)


def fingerprint(parameters: Mapping) -> str:
    """A stable hash of a parameter mapping (for :class:`Checkpoint`)."""
    text = json.dumps(parameters, sort_keys=True, default=_json_default)
    return hashlib.sha256(text.encode()).hexdigest()
