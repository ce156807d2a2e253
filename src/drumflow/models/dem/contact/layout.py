"""The layout of the arrays a contact law reads and writes (plain integers, no Numba).

Parameter vector ``P`` (float64, one per interaction kind: particle-particle, particle-wall), packed
by :func:`.parameters.pack_parameters`; each sub-model lists the slots it reads in its ``PARAMETERS``
and fills them in its ``pack``.

Contact history ``hist[k]`` (float64, one row per contact): columns 0-2 the tangential spring xi
(:mod:`.tangential.spring`), column 3 the largest overlap of the latching spring (kept only for a
normal law with ``extra_history = 1`` in :data:`drumflow.case.contact_registry.NORMAL`).
"""

from __future__ import annotations

# indices into the parameter vector
P_E_STAR = 0  # effective Young's modulus E* [Pa]
P_G_STAR = 1  # effective shear modulus G* [Pa]
P_BETA = 2  # Hertz damping beta (damping.hertz_restitution)
P_K1 = 3  # linear spring constant k = K1 m g / d [N/m]
P_ZETA = 4  # linear dashpot damping ratio
P_K2_RATIO = 5  # latching: k2 / k1 = 1 / e^2
P_KT_RATIO = 6  # linear_history: K0 / K1
P_MU = 7  # Coulomb friction
P_MU_R = 8  # rolling friction coefficient
P_KT_SN = 9  # sqrt(k_t / S_n) = sqrt(4 G* / E*) for Hertz-Mindlin (so gamma_t reuses gamma_n's root)
N_PARAMS = 10

#: history columns of the tangential spring xi
TANGENTIAL_HISTORY = 3
#: column of the latching spring's largest overlap
HISTORY_DELTA_MAX = 3
#: the widest contact history (tangential spring + the latching spring's largest overlap)
HISTORY_WIDTH = 4
