"""The steady rolling bed of mu(I) does not depend on the time step (issue 4; docs/models/continuum-solid-stress.md,
"Relaxed shear rate of the pressure").

The default drum (R 75 mm, 2 mm glass, fill 0.25) at 20 rpm and 001's mesh l/R = 1/37.5, from rest
for 2.5 s. At the acoustic factor c dt/h = 4 the bed is steady to the step (the largest change of a
packed cell's velocity in a step, 4e-7 m/s measured) whatever the shear rate that eq11_shear's
pressure reads. With the step's own shear rate (no relaxation), from c dt/h = 5 on, the packed bed
under the flowing layer oscillates from step to step (period 2: consecutive velocity changes
anti-correlated, -0.8; 0.015 m/s; its pressure by tens of percent) and the angle falls (36.9 against
37.8 deg, measured); with the relaxed one (tau = sqrt(d/g)/4) the bed stays steady at c dt/h = 8 and
the angle stays within 0.05 deg of the factor-4 one (37.846 against 37.832 measured).
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from drumflow.case import build_case
from drumflow.models.continuum.model import build_solver, initial_bed, settings_of, surface_line


#: the end-wall friction of these runs, fixed so that the measured numbers above do not move with
#: the calibrated default (0.36 from drumflow.case.calibration; at 0.36 the bed is still settling
#: at 2.5 s, by 2e-5 m/s a step at factor 4)
END_WALL_FRICTION = 0.4


@functools.lru_cache(maxsize=None)
def _rolling(factor: float, relaxation: float | None):
    """(angle [deg], largest step-to-step velocity change of a packed cell [m/s], mean correlation
    of consecutive changes) of the 20 rpm bed at 2.5 s; ``relaxation`` None: the default tau."""
    cont = {"cell_size_over_radius": 1 / 37.5, "progress": False, "end_wall_friction": END_WALL_FRICTION,
            "numerics": {"acoustic_courant_implicit": factor}}
    if relaxation is not None:
        cont["numerics"]["shear_pressure_relaxation_time_s"] = relaxation
    case = build_case({"model": {"kind": "continuum", "continuum": cont}, "operation": {"speed_rpm": 20.0}})
    setup = build_solver(case, settings_of(case))
    solver = setup.solver
    initial_bed(solver, case, "rest")
    while solver.state.time < 2.5:
        solver.step()
    st, grid = solver.state, solver.grid
    packed = grid.active & (st.phi > 0.3)
    changes = []
    for _ in range(6):
        u0 = st.us.copy()
        v0 = st.vs.copy()
        solver.step()
        changes.append(np.where(packed, np.hypot(st.us - u0, st.vs - v0) * np.sign(st.us - u0), 0.0))
    angle, _ = surface_line(grid, st.phi, 0.3)
    largest = max(float(np.abs(c).max()) for c in changes)
    corr = np.mean([float(np.sum(a * b) / np.sqrt(np.sum(a * a) * np.sum(b * b)))
                    for a, b in zip(changes[:-1], changes[1:])])
    return angle, largest, corr


def test_the_rolling_bed_is_the_same_at_twice_the_time_step():
    angle4, du4, _ = _rolling(4.0, None)
    angle8, du8, _ = _rolling(8.0, None)
    assert du4 < 1e-5 and du8 < 1e-5, (du4, du8)
    assert angle8 == pytest.approx(angle4, abs=0.05)


def test_without_the_relaxation_the_packed_bed_oscillates_step_to_step():
    angle4, _, _ = _rolling(4.0, None)
    angle5, du5, corr5 = _rolling(5.0, 0.0)
    assert du5 > 1e-3 and corr5 < -0.5, (du5, corr5)
    assert angle5 < angle4 - 0.5
