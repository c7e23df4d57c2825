"""The data layer: every file the project generates is written and read here, with one
provenance record, one checksum and one atomic write.

Two kinds of stored item, each a data file with a JSON sidecar of the same stem:

tables (:func:`write`, :func:`read`)
    ``<stem>.csv``: ``#`` comment lines, then one header row of column names with units
    (``amplitude_m``, ``F_crest_N``, ...), then rows at full float precision. The
    reference cases (``validation/reference/<case>__<model>__<level>.csv``), the Fig. 2
    and Fig. 9 analogues, the stability map and the speed-accuracy table.
files (:func:`write_file`, :func:`read_file`)
    Any other data file, e.g. the VTK render fields of :mod:`validation.fields`; the
    sidecar names it (``"file"``).

Every sidecar carries: description, parameters, statistics, wall time, the SHA-256 of
the data file, the provenance (package versions, git revision, source hash, date, host,
:func:`provenance`) and, where given, the hash of the sources the data depend on
(``"sources"``), so :func:`status` can tell data made before those sources changed.

Files are written atomically (:func:`filters._io.write_atomic`: temporary file, fsync,
rename), sidecar after data, so an interrupted write never leaves a corrupt pair: a data
file whose checksum does not match its sidecar is reported by :func:`check`. Long
generations checkpoint each computed point to ``.partial/<case>.jsonl`` (appended and
fsynced) and resume from it (:class:`Checkpoint`).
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
    "source_hash",
    "write",
    "read",
    "write_file",
    "read_file",
    "read_table",
    "status",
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
#: Keys a file sidecar carries instead of ``columns`` and ``rows``.
FILE_KEYS = ("schema", "case", "description", "parameters", "file", "sha256", "provenance")

_ROOT = Path(__file__).resolve().parents[1]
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
#: Sources of every model and case (the default of :func:`source_hash`).
MODEL_SOURCES = ("fem/**/*.py", "filters/**/*.py", "meshes/**/*.py", "validation/cases.py")


class ReferenceDataError(ValueError):
    """A stored reference file is missing, corrupt or does not match its sidecar."""


def _git(*args: str) -> str:
    return subprocess.run(
        ["git", *args], cwd=_ROOT, capture_output=True, text=True, check=True, timeout=10
    ).stdout.strip()


def _git_revision() -> str:
    try:
        dirty = _git("status", "--porcelain", "--untracked-files=no")
        return _git("rev-parse", "HEAD") + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def source_hash(patterns: Iterable[str] = MODEL_SOURCES) -> str:
    """SHA-256 over the repository files matching the glob ``patterns`` (relative names
    and bytes; pattern by pattern, each in sorted order, a file once): the code version of
    a result even when the work tree differs from the git revision. Default: every model
    and case source (:data:`MODEL_SOURCES`)."""
    files: list[Path] = []
    for pattern in patterns:
        files += [f for f in sorted(_ROOT.glob(pattern)) if f.is_file() and f not in files]
    h = hashlib.sha256()
    for f in files:
        h.update(f.relative_to(_ROOT).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def provenance(packages: Iterable[str] = ()) -> dict:
    """Versions of the packages that make reference data (and of ``packages``), git
    revision, source hash, date and host."""
    versions = {}
    for name in (*_PACKAGES, *packages):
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


def _parse_csv(text: str) -> dict[str, np.ndarray]:
    lines = [ln for ln in text.splitlines() if ln and not ln.startswith("#")]
    head = lines[0].split(",")
    arr = np.array([[float(t) for t in ln.split(",")] for ln in lines[1:]], dtype=float).reshape(
        -1, len(head)
    )
    return {h: arr[:, i] for i, h in enumerate(head)}


def read_table(path: Path) -> dict[str, np.ndarray]:
    """Read a numeric CSV the project writes (``#`` comment lines, one header row, then
    rows of numbers: the stored tables here and the user-facing files of
    :func:`filters._io.write_csv`) into column name -> values. No checksum: use
    :func:`read` for stored data."""
    return _parse_csv(Path(path).read_text())


def _sidecar(
    stem: str,
    sha256: str,
    *,
    description: str,
    parameters: Mapping,
    statistics: Mapping | None,
    wall_time_s: float,
    sources: Iterable[str] | None,
    packages: Iterable[str],
    **layout,
) -> bytes:
    meta = {
        "schema": SCHEMA_VERSION,
        "case": stem,
        "description": description,
        "parameters": dict(parameters),
        **layout,
        "statistics": dict(statistics or {}),
        "wall_time_s": float(wall_time_s),
        "provenance": provenance(packages),
        "sha256": sha256,
    }
    if sources is not None:
        patterns = list(sources)
        meta["sources"] = {"patterns": patterns, "sha256": source_hash(patterns)}
    return (json.dumps(meta, indent=1, sort_keys=True, default=_json_default) + "\n").encode()


def _plain_stem(stem: str, what: str = "case") -> str:
    if not stem or "/" in stem or stem.startswith("."):
        raise ValueError(f"{what} must be a plain file stem, got {stem!r}")
    return stem


def write(
    case: str,
    columns: Mapping[str, np.ndarray],
    *,
    description: str,
    parameters: Mapping,
    statistics: Mapping | None = None,
    wall_time_s: float,
    directory: Path = REFERENCE_DIR,
    sources: Iterable[str] | None = None,
) -> Path:
    """Write the table ``<case>.csv`` and its sidecar ``<case>.json`` atomically; return
    the CSV path.

    Column names must carry their unit (``_m``, ``_N``, ``_dB``, ``_s``, or a
    dimensionless name such as ``f_nd``). Values are written with full float precision
    (``repr``), so they read back bit for bit. ``sources``: glob patterns (relative to the
    repository) of the code the data depend on; their hash goes into the sidecar for
    :func:`status`.
    """
    _plain_stem(case)
    data = _csv_bytes(
        columns, [f"reference case {case}: {description}", "see the .json sidecar for provenance"]
    )
    directory = Path(directory)
    csv_path = directory / f"{case}.csv"
    meta = _sidecar(
        case,
        hashlib.sha256(data).hexdigest(),
        description=description,
        parameters=parameters,
        statistics=statistics,
        wall_time_s=wall_time_s,
        sources=sources,
        packages=(),
        columns=list(columns),
        rows=int(np.asarray(next(iter(columns.values()))).size),
    )
    write_atomic(csv_path, data)
    write_atomic(directory / f"{case}.json", meta)
    return csv_path


def write_file(
    name: str,
    data: bytes,
    *,
    description: str,
    parameters: Mapping,
    statistics: Mapping | None = None,
    wall_time_s: float,
    directory: Path = REFERENCE_DIR,
    sources: Iterable[str] | None = None,
    packages: Iterable[str] = (),
) -> Path:
    """Write the data file ``name`` (any format, e.g. ``smooth__fe.vtu``) and its sidecar
    ``<stem>.json`` atomically; return the data file's path.

    The sidecar is that of :func:`write` with ``"file"`` (the data file's name) instead
    of the columns; ``packages`` adds the versions of the tools that wrote the format.
    """
    path = Path(directory) / _plain_stem(name, "name")
    if not path.suffix or path.suffix == ".json":
        raise ValueError(f"name must carry a data suffix other than .json, got {name!r}")
    meta = _sidecar(
        path.stem,
        hashlib.sha256(data).hexdigest(),
        description=description,
        parameters=parameters,
        statistics=statistics,
        wall_time_s=wall_time_s,
        sources=sources,
        packages=packages,
        file=path.name,
    )
    write_atomic(path, data)
    write_atomic(path.with_suffix(".json"), meta)
    return path


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _missing(case: str, directory: Path, hint: str | None) -> ReferenceDataError:
    if hint is None:
        parts = case.split("__")
        args = (
            f"--case {parts[0]} --model {parts[1]} --level {parts[2]}"
            if len(parts) == 3
            else f"--case {case}"
        )
        hint = f"contact-filters reference generate {args}"
    return ReferenceDataError(
        f"reference case {case!r} is missing in {directory}: regenerate it with '{hint}'"
    )


def _meta(stem: str, directory: Path, hint: str | None) -> dict:
    js = Path(directory) / f"{stem}.json"
    if not js.exists():
        raise _missing(stem, directory, hint)
    return json.loads(js.read_text())


def _data(meta: dict, path: Path, verify: bool, hint: str | None) -> bytes:
    if not path.exists():
        raise _missing(path.stem, path.parent, hint)
    raw = path.read_bytes()
    if verify and hashlib.sha256(raw).hexdigest() != meta.get("sha256"):
        raise ReferenceDataError(f"{path} does not match the checksum in its sidecar")
    return raw


def read(
    case: str, *, directory: Path = REFERENCE_DIR, verify: bool = True, hint: str | None = None
) -> tuple[dict[str, np.ndarray], dict]:
    """Read a stored table: (columns name -> array, sidecar dict). Verifies the checksum.

    ``hint``: the command that regenerates it, named when it is missing (default: the
    reference generator's ``--case/--model/--level`` options).
    """
    directory = Path(directory)
    if not (directory / f"{case}.csv").exists():
        raise _missing(case, directory, hint)
    meta = _meta(case, directory, hint)
    raw = _data(meta, directory / f"{case}.csv", verify, hint)
    return _parse_csv(raw.decode()), meta


def read_file(
    stem: str, *, directory: Path = REFERENCE_DIR, verify: bool = True, hint: str | None = None
) -> tuple[Path, dict]:
    """A stored data file of :func:`write_file`: (its path, sidecar dict), after checking
    its checksum (``verify``). ``hint`` as in :func:`read`."""
    directory = Path(directory)
    meta = _meta(stem, directory, hint)
    if "file" not in meta:
        raise ReferenceDataError(f"{directory / stem}.json is the sidecar of a table: use read")
    path = directory / meta["file"]
    _data(meta, path, verify, hint)
    return path, meta


def status(stem: str, *, directory: Path = REFERENCE_DIR, parameters: Mapping | None = None) -> str:
    """Whether a stored item is current.

    Returns
    -------
    str
        ``"missing"`` (no sidecar or no data file), ``"stale"`` (the data file does not
        match its checksum, or the stored parameters differ from ``parameters`` when
        given), ``"outdated"`` (the sources named in its sidecar changed since it was
        written: regenerate it) or ``"ok"``.
    """
    directory = Path(directory)
    js = directory / f"{stem}.json"
    if not js.exists():
        return "missing"
    try:
        meta = json.loads(js.read_text())
    except json.JSONDecodeError:
        return "stale"
    path = directory / meta.get("file", f"{stem}.csv")
    if not path.exists():
        return "missing"
    if hashlib.sha256(path.read_bytes()).hexdigest() != meta.get("sha256"):
        return "stale"
    if parameters is not None and fingerprint(meta.get("parameters", {})) != fingerprint(
        parameters
    ):
        return "stale"
    src = meta.get("sources")
    if src is not None and source_hash(src["patterns"]) != src["sha256"]:
        return "outdated"
    return "ok"


def check(
    cases: Iterable[str] | None = None,
    *,
    directory: Path = REFERENCE_DIR,
    schemas: Mapping[str, Iterable[str]] | None = None,
) -> list[str]:
    """Verify stored items: sidecar keys and checksum; for tables also the columns
    against the sidecar (and the expected ``schemas`` when given), row count and
    finiteness. Returns the problems found (an empty list when everything is sound)."""
    directory = Path(directory)
    if cases is None:
        cases = sorted(p.stem for p in directory.glob("*.json"))
    problems = []
    for case in cases:
        try:
            meta = _meta(case, directory, None)
            if "file" in meta:
                read_file(case, directory=directory)
                missing = [k for k in FILE_KEYS if k not in meta]
                if missing:
                    problems.append(f"{case}: sidecar lacks {missing}")
                continue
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
