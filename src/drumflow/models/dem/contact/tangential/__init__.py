"""Tangential contact laws, with the tangential spring (history) and the Coulomb limit.

History (all laws with a force, :mod:`.spring`): the tangential spring xi (a vector per contact, kept
across neighbour-list rebuilds) is each step rotated into the current tangent plane (its normal
component removed and its length kept, as LIGGGHTS ``tangential history``), then incremented,
xi += v_t dt, v_t the tangential relative velocity of the contact points.

Coulomb limit (all laws): F_t = -k_t xi - gamma_t v_t; if the spring part k_t |xi| exceeds
mu max(F_n, 0), the spring is cut back to xi <- xi mu F_n / (k_t |xi|) and F_t = -k_t xi (sliding,
no dashpot) -- the LIGGGHTS rule.

One module per law, registered in :data:`drumflow.case.contact_registry.TANGENTIAL`. Kernel protocol (a Numba function
``force``, inlined into the contact model)::

    force(nlaw, fx, fy, fz, cvx, cvy, cvz, vn, nx, ny, nz, delta, r_eff, m_eff, kn, sq_sn_m, fn,
          hist, k, P, dt) -> (fx, fy, fz, cx, cy, cz)

from the normal force (fx, fy, fz) on i, the contact-point relative velocity cv, its normal part vn,
the unit normal n, the normal law's code ``nlaw`` (a literal: it picks the damping form of the
Mindlin dashpot), its secant stiffness kn and sqrt(S_n m*), the damped normal force fn and the
spring's time increment dt: the total force on i and c = n x F_t (the torque on i is -l_i c).
Besides ``force``: ``PARAMETERS`` and ``pack(inputs)``.
"""
