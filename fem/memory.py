"""Memory of the LU factors of the elastic block, estimated before the factorisation.

Every solution method factorises the elastic block with MUMPS LU. Its factors grow
faster than its DOFs (nested dissection of a 3-D mesh: memory ~ n^(4/3) in theory); a
mesh refined for short wavelengths over the whole contact zone can need far more memory
than the machine has, and MUMPS then fails only after the meshing and the analysis,
with INFOG(1) = -13 (a Fortran ALLOCATE failed). :func:`check_factor_memory` refuses
such a mesh as soon as its DOFs are known, from the law

    M(n) = M_ref (n / n_ref)^p [MB],   n_ref = 63183, M_ref = 772 MB, p = 1.4,

fitted on the 18 stored finite-element meshes (``validation/reference/*__fem__*.json``,
MUMPS INFOG(22) against the DOFs, 63 to 301 thousand DOFs): the measured memory is 0.98
to 1.25 times the law (the Fig. 6 meshes, whose refined zone is longer, lie highest),
so the law errs low and refuses only meshes that cannot fit. Example: white-noise
roughness sampled at a/20 asks for 4 elements per 0.53 mm wavelength over the contact
zone, 1.69 million DOFs, M = 77 GB (measured here: MUMPS failed after 104 s; refused now
after the meshing, 15 s).
"""

from __future__ import annotations

import os

from filters import _validate as v
from filters.errors import ResolutionError

__all__ = ["factor_memory_mb", "available_memory_mb", "check_factor_memory", "SKIP_VARIABLE"]

#: DOFs and LU factor memory [MB] of the reference point of the law (dipped joint at
#: 100 kN, coarse level).
REFERENCE_DOFS, REFERENCE_MB = 63183, 772.0
#: Exponent of the law (fitted: 1.40 on the dipped joint's meshes, 1.46 on all 18).
EXPONENT = 1.4
#: Environment variable that turns the check off when set to 0 (a machine whose memory
#: the kernel over-reports, or a MUMPS out-of-core run).
SKIP_VARIABLE = "CONTACT_FILTERS_FEM_MEMORY_CHECK"


def factor_memory_mb(dofs: int) -> float:
    """Estimated LU factor memory [MB] of an elastic block of ``dofs`` DOFs (an integer
    >= 1; module law). TypeError or ValueError otherwise.

    Examples
    --------
    >>> round(factor_memory_mb(301224))  # the finer dipped mesh at 100 kN took 6951 MB
    6874
    """
    dofs = v.integer("dofs", dofs, 1)
    return REFERENCE_MB * (dofs / REFERENCE_DOFS) ** EXPONENT


def available_memory_mb() -> float | None:
    """Memory available to new allocations on this machine [MB] (Linux MemAvailable), or
    None where the kernel does not say."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def check_factor_memory(dofs: int, *, hint: str = "", comm=None) -> None:
    """Raise ResolutionError when the factors of ``dofs`` DOFs cannot fit in memory.

    The estimate (:func:`factor_memory_mb`) is compared with the memory available on
    the machines of the ranks of ``comm`` (each host counted once); no check where that
    is unknown or when the environment variable ``CONTACT_FILTERS_FEM_MEMORY_CHECK`` is 0.

    Parameters
    ----------
    dofs : int
        Global DOFs of the elastic block.
    hint : str
        What made the mesh this fine (appended to the message).
    comm : mpi4py communicator or None
        The ranks that share the factorisation (None: this process alone).

    Raises
    ------
    TypeError, ValueError
        ``dofs`` is not an integer >= 1.
    ResolutionError
        Naming the DOFs, the estimate and the memory available.
    """
    need = factor_memory_mb(dofs)  # checks dofs
    if os.environ.get(SKIP_VARIABLE, "1").strip() == "0":
        return
    mine = available_memory_mb()
    if comm is not None and comm.size > 1:
        import socket

        hosts = dict(comm.allgather((socket.gethostname(), mine)))
        if any(m is None for m in hosts.values()):
            return
        available = sum(hosts.values())
    elif mine is None:
        return
    else:
        available = mine
    if need > available:
        raise ResolutionError(
            f"mesh too fine for this machine's memory: {dofs} DOFs need about "
            f"{need / 1024:.3g} GB of LU factors (fem.memory law), {available / 1024:.3g} GB "
            f"are available{hint}; lower resolution or per_wavelength (>= 4), or low-pass "
            f"the roughness: the mesh resolves its shortest wavelength (set "
            f"{SKIP_VARIABLE}=0 to try anyway)"
        )
