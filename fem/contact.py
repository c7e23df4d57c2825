"""Frictionless normal contact of a rigid wheel on an elastic block (DOLFINx + PETSc).

The rigid-wheel / effective-modulus equivalence
------------------------------------------------
Wheel and rail are both steel (E, nu). In frictionless normal contact of two
elastic half-spaces of the same material the tangential surface displacements
of the two bodies are equal and opposite (Dundurs' second constant is zero), so
they do not couple into the normal problem, and the normal displacements add:
the contact behaves as a rigid indenter with the combined initial gap
``h(x, y) = x^2 / (2 R) + y^2 / (2 R_t)`` pressed into ONE elastic half-space of
plane-strain modulus ``E_eff / (1 - nu_eff^2) = E* / 2`` (``scene.contact_modulus``).
The block here takes ``nu_eff = nu`` and ``E_eff = E / 2``. Only ``E_eff / (1 -
nu_eff^2)`` enters the half-space normal compliance, which tests/fem checks on
Hertz with another (E, nu) pair of the same contact modulus.

Gap
---
The wheel surface, lowered by the approach ``delta`` (measured from the mean plane
of the roughness), is the paraboloid ``z_w = h(x - x_c, y) - delta`` (a paraboloid,
not a sphere, so the gap is finite everywhere on the block: no square root of a
negative number far from the wheel). A point of the top face at height ``z_s``
(``z_s = r(x, y)``, entered in the gap on the flat block, or the node height when the
rough surface is meshed) with vertical displacement ``u_z`` satisfies

    g = h(x - x_c, y) - delta - z_s - u_z >= 0.

Methods
-------
``"condensed"`` (default)
    The same discrete problem as ``"active-set"`` (the bound on every vertical DOF of
    the contact face, the contact forces its multipliers), solved on the face: the
    elastic matrix is factorised once per mesh and the contact conditions are a linear
    complementarity problem on the refined zone's contact DOFs (:mod:`fem.condensed`,
    :mod:`fem.complementarity`); at constant load the total load is one more equation,
    so no load iterations are needed.
``"active-set"``
    PETSc SNES variational inequality ``vinewtonrsls`` (reduced-space active set)
    with the upper bound ``u_z <= h - delta - z_s`` on every vertical DOF of the
    contact face that carries no Dirichlet condition. The contact forces are the
    bound multipliers, ``-R_i`` of the elastic residual at those DOFs.
``"penalty"``
    ``int_top kappa <u_z - (h - delta - z_s)>_+ v_z ds`` added to the elastic residual,
    solved by (semismooth) Newton; ``kappa = penalty * E_eff / h_c``. The contact
    force is the penalty term itself.

Both sum the contact force on the contact face only, so reactions of constrained
DOFs (symmetry planes, far faces) never leak into the load.

Half-space from a truncated block
---------------------------------
The far faces and the bottom carry the Boussinesq point-load displacement
(:func:`fem.farfield.boussinesq_displacement`) of the current load, centred at the
wheel. At imposed approach the load is not known beforehand: it is updated from
the computed force until they agree (usually two solves); at constant load the
target load is used directly.

References
----------
K. L. Johnson, *Contact Mechanics*, CUP 1985, sections 3.2 and 5.1; seed paper,
Eqs (1)-(3) and (16); J. Dundurs, J. Appl. Mech. 36 (1969) 650.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import dolfinx_solver  # noqa: F401  (must precede dolfinx and petsc4py)
import numpy as np
import ufl
from dolfinx import default_scalar_type, fem, plot
from dolfinx.fem import petsc as fem_petsc
from dolfinx.io import gmsh as dgmsh
from mpi4py import MPI
from petsc4py import PETSc

from filters.errors import ContactEdgeError, ConvergenceError
from filters.hertz import hertz_elliptical
from filters.scene import Scene
from meshes.block import TAGS, BlockLayout, MeshReport, build_flat_block, build_rough_block

from .farfield import boussinesq_displacement
from .memory import check_factor_memory
from .options import METHODS, Options

__all__ = ["METHODS", "ContactPatch", "SolverStats", "ContactResult", "ContactModel"]

#: Unit of the displacement unknown [m] (micrometre).
DISPLACEMENT_UNIT = 1e-6

_counter = [0]


def _prefix(name: str) -> str:
    _counter[0] += 1
    return f"fem_{name}{_counter[0]}_"


def _ksp(matrix, name: str, ksp_type: str, pc_type: str):
    """A KSP on ``matrix`` with a unique options prefix ``fem_<name><n>_``."""
    ksp = PETSc.KSP().create(matrix.getComm())
    ksp.setOptionsPrefix(_prefix(name))
    ksp.setOperators(matrix)
    ksp.setType(ksp_type)
    ksp.getPC().setType(pc_type)
    return ksp


@dataclass(frozen=True)
class ContactPatch:
    """Where the wheel touches, from the nodal contact forces.

    Attributes
    ----------
    extent_x, extent_y : float
        Extent of the contact patch along x and y [m] (nodes in contact; biased by up to
        one element).
    semi_length, semi_width : float
        Contact semi-axes from the second moments of the contact pressure [m]:
        ``a^2 = 5 int p (x - x_bar)^2 / int p`` (exact for the Hertz ellipsoidal
        pressure), likewise ``b`` with y.
    centroid : float
        Pressure centroid x_bar [m].
    line_x, line_p : ndarray
        Contact pressure [Pa] along the centre line y = 0 at x [m].
    """

    extent_x: float
    extent_y: float
    semi_length: float
    semi_width: float
    centroid: float
    line_x: np.ndarray = field(repr=False, compare=False)
    line_p: np.ndarray = field(repr=False, compare=False)


@dataclass(frozen=True)
class SolverStats:
    """What one contact solve cost.

    Attributes
    ----------
    method : str
        Contact method (module docstring).
    solves : int
        Contact solves (far-field updates and load iterations).
    residual : float
        Final residual norm [N]: SNES's, or ``||A u - b + E lambda||`` of the recovered
        field on the condensed path.
    wall_time, cpu_time : float
        Time of this solve [s] (set-up excluded; see :attr:`ContactModel.setup_time`).
    newton_iterations, linear_iterations : int
        SNES Newton and KSP iterations, totals over the solves (SNES paths; 0 condensed).
    active_set_iterations : int
        Active-set (pivoting) iterations on the contact face (condensed path; 0 else).
    factorisations : int
        LU factorisations this result needed: one per Newton step on the SNES paths
        (vinewtonrsls factorises the reduced Jacobian at each); 0 on the condensed path,
        whose one factorisation per mesh is in :meth:`ContactModel.statistics`.
    rhs_solves : int
        Back-substitutions (right-hand sides) with the factorised matrix.
    """

    method: str
    solves: int
    residual: float
    wall_time: float
    cpu_time: float
    newton_iterations: int = 0
    linear_iterations: int = 0
    active_set_iterations: int = 0
    factorisations: int = 0
    rhs_solves: int = 0


@dataclass(frozen=True, eq=False)
class ContactResult:
    """One finite-element contact solve.

    Attributes
    ----------
    force : float
        Total contact force P [N] (whole contact, symmetry accounted for).
    approach : float
        Approach delta of the wheel [m], from the mean plane of the roughness.
    position : float
        Wheel-centre x_c [m].
    patch : ContactPatch
        Extent, semi-axes, centroid and centre-line pressure of the contact.
    solver : SolverStats
        Iterations, residual and time of the solve.
    dofs : int
        Global number of displacement DOFs.
    mesh : MeshReport
    far_field_load : float
        Load of the Boussinesq far-field condition used [N].
    stiffness : float
        Contact stiffness dF/d delta [N/m] measured by the load balance (secant of its
        last iterates); NaN for a solve at imposed approach.
    """

    force: float
    approach: float
    position: float
    patch: ContactPatch
    solver: SolverStats = field(repr=False)
    dofs: int
    mesh: MeshReport = field(repr=False)
    far_field_load: float
    stiffness: float = float("nan")

    def __getattr__(self, name: str):
        # ``result.newton_iterations`` and ``result.residual`` read the solver's
        # (reports/renders.py records them beside each stored field)
        if name in ("newton_iterations", "residual"):
            return getattr(self.solver, name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")


#: Largest equilibrium residual [in P0] a converged solve may leave: 1e3 times the SNES
#: absolute floor (1e-9 P0, ``_build_snes``) and 1e-6 P0, the default load_rtol (the
#: residuals measured at the defaults are 1e-15 to 1e-14 P0).
RESIDUAL_BOUND = 1e-6


def _default_petsc_options(method: str) -> dict:
    opts = {
        "ksp_type": "preonly",
        "pc_type": "lu",
        "pc_factor_mat_solver_type": "mumps",
        "snes_linesearch_type": "basic",
        "snes_max_it": 50,
        "snes_rtol": 1e-10,
        "snes_stol": 0.0,
    }
    if method == "active-set":
        opts["snes_type"] = "vinewtonrsls"
    else:
        opts["snes_type"] = "newtonls"
    return opts


class ContactModel:
    """A meshed block, its compiled forms and solvers, reused across solves.

    Parameters
    ----------
    scene : Scene
        Wheel/rail scene (radii R, R_t [m]; E [Pa], nu).
    layout : BlockLayout
        Block geometry and sizes (:func:`meshes.block.block_layout`).
    surface : callable or None
        ``surface(x, y) -> r`` [m], the roughness height; None for a smooth surface.
    method : {"condensed", "active-set", "penalty"}
        Contact method (module docstring).
    geometry : {"flat", "rough"}
        ``"flat"``: flat top, the roughness enters the gap (one mesh serves every
        wheel position in the refined zone); ``"rough"``: the rough surface is meshed.
    degree : int
        Lagrange degree of the displacement, 1 or 2.
    penalty : float
        Dimensionless penalty factor, kappa = penalty * E_eff / h_c, > 0.
    petsc_options : dict or None
        Extra SNES/KSP options (merged over the defaults: MUMPS LU, basic line search);
        on the condensed path only the ``mat_mumps_*`` ones apply (its factorisation).
    far_field_rtol : float
        Relative mismatch between the computed load and the far-field load below
        which the approach-controlled solve stops, > 0.
    max_far_field_updates : int
        At most this many solves for the far-field update.
    far_field : {"boussinesq", "fixed"}
        Far faces and bottom carry the Boussinesq displacement of the current load, or
        are fixed (only to measure what truncation costs).
    comm : MPI communicator
    """

    def __init__(
        self,
        scene: Scene,
        layout: BlockLayout,
        surface: Callable | None = None,
        *,
        method: str = "condensed",
        geometry: str = "flat",
        degree: int = 2,
        penalty: float = 1e3,
        petsc_options: dict | None = None,
        far_field_rtol: float = 1e-3,
        max_far_field_updates: int = 6,
        far_field: str = "boussinesq",
        comm=MPI.COMM_WORLD,
    ):
        t0 = time.perf_counter()
        # the same checks as every public call (fem.Options)
        Options(
            method=method, geometry=geometry, degree=degree, penalty=penalty, far_field=far_field
        )
        self.far_field = far_field
        self.scene = scene
        self.layout = layout
        self.method = method
        self.geometry = geometry
        self.comm = comm
        self.far_field_rtol = float(far_field_rtol)
        self.max_far_field_updates = int(max_far_field_updates)
        self.surface = surface if surface is not None else (lambda x, y: np.zeros_like(x))
        self.youngs_modulus = 0.5 * scene.youngs_modulus  # E_eff, module docstring
        self.poisson_ratio = scene.poisson_ratio
        self.symmetry_factor = {"quarter": 4.0, "half": 2.0, "full": 1.0}[layout.symmetry]

        self._build_mesh(geometry)
        self._build_spaces(degree)
        self._build_forms(penalty)
        self._build_solvers(petsc_options)
        self._have_guess = False
        self._position = math.nan
        self.surface_shift = 0.0
        self.setup_time = time.perf_counter() - t0

    # ------------------------------------------------------------------ set-up
    def _build_mesh(self, geometry: str) -> None:
        import gmsh

        own = not gmsh.isInitialized()
        if own:
            gmsh.initialize(interruptible=False)
        try:
            gmsh.option.setNumber("General.Terminal", 0)
            report = None
            if self.comm.rank == 0:
                if geometry == "flat":
                    report = build_flat_block(self.layout, order=1)
                else:
                    report = build_rough_block(self.layout, self.surface, order=2)
            self.mesh_report: MeshReport = self.comm.bcast(report, root=0)
            data = dgmsh.model_to_mesh(gmsh.model, self.comm, 0, gdim=3)
            if self.comm.rank == 0:
                gmsh.model.remove()
        finally:
            if own:
                gmsh.finalize()
        self.msh = data.mesh
        self.facet_tags = data.facet_tags

    def _build_spaces(self, degree: int) -> None:
        msh, ft = self.msh, self.facet_tags
        fdim = msh.topology.dim - 1
        msh.topology.create_connectivity(fdim, msh.topology.dim)
        self.V = fem.functionspace(msh, ("Lagrange", degree, (3,)))
        self.Q, self._q_to_v = self.V.sub(2).collapse()
        self._q_to_v = np.asarray(self._q_to_v, dtype=np.int64).reshape(-1)
        V = self.V
        bs = V.dofmap.index_map_bs
        n_owned = V.dofmap.index_map.size_local
        self.dofs = V.dofmap.index_map.size_global * bs
        lay = self.layout
        check_factor_memory(
            self.dofs,
            hint=(
                f" (elements of {lay.h_contact * 1e3:.3g} mm on the contact face: "
                f"{lay.shortest_wavelength / lay.h_contact:.3g} per shortest wavelength "
                f"{lay.shortest_wavelength * 1e3:.3g} mm of the roughness)"
            ),
            comm=self.comm,
        )

        top = ft.find(TAGS["top"])
        far = np.concatenate([ft.find(TAGS["far"]), ft.find(TAGS["bottom"])])
        self.far_blocks = fem.locate_dofs_topological(V, fdim, far)
        self.g_far = fem.Function(V)
        bcs = [fem.dirichletbc(self.g_far, self.far_blocks)]
        for name, comp in (("symmetry_y", 1), ("symmetry_x", 0)):
            facets = ft.find(TAGS[name]) if TAGS[name] in ft.values else np.array([], np.int32)
            if self.comm.allreduce(len(facets), op=MPI.SUM) == 0:
                continue
            d = fem.locate_dofs_topological(V.sub(comp), fdim, facets)
            bcs.append(fem.dirichletbc(default_scalar_type(0.0), d, V.sub(comp)))
        self.bcs = bcs

        # vertical DOFs of the contact face without a Dirichlet condition, owned
        top_z = fem.locate_dofs_topological(V.sub(2), fdim, top)
        far_unrolled = (bs * self.far_blocks[:, None] + np.arange(bs)[None, :]).ravel()
        top_z = np.setdiff1d(top_z, far_unrolled)
        top_z = top_z[top_z < n_owned * bs]
        self.contact_dofs = top_z.astype(np.int32)
        coords = V.tabulate_dof_coordinates()
        self.contact_xyz = coords[self.contact_dofs // bs]
        self.node_xyz = coords

        # unit far-field displacement (per newton of load), interpolated at the DOFs
        self._unit_far = None
        im = V.dofmap.index_map
        inv = np.full((im.size_local + im.num_ghosts) * bs, -1, dtype=np.int64)
        inv[self._q_to_v] = np.arange(len(self._q_to_v))
        self._contact_q = inv[self.contact_dofs]
        self._q_top = fem.locate_dofs_topological(self.Q, fdim, top)

    def _build_forms(self, penalty: float) -> None:
        msh, V = self.msh, self.V
        sc = self.scene
        E, nu = self.youngs_modulus, self.poisson_ratio
        mu = E / (2.0 * (1.0 + nu))
        lmbda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
        # the unknown is the displacement in micrometres: PETSc's VI active-set test
        # uses an absolute 1e-8 on the distance to the bound
        self.scale = DISPLACEMENT_UNIT
        self.u = fem.Function(V, name="displacement_um")
        v = ufl.TestFunction(V)
        du = ufl.TrialFunction(V)

        def eps(w):
            return ufl.sym(ufl.grad(w))

        def sigma(w):
            return 2.0 * mu * eps(w) + lmbda * ufl.tr(eps(w)) * ufl.Identity(3)

        X = ufl.SpatialCoordinate(msh)
        self.xc = fem.Constant(msh, default_scalar_type(0.0))
        self.delta = fem.Constant(msh, default_scalar_type(0.0))
        self.zs = fem.Function(self.Q, name="surface_height")
        if self.geometry == "rough":
            self.zs.interpolate(lambda p: p[2])
        else:
            self.zs.interpolate(lambda p: self.surface(p[0], p[1]))
        self.zs.x.scatter_forward()
        # nodal surface heights at the contact DOFs (bounds of the active-set method)
        self.contact_zs = self.zs.x.array[self._contact_q]
        # 1: the rough surface; 0: the smooth surface on the same mesh (flat top only)
        self.rscale = fem.Constant(msh, default_scalar_type(1.0))

        gap0 = (
            (X[0] - self.xc) ** 2 / (2.0 * sc.wheel_radius)
            + X[1] ** 2 / (2.0 * sc.rail_radius)
            - self.delta
            - self.rscale * self.zs
        )
        ds = ufl.Measure(
            "ds",
            domain=msh,
            subdomain_data=self.facet_tags,
            subdomain_id=TAGS["top"],
            metadata={"quadrature_degree": 6},
        )
        self.ds_top = ds
        a_el = ufl.inner(sigma(self.scale * self.u), eps(v)) * ufl.dx
        self.F_el = fem.form(a_el)
        if self.method == "penalty":
            self.kappa = fem.Constant(msh, default_scalar_type(penalty * E / self.layout.h_contact))
            pen = self.scale * self.u[2] - gap0
            pressure = self.kappa * ufl.conditional(ufl.gt(pen, 0.0), pen, 0.0)
            F = a_el + pressure * v[2] * ds
            self.F_contact = fem.form(-pressure * v[2] * ds)  # force on the block, -e_z
        else:
            F = a_el
            self.F_contact = None
        self._F_ufl = F
        self._J_ufl = ufl.derivative(F, self.u, du)

        # Hertz-pressure linear guess: a(w, v) = -int p_H v_z ds
        self.p0 = fem.Constant(msh, default_scalar_type(0.0))
        self.ha = fem.Constant(msh, default_scalar_type(1.0))
        self.hb = fem.Constant(msh, default_scalar_type(1.0))
        arg = 1.0 - ((X[0] - self.xc) / self.ha) ** 2 - (X[1] / self.hb) ** 2
        p_h = self.p0 * ufl.sqrt(ufl.conditional(ufl.gt(arg, 0.0), arg, 0.0))
        self._a_lin = ufl.inner(sigma(self.scale * du), eps(v)) * ufl.dx
        self._L_lin = -p_h * v[2] * ds

        # surface mass matrix for the pressure field
        pq, qq = ufl.TrialFunction(self.Q), ufl.TestFunction(self.Q)
        self._m_top = fem.form(pq * qq * ds)

    def _build_solvers(self, petsc_options: dict | None) -> None:
        self._given_petsc_options = dict(petsc_options or {})  # as given, for messages
        self._tally = {"factorisations": 0, "rhs_solves": 0, "factor_nnz": 0}
        if self.method == "condensed":
            self._build_condensed(petsc_options)
        else:
            self._build_snes(petsc_options)
        # pressure projection on the contact face (identity off the face)
        n_q = self.Q.dofmap.index_map.size_local + self.Q.dofmap.index_map.num_ghosts
        off = np.setdiff1d(np.arange(n_q, dtype=np.int32), self._q_top)
        bc_off = fem.dirichletbc(default_scalar_type(0.0), off, self.Q)
        self._M = fem_petsc.assemble_matrix(self._m_top, bcs=[bc_off], diag=1.0)
        self._M.assemble()
        self._mksp = _ksp(self._M, "pressure", "cg", "jacobi")
        self._mksp.setTolerances(rtol=1e-12, atol=0.0, max_it=1000)
        self.pressure = fem.Function(self.Q, name="contact_pressure")
        self._r_el = fem_petsc.create_vector(self.V)

    def _assemble_linear(self) -> None:
        """The elastic matrix with the boundary conditions (it never changes)."""
        self._a_lin_form = fem.form(self._a_lin)
        self._L_lin_form = fem.form(self._L_lin)
        self._A_lin = fem_petsc.assemble_matrix(self._a_lin_form, bcs=self.bcs)
        self._A_lin.assemble()

    def _build_condensed(self, petsc_options: dict | None) -> None:
        from .condensed import CondensedContact

        self.petsc_options = dict(petsc_options or {})
        self.problem = self.snes = None
        self._assemble_linear()
        self._condensed = CondensedContact(self, petsc_options=self.petsc_options)
        self._face = None

    def _build_snes(self, petsc_options: dict | None) -> None:
        opts = _default_petsc_options(self.method)
        # absolute floor of the residual [N]: 1e-9 of the nominal load, well above the
        # round-off floor (~1e-11 N) at which the active set can cycle
        opts["snes_atol"] = 1e-9 * self.scene.load
        opts.update(petsc_options or {})
        self.petsc_options = opts
        self.problem = fem_petsc.NonlinearProblem(
            self._F_ufl,
            self.u,
            bcs=self.bcs,
            J=self._J_ufl,
            petsc_options_prefix=_prefix("contact"),
            petsc_options=opts,
        )
        snes = self.problem.solver
        if self.method == "active-set":
            self._lb = self.problem.x.duplicate()
            self._ub = self.problem.x.duplicate()
            self._lb.set(PETSc.NINFINITY)
            self._ub.set(PETSc.INFINITY)
            snes.setVariableBounds(self._lb, self._ub)
        self.snes = snes
        # linear elastic solve under the Hertz pressure (starting guesses): the matrix
        # does not change, so it is factorised once for the life of the model
        self._assemble_linear()
        self._ksp_lin = _ksp(self._A_lin, "hertz_guess", "preonly", "lu")
        self._ksp_lin.getPC().setFactorSolverType("mumps")
        self._b_lin = fem_petsc.create_vector(self.V)
        self._w_lin = fem.Function(self.V)

    # ------------------------------------------------------------------ pieces
    def _set_position(self, xc: float) -> None:
        if xc == self._position:
            return
        lay = self.layout
        tol = 1e-9 * max(1.0, abs(xc))
        if not (lay.zone_x[0] - tol <= xc <= lay.zone_x[1] + tol):
            raise ValueError(
                f"position {xc!r} m lies outside the refined zone [{lay.zone_x[0]:.6g}, "
                f"{lay.zone_x[1]:.6g}] m of this mesh"
            )
        if lay.symmetry == "quarter" and abs(xc - lay.x_c) > tol:
            raise ValueError(f"the quarter model is built for x_c = {lay.x_c!r} m, got {xc!r}")
        self.xc.value = xc
        pts = self.node_xyz[self.far_blocks]
        w = boussinesq_displacement(
            pts,
            load=1.0,
            youngs_modulus=self.youngs_modulus,
            poisson_ratio=self.poisson_ratio,
            centre=(xc, 0.0),
        )
        self._unit_far = w
        self._position = xc

    def use_roughness(self, on: bool) -> None:
        """Solve on the rough surface (``True``) or on the smooth one on the same mesh.

        The smooth solve on the same mesh and wheel position gives the discretisation's
        own smooth answer, which a difference with the rough solve cancels (flat-top
        geometry only: with ``geometry="rough"`` the surface is the mesh).
        """
        if not on and self.geometry == "rough":
            raise ValueError(
                "use_roughness(False) needs geometry='flat' (the rough surface is meshed)"
            )
        value = 1.0 if on else 0.0
        self.rscale.value = value  # the next solve moves its guess with the new bound

    def shift_surface(self, shift: float) -> None:
        """Put the roughness at ``surface(x + shift, y)`` [m] (flat-topped block only).

        A wheel at x_c on the shifted surface sees what a wheel at x_c + shift sees on
        the original one: a translated quarter model (:mod:`fem.grouping`) serves a
        crest and a trough on one mesh this way.
        """
        shift = float(shift)
        if shift == self.surface_shift:
            return
        if self.geometry == "rough":
            raise ValueError("shift_surface needs geometry='flat' (the rough surface is meshed)")
        self.zs.interpolate(lambda p: self.surface(p[0] + shift, p[1]))
        self.zs.x.scatter_forward()
        self.contact_zs = self.zs.x.array[self._contact_q]
        self.surface_shift = shift

    def statistics(self) -> dict:
        """What this model cost so far: mesh, factorisations, back-substitutions (JSON-ready).

        On the condensed path: its one MUMPS factorisation (time, entries in the factors,
        memory, flops), the size of the condensed face and the right-hand sides solved;
        on the SNES paths: the LU factorisations (one per Newton step, and one for the
        linear starting guess), the right-hand sides and the largest factor (INFOG(29)).
        """
        out = {
            "method": self.method,
            "dofs": int(self.dofs),
            "symmetry": self.layout.symmetry,
            "setup_time_s": float(self.setup_time),
        }
        if self.method == "condensed":
            out.update(self._condensed.statistics())
        else:
            out.update({k: int(v) for k, v in self._tally.items()})
        return out

    def _set_far_load(self, load: float) -> None:
        arr = self.g_far.x.array.reshape(-1, 3)
        scale = 0.0 if self.far_field == "fixed" else load / self.scale
        arr[self.far_blocks] = scale * self._unit_far
        self.g_far.x.scatter_forward()
        self._far_load = load

    def _bound(self) -> np.ndarray:
        sc = self.scene
        xyz = self.contact_xyz
        xc, d = float(self.xc.value), float(self.delta.value)
        return (
            (xyz[:, 0] - xc) ** 2 / (2.0 * sc.wheel_radius)
            + xyz[:, 1] ** 2 / (2.0 * sc.rail_radius)
            - d
            - float(self.rscale.value) * self.contact_zs
        )

    def _linear_hertz(self, load: float) -> np.ndarray:
        """Linear elastic displacement [um] under the Hertz pressure of ``load`` [N] at x_c."""
        sc = self.scene
        h = hertz_elliptical(
            radius_x=sc.wheel_radius,
            radius_y=sc.rail_radius,
            plane_strain_modulus=sc.plane_strain_modulus,
            load=load,
        )
        self.p0.value = h.peak_pressure
        self.ha.value = h.semi_length
        self.hb.value = h.semi_width
        b = self._b_lin
        with b.localForm() as loc:
            loc.set(0.0)
        fem_petsc.assemble_vector(b, self._L_lin_form)
        fem_petsc.apply_lifting(b, [self._a_lin_form], bcs=[self.bcs])
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        fem_petsc.set_bc(b, self.bcs)
        ksp = self._ksp_lin
        if self._tally["rhs_solves"] == 0:
            self._tally["factorisations"] += 1  # the first solve factorises
        ksp.solve(b, self._w_lin.x.petsc_vec)
        self._tally["rhs_solves"] += 1
        if ksp.getConvergedReason() <= 0:
            raise ConvergenceError(
                "linear Hertz-pressure guess did not converge",
                reason=ksp.getConvergedReason(),
                iterations=ksp.getIterationNumber(),
                residual=ksp.getResidualNorm(),
            )
        self._w_lin.x.scatter_forward()
        return self._w_lin.x.array.copy()

    def _start(self, load: float) -> None:
        """Set the far field for ``load`` [N] and the starting guess.

        Cold start: the linear solution under the Hertz pressure (about halves the
        Newton iterations). After a change of wheel position: the previous solution
        moved with the wheel, u += u_H(x_c) - u_H(x_c,previous), u_H the linear Hertz
        solution (one back-substitution each).
        """
        self._set_far_load(load)
        if self.method == "condensed":  # no starting guess: the face problem is direct
            return
        xc = float(self.xc.value)
        if not self._have_guess:
            self._uh = self._linear_hertz(load)
            self.u.x.array[:] = self._uh
            self._uh_xc = xc
            self._have_guess = True
            self._last_bound = None
        elif xc != self._uh_xc:
            uh = self._linear_hertz(load)
            self.u.x.array[:] += uh - self._uh
            self._uh, self._uh_xc = uh, xc
            self._last_bound = None
        self.u.x.scatter_forward()

    def _translate_guess(self) -> None:
        """Move the starting guess rigidly by the change of the smallest gap.

        When the approach or the wheel position changes, the previous solution is
        shifted vertically so that its closest approach to the new wheel surface
        equals that to the old one: the contact set stays in contact and the first
        Newton step starts from the right active set (without it, a small retreat
        of the wheel opens every contact and the first step jumps to no contact).
        """
        bound = self._bound()
        last = getattr(self, "_last_bound", None)
        if last is None:
            return
        uz = self.scale * self.u.x.array[self.contact_dofs]
        big = 1e300
        g_new = self.comm.allreduce(float((bound - uz).min()) if uz.size else big, op=MPI.MIN)
        g_old = self.comm.allreduce(float((last - uz).min()) if uz.size else big, op=MPI.MIN)
        shift = g_new - g_old
        if shift != 0.0 and abs(shift) < big / 2:
            self.u.x.array.reshape(-1, 3)[:, 2] += shift / self.scale
            self.u.x.scatter_forward()

    def _smallest_gap(self) -> float:
        """Smallest gap [m] between the wheel and the deformed surface over the contact face."""
        uz = self.scale * self.u.x.array[self.contact_dofs]
        g = float((self._bound() - uz).min()) if uz.size else 1e300
        return self.comm.allreduce(g, op=MPI.MIN)

    def _nonlinear_solve(self) -> tuple[int, int, float]:
        if self.method == "condensed":
            self._face = self._condensed.face(self._far_load)
            return self._face.iterations, 0, math.nan
        self._translate_guess()
        self._last_bound = self._bound()
        if self.method == "active-set":
            ub = self._ub.getArray()
            ub[self.contact_dofs] = self._bound() / self.scale
            # the projection of a guess onto the bounds happens inside vinewtonrsls
        self.problem.solve()
        snes = self.snes
        reason = snes.getConvergedReason()
        its = snes.getIterationNumber()
        res = snes.getFunctionNorm()
        ksp_reason = snes.getKSP().getConvergedReason()
        if reason <= 0:
            raise ConvergenceError(
                f"SNES ({self.method}) did not converge; remedy: raise snes_max_it, "
                "check the penalty or the resolution",
                reason=reason,
                iterations=its,
                residual=res,
            )
        if its > 0 and ksp_reason <= 0:
            raise ConvergenceError(
                f"KSP inside SNES ({self.method}) did not converge",
                reason=ksp_reason,
                iterations=snes.getKSP().getIterationNumber(),
                residual=snes.getKSP().getResidualNorm(),
            )
        self._check_residual(res, f"SNES ({self.method})", reason, its)
        self._tally["factorisations"] += its  # one reduced Jacobian per Newton step
        self._tally["rhs_solves"] += snes.getLinearSolveIterations()
        if its > 0 and snes.getKSP().getPC().getType() == "lu":
            nnz = snes.getKSP().getPC().getFactorMatrix().getMumpsInfog(29)
            self._tally["factor_nnz"] = max(self._tally["factor_nnz"], int(nnz))
        return its, snes.getLinearSolveIterations(), res

    def _finish(self, residual: float) -> float:
        """Recover the full field of a condensed solution (its residual [N]); else as is."""
        if self.method != "condensed":
            return residual
        res = self._condensed.recover(self._face, self._far_load)
        self._check_residual(res, "condensed solve (MUMPS)", "equilibrium residual", 1)
        return res

    def _check_residual(self, residual: float, what: str, reason, iterations: int) -> None:
        """Raise ConvergenceError when a solve "converged" with an equilibrium residual
        above :data:`RESIDUAL_BOUND` P0 [N] (e.g. ``petsc_options`` loosening snes_atol,
        snes_rtol or snes_stol, or a lossy factorisation: +18 % in force measured with
        ``snes_atol=1e4``)."""
        bound = RESIDUAL_BOUND * self.scene.load
        if not residual <= bound:
            raise ConvergenceError(
                f"{what} stopped at a residual of {residual:.3g} N, above "
                f"{RESIDUAL_BOUND:g} P0 = {bound:.3g} N (the force would be wrong by about "
                f"that much): the petsc_options {self._given_petsc_options} loosen the solver's "
                "tolerances (snes_atol, snes_rtol, snes_stol, or a lossy mat_mumps_* "
                "setting); remove them",
                reason=reason,
                iterations=iterations,
                residual=residual,
            )

    def _contact_forces(self) -> np.ndarray:
        """Contact force on the block at each contact DOF, downward positive [N]."""
        if self.method == "condensed":
            return self._condensed.contact_forces(self._face)
        return self._nodal_forces()

    def _nodal_forces(self) -> np.ndarray:
        """Contact force on the block at each contact DOF, downward positive [N]."""
        b = self._r_el
        with b.localForm() as loc:
            loc.set(0.0)
        form = self.F_el if self.method == "active-set" else self.F_contact
        fem_petsc.assemble_vector(b, form)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        arr = b.getArray(readonly=True)
        return -arr[self.contact_dofs].copy()

    def _active(self) -> np.ndarray:
        if self.method == "condensed":
            return self._condensed.contact_active(self._face)
        gap = self._bound() - self.scale * self.u.x.array[self.contact_dofs]
        tol = 1e-9 * max(float(self.scene.approach), 1e-12)
        if self.method == "active-set":
            return gap <= tol
        return gap < 0.0

    def _measure(self) -> dict:
        comm = self.comm
        f = self._contact_forces()
        xyz = self.contact_xyz
        xc = float(self.xc.value)
        sym = self.layout.symmetry
        s0 = comm.allreduce(float(f.sum()), op=MPI.SUM)
        act = self._active()
        touching = comm.allreduce(int(np.count_nonzero(act)), op=MPI.SUM)
        if s0 <= 0.0 or touching == 0:  # no contact: exactly 0 N (not a solver residue)
            return {
                "force": 0.0,
                "a": 0.0,
                "b": 0.0,
                "xbar": xc,
                "ex": 0.0,
                "ey": 0.0,
                "box": (xc, xc, 0.0, 0.0),
            }
        sx = comm.allreduce(float((f * xyz[:, 0]).sum()), op=MPI.SUM)
        xbar = xc if sym == "quarter" else sx / s0
        sxx = comm.allreduce(float((f * (xyz[:, 0] - xbar) ** 2).sum()), op=MPI.SUM)
        sy = 0.0 if sym != "full" else comm.allreduce(float((f * xyz[:, 1]).sum()), op=MPI.SUM)
        ybar = sy / s0
        syy = comm.allreduce(float((f * (xyz[:, 1] - ybar) ** 2).sum()), op=MPI.SUM)
        big = 1e300
        xa, ya = xyz[act, 0], xyz[act, 1]
        xmin = comm.allreduce(float(xa.min()) if xa.size else big, op=MPI.MIN)
        xmax = comm.allreduce(float(xa.max()) if xa.size else -big, op=MPI.MAX)
        ymin = comm.allreduce(float(ya.min()) if ya.size else big, op=MPI.MIN)
        ymax = comm.allreduce(float(ya.max()) if ya.size else -big, op=MPI.MAX)
        if xmax < xmin:
            ex = ey = 0.0
            xmin = xmax = xc
            ymin = ymax = 0.0
        else:
            ex = 2.0 * (xmax - xc) if sym == "quarter" else xmax - xmin
            ey = 2.0 * ymax if sym != "full" else ymax - ymin
        return {
            "box": (xmin, xmax, ymin, ymax),
            "force": self.symmetry_factor * s0,
            # P2 vertex forces of a positive pressure are negative: a tiny contact
            # (an intermediate load iterate) can give a negative second moment
            "a": math.sqrt(max(5.0 * sxx / s0, 0.0)),
            "b": math.sqrt(max(5.0 * syy / s0, 0.0)),
            "xbar": xbar,
            "ex": ex,
            "ey": ey,
        }

    def _check_edges(self, xmin, xmax, ymin, ymax) -> None:
        lay = self.layout
        h = 0.25 * lay.h_contact  # a contact node this close to the zone edge is refused
        where = []
        if xmax > lay.zone_x[1] - 0.5 * h or (
            lay.symmetry != "quarter" and xmin < lay.zone_x[0] + 0.5 * h
        ):
            where.append(f"x in [{xmin:.6g}, {xmax:.6g}] m vs zone {lay.zone_x}")
        if ymax > lay.zone_y[1] - 0.5 * h or (
            lay.symmetry == "full" and ymin < lay.zone_y[0] + 0.5 * h
        ):
            where.append(f"y up to {ymax:.6g} m vs zone {lay.zone_y}")
        if where:
            raise ContactEdgeError(
                "contact reaches the edge of the refined zone ("
                + "; ".join(where)
                + "): enlarge it (zone_margin) or the block (block_size)"
            )

    def _line(self) -> tuple[np.ndarray, np.ndarray]:
        """Project the nodal forces to a pressure field; return the centre line."""
        f = self._contact_forces()
        b = self._M.createVecRight()
        arr = b.getArray()
        arr[:] = 0.0
        arr[self._contact_q] = f  # contact DOFs are owned
        p = self.pressure.x.petsc_vec
        self._mksp.solve(b, p)
        b.destroy()
        if self._mksp.getConvergedReason() <= 0:
            raise ConvergenceError(
                "pressure projection on the contact face did not converge",
                reason=self._mksp.getConvergedReason(),
                iterations=self._mksp.getIterationNumber(),
                residual=self._mksp.getResidualNorm(),
            )
        self.pressure.x.scatter_forward()
        qxyz = self.Q.tabulate_dof_coordinates()
        top = self._q_top
        n_owned = self.Q.dofmap.index_map.size_local
        top = top[top < n_owned]
        pts = qxyz[top]
        on_line = np.abs(pts[:, 1]) < 1e-9 * max(1.0, self.layout.x_max - self.layout.x_min)
        xs = pts[on_line, 0]
        ps = self.pressure.x.array[top][on_line]
        xs = np.concatenate(self.comm.allgather(xs))
        ps = np.concatenate(self.comm.allgather(ps))
        order = np.argsort(xs)
        return xs[order], ps[order]

    # ------------------------------------------------------------------ solves
    def solve_approach(self, approach: float, position: float, *, far_load=None):
        """Solve with the wheel at ``approach`` [m] and centre ``position`` [m].

        Where the wheel touches nothing at that approach the result's force is exactly
        0 N (loss of contact; the contract of :mod:`filters.models`), not an error.
        """
        t0, c0 = time.perf_counter(), time.process_time()
        rhs0 = self._rhs_count()
        self._set_position(position)
        self.delta.value = approach
        if far_load is None:
            far_load = getattr(self, "_far_load", None) or self.scene.with_approach(approach).load
        newton = linear = solves = 0
        self._start(far_load)
        for _ in range(self.max_far_field_updates):
            self._set_far_load(far_load)
            its, lits, res = self._nonlinear_solve()
            newton, linear, solves = newton + its, linear + lits, solves + 1
            m = self._measure()
            # Loss of contact (force 0: the wheel at this approach touches nothing) is an
            # answer, not an error (filters.models): the far field then carries no load,
            # and the next pass solves with it unloaded; still no contact there: F = 0 N.
            mismatch = abs(m["force"] - far_load)
            far_load = m["force"]
            if mismatch <= self.far_field_rtol * m["force"]:
                break
        else:
            raise ConvergenceError(
                "far-field load update did not settle; remedy: raise block_size",
                reason="far-field",
                iterations=solves,
                residual=mismatch,
            )
        res = self._finish(res)
        counts = self._counts(newton, linear, rhs0)
        return self._result(m, approach, position, res, t0, c0, solves=solves, **counts)

    def solve_load(
        self,
        load: float,
        position: float,
        *,
        approach_guess: float | None = None,
        stiffness_guess: float | None = None,
        load_rtol: float = 1e-6,
        max_load_iterations: int = 30,
    ):
        """Solve with the wheel carrying ``load`` [N] at centre ``position`` [m].

        The approach is iterated until |F - P| <= load_rtol P: Newton steps with a
        contact stiffness dF/d delta [N/m] that starts at ``stiffness_guess`` (None: the
        linearised Hertz stiffness 1.5 F / delta at the current force) and is replaced by
        the secant of the last two iterates once one is available (kept for later steps,
        so the convergence stays superlinear when the steps become small).
        """
        t0, c0 = time.perf_counter(), time.process_time()
        rhs0 = self._rhs_count()
        self._set_position(position)
        sc = self.scene
        d = approach_guess if approach_guess is not None else sc.with_load(load).approach
        self.delta.value = d
        self._start(load)
        if self.method == "condensed":
            return self._solve_load_condensed(load, position, load_rtol, t0, c0, rhs0)
        newton = linear = solves = 0
        prev = None
        k_est = None if stiffness_guess is None else float(stiffness_guess)
        if k_est is not None and not (np.isfinite(k_est) and k_est > 0.0):
            k_est = None
        for _ in range(max_load_iterations):
            self.delta.value = d
            its, lits, res = self._nonlinear_solve()
            newton, linear, solves = newton + its, linear + lits, solves + 1
            m = self._measure()
            f = m["force"]
            err = f - load
            if prev is not None and abs(d - prev[0]) > 1e-9 * abs(d):
                secant = (f - prev[1]) / (d - prev[0])
                if secant > 0.0:
                    k_est = secant
            if abs(err) <= load_rtol * load:
                break
            if f <= 0.0:  # no contact: close the smallest gap, then sink by delta_H/2
                step = max(self._smallest_gap(), 0.0) + 0.5 * sc.with_load(load).approach
            else:
                k = k_est if k_est is not None else sc.with_load(f).stiffness
                step = -err / k
            prev = (d, f)
            d = d + step
        else:
            raise ConvergenceError(
                "load balance on the approach did not converge; remedy: raise "
                "max_load_iterations or load_rtol",
                reason="load-balance",
                iterations=solves,
                residual=abs(err),
            )
        counts = self._counts(newton, linear, rhs0)
        out = self._result(m, d, position, res, t0, c0, solves=solves, **counts)
        k_out = k_est if k_est is not None else sc.with_load(load).stiffness
        return dataclasses.replace(out, stiffness=float(k_out))

    def _solve_load_condensed(self, load, position, load_rtol, t0, c0, rhs0):
        """Constant load on the condensed face: the total load is one more equation, so
        the approach comes out of one face solve (no load iterations) together with the
        exact contact stiffness of the active set."""
        d_ref = float(self.delta.value)
        self._face = self._condensed.face(load, total=load / self.symmetry_factor)
        d = d_ref + self._face.shift * self.scale
        self.delta.value = d  # the face's gaps now hold for the wheel at d
        res = self._condensed.recover(self._face, load)
        m = self._measure()
        if not abs(m["force"] - load) <= load_rtol * load:
            raise ConvergenceError(
                "condensed load balance missed the load",
                reason="load-balance",
                iterations=self._face.iterations,
                residual=abs(m["force"] - load),
            )
        out = self._result(
            m,
            d,
            position,
            res,
            t0,
            c0,
            solves=1,
            **self._counts(self._face.iterations, 0, rhs0),
        )
        k = self._face.stiffness * self.symmetry_factor / self.scale
        return dataclasses.replace(out, stiffness=float(k))

    def _rhs_count(self) -> int:
        if self.method == "condensed":
            return self._condensed.rhs_solves
        return self._tally["rhs_solves"]

    def _counts(self, iterations: int, linear: int, rhs0: int) -> dict:
        """The counters of one result (:class:`SolverStats` fields)."""
        rhs = self._rhs_count() - rhs0
        if self.method == "condensed":
            return {"active_set_iterations": int(iterations), "rhs_solves": rhs}
        return {
            "newton_iterations": int(iterations),
            "linear_iterations": int(linear),
            "factorisations": int(iterations),
            "rhs_solves": rhs,
        }

    def _result(self, m, approach, position, res, t0, c0, **counts):
        self._check_edges(*m["box"])  # on the converged state only
        lx, lp = self._line()
        patch = ContactPatch(m["ex"], m["ey"], m["a"], m["b"], m["xbar"], lx, lp)
        stats = SolverStats(
            method=self.method,
            residual=float(res),
            wall_time=time.perf_counter() - t0,
            cpu_time=time.process_time() - c0,
            **counts,
        )
        return ContactResult(
            force=m["force"],
            approach=float(approach),
            position=float(position),
            patch=patch,
            solver=stats,
            dofs=int(self.dofs),
            mesh=self.mesh_report,
            far_field_load=float(self._far_load),
        )

    # ------------------------------------------------------------------ output
    def write_vtu(self, path) -> str:
        """Write displacement [m] and contact pressure [Pa] to a VTK .vtu for pyvista.

        Under MPI each rank writes its own piece, ``<stem>_r<rank>.vtu``.

        Returns
        -------
        str
            The path written on this rank (``pyvista.read`` opens it).
        """
        import pathlib

        import pyvista

        path = pathlib.Path(path)
        if self.comm.size > 1:
            path = path.with_name(f"{path.stem}_r{self.comm.rank}.vtu")
        elif path.suffix != ".vtu":
            path = path.with_suffix(".vtu")
        cells, types, x = plot.vtk_mesh(self.V)
        grid = pyvista.UnstructuredGrid(cells, types, x)
        n = x.shape[0]
        grid.point_data["displacement"] = self.scale * self.u.x.array.reshape(-1, 3)[:n]
        p = np.zeros(n)
        # Q is the collapsed z-subspace: Q DOF i is the z-DOF of V's node q_to_v[i] // 3
        p[self._q_to_v // 3] = self.pressure.x.array
        grid.point_data["contact_pressure"] = p
        grid.save(str(path))
        return str(path)

    def close(self) -> None:
        """Destroy PETSc objects collectively (call on every rank before exit)."""
        cond = getattr(self, "_condensed", None)
        if cond is not None:
            cond.close()
        for obj in ("_mksp", "_M", "_r_el", "_lb", "_ub", "_ksp_lin", "_A_lin", "_b_lin"):
            o = getattr(self, obj, None)
            if o is not None:
                o.destroy()
                setattr(self, obj, None)
        self.problem = None
