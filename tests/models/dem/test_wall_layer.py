"""The settled bed's layer on the drum wall is dense and interlocked, as a poured bed's.

A sparse, weakly connected layer of spheres on the curved wall rolls between the wall and the bed
like ball bearings and lets the whole bed slip back on it, however rough the wall: from a lattice
start (0.93 contacts per sphere within that layer, against 1.34 in LIGGGHTS's poured bed of the same
75 mm drum) the 10 mm slice of validation/dem_liggghts turned at 0.45 of the drum's speed and
slumped, where the same engine started from LIGGGHTS's packing, or from drumflow's random-gas fill
(1.48), was carried with the drum and rolled at LIGGGHTS's angle.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from drumflow.case import build_case
from drumflow.case.dem import DemSettings
from drumflow.core.files import RunLog
from drumflow.run.driver import run_model
from drumflow.run.snapshots import load_particle_snapshots

R, L, D = 0.04, 0.006, 0.002


def wall_layer_connectivity(position: np.ndarray, radius: float, drum_radius: float, period: float) -> float:
    """Contacts (centre distance below 2 a) among the spheres within 1.2 a of the wall, per sphere."""
    p = position.copy()
    p[:, :2] += 1.0  # a periodic KD-tree needs positive coordinates
    p[:, 2] %= period
    pairs = cKDTree(p, boxsize=[1e3, 1e3, period]).query_pairs(2 * radius * 1.0005, output_type="ndarray")
    r = np.hypot(position[:, 0], position[:, 1])
    layer = r > drum_radius - 1.2 * radius
    return float(np.sum(layer[pairs[:, 0]] & layer[pairs[:, 1]]) / layer.sum())


def test_the_settled_wall_layer_is_interlocked(tmp_path):
    """A 6 mm periodic slice of a 40 mm drum (fill 0.25, about 1,100 glass spheres of 2 mm, E 5 MPa),
    filled and settled: at least 1.2 contacts per sphere among the spheres touching the wall."""
    case = build_case({
        "drum": {"radius_m": R, "length_m": L, "end_walls": "periodic"},
        "material": {"name": "glass", "particle_diameter_m": D, "particle_density_kg_m3": 2363.0,
                     "youngs_modulus_pa": 5e6, "poisson_ratio": 0.3, "restitution_coefficient": 0.9,
                     "sliding_friction": 0.5, "wall_friction": 0.6, "rolling_friction": 0.1},
        "operation": {"speed_rpm": 10.0, "fill": 0.25},
        "output": {"directory": str(tmp_path), "figures": False},
    })
    settings = DemSettings(duration_s=0.002, time_step_s=2e-5, snapshot_interval_s=0.002, checkpoint_interval_s=0.002,
                           settle_max_time_s=1.0, tagging="none", progress=False, threads=1)
    run_model(case, RunLog(), settings, kind="dem")
    settled = load_particle_snapshots(tmp_path / "particles").frames[0]
    assert wall_layer_connectivity(settled.position, 0.5 * D, R, L) >= 1.2
