"""The command line of the studies run as ``python -m validation.<study>``.

Each study (:mod:`validation.stability`, :mod:`validation.speed_accuracy`,
:mod:`validation.claims`, :mod:`validation.fig9_interaction`,
:mod:`validation.fig2_random`, :mod:`validation.fields`) parses its arguments with
:func:`parser` before any work, so ``--help`` prints the usage and an unknown argument is
refused (exit status 2) instead of running the study, and ``--out`` sends the files a
study writes to another folder than the stored data.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from filters._cli import OptionError, check_output_dir

__all__ = ["parser", "output_dir"]


def parser(module: str, doc: str | None, *, out: Path | None) -> argparse.ArgumentParser:
    """The argument parser of ``python -m <module>``: its description is the first
    paragraph of the module docstring ``doc``; with ``out`` (the folder the study writes
    by default) it takes ``--out DIR``.

    >>> p = parser("validation.x", "Study x.\\n\\nMore.", out=Path("/stored"))
    >>> p.parse_args([]).out, p.parse_args(["--out", "/tmp/a"]).out
    (PosixPath('/stored'), PosixPath('/tmp/a'))
    """
    p = argparse.ArgumentParser(
        prog=f"python -m {module}",
        description=(doc or "").strip().split("\n\n")[0],
    )
    if out is not None:
        p.add_argument(
            "--out",
            type=Path,
            default=out,
            metavar="DIR",
            help=f"folder the results are written to (default {out}, the stored data)",
        )
    return p


def output_dir(p: argparse.ArgumentParser, folder: Path) -> Path:
    """``folder`` once :func:`filters._cli.check_output_dir` accepts it as ``--out``;
    else the parser's error (exit status 2), before any work."""
    try:
        return check_output_dir("--out", folder)
    except OptionError as exc:
        p.error(str(exc))
