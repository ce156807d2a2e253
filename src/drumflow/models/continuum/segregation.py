"""The segregation equation of a binary mixture: the first species' share of the solids carried by
the mixture's flux, separated by a segregation flux and remixed by a shear-induced diffusion.

The mixture's momentum is the one-phase mu(I) model on the mixture's mean material; the
concentration ``c = phi_a / phi`` of species a (the first of ``[mixture]``) obeys the
advection-diffusion-segregation equation of Gray & Thornton (2005, Proc. R. Soc. A 461, 1447) in
the form of Fan, Schlick, Umbanhowar, Ottino & Lueptow (2014, J. Fluid Mech. 741, 252)::

    d(phi c)/dt + div(phi c u) + div(phi c (1 - c) w) = div(phi D grad c)

* ``u`` the mixture's solid velocity: species a moves with the very volume fluxes that moved the
  solid fraction in the step (both stages of the advection, and the implicit solid pressure), each carrying the face
  concentration (van Leer limited MUSCL for the advection, as the solid fraction's; upwind for the
  pressure's small fluxes), so a uniform ``c`` stays uniform to round-off and ``sum phi_a V`` is
  conserved to round-off. (First-order upwind smears a flowing layer's profile by ``u h / 2``,
  ten times the shear-induced diffusivity on 001's mesh.)
* ``w = S gamma_dot g_n`` the segregation velocity of species a relative to the mixture, ``g_n``
  the component of gravity's unit vector normal to the local solid velocity (normal to the
  streamlines: in a chute flow of inclination zeta, ``cos zeta`` into the bed, the direction
  of Gray & Thornton's percolation; where the solids are at rest, gravity's unit vector).
  ``S = S_d + S_rho`` (positive: species a sinks):

  - size, Schlick, Fan, Isner, Umbanhowar, Ottino & Lueptow (2015, J. Fluid Mech. 765, 632):
    ``S_d = C_d d_s ln(d_l / d_s)``, positive when a is the smaller;
  - density, Xiao, Umbanhowar, Ottino & Lueptow (2016, J. Fluid Mech. 809, 248):
    ``S_rho = C_rho d ln(rho_h / rho_l)``, positive when a is the heavier, ``d`` the mean of the
    two diameters (Xiao et al.'s species share one);

  the sum of the two is an interpretation (Duan et al. 2021 measure a concentration-dependent
  combination for mixtures differing in both);
* ``D = C_D gamma_dot d_bar^2`` the shear-induced diffusivity (Utter & Behringer 2004, Phys. Rev. E
  69, 031308; the closure of Schlick et al. 2015), ``d_bar = sum x_i d_i`` the mixture's mean
  diameter;
* ``gamma_dot`` the solids' shear rate ``sqrt(2 D':D')`` (capped as the closures see it).

The coupling is one-way: ``c`` does not change the mixture's flow (its diameter and density are the
loaded mixture's means), as in the kinematic models above, which take their velocity field from
DEM or experiment. Discretisation: the segregation and diffusion fluxes on faces between cells
that hold a bed (``phi > phi_cfl`` on both sides, cut cells of at least :data:`MIN_ALPHA`; cell
by cell, as the implicit solid pressure, inside merged cut-cell groups too), the
face fraction the smaller of the two cells', the segregation flux ``w_n phi c_donor (1 -
c_receiver)`` (monotone for the flux ``c (1 - c)``), explicit in equal sub-steps, as many as keep
each cell's outflow at the step's first rates below :data:`SUBSTEP_COURANT` of its content. The coefficients ``C_d``, ``C_rho``,
``C_D`` are the literature's fits, declared in :mod:`drumflow.case.calibration`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from drumflow.models.continuum import operators as op

#: cut cells below this aperture fraction take no segregation or diffusion flux (slivers whose
#: volume would force tiny sub-steps; they keep the advective flux, so nothing is lost)
MIN_ALPHA = 0.05
#: a cell holds solids to take a concentration slope from above this solid fraction
SOLID_PRESENT = 1e-6
#: the largest share of a cell's content the segregation and diffusion fluxes take out per sub-step
SUBSTEP_COURANT = 0.45


@dataclass(frozen=True)
class SegregationClosure:
    """The segregation equation's coefficients for one mixture: ``S`` [m] (positive: species a
    sinks), the diffusion's ``C_D`` [-] and the mean diameter ``d_bar`` [m]."""

    segregation_length_m: float
    diffusion_coefficient: float
    mean_diameter_m: float

    def describe(self) -> str:
        return (f"segregation equation: S = {1e3 * self.segregation_length_m:.4g} mm (positive: the first species "
                f"sinks), C_D = {self.diffusion_coefficient:g}")

    def diffusivity(self, shear_rate: np.ndarray) -> np.ndarray:
        """``D = C_D gamma_dot d_bar^2`` [m^2/s]."""
        return self.diffusion_coefficient * shear_rate * self.mean_diameter_m**2


def segregation_length_m(d_a: float, d_b: float, rho_a: float, rho_b: float, size_coefficient: float,
                         density_coefficient: float) -> float:
    """``S = S_d + S_rho`` [m] of species a against b (module docstring): positive when a sinks
    (smaller or heavier), zero for identical species."""
    d_small, d_large = min(d_a, d_b), max(d_a, d_b)
    s_size = size_coefficient * d_small * math.log(d_large / d_small) * (1.0 if d_a < d_b else -1.0)
    d_bar = 0.5 * (d_a + d_b)
    rho_light, rho_heavy = min(rho_a, rho_b), max(rho_a, rho_b)
    s_density = density_coefficient * d_bar * math.log(rho_heavy / rho_light) * (1.0 if rho_a > rho_b else -1.0)
    return s_size + s_density


def closure_of(mixture, size_coefficient: float, density_coefficient: float,
               diffusion_coefficient: float) -> SegregationClosure:
    """The :class:`SegregationClosure` of a case's ``[mixture]``."""
    a, b = mixture.species
    S = segregation_length_m(a.particle_diameter_m, b.particle_diameter_m, a.particle_density_kg_m3,
                             b.particle_density_kg_m3, size_coefficient, density_coefficient)
    d_bar = sum(s.volume_fraction * s.particle_diameter_m for s in mixture.species)
    return SegregationClosure(S, diffusion_coefficient, d_bar)


def concentration(phi_a: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """``c = phi_a / phi`` in [0, 1] (0 where there are no solids; a round-off negative ``phi``,
    which the bounded advection allows at 1e-14 of a cell, has the share of its ``phi_a``)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(phi != 0.0, np.clip(phi_a / np.where(phi != 0.0, phi, 1.0), 0.0, 1.0), 0.0)


def initial_species_fraction(grid, phi: np.ndarray, share: float, state: str) -> np.ndarray:
    """``phi_a`` of a bed ``phi``: species a holding ``share`` of the solids' volume, ``mixed``
    (uniform), ``layered`` (at the bottom: the cells sorted by height) or ``side_by_side`` (at
    x < 0: sorted by x); the cell where the share is reached is filled in part."""
    if state == "mixed":
        return share * phi
    key = np.broadcast_to(grid.yc[:, None] if state == "layered" else grid.xc[None, :], phi.shape)
    amount = (phi * grid.volume).ravel()
    order = np.argsort(key.ravel(), kind="stable")
    before = np.cumsum(amount[order]) - amount[order]
    target = share * amount.sum()
    part = np.clip((target - before) / np.where(amount[order] > 0, amount[order], 1.0), 0.0, 1.0)
    c = np.empty(amount.size)
    c[order] = part
    return c.reshape(phi.shape) * phi


@njit(cache=True)
def _face_concentrations(conc, solid, Fx, Fy, ax, ay, limited):
    """Upwind MUSCL face values of ``conc`` (van Leer limited slope, as
    :func:`.operators.muscl_face_values`), the slope taken only from neighbours that hold solids
    (``solid``): a cell without solids has no concentration to take a slope from."""
    ny, nx = conc.shape
    fx = np.zeros((ny, nx))
    fy = np.zeros((ny, nx))
    for j in range(ny):
        for i in range(nx):
            for d in range(2):
                if d == 0:
                    F, a = Fx[j, i], ax[j, i]
                    back, ahead = op.previous_cell(i, nx), op.next_cell(i, nx)
                    lj, li, uj, ui, rj, ri = j, back, j, op.previous_cell(back, nx), j, ahead
                    a_up = ax[j, back] if F >= 0.0 else ax[j, ahead]
                else:
                    F, a = Fy[j, i], ay[j, i]
                    back, ahead = op.previous_cell(j, ny), op.next_cell(j, ny)
                    lj, li, uj, ui, rj, ri = back, i, op.previous_cell(back, ny), i, ahead, i
                    a_up = ay[back, i] if F >= 0.0 else ay[ahead, i]
                if a <= 0.0:
                    continue
                if F >= 0.0:
                    cj, ci, pj, pi, dj, di = lj, li, uj, ui, j, i
                else:
                    cj, ci, pj, pi, dj, di = j, i, rj, ri, lj, li
                c = conc[cj, ci]
                value = c
                if limited and a_up > 0.0 and solid[pj, pi] and solid[dj, di]:
                    s1, s2 = c - conc[pj, pi], conc[dj, di] - c
                    if s1 * s2 > 0.0:
                        value = c + s1 * s2 / (s1 + s2)
                if d == 0:
                    fx[j, i] = value
                else:
                    fy[j, i] = value
    return fx, fy


@njit(cache=True)
def _carry_species(m_a, cfx, cfy, Fx, Fy, group):
    """Species volumes ``m_a`` after face volumes ``Fx, Fy`` (over the step, +x / +y) carry the
    face concentrations ``cfx, cfy``; faces inside a merged group or to an inactive cell carry
    nothing (as in :func:`.operators.bounded_update`)."""
    ny, nx = m_a.shape
    out = m_a.copy()
    for j in range(ny):
        for i in range(nx):
            for d in range(2):
                if d == 0:
                    F, c = Fx[j, i], cfx[j, i]
                    aj, ai = j, op.previous_cell(i, nx)
                else:
                    F, c = Fy[j, i], cfy[j, i]
                    aj, ai = op.previous_cell(j, ny), i
                if F == 0.0:
                    continue
                ga, gb = group[aj * nx + ai], group[j * nx + i]
                if ga < 0 or gb < 0 or ga == gb:
                    continue
                out[aj, ai] -= c * F
                out[j, i] += c * F
    return out


@njit(cache=True)
def _segregation_diffusion_rates(phi, conc, wx, wy, diff, ax, ay, h, live):
    """Volume rates [m^2/s] of species a into each cell by segregation (``w`` the cell segregation
    velocity, its face normal the mean of the two cells') and diffusion (``diff`` the cell
    diffusivity), on open faces between live cells; and each cell's outflow capacity (for the
    sub-step)."""
    ny, nx = phi.shape
    rate = np.zeros((ny, nx))
    out_cap = np.zeros((ny, nx))
    for j in range(ny):
        for i in range(nx):
            for d in range(2):
                if d == 0:
                    a = ax[j, i]
                    aj, ai = j, op.previous_cell(i, nx)
                    wn = 0.5 * (wx[aj, ai] + wx[j, i])
                else:
                    a = ay[j, i]
                    aj, ai = op.previous_cell(j, ny), i
                    wn = 0.5 * (wy[aj, ai] + wy[j, i])
                if a <= 0.0 or not (live[aj, ai] and live[j, i]):
                    continue
                phi_f = min(phi[aj, ai], phi[j, i])
                ca, cb = conc[aj, ai], conc[j, i]
                seg = wn * (ca * (1.0 - cb) if wn > 0.0 else cb * (1.0 - ca))
                dfc = 0.5 * (diff[aj, ai] + diff[j, i])
                F = a * phi_f * (h * seg + dfc * (ca - cb))
                rate[aj, ai] -= F
                rate[j, i] += F
                cap = a * phi_f * (h * abs(wn) + 2.0 * dfc)
                out_cap[aj, ai] += cap
                out_cap[j, i] += cap
    return rate, out_cap


def flux_cells(solver) -> np.ndarray:
    """The cells whose faces take the segregation (or relative) and diffusion fluxes: those that
    carry solid stress (:meth:`.solver.ContinuumSolver.stress_cells`), of aperture fraction at
    least :data:`MIN_ALPHA`."""
    return solver.stress_cells(solver.state.phi) & (solver.grid.alpha >= MIN_ALPHA)


def substep_count(out_cap, live, volume, phi, dt) -> int:
    """Equal sub-steps of ``dt``, as many as keep each live cell's outflow (``out_cap`` [m^2/s], at
    the first rates) below :data:`SUBSTEP_COURANT` of its content ``volume phi``."""
    with np.errstate(divide="ignore", invalid="ignore"):
        fastest = float(np.where(live, out_cap / (volume * np.maximum(phi, 1e-300)), 0.0).max(initial=0.0))
    if math.isfinite(fastest) and fastest * dt > SUBSTEP_COURANT:
        return math.ceil(fastest * dt / SUBSTEP_COURANT)
    return 1


class SpeciesTransport:
    """The segregation equation on a solver's grid (module docstring): :meth:`advance` after each
    step of the solid fraction."""

    def __init__(self, closure: SegregationClosure):
        self.closure = closure
        self.last_substeps = 0
        self._cells = None

    def output_fields(self, state, grid) -> dict[str, np.ndarray]:
        """Cell fields of the transport for ``fields.nc`` beyond the two species' fractions: none."""
        return {}

    def advance(self, solver, phi_old, phi_adv, stages, pressure_volumes, dt) -> np.ndarray:
        """``phi_a`` at the end of a step: carried through the advection's two stages ``stages =
        (F1x, F1y, phi1, F2x, F2y)`` (:func:`.operators.advect_with_fluxes`, from ``phi_old`` to
        ``phi_adv``) and by the implicit solid pressure's face volumes ``pressure_volumes`` (None:
        none; to the solver's new ``phi``), then segregated and diffused over ``dt``."""
        s, g = solver.state, solver.grid
        act = g.active
        V = np.where(act, g.volume, 0.0)
        inv_v = 1.0 / np.where(act, g.volume, 1.0)
        limited = solver.opt.limited
        F1x, F1y, phi1, F2x, F2y = stages

        def stage(phi_a, phi, Fx, Fy):
            conc = concentration(phi_a, phi)
            cfx, cfy = _face_concentrations(conc, phi > SOLID_PRESENT, Fx, Fy, g.ax, g.ay, limited)
            return op.group_mean(_carry_species(phi_a * V, cfx, cfy, Fx * dt, Fy * dt, g.group) * inv_v,
                                 g.volume, g.group)

        a1 = stage(s.phi_a, phi_old, F1x, F1y)
        a2 = stage(a1, phi1, F2x, F2y)
        phi_a = op.group_mean(0.5 * (s.phi_a + a2), g.volume, g.group)
        if pressure_volumes is not None:
            # the implicit pressure's fluxes act cell by cell (inside merged groups too), upwind
            if self._cells is None:  # every active cell its own group (fixed with the grid)
                self._cells = np.where(act.ravel(), np.arange(act.size), -1)
            conc = concentration(phi_a, phi_adv)
            Px, Py = pressure_volumes
            cfx, cfy = _face_concentrations(conc, phi_adv > SOLID_PRESENT, Px, Py, g.ax, g.ay, False)
            phi_a = _carry_species(phi_a * V, cfx, cfy, Px, Py, self._cells) * inv_v
        return np.where(act, self._segregate(solver, phi_a, dt), 0.0)

    def _segregate(self, solver, phi_a, dt) -> np.ndarray:
        """``phi_a`` after the segregation and diffusion fluxes of ``dt`` on the solver's new state
        (module docstring)."""
        s, g = solver.state, solver.grid
        phi = s.phi
        gamma = np.minimum(s.shear_rate, solver.shear_rate_cap)
        gx, gy = solver.g
        gmag = math.hypot(gx, gy)
        ux, uy = gx / gmag, gy / gmag
        speed = np.hypot(s.us, s.vs)
        moving = speed > 1e-12
        tx = np.where(moving, s.us / np.where(moving, speed, 1.0), 0.0)
        ty = np.where(moving, s.vs / np.where(moving, speed, 1.0), 0.0)
        along = ux * tx + uy * ty
        w = self.closure.segregation_length_m * gamma
        wx, wy = w * (ux - along * tx), w * (uy - along * ty)
        diff = self.closure.diffusivity(gamma)
        live = flux_cells(solver)
        V = np.where(g.active, g.volume, 1.0)
        conc = concentration(phi_a, phi)
        rate, cap = _segregation_diffusion_rates(phi, conc, wx, wy, diff, g.ax, g.ay, g.h, live)
        n = substep_count(cap, live, V, phi, dt)
        for k in range(n):
            if k > 0:
                conc = concentration(phi_a, phi)
                rate, _ = _segregation_diffusion_rates(phi, conc, wx, wy, diff, g.ax, g.ay, g.h, live)
            phi_a = phi_a + (dt / n) * rate / V
        self.last_substeps = n
        return phi_a
