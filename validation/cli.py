"""The validation layer's command of ``contact-filters``: ``reference``.

``contact-filters reference generate|check`` (or ``reference --check``) generates the
stored reference data of ``validation/reference/`` or checks the stored files against
their schema and checksums. The application (:func:`reports.cli.main`) mounts it through
:func:`register`.
"""

from __future__ import annotations

import argparse
import functools
import sys
from pathlib import Path

from filters._cli import OptionError, check_output_dir
from filters.cli import guarded
from filters.models import MODELS

__all__ = ["register"]


def register(subparsers) -> None:
    """Add ``reference`` to the application's sub-parsers (handler in ``args._run``)."""
    ref = subparsers.add_parser(
        "reference",
        help="generate or check the stored reference data",
        description=(
            "Generate the reference data of validation/reference/ (offline; FE cases take "
            "hours) or check the stored files against their schema and checksums. An "
            "interrupted generation resumes where it stopped."
        ),
    )
    ref_sub = ref.add_subparsers(dest="action", required=False, metavar="ACTION")
    gen = ref_sub.add_parser("generate", help="compute and store reference cases")
    gen.add_argument("--case", action="append", help="case name (repeatable; default: every case)")
    gen.add_argument(
        "--model",
        action="append",
        help="model name (repeatable; default: every model with declared stored files)",
    )
    gen.add_argument(
        "--level",
        "--resolution",
        dest="level",
        action="append",
        help="accuracy level, e.g. fine or coarse (repeatable; default: every declared level)",
    )
    gen.add_argument(
        "--ranks-per-point",
        type=int,
        default=1,
        metavar="K",
        help="under mpiexec/srun: MPI ranks that solve one point together (default 1; "
        "the number of ranks must be a multiple of K)",
    )
    gen.add_argument(
        "--restart",
        action="store_true",
        help="set aside a checkpoint made by other code and start afresh (a resume after "
        "a code change is refused otherwise)",
    )
    gen.add_argument(
        "--missing",
        action="store_true",
        help="skip the files already stored as 'reference check' accepts them (sound, "
        "made at the declared options; older code too): run an interrupted job list "
        "again as it is and only what is not done is computed",
    )
    gen.add_argument("--no-progress", action="store_true", help="no progress bars")
    gen.add_argument("--directory", type=Path, help="output folder (default validation/reference)")
    chk = ref_sub.add_parser("check", help="verify stored files (schema, checksum)")
    chk.add_argument(
        "--directory", type=Path, help="folder to check (default validation/reference)"
    )
    ref.add_argument("--check", action="store_true", help="same as 'reference check'")
    ref.add_argument(
        "--directory",
        dest="check_directory",
        type=Path,
        metavar="DIRECTORY",
        help="the folder --check checks (default validation/reference)",
    )
    ref.set_defaults(_run=guarded(functools.partial(_cmd_reference, parser=ref)))


def _cmd_reference(args: argparse.Namespace, *, parser: argparse.ArgumentParser) -> int:
    from validation import cases, manifest, store

    if args.check and args.action == "generate":
        parser.error("--check checks the stored files; it is not allowed with generate")
    if args.action is None:
        if not args.check:
            parser.error("reference needs an action: generate or check (or --check)")
        args.action = "check"
        args.directory = None
    if args.check_directory is not None:
        if args.action == "generate":
            parser.error("--directory of generate goes after it: reference generate --directory")
        args.directory = args.directory or args.check_directory
    directory = args.directory or store.REFERENCE_DIR
    if args.action == "check":
        if not Path(directory).is_dir():
            what = "is not a folder" if Path(directory).exists() else "no such folder"
            raise OptionError(f"--directory {str(directory)!r}: {what} (nothing to check)")
        result = manifest.check(Path(directory))
        for pr in result.problems:
            print(f"contact-filters: {pr}", file=sys.stderr)
        print(f"contact-filters: {result.summary()}", file=sys.stderr)
        return 0 if result.ok else 1
    check_output_dir("--directory", directory)
    for c in args.case or ():
        if c not in cases.CASES:
            raise OptionError(f"--case {c!r}: unknown case; choose from {sorted(cases.CASES)}")
    for m in args.model or ():
        if m not in MODELS:
            raise OptionError(f"--model {m!r}: unknown model; choose from {sorted(MODELS)}")
    levels = sorted({lv for m in args.model or cases.LEVELS for lv in cases.LEVELS.get(m, ())})
    for lv in args.level or ():
        if lv not in levels:
            raise OptionError(
                f"--level {lv!r}: unknown level of the model(s) "
                f"{', '.join(args.model or sorted(cases.LEVELS))}; choose from {levels}"
            )
    manifest.generate(
        args.case,
        args.model,
        args.level,
        directory=Path(directory),
        comm="auto",
        ranks_per_point=args.ranks_per_point,
        restart=args.restart,
        progress=not args.no_progress,
        written=lambda p: print(f"contact-filters: wrote {p}", file=sys.stderr),
        missing_only=args.missing,
        kept=lambda p: print(f"contact-filters: kept {p} (stored and sound)", file=sys.stderr),
    )
    return 0
