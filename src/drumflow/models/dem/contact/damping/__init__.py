"""Damping: the normal (and Mindlin tangential) dissipation, set from the restitution coefficient e
in the form the normal law's row of :data:`drumflow.case.contact_registry.NORMAL` names.

One module per form, registered in :data:`drumflow.case.contact_registry.DAMPING`. Kernel protocol (Numba functions,
inlined into the contact model)::

    normal_force(fn_el, sn, m_eff, vn, P) -> (fn, sq_sn_m)
    tangential_coefficient(kt, m_eff, sq_sn_m, P) -> gamma_t

``normal_force``: the damped normal force fn = fn_el - gamma_n vn from the elastic force fn_el, the
tangent stiffness sn (:mod:`..normal`) and the normal relative speed vn (> 0 separating), and
sqrt(S_n m*) for the tangential coefficient; ``tangential_coefficient``: the dashpot gamma_t of the
Mindlin spring of stiffness kt. Besides: ``PARAMETERS`` and ``pack(inputs)``.

The damping force is not clipped at zero at the end of a contact (an attractive damping force as the
overlap closes), the convention under which the restitution formulas are exact.

The time scales that set the step (:mod:`..time_scales`) are re-exported here with the Python-side
helpers of the forms.
"""

from drumflow.models.dem.contact.damping.hertz_restitution import hertz_damping_beta, hertz_rebound_exact, liggghts_beta
from drumflow.models.dem.contact.damping.linear_dashpot import linear_damping_ratio
from drumflow.models.dem.contact.normal.latching import latching_unloading_ratio
from drumflow.models.dem.contact.time_scales import hertz_contact_time, linear_contact_time, rayleigh_time

__all__ = ["hertz_contact_time", "hertz_damping_beta", "hertz_rebound_exact", "latching_unloading_ratio",
           "liggghts_beta", "linear_contact_time", "linear_damping_ratio", "rayleigh_time"]
