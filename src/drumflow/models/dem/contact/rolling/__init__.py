"""Rolling resistance laws.

One module per law, registered in :data:`drumflow.case.contact_registry.ROLLING`. Kernel protocol (a Numba function
``torque``, inlined into the contact model)::

    torque(wx, wy, wz, nx, ny, nz, fn_el, r_eff, P) -> (rx, ry, rz)

the rolling torque on particle i (on j it is minus that) from the relative angular velocity
w = omega_i - omega_j (against a wall: omega_j = the wall's angular velocity), the contact normal n,
the elastic normal force and the effective radius. Besides ``torque``: ``PARAMETERS`` and ``pack(inputs)``.
"""
