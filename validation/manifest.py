"""The manifest of the stored reference files, and the check of a reference folder
against it.

The manifest is :data:`validation.cases.STORED`: every case at every level of every
model of :data:`validation.cases.LEVELS`, except the combinations
:data:`validation.cases.NOT_STORED` lists with their reasons. :func:`check` verifies a
folder: every declared file present (a deleted case is an error, not a shorter list),
every present ``<case>__<model>__<level>`` file declared, and every file sound
(:func:`validation.store.check`: both checksums, columns against the case's schema, row
count, finite values), those of the sub-folders (``fields/``, ``fig2_random/``,
``fig9_interaction/``) included. :func:`plan` is what ``reference generate`` computes when it is
not told everything.

These functions are what the ``reference`` command runs (its ``check`` and
``generate`` actions print their results; ``validation/cli.py``).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from . import cases, store

__all__ = ["Entry", "entries", "plan", "generate", "CheckResult", "check"]


@dataclass(frozen=True)
class Entry:
    """One declared reference file, ``<case>__<model>__<level>.{csv,json}``."""

    case: str
    model: str
    level: str

    @property
    def stem(self) -> str:
        """The file stem."""
        return cases.file_stem(self.case, self.model, self.level)


def entries() -> tuple[Entry, ...]:
    """Every declared reference file (:data:`validation.cases.STORED`), in the order of
    the cases, then models, then levels."""
    return tuple(Entry(*e) for e in cases.STORED)


def _names(given: Iterable[str] | None, allowed: Iterable[str], what: str) -> list[str]:
    allowed = list(allowed)
    if given is None:
        return allowed
    given = list(given)
    unknown = [g for g in given if g not in allowed]
    if unknown:
        raise ValueError(f"unknown {what} {unknown}; choose from {sorted(allowed)}")
    return given


def plan(
    case: Iterable[str] | None = None,
    model: Iterable[str] | None = None,
    level: Iterable[str] | None = None,
) -> list[Entry]:
    """The declared files to generate: those matching every given selection (None:
    any), in manifest order.

    Parameters
    ----------
    case, model, level : iterable of str or None
        Case names, model names, level names.

    Raises
    ------
    ValueError
        On an unknown name (listing the known ones), or when the selection matches no
        declared file (naming why the combinations are not stored).

    Examples
    --------
    >>> [e.level for e in plan(["fig5_load_amplitude"], ["fem"])]
    ['fine', 'finer']
    """
    cs = set(_names(case, cases.CASES, "case(s)"))
    ms = set(_names(model, cases.LEVELS, "model(s)"))
    levels = {lv for m in ms for lv in cases.LEVELS[m]}
    ls = set(_names(level, levels, "level(s) of the models " + ", ".join(sorted(ms))))
    out = [e for e in entries() if e.case in cs and e.model in ms and e.level in ls]
    if not out:
        why = sorted(
            {
                f"{c}/{m}/{lv}: {cases.not_stored_reason(c, m, lv)}"
                for c in cs
                for m in ms
                for lv in ls & set(cases.LEVELS[m])
            }
        )
        raise ValueError(
            "no declared reference file matches the selection (validation/cases.py, "
            f"NOT_STORED): {'; '.join(why[:5])}{' ...' if len(why) > 5 else ''}"
        )
    return out


def generate(
    case: Iterable[str] | None = None,
    model: Iterable[str] | None = None,
    level: Iterable[str] | None = None,
    *,
    directory: Path = store.REFERENCE_DIR,
    comm="auto",
    ranks_per_point: int = 1,
    restart: bool = False,
    progress: bool = True,
    written: Callable[[Path], None] | None = None,
    missing_only: bool = False,
    kept: Callable[[Path], None] | None = None,
) -> list[Path]:
    """Generate the declared files of the selection (:func:`plan`), one after the other
    (:func:`validation.cases.generate`, resumable).

    Parameters
    ----------
    case, model, level : iterable of str or None
        Selection, as in :func:`plan`.
    directory : Path
        Output folder.
    comm : "auto", mpi4py communicator or None
        "auto": ``MPI.COMM_WORLD`` when started by an MPI launcher with several ranks
        (:func:`validation.parallel.world`), else None (serial).
    ranks_per_point, restart, progress
        As in :func:`validation.cases.generate`.
    written : callable or None
        Called with each file's path once it is written, on rank 0 only (e.g. to print
        it).
    missing_only : bool
        Skip a file already stored as :func:`check` accepts it (both files present,
        checksums sound, made at the options its level declares), so that a job list
        interrupted part-way is run again as it is: finished files kept, the
        interrupted one resumed from its checkpoint, the others computed. A file made
        by older code is kept too (the code version is not compared: any edit of
        ``validation/cases.py`` changes the finite elements' code version); name it
        without ``missing_only`` to make it again.
    kept : callable or None
        Called with the path of each file skipped by ``missing_only``, on rank 0 only.

    Returns
    -------
    list of Path
        The CSV files written (on every rank; with ``missing_only`` not those kept).
    """
    from .parallel import world

    todo = plan(case, model, level)  # every rank validates the same selection
    if isinstance(comm, str):
        if comm != "auto":
            raise ValueError(f"comm must be 'auto', an MPI communicator or None, got {comm!r}")
        comm = world()
    root = comm is None or comm.rank == 0
    paths = []
    for e in todo:
        if missing_only and _stored_sound(Path(directory), e):
            if kept is not None and root:
                kept(Path(directory) / f"{e.stem}.csv")
            continue
        path = cases.generate(
            e.case,
            e.model,
            e.level,
            directory=directory,
            progress=progress,
            comm=comm,
            ranks_per_point=ranks_per_point,
            restart=restart,
        )
        paths.append(path)
        if written is not None and root:
            written(path)
    return paths


@dataclass(frozen=True)
class CheckResult:
    """What :func:`check` found.

    Attributes
    ----------
    directory : Path
        Directory of the manifest and the reference files checked.
    checked : int
        Sidecars verified.
    declared : int
        Reference files the manifest declares.
    problems : tuple of str
        One line per problem (empty: all sound).
    """

    directory: Path
    checked: int
    declared: int
    problems: tuple[str, ...]

    @property
    def ok(self) -> bool:
        """True when no problem was found."""
        return not self.problems

    def summary(self) -> str:
        """One line: what was checked and the verdict."""
        verdict = "all sound" if self.ok else f"{len(self.problems)} problem(s)"
        return (
            f"checked {self.checked} stored files in {self.directory} against "
            f"{self.declared} declared reference files: {verdict}"
        )


def _stored_sound(directory: Path, e: Entry) -> bool:
    """True when ``e``'s files are in ``directory`` as :func:`check` accepts them: both
    present, sound (:func:`validation.store.check`) and made at the declared options."""
    if not all((directory / f"{e.stem}{s}").exists() for s in (".csv", ".json")):
        return False
    schema = {e.stem: cases.schema(e.case)}
    return not store.check([e.stem], directory=directory, schemas=schema) and not (
        _option_mismatches(directory, [e])
    )


def _option_mismatches(directory: Path, declared: Iterable[Entry]) -> list[str]:
    """A problem for every declared file whose sidecar's model options differ from the
    options the cases declare for its level (:func:`validation.cases.level_options`): a
    file made at another level, or a declaration changed without regenerating it."""
    problems = []
    for e in declared:
        path = directory / f"{e.stem}.json"
        if not path.exists():
            continue
        try:
            stored = json.loads(path.read_bytes().decode()).get("parameters", {}).get("options")
        except (ValueError, AttributeError):  # not JSON, not UTF-8, not an object
            continue  # reported by validation.store.check
        wanted = cases.declared_options(e.case, e.model, e.level)
        if store._canonical(stored) != store._canonical(wanted):
            problems.append(
                f"{e.stem}: made with options {stored}, the case declares {wanted} for "
                f"level {e.level}: regenerate it with "
                f"'{store.generate_command(e.stem, directory)}'"
            )
    return problems


def check(directory: Path = store.REFERENCE_DIR) -> CheckResult:
    """Check a reference folder against the manifest (module docstring).

    Problems reported: the folder does not exist; a declared file (its CSV or its
    sidecar) is missing, with the command that regenerates it; a
    ``<case>__<model>__<level>`` file present that the manifest does not declare; and
    every problem of :func:`validation.store.check` on the folder's sidecars (the case
    files checked against :func:`validation.cases.schema`) and on those of its
    sub-folders (hidden ones, such as the checkpoints' ``.partial``, excepted).

    Returns
    -------
    CheckResult
    """
    directory = Path(directory)
    declared = entries()
    if not directory.is_dir():
        return CheckResult(directory, 0, len(declared), (f"{directory}: no such directory",))
    problems = []
    for e in declared:
        lost = [s for s in (".csv", ".json") if not (directory / f"{e.stem}{s}").exists()]
        if lost:
            problems.append(
                f"{e.stem}: declared stored but {' and '.join(lost)} missing in {directory}: "
                f"regenerate it with '{store.generate_command(e.stem, directory)}'"
            )
    problems += _option_mismatches(directory, declared)
    known = {e.stem for e in declared}
    stems = sorted(
        {p.stem for p in directory.glob("*.json")} | {p.stem for p in directory.glob("*.csv")}
    )
    for stem in stems:
        parts = stem.split("__")
        if len(parts) == 3 and stem not in known:
            why = (
                cases.not_stored_reason(*parts)
                if parts[0] in cases.CASES and parts[1] in cases.LEVELS
                else None
            )
            problems.append(
                f"{stem}: not a declared reference file (validation/cases.py"
                f"{', NOT_STORED: ' + why if why else ': unknown case, model or level'})"
            )
    sidecars = sorted(p.stem for p in directory.glob("*.json"))
    schemas = {s: cases.schema(s.split("__")[0]) for s in sidecars if s in known}
    problems += store.check(sidecars, directory=directory, schemas=schemas)
    checked = len(sidecars)
    for sub in sorted(d for d in directory.iterdir() if d.is_dir() and not d.name.startswith(".")):
        problems += [f"{sub.name}/{p}" for p in store.check(directory=sub)]
        checked += len(list(sub.glob("*.json")))
    return CheckResult(directory, checked, len(declared), tuple(problems))
