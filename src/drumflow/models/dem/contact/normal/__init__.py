"""Normal contact laws: the elastic part of the normal force (its damping is :mod:`..damping`).

Notation: overlap ``delta > 0``, effective radius R* = R_i R_j / (R_i + R_j) (R* = R_i against a
wall), effective mass m* = m_i m_j / (m_i + m_j) (m* = m_i against a wall), effective modulus
1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j.

One module per law, registered in :data:`drumflow.case.contact_registry.NORMAL`. Kernel protocol (a Numba function
``force``, inlined into the contact model)::

    force(delta, r_eff, P, hist, k) -> (fn_el, kn, sn)

the elastic normal force fn_el [N], the secant stiffness kn = fn_el / delta (the reference of the
``linear_history`` tangential spring) and the tangent stiffness sn = d fn_el / d delta (the
reference of the damping) [N/m]; ``hist[k]`` is the contact's history row (a law that keeps state
uses the columns past the tangential spring's, :mod:`..layout`). Besides ``force``: ``PARAMETERS``
(the slots of ``P`` it reads), ``pack(inputs)`` (their values) and ``elastic_energy(delta, r_eff, P)``
(NumPy, for the energy checks).
"""
