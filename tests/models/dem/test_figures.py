"""The DEM result folder has its figures: the end view and the torque / kinetic-energy series
(a tiny run through :func:`drumflow.api.run`, with lifters so the whole lifter path runs too)."""

from __future__ import annotations

import numpy as np

from drumflow.api import run
from drumflow.case import build_case


def test_dem_figures_in_the_result_folder(tmp_path):
    case = build_case({
        "drum": {"radius_m": 0.025, "length_m": 0.012, "end_walls": "rotating"},
        "material": {"name": "glass", "particle_diameter_m": 0.003, "youngs_modulus_pa": 5e6, "poisson_ratio": 0.3,
                     "restitution_coefficient": 0.5, "sliding_friction": 0.5, "wall_friction": 0.6,
                     "rolling_friction": 0.05},
        "operation": {"speed_rpm": 30.0, "fill": 0.2},
        "model": {"kind": "dem", "dem": {
            "duration_s": 0.1, "snapshot_interval_s": 0.025, "checkpoint_interval_s": 0.05, "settle_max_time_s": 0.3,
            "settle_kinetic_energy_ratio": 1e-3, "progress": False,
            "lifters": {"count": 4, "height_m": 0.004, "thickness_m": 0.001}}},
        "output": {"directory": str(tmp_path), "figures": True, "dpi": 60},
    })
    out = run(case)
    for stem in ("dem_end_view", "dem_time_series"):
        png = out.directory / "figures" / f"{stem}.png"
        assert png.exists() and png.stat().st_size > 1000, stem
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "dem_end_view" in (out.directory / "report.html").read_text()
    import xarray as xr

    with xr.open_dataset(out.directory / "fields.nc") as ds:
        ke = ds["kinetic_energy"].values
        assert ke.size == 5 and np.all(np.isfinite(ke)) and ke[-1] > 0
