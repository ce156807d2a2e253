"""The two-fluid model of a binary mixture (seed 002 Table 1 eqs 21-28) in its mixture form: the
mixture's momentum, and the two species' relative momentum.

Each species ``i`` (``a``, ``b`` of ``[mixture]``; solid fraction ``phi_i``, density ``rho_i``)
obeys its continuity and momentum equation::

    d(phi_i)/dt + div(phi_i u_i) = 0
    phi_i rho_i Du_i/Dt = -phi_i grad p_f - grad p_i + c_i div(sigma) + phi_i rho_i g
                          + K_ab (u_j - u_i) + (fluid drag)

``p_i`` the partial kinetic-collisional pressure of eq 21 (radial distribution eqs 22-23, at the
packing limit of eqs 24-27), ``K_ab`` the solid-solid exchange of eq 28
(:mod:`.closures.binary_kinetic_theory`), ``c_i = phi_i / phi`` the species' share of the solids
and ``sigma`` every other solid stress: the frictional stress, "as for one phase", and the
kinetic-collisional viscous stresses, which the species share in proportion to their volume, as
they share the fluid's pressure.

Written for the mixture and the difference (interpretation: the drift-flux or algebraic-slip form
of a two-fluid model, Manninen, Taivassalo & Kallio 1996, VTT Publications 288, with the relative
velocity's time derivative kept):

* the **mixture**: the sum of the two momentum equations is the one-phase solver's (kinetic theory
  on the mean material, :mod:`.solver`), with the volume-averaged velocity ``u = c_a u_a + c_b u_b``;
* the **relative velocity** ``w = u_a - u_b``: the difference of the two equations, each divided
  by ``phi_i rho_i``, with the shared stress taken from the mixture's balance
  (``c_i div(sigma) = c_i [phi rho_m (Du/Dt - g) + phi grad p_f + grad(p_a + p_b)]``)::

      dw/dt = F - M |w| w
      F = -grad(p_a)/(phi_a rho_a) + grad(p_b)/(phi_b rho_b)
          + (1/rho_a - 1/rho_b) [grad(p_a + p_b)/phi - rho_m g]                           (*)

  with ``M = K_ab (1/(phi_a rho_a) + 1/(phi_b rho_b)) / |w|`` [1/m]
  (:func:`.closures.binary_kinetic_theory.relative_drag_coefficient`) and ``rho_m = c_a rho_a +
  c_b rho_b``. Neglected: the advection of ``w`` by the mixture and the mixture's acceleration
  ``Du/Dt`` against ``g`` (the drum's centripetal ``omega^2 R`` is 0.08 m/s^2 at 10 rpm in a
  75 mm drum). The fluid's pressure drops out of (*): both species feel it by volume, as the
  shared stress. The fluid's drag on each species is neglected in (*) (it acts on the mixture).
  At equilibrium ``w = F / sqrt(M |F|)``; ``M |w|`` is the inverse relaxation time: for 1.5 / 3 mm
  glass mixed 50/50 at ``phi = 0.6`` (packing limit 0.681), ``M`` is 1.4e4 1/m, so ``w = 1 mm/s``
  relaxes in 0.07 s, short against the seconds over which a core forms.

The species' continuity is then ``d(phi c_a)/dt + div(phi c_a u) + div(phi c_a c_b w) = 0``:
the segregation equation's form (:mod:`.segregation`) with ``w`` from the two-fluid forces
instead of a fitted segregation velocity and no separate diffusion; the ideal-gas part of eq 21,
``phi_i rho_i Theta_i``, gives (*) the term ``-Theta grad(c_a) / (c_a c_b)`` (equal
temperatures), the kinetic theory's mutual diffusion.

Granular temperature of each species (002 eq 21's ``Theta_si``; ``model.continuum.
mixture_granular_temperature``): ``per_species``, ``Theta_i = Theta (d_i / d_mean)^2``, the local
balance of production and dissipation (:mod:`.closures.kinetic_theory`, algebraic form) of grains
of diameter ``d_i`` in the mixture's shear, which at a given ``phi``, ``e`` and shear rate scales as
``d^2`` (interpretation: no energy exchange between the species); or ``shared``, the solver's
``Theta`` (of the mean material, ``d_mean``) for both.

What drives ``w``: in two species that differ only in size, the partial pressures of eq 21: the
species whose pressure per unit mass grows faster with depth is pushed up. With one shared
temperature that is the small grain (``(d_ik/d_i)^3`` makes its collisional pressure the larger);
with each species' own temperature, the large grain. Where ``Theta = 0`` (a bed at rest under the
algebraic temperature) they vanish and the species do not move apart. In two species of
different densities, also the last term of (*): the mixture's weight that the kinetic pressure
does not carry pushes the heavier species down, at rest too (eq 28 is the only resistance to
relative motion).

Discretisation: ``w`` lives on the faces (``Fields.w_ax``, ``w_ay``; zero on faces that are not
between two cells holding a bed, as the segregation equation's, :data:`.segregation.MIN_ALPHA`).
``F`` comes from the two cells' pressures and the face means of ``phi_a``, ``phi_b``, ``phi``,
``rho_m`` and ``M``; each step advances ``w`` with the drag implicit
(:func:`implicit_relative_velocity`: the equilibrium's ``sqrt`` law has an infinite slope at
``F = 0``, which an explicit flux turns into noise near a uniform mixture) and then moves the
species by the flux ``w_n phi_f c_donor (1 - c_receiver)``, in equal sub-steps
(:data:`.segregation.SUBSTEP_COURANT`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from drumflow.models.continuum import operators as op
from drumflow.models.continuum.closures import binary_kinetic_theory as bkt
from drumflow.models.continuum.segregation import SpeciesTransport, concentration, flux_cells, substep_count


@dataclass(frozen=True)
class TwoFluidMixture:
    """The two species' properties the two-fluid relative momentum takes (SI): diameters, densities,
    the pairs' restitution ``e``, eq 28's friction coefficient ``C_fr``, each species' own packing
    limit and the floor of ``phi_max - phi`` of the radial distribution."""

    d_a: float
    d_b: float
    rho_a: float
    rho_b: float
    restitution: float
    friction: float
    phi_max_a: float
    phi_max_b: float
    gap_min: float
    #: each species' granular temperature over the mixture's (1, 1: one shared temperature)
    temperature_ratio_a: float = 1.0
    temperature_ratio_b: float = 1.0

    def describe(self) -> str:
        return (f"two-fluid mixture (002 eqs 21-28): d {1e3 * self.d_a:.4g} / {1e3 * self.d_b:.4g} mm, "
                f"rho {self.rho_a:.5g} / {self.rho_b:.5g} kg/m3, e {self.restitution:g}, C_fr {self.friction:g}, "
                f"Theta_i / Theta {self.temperature_ratio_a:.4g} / {self.temperature_ratio_b:.4g}")

    def cell_terms(self, phi_a, phi_b, theta):
        """Each cell's partial pressures ``p_a``, ``p_b`` [Pa] (eq 21, at the packing limit of
        eqs 24-27 of the cell's composition) and the relative drag coefficient ``M`` [1/m] (eq 28)."""
        phi_a, phi_b = np.asarray(phi_a, dtype=float), np.asarray(phi_b, dtype=float)
        theta = np.broadcast_to(np.asarray(theta, dtype=float), phi_a.shape)
        out = _cell_terms(phi_a.ravel(), phi_b.ravel(), np.ascontiguousarray(theta).ravel(), self.d_a, self.d_b,
                          self.rho_a, self.rho_b, self.restitution, self.friction, self.phi_max_a, self.phi_max_b,
                          self.gap_min, self.temperature_ratio_a, self.temperature_ratio_b)
        return tuple(x.reshape(phi_a.shape) for x in out)


@njit(cache=True)
def _cell_terms(phi_a, phi_b, theta, d_a, d_b, rho_a, rho_b, e, friction, phi_max_a, phi_max_b, gap_min, ratio_a,
                ratio_b):
    """:meth:`TwoFluidMixture.cell_terms` over flat arrays, one loop (the closures' scalar forms)."""
    n = phi_a.size
    p_a = np.empty(n)
    p_b = np.empty(n)
    M = np.empty(n)
    a_large = d_a >= d_b
    if a_large:
        pl, ps, ratio = phi_max_a, phi_max_b, d_b / d_a
    else:
        pl, ps, ratio = phi_max_b, phi_max_a, d_a / d_b
    for k in range(n):
        fa, fb = phi_a[k], phi_b[k]
        phi = max(fa, 0.0) + max(fb, 0.0)
        share = (max(fa, 0.0) if a_large else max(fb, 0.0)) / phi if phi > 0.0 else 0.5
        phi_max = bkt.binary_packing_limit(share, pl, ps, ratio)
        g_aa = bkt.binary_self_distribution(fa, fb, d_a, d_b, phi_max, gap_min)
        g_bb = bkt.binary_self_distribution(fb, fa, d_b, d_a, phi_max, gap_min)
        g_ab = bkt.binary_cross_distribution(g_aa, g_bb, d_a, d_b)
        p_a[k] = bkt.partial_pressure(fa, fb, ratio_a * theta[k], rho_a, d_a, d_b, e, g_aa, g_ab)
        p_b[k] = bkt.partial_pressure(fb, fa, ratio_b * theta[k], rho_b, d_b, d_a, e, g_bb, g_ab)
        M[k] = bkt.relative_drag_coefficient(fa, fb, rho_a, rho_b, d_a, d_b, e, friction, g_ab)
    return p_a, p_b, M


def mixture_of(mixture, restitution: float, friction: float, packing_limit: float, gap_min: float,
               mean_diameter_m: float, temperature: str = "per_species") -> TwoFluidMixture:
    """The :class:`TwoFluidMixture` of a case's ``[mixture]`` (each species' packing limit the
    kinetic theory's ``packing_limit``; ``temperature``: ``per_species``, each species'
    ``Theta (d_i / d_mean)^2``, or ``shared``)."""
    a, b = mixture.species
    d_a, d_b = a.particle_diameter_m, b.particle_diameter_m
    ratios = ((d_a / mean_diameter_m) ** 2, (d_b / mean_diameter_m) ** 2) if temperature == "per_species" else (1.0, 1.0)
    return TwoFluidMixture(d_a, d_b, a.particle_density_kg_m3, b.particle_density_kg_m3, restitution, friction,
                           packing_limit, packing_limit, gap_min, *ratios)


@njit(cache=True)
def _face_relative_force(pa_p, pa_q, pb_p, pb_q, fa_p, fa_q, fb_p, fb_q, rho_a, rho_b, g_n, h):
    """``F_n`` [m/s^2], the relative momentum's force per unit mass on the face from cell p to
    cell q (module docstring, (*)); 0 where either species is absent from both cells."""
    fa = 0.5 * (fa_p + fa_q)
    fb = 0.5 * (fb_p + fb_q)
    if fa <= 0.0 or fb <= 0.0:
        return 0.0
    dpa = (pa_q - pa_p) / h
    dpb = (pb_q - pb_p) / h
    phi = fa + fb
    rho_m = (fa * rho_a + fb * rho_b) / phi
    return -dpa / (fa * rho_a) + dpb / (fb * rho_b) + (1.0 / rho_a - 1.0 / rho_b) * ((dpa + dpb) / phi - rho_m * g_n)


@njit(cache=True)
def implicit_relative_velocity(w_old, force, drag, dt):
    """``w`` after ``dt`` of ``dw/dt = F - M |w| w``, the drag implicit: the root of
    ``dt M |w| w + w = w_old + dt F`` [m/s] (it tends to the equilibrium ``F / sqrt(M |F|)`` when
    ``dt M |w| >> 1`` and to ``w_old + dt F`` when ``w`` is small: unconditionally stable)."""
    b = w_old + dt * force
    if b == 0.0:
        return 0.0
    return 2.0 * b / (1.0 + math.sqrt(1.0 + 4.0 * dt * drag * abs(b)))


@njit(cache=True)
def _relative_rates(phi, conc, p_a, p_b, M, w_x, w_y, rho_a, rho_b, gx, gy, ax, ay, h, live, dt):
    """The relative velocities after ``dt`` on open faces between live cells (0 elsewhere), the
    volume rates [m^2/s] of species a into each cell that they carry, and each cell's outflow
    capacity (for the sub-step)."""
    ny, nx = phi.shape
    rate = np.zeros((ny, nx))
    out_cap = np.zeros((ny, nx))
    new_x = np.zeros((ny, nx))
    new_y = np.zeros((ny, nx))
    for j in range(ny):
        for i in range(nx):
            for d in range(2):
                if d == 0:
                    a, w_old, g_n = ax[j, i], w_x[j, i], gx
                    pj, pi = j, op.previous_cell(i, nx)
                else:
                    a, w_old, g_n = ay[j, i], w_y[j, i], gy
                    pj, pi = op.previous_cell(j, ny), i
                if a <= 0.0 or not (live[pj, pi] and live[j, i]):
                    continue
                cp, cq = conc[pj, pi], conc[j, i]
                force = _face_relative_force(p_a[pj, pi], p_a[j, i], p_b[pj, pi], p_b[j, i], phi[pj, pi] * cp,
                                             phi[j, i] * cq, phi[pj, pi] * (1.0 - cp), phi[j, i] * (1.0 - cq),
                                             rho_a, rho_b, g_n, h)
                wn = implicit_relative_velocity(w_old, force, 0.5 * (M[pj, pi] + M[j, i]), dt)
                if d == 0:
                    new_x[j, i] = wn
                else:
                    new_y[j, i] = wn
                phi_f = min(phi[pj, pi], phi[j, i])
                seg = wn * (cp * (1.0 - cq) if wn > 0.0 else cq * (1.0 - cp))
                F = a * phi_f * h * seg
                rate[pj, pi] -= F
                rate[j, i] += F
                cap = a * phi_f * h * abs(wn)
                out_cap[pj, pi] += cap
                out_cap[j, i] += cap
    return new_x, new_y, rate, out_cap


class TwoFluidTransport(SpeciesTransport):
    """The first species carried as :class:`.segregation.SpeciesTransport` carries it, and moved
    against the second by the two-fluid relative velocity (module docstring), which the state
    keeps on the faces (``Fields.w_ax``, ``w_ay``)."""

    def output_fields(self, state, grid) -> dict[str, np.ndarray]:
        """``u_ab``, ``v_ab``: the relative velocity ``u_a - u_b`` at the cell centres [m/s], the
        aperture-weighted mean of each cell's two faces in each direction
        (:func:`.operators.face_to_cell`; a face without a bed on both sides counts as 0)."""
        u_ab, v_ab = op.face_to_cell(state.w_ax, state.w_ay, grid.ax, grid.ay, grid.alpha)
        return {"u_ab": u_ab, "v_ab": v_ab}

    def _rates(self, solver, phi_a, live, w_x, w_y, dt):
        s, g = solver.state, solver.grid
        phi = s.phi
        conc = concentration(phi_a, phi)
        p_a, p_b, M = self.closure.cell_terms(phi * conc, phi * (1.0 - conc), s.theta)
        gx, gy = solver.g
        return _relative_rates(phi, conc, p_a, p_b, M, w_x, w_y, self.closure.rho_a, self.closure.rho_b, float(gx),
                               float(gy), g.ax, g.ay, g.h, live, dt)

    def _segregate(self, solver, phi_a, dt) -> np.ndarray:
        """``phi_a`` after the relative fluxes of ``dt`` on the solver's new state; the relative
        velocity advanced with it, in the same sub-steps (the first sized by a trial over ``dt``)."""
        s, g = solver.state, solver.grid
        live = flux_cells(solver)
        V = np.where(g.active, g.volume, 1.0)
        trial = self._rates(solver, phi_a, live, s.w_ax, s.w_ay, dt)
        n = substep_count(trial[3], live, V, s.phi, dt)
        if n == 1:  # the trial over dt is the step
            w_x, w_y, rate, _ = trial
            phi_a = phi_a + dt * rate / V
        else:
            w_x, w_y = s.w_ax, s.w_ay
            for _ in range(n):
                w_x, w_y, rate, _ = self._rates(solver, phi_a, live, w_x, w_y, dt / n)
                phi_a = phi_a + (dt / n) * rate / V
        s.w_ax, s.w_ay = w_x, w_y
        self.last_substeps = n
        return phi_a
