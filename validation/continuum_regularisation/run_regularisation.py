"""Does the drum converge as the mu(I) regularisation is tightened? (issue 4)

mu(I) has no viscosity at zero shear rate; drumflow regularises it as
``eta = mu(I) p_s / sqrt(gamma_dot^2 + gamma_reg^2)`` (:mod:`drumflow.models.continuum.closures.mu_i`), so a
bed at rest is a very viscous fluid, not a solid. This script runs the 001 glass drum (dry, 10 rpm,
fill 0.25) with ``numerics.shear_rate_reg_per_s`` = 10, 1, 0.1, 0.01, 1e-3 (the default) and 1e-4 1/s and tabulates
the dynamic angle, the flowing depth, the surface speed and the creep of the passive bed (its
mean drum-frame speed), with the change from one row to the next. Converged: the angle and depth
stop changing (within the steady-state scatter, ~0.3 deg) as gamma_reg falls.

    python validation/continuum_regularisation/run_regularisation.py [--mesh 15] [--duration 4]

Every run goes through ``drumflow.api.run``; folders land in ``out/``, the table in ``table.md``.
Out of the default test run (about a minute per run at l/R = 1/15 on 2 cores).
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REGS = (10.0, 1.0, 1e-1, 1e-2, 1e-3, 1e-4)


def passive_creep(directory: Path, omega: float) -> float:
    """Mean |u_s - omega x r| [m/s] over the cells of the steady mean field whose solid fraction is
    above 0.59 and whose lab speed is within 20 % of the rigid speed (the passive bed)."""
    import xarray as xr

    with xr.open_dataset(directory / "fields.nc") as ds:
        phi = ds["phi_s_mean"].values
        ux = ds["u_s_mean"].values
        uy = ds["v_s_mean"].values
        X, Y = np.meshgrid(ds["x"].values, ds["y"].values)
    rx, ry = -omega * Y, omega * X          # omega x r, counter-clockwise positive
    dev = np.hypot(ux - rx, uy - ry)
    rigid = np.hypot(rx, ry)
    sel = np.isfinite(dev) & (phi > 0.59) & (dev < 0.2 * np.maximum(rigid, 1e-12))
    return float(dev[sel].mean()) if sel.any() else float("nan")


def run_one(reg: float, mesh: float, duration: float) -> dict:
    from drumflow import api
    from drumflow.case import build_case

    out = HERE / "out" / f"reg_{reg:g}"
    case = build_case({
        "material": {"name": "glass"}, "fluid": {"name": "air"},
        "operation": {"speed_rpm": 10.0, "fill": 0.25},
        "model": {"kind": "continuum", "continuum": {
            "cell_size_over_radius": 1.0 / mesh, "duration_s": duration, "stop_at_steady": True,
            "steady_settle_s": 1.0, "progress": False, "numerics": {"shear_rate_reg_per_s": reg}}},
        "output": {"directory": str(out), "figures": False},
    })
    t0 = time.time()
    m = api.run(case).metrics
    return {"gamma_reg_per_s": reg, "angle_deg": m.get("angle_of_repose_deg"),
            "flowing_depth_mm": 1e3 * m.get("flowing_depth_m", float("nan")),
            "surface_velocity_m_s": m.get("surface_velocity_max_m_s"),
            "passive_creep_m_s": passive_creep(out, case.operation.omega_rad_s),
            "steady": m.get("steady_state_reached"), "wall_s": round(time.time() - t0, 1)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mesh", type=float, default=15.0, help="R / l")
    ap.add_argument("--duration", type=float, default=4.0, help="longest simulated time per run [s]")
    args = ap.parse_args()
    rows = []
    for reg in REGS:
        rows.append(run_one(reg, args.mesh, args.duration))
        print(json.dumps(rows[-1]), flush=True)
    lines = [f"mu(I) regularisation, 001 glass drum, dry, 10 rpm, fill 0.25, l/R = 1/{args.mesh:g}; "
             f"{platform.processor() or platform.machine()}, {time.strftime('%Y-%m-%d')}", "",
             "| gamma_reg [1/s] | angle [deg] | change [deg] | flowing depth [mm] | change [mm] | "
             "surface speed [m/s] | passive-bed creep [m/s] | steady |",
             "|---|---|---|---|---|---|---|---|"]
    prev = None
    for r in rows:
        da = "" if prev is None else f"{r['angle_deg'] - prev['angle_deg']:+.2f}"
        dd = "" if prev is None else f"{r['flowing_depth_mm'] - prev['flowing_depth_mm']:+.2f}"
        sv = r["surface_velocity_m_s"]
        lines.append(f"| {r['gamma_reg_per_s']:g} | {r['angle_deg']:.2f} | {da} | {r['flowing_depth_mm']:.2f} | {dd} | "
                     f"{'' if sv is None else format(sv, '.3f')} | {r['passive_creep_m_s']:.2e} | {r['steady']} |")
        prev = r
    (HERE / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
