"""The two-phase (Euler-Euler) solver core: Chen et al. (2024) eqs 1-7 on a :class:`.grid.Grid`.

Equations (per unit volume; ``phi = phi_s``, ``phi_f = 1 - phi``; one shared fluid pressure ``p``;
``p_s`` the solid pressure per unit mixture area of docs/models/continuum-solid-stress.md)::

    d phi/dt + div(phi u_s) = 0,          div(phi u_s + phi_f u_f) = 0
    phi rho_s Du_s/Dt   = -phi grad p - grad p_s + div(2 eta D'_s) + phi rho_s g + K (u_f - u_s)
    phi_f rho_f Du_f/Dt = -phi_f grad p + mu_f lap u_f           + phi_f rho_f g - K (u_f - u_s)

Time step (fractional step on the mixture volume flux, pressure increment form):

1. closures at the old state: shear rate (Green-Gauss gradient), ``p_s`` and ``eta`` from the
   solid-stress closure, ``K`` from the drag closure (slip lagged);
2. ``dt`` from the Courant number (0.8) on the face velocities that carry flux, the acoustic
   Courant number (0.5) of the solid-pressure wave speed ``c = sqrt((dp_s/dphi)/rho_s)`` (the
   stiffness limit) and the diffusive limit of a rate-dependent pressure (``zeta = dp_s/dgamma``);
3. *face forces* ``f_s = -phi grad_n p - grad_n p_s + phi rho_s g.n`` and
   ``f_f = -phi_f grad_n p + phi_f rho_f g.n`` on every face (balanced force: a hydrostatic state
   has ``f = 0`` on every face, hence no spurious motion), reconstructed to cells
   (:func:`.momentum.face_forces`);
4. predictor with implicit drag and implicit full-tensor solid stress: the fluid momentum is
   eliminated cell by cell (``u_f = (b_f + K u_s)/A_f``), which leaves one sparse system for the
   solid deviation velocity ``u_s - u_rigid`` (:func:`.momentum.predictor`, :mod:`.stress_solve`);
   the upwind momentum advection and the fluid viscosity are point-implicit (their diagonal implicit);
5. face velocities by momentum interpolation (Rhie-Chow with the drag-coupled 2x2 face inverse,
   phase-fraction weighted, plus ``face_memory`` times the previous face/cell mismatch), then a
   Poisson equation for the pressure increment ``dp`` that makes the mixture face flux divergence
   free (:mod:`.projection`);
6. the solid fraction is advected with the corrected solid face velocities (SSP-RK2, van Leer,
   bounded in ``[0, phi_max]``, conservative on merged cut cells, :func:`.operators.advect`), then
   takes the implicit (linearised backward-Euler) solid pressure (:mod:`.solid_pressure`).

Empty cells: the solid inertia and drag use ``max(phi, phi_res)`` (``phi_res = 1e-6``) plus a
residual drag ``K_res = rho_s phi_res / tau_res`` (``tau_res = 1e-2 s``), while the forces
(gravity, pressure) use the true ``phi``: the solid momentum equation stays regular where there are
no solids and its velocity there relaxes to the fluid's; below ``phi_res`` it is set to the fluid's
(a phantom: its flux ``phi U`` is 0). Phantoms are kept out of the solid shear rate (phi-weighted
Green-Gauss) and out of the solid stress (cells below ``phi_cfl = 1e-4`` carry none, and a
tangential derivative next to them is one-sided, as at a free surface).

Kinetic theory: the granular temperature ``Theta`` (``Fields.theta``) enters every
:class:`SolidState` the solver builds (:meth:`ContinuumSolver.solid_state`; a bed at rest set up by
:meth:`ContinuumSolver.set_bed_at_rest` has ``Theta = 0``, held by the frictional pressure alone).
``granular_temperature = "algebraic"``: :meth:`ContinuumSolver.refresh` sets Theta to the closure's
local equilibrium, capped by the mean free path (``Theta d^2/(d^2 + lambda^2)``, d the grain diameter), without the
compression work (``max(div u, 0)``), and :meth:`ContinuumSolver.time_step` keeps the diffusive
limit of its rate-dependent kinetic pressure (without it the default drum ran 3.7x longer steps,
stably, but its angle came out 2.7 deg lower; halving the limited step changes it by 0.01 deg:
docs/models/continuum-solid-stress.md). ``"transport"``: after step 6, one step of Rong et al. (2022) eq 14 / 004 eq 12::

    3/2 [d(phi rho_s Theta)/dt + div(phi rho_s u_s Theta)]
        = (-p_s I + tau):grad u_s + div(kappa grad Theta) - gamma_s - 3 K Theta

(:mod:`.granular_temperature`: upwind advection with the solid face fluxes, point-implicit;
conduction implicit; dissipation ``gamma(Theta^n)/Theta^n Theta^{n+1}`` and drag exchange implicit;
production explicit and >= 0; Theta >= 0, 0 in empty cells; no-slip walls adiabatic, the
Johnson-Jackson wall its Robin flux). Cut cells below ``source_merge_alpha`` (0.5) take the sources
``div u_s`` and ``D':D'`` as the volume mean over the group that links them to their widest
neighbour (:func:`.grid.small_cell_groups`, :func:`.operators.group_mean`): the face divergence
of a sliver is its net flux over a tiny volume, and fed to the explicit compression heating it
raised Theta to 1e2-1e3 m^2/s^2 in single corner cells once the step grew (docs/models/continuum-solid-stress.md).

Johnson-Jackson wall (Rong et al. 2022, eq 33; ``closures.wall.velocity_condition == "stress"``):
a wall stress on a free-slip stress operator, point-implicit (:mod:`.stress_solve`); the implicit
solid unknown is then ``u_s`` itself rather than its deviation from the rigid wall motion; the fluid
keeps its no-slip wall.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from drumflow.core.constants import STANDARD_GRAVITY_M_S2
from drumflow.models.continuum import operators as op
from drumflow.models.continuum import implicit_operators as iop
from drumflow.models.continuum.closures.base import SolidState
from drumflow.models.continuum.closures.end_walls import NoEndWalls
from drumflow.models.continuum.closures.kinematics import shear_rate as shear_rate_ufunc
from drumflow.models.continuum.closures.kinetic_theory import free_path_factor
from drumflow.models.continuum.fields import Fields
from drumflow.models.continuum.granular_temperature import advance_granular_temperature
from drumflow.models.continuum.grid import Grid, small_cell_groups
from drumflow.models.continuum.linsolve import (NonsymmetricSolver, SymmetricPatternSolver, TiledSubsetSolver,
                                                nested_dissection_order)
from drumflow.models.continuum.momentum import face_forces, predictor
from drumflow.models.continuum.projection import project
from drumflow.models.continuum.solid_pressure import implicit_pressure_correction
from drumflow.models.continuum.stress_solve import segregated_stress_solve
from drumflow.models.continuum.walls import WallMotion


@dataclass
class SolverOptions:
    """Numerical options: Courant number (001: 0.8), largest step [s], residual fraction and drag
    time, advection limiter on/off, the solid fraction below which solids do not limit the step,
    the acoustic Courant number of the explicit solid pressure, the slaving threshold of cut cells."""

    courant: float = 0.8
    dt_max: float = 1e-3
    phi_res: float = 1e-6
    tau_res: float = 1e-2
    limited: bool = True
    phi_cfl: float = 1e-4  # solids below this fraction do not limit dt (their flux is ~0)
    acoustic_courant: float = 0.5  # c dt / h of the solid-pressure waves (stability: < 0.707)
    slave_alpha: float = 0.0  # cut cells below this volume fraction are slaved to their faces (off)
    face_memory: float = 0.5  # m of the face momentum interpolation (0: plain Rhie-Chow)
    implicit_solid_pressure: bool = True  # linearised backward-Euler solid pressure
    shear_rate_cap_factor: float = 10.0  # closures see min(gamma_dot, factor sqrt(g/d)) (0: no cap)
    rate_pressure_dt_limit: bool = False  # diffusive dt limit of a rate-dependent p_s (needed without the cap; always on with the algebraic Theta)
    acoustic_courant_implicit: float = 2.0  # c dt / h with the implicit pressure (its linearisation's range)
    implicit_pressure_iterations: int = 1  # most solves of the implicit pressure a step (Picard on the secant stiffness)
    implicit_pressure_tolerance: float = 0.01  # largest linearisation error of p_s, in (rho_s - rho_f) phi_max |g| h
    source_merge_alpha: float = 0.5  # cut cells below this fraction take the Theta sources of their merged group
    acoustic_alpha_min: float = 0.01  # cut cells below this volume fraction do not limit the acoustic step
    segregated_stress: bool = True  # u' and v' on one SPD matrix (4/3 eta Laplacian), the rest lagged (no-slip walls)
    pressure_rate_relaxation_time: float = 0.0  # [s] a rate-dependent p_s reads the shear rate relaxed over this (0: as is)
    implicit_pressure_reject_residual: float = 0.0  # a step whose implicit p_s misses by more (units of the tolerance's) is redone at dt/2 (0: never)
    step_retries: int = 6  # most halvings of a rejected step


#: the guards that alter the state, counted per run (``take_guard_counts``): cell evaluations of the
#: shear rate held at the cap (:meth:`ContinuumSolver._shear_rate`), solid-fraction advection steps
#: whose fluxes were scaled to keep ``0 <= phi <= phi_max`` (:func:`.operators.bounded_update`),
#: wall cells whose solid velocity into the wall was removed
#: (:meth:`ContinuumSolver._stop_solids_at_the_wall`), and cells holding solids below ``phi_res``
#: whose velocity was set to the fluid's (phantoms, :func:`.projection.project`); and, not a guard
#: but counted with them, steps whose implicit solid pressure missed its tolerance in the most
#: solves allowed (:func:`.solid_pressure.implicit_pressure_correction`), and steps rejected and
#: redone at half the step because that miss exceeded ``implicit_pressure_reject_residual``
#: (:meth:`ContinuumSolver.step`)
GUARDS = ("shear_rate_capped_cells", "bounded_flux_steps", "wall_normal_removed_cells", "phantom_reset_cells",
          "pressure_unconverged_steps", "rejected_steps")


class ContinuumSolver:
    """Two-phase solver on ``grid`` with a :class:`.closures.registry.ClosureSet` ``closures``.

    ``rho_s`` [kg/m^3]; ``fluid_density``, ``fluid_viscosity`` [kg/m^3, Pa s]; ``gravity`` (gx, gy)
    [m/s^2] (default: standard gravity along -y; a run passes its case's); ``walls`` the rigid wall
    motion; ``phi_max`` the upper bound of the solid fraction (default: the closure's ``phi_max``).
    """

    def __init__(self, grid: Grid, closures, rho_s: float, fluid_density: float, fluid_viscosity: float,
                 gravity=(0.0, -STANDARD_GRAVITY_M_S2), walls: WallMotion = WallMotion(), phi_max: float | None = None,
                 options: SolverOptions | None = None):
        self.grid = grid
        self.closures = closures
        unsupported = [f for f in closures.extra_fields if f != "granular_temperature"]
        if unsupported:
            raise ValueError(f"this solver core transports only the granular temperature; closure needs {unsupported}")
        if closures.wall.velocity_condition not in ("dirichlet", "stress"):
            raise ValueError(f"wall closure {closures.wall.name!r}: velocity condition "
                             f"{closures.wall.velocity_condition!r} is not supported (dirichlet or stress)")
        self.stress = closures.solid_stress
        # the kinetic-theory term (carries Theta), its mode ("transport" / "algebraic") and the wall
        self._kt = next((t for t in self.stress.terms if "granular_temperature" in t.extra_fields), None)
        self._algebraic = self._kt is not None and self._kt.temperature == "algebraic"
        self.wall = closures.wall
        self._jj_wall = closures.wall.velocity_condition == "stress"  # partial slip (Johnson-Jackson)
        self.drag = closures.drag
        self.end_walls = getattr(closures, "end_walls", None) or NoEndWalls()
        self.rho_s = float(rho_s)
        self.rho_f = float(fluid_density)
        self.mu_f = float(fluid_viscosity)
        self.g = (float(gravity[0]), float(gravity[1]))
        self.walls = walls
        if phi_max is None:
            phi_max = min((getattr(t, "phi_max", 1.0) for t in self.stress.terms), default=0.635)
        self.phi_max = float(phi_max)
        self.opt = options or SolverOptions()
        d = getattr(self.stress.terms[0], "d", None) if self.stress.terms else None
        gmag = float(np.hypot(*self.g))
        self.shear_rate_cap = (self.opt.shear_rate_cap_factor * np.sqrt(gmag / d)
                               if d and gmag > 0 and self.opt.shear_rate_cap_factor > 0 else np.inf)
        self.index = -np.ones(grid.shape, dtype=np.int64)
        act = grid.active
        self.index[act] = np.arange(int(act.sum()))
        self.n = int(act.sum())
        # linear solvers (.linsolve): one fixed pattern for the face-Laplacian systems (open faces),
        # a nested-dissection order for the stress system (u', v' of a cell together)
        ones = np.ones(grid.shape)
        fr, fc, _ = iop.poisson_matrix(self.index, grid.ax, grid.ay, ones, ones)
        self._face_rows, self._face_cols = fr, fc   # the pattern of every iop.poisson_values
        self._face_solver = SymmetricPatternSolver(fr, fc, self.n)
        jj, ii = np.nonzero(act)
        # the systems that couple only cells holding solids (implicit solid pressure, Theta
        # conduction) factorise only the 8 x 8 tiles of the grid that hold a coupled cell
        self._solid_pressure_solver = TiledSubsetSolver(fr, fc, self.n, jj // 8, ii // 8)
        self._theta_solver = TiledSubsetSolver(fr, fc, self.n, jj // 8, ii // 8)
        self._stress_iso_solver = TiledSubsetSolver(fr, fc, self.n, jj // 8, ii // 8)
        cells = nested_dissection_order(ii, jj)
        self._stress_solver = NonsymmetricSolver(np.stack([cells, cells + self.n], axis=1).ravel())
        self.urx, self.ury = walls.velocity(grid.cx, grid.cy)
        self.wvx, self.wvy = walls.velocity(grid.wall_x, grid.wall_y)
        # the end walls' velocity at the cells (the drum's rigid rotation when they turn with it)
        self.ewx, self.ewy = self.end_walls.wall_velocity(self.urx, self.ury)
        self.state = Fields.zeros(grid.shape)
        # the walls hold the solids with no-slip, or (Johnson-Jackson) by a wall stress on a free-slip
        # stress operator (.stress_solve.wall_friction_triplets); the fluid keeps its no-slip wall either way
        self._solid_noslip = np.zeros_like(grid.wall_noslip) if self._jj_wall else grid.wall_noslip
        # reference of the implicit solid velocity unknown: the rigid wall motion with no-slip walls
        # (the deviation vanishes on them); zero with a slip wall, whose bed at rest is then exactly
        # stress-free (the stress operator on cut cells is not exact for a rigid rotation)
        z = np.zeros(grid.shape)
        self._srefx, self._srefy = (z, z.copy()) if self._jj_wall else (self.urx, self.ury)
        # cut cells below slave_alpha: velocity reconstructed from their faces after each step, and
        # (almost) no weight in the momentum interpolation of face velocities
        self._slaved = grid.active & (grid.alpha < self.opt.slave_alpha)
        # the cut cells at the wall, (j, i), and their wall normal for the solids' no-penetration:
        # the drum's exact radial normal at the wall point (omega x r is normal to it, so a rigid
        # rotation has no normal velocity there), a strip's flat-wall normal
        self._wall_cells = np.nonzero(grid.active & (grid.wall_area > 0))
        if grid.kind == "drum":
            wx, wy = grid.wall_x[self._wall_cells], grid.wall_y[self._wall_cells]
            r = np.hypot(wx, wy)
            self._wall_normal = (wx / r, wy / r)
        else:
            self._wall_normal = (grid.wall_nx[self._wall_cells], grid.wall_ny[self._wall_cells])
        self._interp_weight = np.where(self._slaved, 1e-9, 1.0)
        # cut cells below source_merge_alpha read the granular-temperature sources (div u, D':D')
        # as the volume mean over them and their widest neighbour (a sliver's own face divergence
        # is meaningless: 1e3-1e4 1/s over a volume fraction of 1e-2)
        self._source_group = small_cell_groups(grid, self.opt.source_merge_alpha)
        # diagonal of the fluid viscous operator mu_f (sum_f a + A_w/delta)/V [kg/(m^3 s)]
        gg = grid
        asum = gg.ax + np.roll(gg.ax, -1, axis=1) + gg.ay + np.roll(gg.ay, -1, axis=0)
        wall_dist = np.where(gg.wall_dist > 0, gg.wall_dist, 1.0)
        wall = np.where(gg.wall_noslip > 0, gg.wall_area / wall_dist, 0.0)
        # the solids' no-slip wall area and distance on the unknowns: eta A_w / delta of the
        # segregated stress solve
        self._solid_wall_area = np.where(self._solid_noslip > 0, gg.wall_area, 0.0)[gg.active]
        self._solid_wall_dist = wall_dist[gg.active]
        self._fluid_visc_diag = np.where(gg.active, self.mu_f * (asum + wall) / np.where(gg.active, gg.volume, 1.0), 0.0)
        self.set_hydrostatic_fluid_pressure()
        self.last_dt = 0.0
        self.last_limiter = 1.0
        self.guard_counts = dict.fromkeys(GUARDS, 0)
        self.last_pressure_solves, self.last_pressure_residual = 0, 0.0
        self._stiffness_cache = None
        self._raw_pressure = None
        #: a mixture's segregation equation (:class:`.segregation.SpeciesTransport`), or None
        self.species = None
        self.last_pressure_face_volumes = None

    # ------------------------------------------------------------------------------------------
    # set-up helpers
    # ------------------------------------------------------------------------------------------
    @property
    def kinetic_theory(self):
        """The kinetic-theory term of the solid stress (it carries Theta); None without one."""
        return self._kt

    def set_hydrostatic_fluid_pressure(self) -> None:
        """``p = rho_f g . x`` at the nominal cell centres (zero at the origin): the face gradients
        use the nominal spacing ``h``, so this is the discrete hydrostatic fluid pressure."""
        g = self.grid
        X, Y = np.meshgrid(g.xc, g.yc)
        self.state.p = np.where(g.active, self.rho_f * (self.g[0] * X + self.g[1] * Y), 0.0)

    def set_rigid_motion(self) -> None:
        """Both phases move with the walls (the rigid field ``U + omega x r``), cells and faces."""
        s, g = self.state, self.grid
        act = g.active
        s.us = np.where(act, self.urx, 0.0)
        s.vs = np.where(act, self.ury, 0.0)
        s.uf, s.vf = s.us.copy(), s.vs.copy()
        xf = (g.x0 + np.arange(g.nx) * g.h)[None, :] + 0.0 * g.cy   # x-faces: x = x0 + i h
        s.usx = np.where(g.ax > 0, self.walls.velocity(xf, g.yc[:, None] + 0.0 * g.cx)[0], 0.0)
        yf = (g.y0 + np.arange(g.ny) * g.h)[:, None] + 0.0 * g.cx   # y-faces: y = y0 + j h
        s.usy = np.where(g.ay > 0, self.walls.velocity(g.xc[None, :] + 0.0 * g.cy, yf)[1], 0.0)
        s.ufx, s.ufy = s.usx.copy(), s.usy.copy()

    def solid_state(self, phi, shear_rate, theta=None, div_u=0.0) -> SolidState:
        """The :class:`SolidState` the closures read. With a closure that carries the granular
        temperature, ``theta`` defaults to the state's ``theta`` when ``phi`` has the grid's shape
        (else 0, e.g. the bed at rest of :meth:`hydrostatic_column`); without one it is ``None``."""
        if self._kt is None:
            theta = None
        elif theta is None:
            theta = self.state.theta if np.shape(phi) == self.state.theta.shape else 0.0
        return SolidState(phi=phi, shear_rate=shear_rate, div_u=div_u, granular_temperature=theta)

    def pressure_of(self, phi, shear_rate, theta=None) -> np.ndarray:
        """Solid pressure [Pa] (``theta``: :meth:`solid_state`)."""
        return np.asarray(self.stress.pressure(self.solid_state(phi, shear_rate, theta)), dtype=float)

    def stress_cells(self, phi) -> np.ndarray:
        """The cells that carry solid stress: active, with ``phi > phi_cfl`` (those whose stiffness
        the time step and the implicit solid pressure read, :meth:`pressure_stiffness`)."""
        return self.grid.active & (phi > self.opt.phi_cfl)

    def pressure_on(self, cells, phi, shear_rate) -> np.ndarray:
        """:meth:`pressure_of` of grid fields on the cells of the mask ``cells`` alone, 0 elsewhere:
        the same numbers on those cells (the closures act cell by cell), at the cost of those cells
        (with the state's Theta there)."""
        out = np.zeros(np.shape(phi))
        theta = self.state.theta[cells] if self._kt is not None else None
        out[cells] = self.pressure_of(phi[cells], shear_rate[cells], theta)
        return out

    def invert_pressure(self, target: float, shear_rate: float = 0.0, lo: float | None = None) -> float:
        """The ``phi`` at which the closure pressure equals ``target`` (bisection on (lo, phi_max));
        kinetic theory at ``Theta = 0`` (only the frictional pressure)."""
        lo = 0.0 if lo is None else lo
        hi = self.phi_max
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if float(self.pressure_of(np.array([mid]), np.array([shear_rate]), theta=0.0)[0]) > target:
                hi = mid
            else:
                lo = mid
        return 0.5 * (lo + hi)

    def hydrostatic_column(self, n_rows: int, top_row: int, shear_rates=None) -> tuple[np.ndarray, np.ndarray]:
        """Discrete equilibrium of a settled layer of ``n_rows`` rows ending at ``top_row`` (rows
        above empty), gravity ``g_y < 0``: each y-face satisfies
        ``(p_s,U - p_s,D)/h = -(phi_U + phi_D)/2 (rho_s - rho_f) |g_y|`` exactly (the balance of the
        face forces), solved row by row downwards. Returns ``(phi, p_s)`` per row, top first.
        A bed at rest has ``Theta = 0``: with kinetic theory only the frictional pressure holds it."""
        dr = (self.rho_s - self.rho_f) * (-self.g[1]) * self.grid.h
        phis, ps = [], []
        phi_up, p_up = 0.0, 0.0
        for k in range(n_rows):
            gam = 0.0 if shear_rates is None else float(shear_rates[k])

            def resid(ph):
                return (float(self.pressure_of(np.array([ph]), np.array([gam]), theta=0.0)[0]) - p_up
                        - 0.5 * (phi_up + ph) * dr)

            lo, hi = 0.0, self.phi_max
            if resid(lo) > 0:
                lo = 0.0
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                if resid(mid) > 0:
                    hi = mid
                else:
                    lo = mid
            ph = 0.5 * (lo + hi)
            p_up = p_up + 0.5 * (phi_up + ph) * dr
            phi_up = ph
            phis.append(ph)
            ps.append(p_up)
        return np.array(phis), np.array(ps)

    def set_bed_at_rest(self, surface_y: float) -> None:
        """A bed at rest filling every active cell whose nominal centre lies below ``surface_y``,
        in the discrete hydrostatic equilibrium of :meth:`hydrostatic_column`."""
        g = self.grid
        rows = np.nonzero(g.yc < surface_y)[0]
        if rows.size == 0:
            return
        top = int(rows.max())
        phis, _ = self.hydrostatic_column(top + 1, top)
        phi = np.zeros(g.shape)
        for k, row in enumerate(range(top, -1, -1)):
            phi[row, :] = phis[k]
        self.state.phi = np.where(g.active, phi, 0.0)
        self.state.theta = np.zeros(g.shape)
        self.refresh()

    def refresh(self) -> None:
        """Recompute p_s, eta and the shear rate from the current state (diagnostics); with the
        algebraic granular temperature also Theta (:meth:`_algebraic_temperature`)."""
        self._stiffness_cache = None
        gamma = self._shear_rate(self.state.us, self.state.vs)
        if self._algebraic:
            self.state.theta = self._algebraic_temperature(gamma)
        relaxed = self.state.shear_rate_pressure if self.opt.pressure_rate_relaxation_time > 0 else None
        ps, eta = self._stress(self.state.phi, gamma, relaxed)
        self.state.shear_rate, self.state.p_s, self.state.eta = gamma, ps, eta

    def pressure_shear_rate(self) -> np.ndarray:
        """The shear rate the solid pressure reads: the state's relaxed one
        (``pressure_rate_relaxation_time > 0``, :meth:`_relax_pressure_shear_rate`), else the
        shear rate."""
        s = self.state
        return s.shear_rate_pressure if self.opt.pressure_rate_relaxation_time > 0 else s.shear_rate

    def _relax_pressure_shear_rate(self, dt: float) -> None:
        """``d gamma_p/dt = (gamma_dot - gamma_p)/tau`` over the step, backward Euler with the
        step's shear rate: ``gamma_p <- (gamma_p + (dt/tau) gamma_dot)/(1 + dt/tau)``. The same
        steady state; a shear-rate change at the grid scale and step rate reaches the pressure
        damped by ``(dt/tau)/(2 + dt/tau)`` (docs/models/continuum-solid-stress.md, "Relaxed shear rate of the pressure")."""
        tau = self.opt.pressure_rate_relaxation_time
        if tau <= 0:
            return
        s = self.state
        w = dt / tau
        s.shear_rate_pressure = (s.shear_rate_pressure + w * s.shear_rate) / (1.0 + w)

    # ------------------------------------------------------------------------------------------
    # pieces of a step
    # ------------------------------------------------------------------------------------------
    def _shear_rate(self, u, v):
        g = self.grid
        slip = self._solid_noslip > 0  # wall value: the wall velocity (no-slip) or the cell's own (slip)
        wu = np.where(slip, self.wvx, u)
        wv = np.where(slip, self.wvy, v)
        w = np.maximum(self.state.phi, self.opt.phi_res)
        ux, uy = op.gradient(u, g.ax, g.ay, g.alpha, g.h, g.wall_area, g.wall_nx, g.wall_ny, wu, w)
        vx, vy = op.gradient(v, g.ax, g.ay, g.alpha, g.h, g.wall_area, g.wall_nx, g.wall_ny, wv, w)
        gam = np.where(g.active, shear_rate_ufunc(ux, uy, vx, vy), 0.0)
        if self.opt.shear_rate_cap_factor > 0:
            # granular shear rates scale with sqrt(g/d); a Green-Gauss gradient in a sliver cut cell
            # can be orders above (velocities of a nearly empty neighbour over a tiny volume)
            capped = gam > self.shear_rate_cap
            self.guard_counts["shear_rate_capped_cells"] += int(np.count_nonzero(capped))
            gam = np.where(capped, self.shear_rate_cap, gam)
        return gam

    def _stress(self, phi, gamma, gamma_p=None):
        """(p_s, eta) at ``phi`` and the shear rate ``gamma``, the pressure at the shear rate
        ``gamma_p`` (default ``gamma``)."""
        gamma_p = gamma if gamma_p is None else gamma_p
        st = self.solid_state(phi, gamma)
        if gamma_p is not gamma:
            st = dataclasses.replace(st, pressure_shear_rate=gamma_p)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            # I = gamma d / sqrt(p/rho) divides by a vanishing pressure in empty cells (-> mu_d)
            res = self.stress.evaluate(st)
        # kept for pressure_stiffness (evaluate's pressure is pressure_of's, the same arithmetic)
        self._raw_pressure = ((phi, gamma_p, self.state.theta), np.asarray(res.pressure, dtype=float))
        act = self.grid.active
        return np.where(act, res.pressure, 0.0), np.where(act, np.nan_to_num(res.viscosity, posinf=1e300), 0.0)

    # --- granular temperature and the Johnson-Jackson wall --------------------------------------
    def _drag_coefficient(self) -> np.ndarray:
        """The drag closure's K_fs at the current state (without the residual drag) [kg/(m^3 s)]."""
        s = self.state
        phie = np.maximum(s.phi, self.opt.phi_res)
        slip = np.hypot(s.uf - s.us, s.vf - s.vs)
        return np.where(self.grid.active, np.asarray(self.drag.coefficient(phie, slip), dtype=float), 0.0)

    def _solid_divergence(self) -> np.ndarray:
        """``div u_s`` [1/s] of the solid face velocities (the flux-carrying ones), over the merged
        groups of the small cut cells (``source_merge_alpha``): net outflow of the group / its volume."""
        s, g = self.state, self.grid
        return self._group_mean(op.divergence(s.usx, s.usy, g.ax, g.ay, g.alpha, g.h))

    def _group_mean(self, q) -> np.ndarray:
        """``q`` averaged (volume-weighted) over the source groups of small cut cells."""
        return op.group_mean(q, self.grid.volume, self._source_group)

    def _algebraic_temperature(self, gamma) -> np.ndarray:
        """Local-equilibrium Theta of the kinetic-theory closure (its ``algebraic_temperature``:
        production = dissipation + drag exchange) at the shear rate ``gamma``, the solid face
        divergence and the drag of the current state; 0 in empty cells (``phi < phi_cfl``). Small
        cut cells read the sources (``gamma^2``, ``div u``) of their merged group, as in the
        transport mode. The local balance holds where the mean free path ``lambda`` is short against
        a grain; beyond, Theta is capped at the velocity difference over a grain diameter d,
        ``Theta d^2 / (d^2 + lambda^2)`` (closures.kinetic_theory, "Local equilibrium"). The balance reads
        ``max(div u, 0)``: dilation cools, but the compression work ``-p_s div u`` is left out (with
        no heat capacity it fed back through the pressure and diverged; docs/models/continuum-solid-stress.md)."""
        return self._local_balance_temperature(np.sqrt(self._group_mean(gamma * gamma)))

    def _local_balance_temperature(self, gamma_src) -> np.ndarray:
        """:meth:`_algebraic_temperature` at the shear rate ``gamma_src`` the balance reads."""
        s, g = self.state, self.grid
        st = SolidState(phi=s.phi, shear_rate=gamma_src, div_u=np.maximum(self._solid_divergence(), 0.0))
        with np.errstate(invalid="ignore", over="ignore"):
            th = np.asarray(self._kt.equilibrium_temperature(st, self._drag_coefficient()), dtype=float)
            th = th * np.asarray(free_path_factor(s.phi, self._kt.d, self._kt.phi_max, self._kt.gap_min), dtype=float)
        ok = g.active & (s.phi >= self.opt.phi_cfl) & np.isfinite(th)
        return np.where(ok, np.maximum(th, 0.0), 0.0)

    def _algebraic_rate_stiffness(self) -> np.ndarray:
        """``zeta = dp_s/d gamma_dot`` [Pa s] with the algebraic granular temperature, whose kinetic
        pressure follows the shear rate at once (~ gamma_dot^2 in simple shear): a one-sided
        difference of 1 % in the shear rate the balance reads (of the merged group in small cut
        cells) at the current state (``state.p_s`` from :meth:`refresh`)."""
        s = self.state
        gamma_src = np.sqrt(self._group_mean(s.shear_rate * s.shear_rate))
        th1 = self._local_balance_temperature(1.01 * gamma_src)
        p1 = self.pressure_of(s.phi, s.shear_rate, theta=th1)
        with np.errstate(divide="ignore", invalid="ignore"):
            zeta = np.maximum(p1 - s.p_s, 0.0) / (0.01 * gamma_src)
        return np.where(gamma_src > 0, zeta, 0.0)

    def wall_slip(self) -> np.ndarray:
        """Signed tangential slip ``(u_s - u_rigid) . t`` [m/s] of the wall cells, ``t = (-n_y, n_x)``
        (the rigid motion at the cell centroid, the convention of the no-slip stress operator,
        whose deviation velocity vanishes on the wall); 0 in cells without wall."""
        s, g = self.state, self.grid
        ut = -(s.us - self.urx) * g.wall_ny + (s.vs - self.ury) * g.wall_nx
        return np.where(g.wall_area > 0, ut, 0.0)

    def _segregated_stress_solve(self, diag, rhs, etax, etay, eta_t) -> np.ndarray:
        """The segregated implicit solid stress (:func:`.stress_solve.segregated_stress_solve`)."""
        return segregated_stress_solve(self, diag, rhs, etax, etay, eta_t)

    def _advance_temperature(self, dt, phi_old, k_fs) -> None:
        """Theta^{n+1} by :func:`.granular_temperature.advance_granular_temperature` (transport),
        with the step's solid face fluxes (first-order upwind in ``phi_old``), its shear rate (the
        old state's, as the stress of the step) and the divergence of the new solid face velocities."""
        s, g = self.state, self.grid
        phx_up, phy_up = op.muscl_face_values(phi_old, s.usx, s.usy, g.ax, g.ay, False)
        Qx, Qy = g.ax * g.h * s.usx * phx_up, g.ay * g.h * s.usy * phy_up
        strain_sq = self._group_mean(0.5 * s.shear_rate * s.shear_rate)  # D':D' of the merged cut cells
        s.theta = advance_granular_temperature(
            s.theta, s.phi, dt, Qx, Qy, self._solid_divergence(), strain_sq, k_fs,
            self._kt, g, index=self.index, phi_cfl=self.opt.phi_cfl,
            wall=self.wall if self._jj_wall else None, wall_slip=self.wall_slip() if self._jj_wall else None,
            linear_solver=self._theta_solver, rate_cap=self.shear_rate_cap,
        )

    def pressure_stiffness(self, phi, gamma) -> np.ndarray:
        """``dp_s/dphi >= 0`` [Pa] by a one-sided difference (step 1e-7, kept below phi_max) on the
        cells that carry solid stress (:meth:`stress_cells`: those the time step and the implicit
        solid pressure read), 0 elsewhere.
        The last result is kept for the same ``phi``, ``gamma`` and Theta arrays (the step's
        :meth:`time_step` and its implicit pressure correction ask for the same state; the solver
        replaces these arrays, never writes into them)."""
        key = (phi, gamma, self.state.theta)
        last = self._stiffness_cache
        if last is not None and all(x is y for x, y in zip(key, last[0])):
            return last[1]
        eps = 1e-7
        live = self.stress_cells(phi)
        p0 = self._state_pressure(phi, gamma)
        p1 = self.pressure_on(live, np.minimum(phi + eps, self.phi_max - 1e-12), gamma)
        stiff = np.where(live, np.maximum(p1 - p0, 0.0) / eps, 0.0)
        self._stiffness_cache = (key, stiff)
        return stiff

    def _state_pressure(self, phi, gamma) -> np.ndarray:
        """The closure's pressure at ``phi``, ``gamma`` and the state's Theta: the one of the last
        :meth:`_stress` if it was of these arrays, else evaluated."""
        raw = self._raw_pressure
        if raw is not None and all(x is y for x, y in zip((phi, gamma, self.state.theta), raw[0])):
            return raw[1]
        return self.pressure_of(phi, gamma)

    def wave_speed(self, phi, gamma) -> np.ndarray:
        """``c = sqrt((dp_s/dphi)/rho_s)`` [m/s]."""
        return np.sqrt(self.pressure_stiffness(phi, gamma) / self.rho_s)

    def time_step(self) -> float:
        s, g, o = self.state, self.grid, self.opt
        # advective limit on the FACE velocities that carry fluxes (cell velocities of nearly empty
        # cells carry no flux and are not limited); solid faces count where the upwind side holds
        # solids above phi_cfl
        solid = self.stress_cells(s.phi)
        phx_up, phy_up = op.muscl_face_values(s.phi, s.usx, s.usy, g.ax, g.ay, False)
        us_f = max(float(np.abs(s.usx)[(g.ax > 0) & (phx_up > o.phi_cfl)].max(initial=0.0)),
                   float(np.abs(s.usy)[(g.ay > 0) & (phy_up > o.phi_cfl)].max(initial=0.0)))
        uf_f = max(float(np.abs(s.ufx)[g.ax > 0].max(initial=0.0)), float(np.abs(s.ufy)[g.ay > 0].max(initial=0.0)))
        umax = max(us_f, uf_f)
        c = self.wave_speed(s.phi, self.pressure_shear_rate())
        cmax = float(c[solid & (g.alpha >= o.acoustic_alpha_min)].max(initial=0.0))
        # a rate-dependent solid pressure (eq11_shear: p ~ gamma_dot^2) acts as an explicit bulk
        # viscosity zeta = dp/dgamma = 2 (p(gamma) - p(0))/gamma: diffusive limit rho phi h^2/(4 zeta);
        # always on with the algebraic granular temperature, whose kinetic pressure follows the
        # shear rate at once (zeta by a difference in the shear rate)
        dt = o.dt_max
        if o.rate_pressure_dt_limit or self._algebraic:
            gam = s.shear_rate
            with np.errstate(divide="ignore", invalid="ignore"):
                if self._algebraic:
                    zeta = np.where(solid, self._algebraic_rate_stiffness(), 0.0)
                else:
                    dp_rate = s.p_s - self.pressure_of(s.phi, np.zeros_like(gam))
                    zeta = np.where(solid & (gam > 0), 2.0 * np.maximum(dp_rate, 0.0) / np.where(gam > 0, gam, 1.0), 0.0)
                ratio = np.where(zeta > 0, self.rho_s * np.maximum(s.phi, o.phi_cfl) * g.h * g.h / (4.0 * zeta), np.inf)
            dt = min(dt, float(ratio.min(initial=np.inf)))
        if umax > 0:
            dt = min(dt, o.courant * g.h / umax)
        if cmax > 0:
            # explicit solid pressure: a wave that the semi-implicit (symplectic) update resolves
            # only for c dt/h < 1/sqrt(2) in 2D; the implicit (linearised) one is stable beyond, but
            # its linearisation of a convex p_s(phi) holds only while a step compresses a cell by
            # a fraction of its distance to phi_min: a few cells per wave passage
            c_ac = o.acoustic_courant_implicit if o.implicit_solid_pressure else o.acoustic_courant
            dt = min(dt, c_ac * g.h / (umax + cmax))
        return dt

    def step(self, dt: float | None = None, *, refreshed: bool = False) -> float:
        """Advance by ``dt`` (adaptive unless given): one step, or, when the implicit solid
        pressure of the step misses the closure's pressure by more than
        ``implicit_pressure_reject_residual`` (the units of its tolerance: a pressure error of one
        cell layer's weight at 1.0, where the linearisation no longer holds and the error grows
        from step to step), the step is undone and ``dt`` covered by two steps of ``dt/2``, each
        again checked, at most ``step_retries`` halvings deep (counted in
        ``guard_counts["rejected_steps"]``). Returns ``dt``. No state outlives the step, so a
        resumed run follows the uninterrupted one.
        ``refreshed=True``: the caller has just called :meth:`refresh` on this state (the runner,
        which needs it for :meth:`time_step`), so the closures are not evaluated a second time."""
        if not refreshed:
            self.refresh()  # closures at the old state
        if dt is None:
            dt = self.time_step()
        o = self.opt
        if not (o.implicit_solid_pressure and o.implicit_pressure_reject_residual > 0):
            self._single_step(dt)
            return dt
        self._checked_step(dt, o.step_retries)
        self.last_dt = dt
        return dt

    def _checked_step(self, dt: float, retries: int) -> None:
        """One step of ``dt``, or two checked halves of it when the step is rejected (:meth:`step`)."""
        saved, counts = self.state.copy(), dict(self.guard_counts)
        self._single_step(dt)
        if retries <= 0 or self.last_pressure_residual <= self.opt.implicit_pressure_reject_residual:
            return
        self.state, self.guard_counts = saved, counts
        self.guard_counts["rejected_steps"] += 1
        for _ in range(2):
            self.refresh()
            self._checked_step(0.5 * dt, retries - 1)

    def _single_step(self, dt: float) -> None:
        """One time step of ``dt`` from the refreshed state. The pieces: :func:`.momentum.face_forces`
        and :func:`.momentum.predictor` (steps 3-4), :func:`.projection.project` (step 5), the
        solid fraction (step 6: :func:`.operators.advect` and :meth:`_implicit_pressure_correction`),
        the granular temperature."""
        s, g, o = self.state, self.grid, self.opt
        act = g.active
        phi = s.phi
        k_res = self.rho_s * o.phi_res / o.tau_res
        K = np.where(act, self._drag_coefficient() + k_res, 0.0)
        # end-wall friction: a point-implicit drag of the solids towards the end walls' motion
        Kw = np.where(self.stress_cells(phi),
                      self.end_walls.coefficient(s.p_s, np.hypot(s.us - self.ewx, s.vs - self.ewy)), 0.0)
        forces = face_forces(self, K, Kw)
        star = predictor(self, dt, forces)
        (Usx, Usy), (cpx, cpy) = project(self, dt, forces, star)

        # --- solid fraction -----------------------------------------------------------------------
        phi_adv, self.last_limiter, *stages = op.advect_with_fluxes(phi, Usx, Usy, g.ax, g.ay, g.h, dt, g.volume,
                                                                    g.group, self.phi_max, o.limited)
        self.guard_counts["bounded_flux_steps"] += int(self.last_limiter < 1.0)
        phi_new = phi_adv
        self.last_pressure_face_volumes = None
        if o.implicit_solid_pressure:
            phi_new = self._implicit_pressure_correction(phi, phi_adv, dt, cpx, cpy, forces.phx, forces.phy,
                                                         forces.pfx, forces.pfy)
        s.phi = phi_new
        if self.species is not None:  # a mixture's first species, carried by the same fluxes
            s.phi_a = self.species.advance(self, phi, phi_adv, stages, self.last_pressure_face_volumes, dt)
        self._stop_solids_at_the_wall()
        self._relax_pressure_shear_rate(dt)
        if self._kt is not None and self._kt.temperature == "transport":
            self._advance_temperature(dt, phi, np.where(act, K - k_res, 0.0))
        s.time += dt
        s.steps += 1
        self.last_dt = dt

    def _stop_solids_at_the_wall(self) -> None:
        """No penetration of the solids' cell velocity in the cut cells at the drum wall: the
        component of ``u_s`` along the wall's outward normal ``n``, where positive (into the wall),
        is removed -- a perfectly inelastic normal impact, the wall taking that momentum. The wall
        has no normal velocity (a circle turning about its axis, or a strip's resting wall). ``n``
        is the drum's radial direction through the cell's wall point, not the cut chord's normal:
        ``omega x r`` is exactly tangential to it, so a bed turning with the drum (or one at rest)
        is left as it is.
        The wall faces carry no flux, so nothing else stops it: in a nearly empty wall cell (no solid
        pressure, no stress) the solids' cell velocity otherwise gathers gravity, reaching 2-3.5 m/s
        into the wall at the toe of a 20 rpm cascade (mu(I), l/R = 1/20) though it carries no flux.
        The bulk does not notice (angles unchanged to 0.01 deg, docs/models/continuum-walls.md)."""
        s = self.state
        k = self._wall_cells
        if k[0].size == 0:
            return
        nx_, ny_ = self._wall_normal
        vn = np.maximum(s.us[k] * nx_ + s.vs[k] * ny_, 0.0)
        self.guard_counts["wall_normal_removed_cells"] += int(np.count_nonzero(vn))
        s.us[k] -= vn * nx_
        s.vs[k] -= vn * ny_

    def take_guard_counts(self) -> dict[str, int]:
        """The guards' counts since the last call (:data:`GUARDS`), and zero them."""
        counts, self.guard_counts = self.guard_counts, dict.fromkeys(GUARDS, 0)
        return counts

    def _implicit_pressure_correction(self, phi, phi_adv, dt, cpx, cpy, phx, phy, pfx, pfy):
        """The implicit solid pressure on ``phi_adv``
        (:func:`.solid_pressure.implicit_pressure_correction`)."""
        return implicit_pressure_correction(self, phi, phi_adv, dt, cpx, cpy, phx, phy, pfx, pfy)

    def run(self, duration: float, max_steps: int = 10**7, callback=None) -> Fields:
        """Advance by ``duration`` [s] (the last step shortened to land on it); ``callback(solver)``
        after every step."""
        t_end = self.state.time + duration
        for _ in range(max_steps):
            left = t_end - self.state.time
            if left <= 1e-12 * max(t_end, 1.0):
                break
            self.refresh()
            self.step(min(self.time_step(), left), refreshed=True)
            if callback is not None:
                callback(self)
        self.refresh()
        return self.state

    # ------------------------------------------------------------------------------------------
    # diagnostics
    # ------------------------------------------------------------------------------------------
    def max_solid_speed(self, phi_min: float = 1e-3) -> float:
        s = self.state
        m = self.grid.active & (s.phi > phi_min)
        return float(np.hypot(s.us, s.vs)[m].max(initial=0.0))

    def max_fluid_speed(self) -> float:
        s = self.state
        return float(np.hypot(s.uf, s.vf)[self.grid.active].max(initial=0.0))
