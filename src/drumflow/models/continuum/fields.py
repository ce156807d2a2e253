"""The state of the continuum solver: cell and face fields on a :class:`.grid.Grid`.

Cell fields ``(ny, nx)`` float64: ``phi`` solid fraction, ``us, vs`` solid and ``uf, vf`` fluid
velocity [m/s], ``p`` shared fluid pressure [Pa] (hydrostatic part included), ``p_s`` solid
pressure [Pa] (per unit mixture area, the one definition of docs/models/continuum-solid-stress.md), ``eta`` solid shear
viscosity [Pa s], ``shear_rate`` ``sqrt(2 D':D')`` [1/s] of the solids, ``theta`` the granular
temperature Theta [m^2/s^2] (kinetic theory; zeros otherwise), ``shear_rate_pressure`` the shear
rate a rate-dependent solid pressure reads (``shear_rate`` relaxed over a short time; zeros until
the first step), ``phi_a`` the solid fraction of a mixture's first species (zeros without
a mixture; :mod:`.segregation`). Face fields (layout of
:mod:`.operators`): ``usx, usy`` solid and ``ufx, ufy`` fluid normal velocities, which carry the
fluxes; ``w_ax, w_ay`` the two-fluid mixture's relative velocity of its species, ``u_a - u_b``
(zeros otherwise; :mod:`.two_fluid_mixture`). ``phi_f = 1 - phi`` is never stored.
"""

from __future__ import annotations

from dataclasses import dataclass, fields as dc_fields

import numpy as np


@dataclass
class Fields:
    phi: np.ndarray
    us: np.ndarray
    vs: np.ndarray
    uf: np.ndarray
    vf: np.ndarray
    p: np.ndarray
    p_s: np.ndarray
    eta: np.ndarray
    shear_rate: np.ndarray
    usx: np.ndarray
    usy: np.ndarray
    ufx: np.ndarray
    ufy: np.ndarray
    theta: np.ndarray = None  # granular temperature [m^2/s^2]; None -> zeros of phi's shape
    shear_rate_pressure: np.ndarray = None  # [1/s]; None -> zeros of phi's shape
    phi_a: np.ndarray = None  # solid fraction of a mixture's first species; None -> zeros
    # two-fluid mixture: relative velocity u_a - u_b [m/s] on the -x and -y face of each cell; None -> zeros
    w_ax: np.ndarray = None
    w_ay: np.ndarray = None
    time: float = 0.0
    steps: int = 0

    def __post_init__(self) -> None:
        if self.theta is None:
            self.theta = np.zeros(np.shape(self.phi))
        if self.shear_rate_pressure is None:
            self.shear_rate_pressure = np.zeros(np.shape(self.phi))
        for name in ("phi_a", "w_ax", "w_ay"):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros(np.shape(self.phi)))

    @classmethod
    def zeros(cls, shape) -> "Fields":
        z = {f.name: np.zeros(shape) for f in dc_fields(cls) if f.name not in ("time", "steps")}
        return cls(**z)

    def copy(self) -> "Fields":
        kw = {f.name: (getattr(self, f.name).copy() if isinstance(getattr(self, f.name), np.ndarray)
                       else getattr(self, f.name)) for f in dc_fields(self)}
        return Fields(**kw)

    def solid_volume(self, grid) -> float:
        """Total solid volume per unit depth ``sum phi alpha h^2`` [m^2]."""
        return float((self.phi * grid.volume).sum())
