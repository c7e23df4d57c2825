"""The condensed contact solver: the block factorised once, the contact solved on its face.

The elastic block is linear; only the contact is not. With the DOFs split into the
Dirichlet ones (far faces, bottom, symmetry planes), the vertical DOFs Z of the contact
face inside the refined zone, and the rest, the discrete problem of the variational
inequality in :mod:`fem.contact` (``A u = b(s) - E_Z lambda`` with ``u_z <= ub`` on the
contact face, lambda >= 0 the contact forces on the block, s the far-field load) reduces
on Z to

    u_Z = s w_Z - C lambda,    C = (A^{-1})_ZZ,    w = A^{-1} b(1),

and the contact conditions become the linear complementarity problem of
:mod:`fem.complementarity` with g0 = ub_Z - s w_Z. ``A`` (the matrix the SNES path
factorises at every Newton step) is factorised ONCE per mesh by MUMPS; C comes from the
Schur complement of A on Z that MUMPS forms during that factorisation (serial:
``C = S^{-1}``, ``S = A_ZZ - A_Zr A_rr^{-1} A_rZ``), or from multi-right-hand-side solves
``A X = E_Z`` (under MPI, where PETSc does not offer MUMPS Schur complements). Every
position, the smooth surface and each load iteration then costs one back-substitution for
the far-field response of a new wheel position and a dense solve on the face; the full
displacement (for the pressure, the patch and :func:`fem.write_fields`) is one more
back-substitution, after which the vertical DOFs of the contact face outside the zone are
checked to be open (the problem solved is the SNES one, not a truncated one).

References
----------
P. Wriggers, *Computational Contact Mechanics*, 2nd ed., Springer 2006, section 6.3
(static condensation onto the contact DOFs); MUMPS 5 user's guide, section 5.14 (Schur
complement), ICNTL(19).
"""

from __future__ import annotations

import ctypes
import dataclasses
import time
from dataclasses import dataclass
from typing import NamedTuple

import dolfinx_solver  # noqa: F401  (must precede dolfinx and petsc4py)
import numpy as np
from dolfinx.fem import petsc as fem_petsc
from mpi4py import MPI
from petsc4py import PETSc
from scipy import linalg
from threadpoolctl import threadpool_limits

from filters.errors import ContactEdgeError, ConvergenceError

from .complementarity import FaceSolution, solve_face
from .memory import factor_memory_mb

__all__ = ["FactorStats", "CondensedContact", "STRATEGIES", "spd_inverse"]

#: How the compliance of the zone is formed: MUMPS Schur complement (serial only),
#: multi-right-hand-side solves, or "auto" (Schur in serial, columns under MPI).
STRATEGIES = ("auto", "schur", "columns")

#: Right-hand sides per multi-RHS block of the "columns" strategy.
COLUMN_BLOCK = 64
#: MUMPS INFOG(1) of a failed Fortran ALLOCATE (out of memory; MUMPS users' guide, sec. 8).
MUMPS_ALLOCATION_FAILED = -13

#: Far-field responses kept (one per wheel position of a group).
FAR_CACHE = 8


class FarResponse(NamedTuple):
    """Response of the block to a 1 N far-field load at one wheel position.

    Attributes
    ----------
    field : ndarray
        Displacement w [um/N] at the owned DOFs.
    zone : ndarray
        w at the zone DOFs, in their global order [um/N].
    rhs : ndarray
        The right-hand side b(1) [um/N x stiffness = N/N] at the owned DOFs.
    """

    field: np.ndarray
    zone: np.ndarray
    rhs: np.ndarray


@dataclass(frozen=True)
class FactorStats:
    """The one factorisation of a condensed model: how the compliance was formed
    (``strategy``, "schur" or "columns"), its size (``zone_dofs``, the vertical DOFs of the
    contact face in the refined zone), the wall times of the MUMPS analysis and
    factorisation and of forming C [s], the entries in the factors (MUMPS INFOG(29)), the
    memory the factorisation used on all ranks [MB] (INFOG(22)) and its floating-point
    operations (RINFOG(3))."""

    strategy: str
    zone_dofs: int
    factor_time_s: float
    compliance_time_s: float
    factor_nnz: int
    factor_memory_mb: int
    factor_flops: float


def _petsc_lib():
    """The PETSc shared library petsc4py is linked to (for calls petsc4py does not wrap)."""
    lib = ctypes.CDLL(PETSc.__file__)  # dlsym also searches its dependencies (libpetsc)
    vp = ctypes.c_void_p
    lib.MatFactorSetSchurIS.argtypes = [vp, vp]
    lib.MatFactorGetSchurComplement.argtypes = [
        vp,
        ctypes.POINTER(vp),
        ctypes.POINTER(ctypes.c_int),
    ]
    lib.MatFactorRestoreSchurComplement.argtypes = [vp, ctypes.POINTER(vp), ctypes.c_int]
    lib.MatDenseGetArrayRead.argtypes = [vp, ctypes.POINTER(ctypes.POINTER(ctypes.c_double))]
    lib.MatDenseRestoreArrayRead.argtypes = [vp, ctypes.POINTER(ctypes.POINTER(ctypes.c_double))]
    return lib


#: Columns per block of the in-place triangle copies of :func:`spd_inverse`.
_TRIANGLE_BLOCK = 512


def _symmetrise_lower(a: np.ndarray) -> None:
    """Set the lower triangle of ``a`` to that of ``(a + a^T) / 2``, in place, by column
    blocks (no n x n temporary)."""
    n = a.shape[0]
    for j0 in range(0, n, _TRIANGLE_BLOCK):
        j1 = min(j0 + _TRIANGLE_BLOCK, n)
        a[j0:, j0:j1] = 0.5 * (a[j0:, j0:j1] + a[j0:j1, j0:].T)


def _mirror_lower(a: np.ndarray) -> None:
    """Copy the lower triangle of ``a`` onto its upper one, in place, by column blocks."""
    n = a.shape[0]
    for j0 in range(0, n, _TRIANGLE_BLOCK):
        j1 = min(j0 + _TRIANGLE_BLOCK, n)
        a[j0:j1, j1:] = a[j1:, j0:j1].T
        blk = a[j0:j1, j0:j1]
        a[j0:j1, j0:j1] = np.tril(blk) + np.tril(blk, -1).T


def spd_inverse(stiff: np.ndarray) -> np.ndarray:
    """The inverse of the symmetric part of ``stiff`` (n x n, positive definite), computed
    in place in ``stiff`` (Fortran order) by LAPACK potrf + potri: n^3 flops, against
    7n^3/3 for a Cholesky solve with the identity, and no n x n temporaries.

    Raises
    ------
    ConvergenceError
        When the matrix is not positive definite (LAPACK info > 0).

    Examples
    --------
    >>> a = np.asfortranarray([[4.0, 2.0], [2.0, 3.0]])
    >>> spd_inverse(a).round(6).tolist()
    [[0.375, -0.25], [-0.25, 0.5]]
    """
    if not (stiff.ndim == 2 and stiff.shape[0] == stiff.shape[1] and stiff.flags.f_contiguous):
        raise ValueError("stiff must be a square Fortran-ordered array")
    _symmetrise_lower(stiff)
    for name in ("potrf", "potri"):
        (fn,) = linalg.lapack.get_lapack_funcs((name,), (stiff,))
        out, info = (
            fn(stiff, lower=1, overwrite_a=1)
            if name == "potrf"
            else fn(stiff, lower=1, overwrite_c=1)
        )
        if info != 0:
            raise ConvergenceError(
                "the condensed stiffness of the contact face is not positive definite",
                reason=f"LAPACK {name} info = {info}",
            )
        if out is not stiff and not np.shares_memory(out, stiff):
            stiff[...] = out
    _mirror_lower(stiff)
    return stiff


def _check(code: int, what: str) -> None:
    if code != 0:
        raise ConvergenceError(f"PETSc {what} failed", reason=f"PetscErrorCode {code}")


class CondensedContact:
    """The factorised block of a :class:`fem.contact.ContactModel` and its face problem.

    Parameters
    ----------
    model : fem.contact.ContactModel
        A model built with ``method="condensed"`` (its matrix ``_A_lin``, boundary
        conditions, contact DOFs, layout and bounds are used).
    strategy : {"auto", "schur", "columns"}
        How the compliance is formed (:data:`STRATEGIES`).
    petsc_options : dict or None
        ``mat_mumps_*`` options for the factorisation (others are ignored here).
    """

    def __init__(self, model, *, strategy: str = "auto", petsc_options: dict | None = None):
        if strategy not in STRATEGIES:
            raise ValueError(f"strategy must be one of {STRATEGIES}, got {strategy!r}")
        self.model = model
        self.comm = model.comm
        if strategy == "auto":
            strategy = "schur" if self.comm.size == 1 else "columns"
        if strategy == "schur" and self.comm.size > 1:
            raise ValueError("strategy='schur' needs one rank (PETSc: no parallel MUMPS Schur)")
        self.rhs_solves = 0
        self.factorisations = 0
        self._far: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        self._last_active: np.ndarray | None = None
        self._select_zone()
        self._factorise(strategy, petsc_options or {})

    # ------------------------------------------------------------------ set-up
    def _select_zone(self) -> None:
        """The contact-face DOFs inside the refined zone, in one global order."""
        m = self.model
        lay = m.layout
        xyz = m.contact_xyz
        tol = 1e-9 * max(1.0, lay.x_max - lay.x_min)
        inside = (
            (xyz[:, 0] >= lay.zone_x[0] - tol)
            & (xyz[:, 0] <= lay.zone_x[1] + tol)
            & (xyz[:, 1] >= lay.zone_y[0] - tol)
            & (xyz[:, 1] <= lay.zone_y[1] + tol)
        )
        self.in_zone = inside  # over model.contact_dofs (owned, local)
        im = m.V.dofmap.index_map
        bs = m.V.dofmap.index_map_bs
        mine = bs * im.local_range[0] + m.contact_dofs[inside].astype(np.int64)
        everyone = np.concatenate(self.comm.allgather(mine))
        self.zone_global = np.sort(everyone)
        self.n_zone = int(self.zone_global.size)
        if self.n_zone == 0:
            raise ContactEdgeError("no contact-face DOF inside the refined zone: raise resolution")
        # where this rank's zone DOFs sit in the global order (contact_dofs are sorted)
        self._where = np.searchsorted(self.zone_global, mine)

    def _factorise(self, strategy: str, petsc_options: dict) -> None:
        from .contact import _ksp

        m = self.model
        A = m._A_lin
        self.ksp = _ksp(A, "condensed", "preonly", "lu")
        pc = self.ksp.getPC()
        pc.setFactorSolverType("mumps")
        mumps = {k: v for k, v in petsc_options.items() if k.startswith("mat_mumps_")}
        if mumps:
            opts = PETSc.Options()
            for k, v in mumps.items():
                opts[f"{self.ksp.getOptionsPrefix()}{k}"] = v
            self.ksp.setFromOptions()
        t0 = time.perf_counter()
        schur_is = None
        if strategy == "schur":
            pc.setFactorSetUpSolverType()
            lib = _petsc_lib()
            idx = self.zone_global.astype(PETSc.IntType)
            schur_is = PETSc.IS().createGeneral(idx, comm=self.comm)
            _check(
                lib.MatFactorSetSchurIS(pc.getFactorMatrix().handle, schur_is.handle), "Schur IS"
            )
        self.ksp.setUp()
        self.factorisations += 1
        self._check_factor()
        factor_time = time.perf_counter() - t0
        t1 = time.perf_counter()
        if strategy == "schur":
            self.compliance = self._compliance_from_schur(lib)
            schur_is.destroy()
        else:
            self.compliance = self._compliance_from_columns()
        F = pc.getFactorMatrix()
        self.stats = FactorStats(
            strategy=strategy,
            zone_dofs=self.n_zone,
            factor_time_s=factor_time,
            compliance_time_s=time.perf_counter() - t1,
            factor_nnz=int(F.getMumpsInfog(29)),
            factor_memory_mb=int(F.getMumpsInfog(22)),
            factor_flops=float(F.getMumpsRinfog(3)),
        )

    def _check_factor(self) -> None:
        pc = self.ksp.getPC()
        failed = pc.getFailedReason()
        info = pc.getFactorMatrix().getMumpsInfog(1)
        if failed != PETSc.PC.FailedReason.NOERROR or info < 0:
            reason = f"PC failed reason {failed}, MUMPS INFOG(1) = {info}"
            if info == MUMPS_ALLOCATION_FAILED:
                raise ConvergenceError(
                    f"MUMPS could not allocate the LU factors of the elastic block "
                    f"({self.model.dofs} DOFs, about "
                    f"{factor_memory_mb(self.model.dofs) / 1024:.3g} GB by fem.memory): out "
                    "of memory; remedy: lower resolution or per_wavelength, or run on more "
                    "memory",
                    reason=reason,
                )
            raise ConvergenceError(
                "MUMPS factorisation of the elastic block failed; remedy: check the mesh "
                "and the boundary conditions, or raise mat_mumps_icntl_14",
                reason=reason,
            )

    def _compliance_from_schur(self, lib) -> np.ndarray:
        F = self.ksp.getPC().getFactorMatrix()
        S = ctypes.c_void_p()
        status = ctypes.c_int()
        _check(
            lib.MatFactorGetSchurComplement(F.handle, ctypes.byref(S), ctypes.byref(status)),
            "MatFactorGetSchurComplement",
        )
        ptr = ctypes.POINTER(ctypes.c_double)()
        _check(lib.MatDenseGetArrayRead(S, ctypes.byref(ptr)), "MatDenseGetArrayRead")
        n = self.n_zone
        # column-major storage: the transpose of the C-order view is S, Fortran-ordered
        stiff = np.array(np.ctypeslib.as_array(ptr, shape=(n, n)).T, order="F")
        lib.MatDenseRestoreArrayRead(S, ctypes.byref(ptr))
        lib.MatFactorRestoreSchurComplement(F.handle, ctypes.byref(S), status.value)
        with threadpool_limits(limits=1, user_api="blas"):  # see fem.complementarity
            return spd_inverse(stiff)

    def _compliance_from_columns(self) -> np.ndarray:
        A = self.model._A_lin
        F = self.ksp.getPC().getFactorMatrix()
        rows = A.getOwnershipRange()
        n_local = rows[1] - rows[0]
        n_global = A.getSize()[0]
        mine_local = self.zone_global[self._where] - rows[0]  # my zone rows, local index
        block_rows = []
        for start in range(0, self.n_zone, COLUMN_BLOCK):
            cols = np.arange(start, min(start + COLUMN_BLOCK, self.n_zone))
            B = PETSc.Mat().createDense([(n_local, n_global), (None, cols.size)], comm=self.comm)
            B.setUp()
            arr = B.getDenseArray()
            arr[:] = 0.0
            g = self.zone_global[cols]
            own = (g >= rows[0]) & (g < rows[1])
            arr[g[own] - rows[0], np.flatnonzero(own)] = 1.0
            B.assemble()
            X = PETSc.Mat().createDense([(n_local, n_global), (None, cols.size)], comm=self.comm)
            X.setUp()
            X.assemble()
            F.matSolve(B, X)
            self.rhs_solves += cols.size
            block_rows.append(X.getDenseArray()[mine_local, :].copy())
            B.destroy()
            X.destroy()
        local = np.hstack(block_rows) if block_rows else np.zeros((0, self.n_zone))
        pieces = self.comm.allgather((self._where, local))
        c = np.empty((self.n_zone, self.n_zone))
        for where, part in pieces:
            c[where] = part
        return 0.5 * (c + c.T)

    def _unit_far_rhs(self):
        """b(1): the right-hand side of the far-field condition of a 1 N load at the
        model's current wheel position (its far-field state is restored)."""
        m = self.model
        load = getattr(m, "_far_load", None)
        m._set_far_load(1.0)
        b = fem_petsc.create_vector(m.V)
        with b.localForm() as loc:
            loc.set(0.0)
        fem_petsc.apply_lifting(b, [m._a_lin_form], bcs=[m.bcs])
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        fem_petsc.set_bc(b, m.bcs)
        if load is None:
            del m._far_load
        else:
            m._set_far_load(load)
        return b

    # ------------------------------------------------------------------ solves
    def _solve(self, rhs, out) -> None:
        self.ksp.solve(rhs, out)
        self.rhs_solves += 1
        reason = self.ksp.getConvergedReason()
        if reason <= 0:
            raise ConvergenceError(
                "back-substitution with the factorised block failed",
                reason=f"KSP {reason}, PC failed reason {self.ksp.getPC().getFailedReason()}",
                iterations=self.ksp.getIterationNumber(),
                residual=self.ksp.getResidualNorm(),
            )

    def _gather_zone(self, local: np.ndarray) -> np.ndarray:
        """A zone array in the global order from each rank's own entries."""
        out = np.empty(self.n_zone)
        for where, part in self.comm.allgather((self._where, local)):
            out[where] = part
        return out

    def far_response(self) -> FarResponse:
        """The displacement per newton of far-field load at the model's current wheel
        position (cached per position)."""
        m = self.model
        xc = float(m.xc.value)
        if xc in self._far:
            return self._far[xc]
        b = self._unit_far_rhs()
        x = b.duplicate()
        self._solve(b, x)
        w = x.getArray().copy()
        out = FarResponse(
            w, self._gather_zone(w[m.contact_dofs[self.in_zone]]), b.getArray().copy()
        )
        b.destroy()
        x.destroy()
        if len(self._far) >= FAR_CACHE:
            self._far.pop(next(iter(self._far)))
        self._far[xc] = out
        return out

    def _gap_tol(self) -> float:
        """Gap [um] below which a DOF counts as in contact (1e-9 of delta0, as the SNES path)."""
        m = self.model
        return 1e-9 * max(float(m.scene.approach), 1e-12) / m.scale

    def face(self, far_load: float, *, total: float | None = None, shift_guess: float = 0.0):
        """Solve the face problem at the model's approach, position and surface.

        Parameters
        ----------
        far_load : float
            Far-field load s [N].
        total : float or None
            Force [N] on the modelled part of the block (P / symmetry factor) at constant
            load; None: at the model's approach.
        shift_guess : float
            Guess of the approach to add [um] (constant load).

        Returns
        -------
        FaceSolution
        """
        m = self.model
        w_zone = self.far_response().zone
        ub = self._gather_zone(m._bound()[self.in_zone] / m.scale)
        g0 = ub - far_load * w_zone
        last = self._last_active
        sol = solve_face(
            self.compliance,
            g0,
            total=total,
            active=last if last is not None and last.size == g0.size else None,
            shift_guess=shift_guess,
            gap_tol=self._gap_tol(),
        )
        self._last_active = sol.active
        return sol

    def contact_forces(self, sol: FaceSolution) -> np.ndarray:
        """Nodal contact forces [N] at ``model.contact_dofs`` (zero outside the zone)."""
        f = np.zeros(self.model.contact_dofs.size)
        f[self.in_zone] = sol.forces[self._where]
        return f

    def contact_active(self, sol: FaceSolution) -> np.ndarray:
        """In-contact mask over ``model.contact_dofs`` (gap <= 1e-9 delta0)."""
        act = np.zeros(self.model.contact_dofs.size, dtype=bool)
        act[self.in_zone] = sol.gaps[self._where] <= self._gap_tol()
        return act

    def recover(self, sol: FaceSolution, far_load: float) -> float:
        """Set ``model.u`` to the full displacement [um] of the face solution; check that
        the contact face outside the zone stays open; return the residual
        ``||A u - b(s) + E_Z lambda||`` [N]."""
        m = self.model
        far = self.far_response()
        rhs = fem_petsc.create_vector(m.V)
        with rhs.localForm() as loc:
            loc.set(0.0)
        forces = np.zeros(far.field.size)
        forces[m.contact_dofs[self.in_zone]] = sol.forces[self._where]
        rhs.getArray()[:] = -forces
        x = rhs.duplicate()
        self._solve(rhs, x)
        n = far.field.size
        m.u.x.array[:n] = far_load * far.field + x.getArray()
        m.u.x.scatter_forward()
        # residual of the equilibrium A u = s b(1) - E_Z lambda (zero at the Dirichlet rows)
        m._A_lin.mult(m.u.x.petsc_vec, x)
        r = x.getArray() - far_load * far.rhs + forces
        residual = np.sqrt(self.comm.allreduce(float(r @ r), op=MPI.SUM))
        rhs.destroy()
        x.destroy()
        outside = ~self.in_zone
        gap = m._bound()[outside] - m.scale * m.u.x.array[m.contact_dofs[outside]]
        tol = self._gap_tol() * m.scale
        worst = self.comm.allreduce(float(gap.min()) if gap.size else np.inf, op=MPI.MIN)
        if worst < -tol:
            raise ContactEdgeError(
                f"the contact reaches beyond the refined zone (gap {worst:.3g} m outside it): "
                "enlarge it (zone_margin) or the block (block_size)"
            )
        return float(residual)

    def statistics(self) -> dict:
        """Factorisation and solve counts of this model (JSON-ready)."""
        counts = {"factorisations": self.factorisations, "rhs_solves": self.rhs_solves}
        return {**dataclasses.asdict(self.stats), **counts}

    def close(self) -> None:
        """Destroy the PETSc objects (collective)."""
        for obj in ("ksp",):
            o = getattr(self, obj, None)
            if o is not None:
                o.destroy()
                setattr(self, obj, None)
