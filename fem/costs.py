"""What the finite-element solves cost: a ledger of the models built, by options.

Every mesh a sweep builds adds its :meth:`fem.contact.ContactModel.statistics` here when it
is closed; :func:`statistics` reports the solver path of a set of options and the totals
of the models built with them since the last report (the reference generator calls it
once after a case, so its sidecar carries what that run cost).
"""

from __future__ import annotations

import dataclasses
import json
import threading

from .options import Options

__all__ = ["LEDGER", "Ledger", "SOLVER_PATHS", "statistics"]

#: The solver path of each method, as the sidecars state it.
SOLVER_PATHS = {
    "condensed": (
        "condensed face problem: the elastic block factorised once per mesh by MUMPS LU, "
        "the compliance of the refined zone's contact DOFs from the MUMPS Schur complement "
        "(serial) or multi-right-hand-side solves (MPI); block principal pivoting on the "
        "face, the total load as one more equation at constant load"
    ),
    "active-set": (
        "SNES vinewtonrsls (reduced-space active set) with MUMPS LU of the reduced "
        "Jacobian at every Newton step; secant load balance at constant load"
    ),
    "penalty": "penalty + SNES newtonls with MUMPS LU at every Newton step",
}

#: Totals summed over models (the others are the largest over models).
_SUMMED = ("factorisations", "rhs_solves", "setup_time_s", "factor_time_s", "compliance_time_s")


def _key(opts: Options) -> str:
    values = {f.name: getattr(opts, f.name) for f in dataclasses.fields(opts) if f.name != "comm"}
    return json.dumps(values, sort_keys=True, default=str)


class Ledger:
    """Model statistics collected per options record (thread-safe)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._runs: dict[str, list[dict]] = {}

    def add(self, opts: Options, stats: dict) -> None:
        """Record the statistics of one closed model built with ``opts``."""
        with self._lock:
            self._runs.setdefault(_key(opts), []).append(dict(stats))

    def take(self, opts: Options) -> list[dict]:
        """The models recorded with ``opts`` since the last call, and forget them."""
        with self._lock:
            return self._runs.pop(_key(opts), [])


#: The process-wide ledger the sweeps write to.
LEDGER = Ledger()


def statistics(*, progress: bool = True, **options) -> dict:
    """Solver path and cost of the finite-element solves with these options (JSON-ready).

    Parameters
    ----------
    progress : bool
        Ignored (accepted so that the options of a call can be passed as they are).
    **options
        :class:`fem.Options` fields.

    Returns
    -------
    dict
        ``method`` and ``solver`` (the path, :data:`SOLVER_PATHS`), and over the meshes
        built with these options since the previous call: ``meshes``, ``factorisations``,
        ``rhs_solves``, ``setup_time_s``, ``factor_time_s`` and ``compliance_time_s``
        (sums), ``dofs``, ``zone_dofs``, ``factor_nnz`` and ``factor_memory_mb`` (largest).

    Examples
    --------
    >>> statistics(method="active-set")["meshes"]
    0
    """
    opts = Options.from_keywords(options)
    runs = LEDGER.take(opts)
    out: dict = {"method": opts.method, "solver": SOLVER_PATHS[opts.method], "meshes": len(runs)}
    if opts.method == "condensed":
        out["compliance"] = sorted({r.get("strategy", "") for r in runs})
    for name in _SUMMED:
        values = [r[name] for r in runs if name in r]
        if values:
            out[name] = sum(values)
    for name in ("dofs", "zone_dofs", "factor_nnz", "factor_memory_mb"):
        values = [r[name] for r in runs if name in r]
        if values:
            out[name] = max(values)
    return out
