"""Ensemble parallelism of the reference generation on MPI: groups of ranks, one point
each at a time, a shared work counter.

``mpiexec -n N`` (or ``srun -n N``) runs N copies of the generation; each copy calls
:func:`validation.cases.generate` with ``comm=MPI.COMM_WORLD``. The ranks are split into
N / K groups of K consecutive ranks (:func:`split`, ``ranks_per_point=K``); each group
computes one point at a time (a model that takes the option ``comm`` gets the group's
communicator, so the finite elements solve one point on K ranks; any other model runs on
the group's first rank). A group takes its next point from a shared counter
(:class:`WorkCounter`, a file under an exclusive ``flock``), so a group that drew cheap
points takes more of them: the finite-element points of one case differ tenfold in cost,
and a static split would leave ranks idle. Every group appends its points to the one
checkpoint of the case (:class:`validation.store.Checkpoint`), and rank 0 writes the
final files once every point is done.

mpi4py is imported only by :func:`world` (when the process was started by an MPI
launcher), so non-MPI use needs nothing of MPI. The lock files need a file system with
working ``flock`` across the processes (a local disk; on a cluster, a shared file system
mounted with locking, e.g. Lustre with ``-o flock``, or NFSv4).
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

__all__ = ["LAUNCHER_VARIABLES", "SerialComm", "world", "split", "WorkCounter", "PointError"]

#: Environment variables an MPI launcher sets in the processes it starts (MPICH/Hydra
#: and Intel MPI: PMI_SIZE; Open MPI: OMPI_COMM_WORLD_SIZE; PMIx, as from srun --mpi=pmix:
#: PMIX_RANK).
LAUNCHER_VARIABLES = ("PMI_SIZE", "OMPI_COMM_WORLD_SIZE", "PMIX_RANK")


class PointError(RuntimeError):
    """A point of an MPI generation failed on another rank (the message names the
    rank, the point and the error)."""


class SerialComm:
    """The communicator of a run without MPI: one rank, collectives that return their
    argument. Offers the few calls :func:`validation.cases.generate` makes."""

    rank = 0
    size = 1

    def bcast(self, obj, root: int = 0):
        """``obj``."""
        return obj

    def allgather(self, obj) -> list:
        """``[obj]``."""
        return [obj]

    def Barrier(self) -> None:  # noqa: N802 (the mpi4py name)
        """Nothing to wait for."""

    def Split(self, color: int = 0, key: int = 0) -> SerialComm:  # noqa: N802
        """Itself."""
        return self


def world():
    """``MPI.COMM_WORLD`` when this process was started by an MPI launcher with more than
    one rank (:data:`LAUNCHER_VARIABLES`), else None; mpi4py is imported only in the
    first case. For the command line, which does not know whether it runs under
    ``mpiexec``.
    """
    if not any(v in os.environ for v in LAUNCHER_VARIABLES):
        return None
    from mpi4py import MPI

    return MPI.COMM_WORLD if MPI.COMM_WORLD.size > 1 else None


def split(comm, ranks_per_point: int = 1):
    """The group of ``comm``'s ranks this rank computes points with.

    Groups are ``ranks_per_point`` consecutive ranks (rank // ranks_per_point), so on a
    cluster a group's ranks usually share a node.

    Parameters
    ----------
    comm : mpi4py communicator or SerialComm
        All ranks of the generation.
    ranks_per_point : int
        Ranks per group, >= 1, dividing ``comm.size``.

    Returns
    -------
    (group, index, count)
        The group's communicator, this group's index and the number of groups.

    Raises
    ------
    ValueError
        When ``ranks_per_point`` is not a positive integer dividing the number of ranks
        (the message lists the divisors).

    Examples
    --------
    >>> group, index, count = split(SerialComm(), 1)
    >>> group.size, index, count
    (1, 0, 1)
    """
    if isinstance(ranks_per_point, bool) or not isinstance(ranks_per_point, int):
        raise TypeError(f"ranks_per_point must be an int, got {type(ranks_per_point).__name__}")
    n = comm.size
    if ranks_per_point < 1 or n % ranks_per_point:
        divisors = [k for k in range(1, n + 1) if n % k == 0]
        raise ValueError(
            f"ranks_per_point must divide the number of MPI ranks ({n}), got "
            f"{ranks_per_point}; choose one of {divisors}"
        )
    index = comm.rank // ranks_per_point
    if ranks_per_point == 1 and n == 1:
        return comm, 0, 1
    return comm.Split(color=index, key=comm.rank), index, n // ranks_per_point


class WorkCounter:
    """A counter in a file, shared by the processes of one generation: :meth:`claim`
    returns 0, 1, 2, ... once each across all of them (read and increment under an
    exclusive ``flock``).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> c = WorkCounter(pathlib.Path(tempfile.mkdtemp()) / "n.counter")
    >>> c.reset(); [c.claim() for _ in range(3)]
    [0, 1, 2]
    """

    def __init__(self, path: Path) -> None:
        self.path = Path(path)

    def reset(self, value: int = 0) -> None:
        """Set the next claim to ``value`` (the first rank, before the others claim)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("w") as fh:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
            fh.write(f"{int(value)}\n")
            fh.flush()
            os.fsync(fh.fileno())

    def claim(self) -> int:
        """The next index (and advance the counter)."""
        fd = os.open(self.path, os.O_RDWR)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
            value = int(os.pread(fd, 64, 0).decode().strip() or 0)
            text = f"{value + 1}\n".encode()
            os.ftruncate(fd, 0)
            os.pwrite(fd, text, 0)
            return value
        finally:
            os.close(fd)  # releases the lock

    def remove(self) -> None:
        """Delete the counter file."""
        self.path.unlink(missing_ok=True)
