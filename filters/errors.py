"""Exceptions shared by every contact model.

Bad values raise the built-in :class:`ValueError` or :class:`TypeError`; the
classes here are for *domain* conditions that a user can act on, each with its
remedy in the message (after ContactMechanics' ``FreeBoundaryError``).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "ContactFilterError",
    "ContactEdgeError",
    "ContactLostError",
    "ResolutionError",
    "ConvergenceError",
    "raise_unterminated",
]


class ContactFilterError(Exception):
    """Base class of the project's domain errors."""


class ContactEdgeError(ContactFilterError, ValueError):
    """The contact reaches the edge of the integration window, grid or domain.

    Remedy: enlarge the window/grid/domain (the message says which parameter).
    """


class ContactLostError(ContactFilterError, ValueError):
    """The roughness is lost from contact entirely where a contact is required
    (e.g. at constant load no approach carries the load inside the window)."""


class ResolutionError(ContactFilterError, ValueError):
    """The sampling, grid or mesh is too coarse for the contact or the wavelength."""


class ConvergenceError(ContactFilterError, RuntimeError):
    """An iterative solver did not converge.

    Attributes
    ----------
    reason : str or int
        Solver's own reason (PETSc converged reason, or a text).
    iterations : int
        Iterations performed.
    residual : float
        Final residual (solver-specific norm, stated in the message).
    """

    def __init__(
        self,
        message: str,
        *,
        reason=None,
        iterations: int | None = None,
        residual: float | None = None,
    ):
        self.reason = reason
        self.iterations = iterations
        self.residual = residual
        details = []
        if reason is not None:
            details.append(f"reason={reason}")
        if iterations is not None:
            details.append(f"iterations={iterations}")
        if residual is not None:
            details.append(f"residual={residual:.3e}")
        super().__init__(message + (f" ({', '.join(details)})" if details else ""))


def raise_unterminated(unterminated, positions, iterations, *, what: str, reason: str) -> None:
    """Raise :class:`ConvergenceError` at the first wheel position whose iteration did not
    terminate (nothing when every position did).

    Parameters
    ----------
    unterminated : array_like
        One truth value per position (a kernel's flag bit).
    positions : array_like
        Wheel-centre positions x_c [m], named in the message.
    iterations : array_like
        Iterations per position, carried by the error.
    what, reason : str
        The iteration ("mattress load balance") and the solver's reason.

    Examples
    --------
    >>> try:
    ...     raise_unterminated([0, 4], [0.1, 0.2], [3, 50], what="the balance", reason="cap")
    ... except ConvergenceError as e:
    ...     print(e)
    the balance did not terminate at x_c = 0.2 m (reason=cap, iterations=50)
    >>> raise_unterminated([0, 0], [0.1, 0.2], [3, 5], what="the balance", reason="cap")
    """
    stuck = np.flatnonzero(unterminated)
    if stuck.size:
        i = int(stuck[0])
        raise ConvergenceError(
            f"{what} did not terminate at x_c = {positions[i]:.6g} m",
            reason=reason,
            iterations=int(iterations[i]),
        )
