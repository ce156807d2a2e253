"""Where the bed joins the drum's rotation, read from a sweep's ``table.csv`` and ``profiles.csv``.

For each run, on the centre normal (mean fields): the drum-frame speed |u - omega x r| at the
zero-velocity interface as a fraction of its value at the free surface, the depth where it has
fallen to 10 % of that value (the bottom of the sheared bed), and Theta and the shear rate there.
004's Theta falls to zero at its interface; a local Theta can do so only where the shear stops.
Then 004's own reading of the interface (its section 3: "the point at which the granular
temperature is zero"): the smallest Theta on the normal below Theta's maximum and above the last
cell of the bed (phi > 0.3), its depth, the solid fraction, drum-frame speed and shear rate there,
and Theta in the bed's last cell, at the no-slip wall (004 has Theta rise in a thin layer there);
and the depth of the hot layer, where Theta has fallen to 10 % of its maximum (004: the active
layer thickens as e rises).

    python validation/continuum_004_trends/creep_depth.py [FOLDER]   (default: this folder)
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np


def creep_rows(folder: Path) -> list[str]:
    with open(folder / "table.csv") as fh:
        table = {r["run"]: r for r in csv.DictReader(fh)}
    profiles: dict[str, list[list[float]]] = {}
    with open(folder / "profiles.csv") as fh:
        for r in csv.DictReader(fh):
            profiles.setdefault(r["run"], []).append(
                [float(r[k]) for k in ("z_mm", "u_drum_frame_m_s", "theta_m2_s2", "shear_rate_1_s")])
    lines = []
    for run, rows in profiles.items():
        depth = table[run].get("interface_depth_normal_mm")
        if not depth:
            continue
        z, u_drum, theta, gamma = np.array(rows).T
        inside = z >= 0
        z_i = float(depth)
        u_surface = float(u_drum[inside][0])
        below = np.nonzero(inside & (u_drum < 0.1 * u_surface))[0]
        z_10 = float(z[below[0]]) if below.size else float("nan")
        theta_max = float(theta[inside].max())
        lines.append(
            f"{run}: interface {z_i:.1f} mm, drum-frame speed there {np.interp(z_i, z, u_drum) / u_surface:.2f} of "
            f"the surface's {u_surface:.3f} m/s; 10 % of it at {z_10:.1f} mm, where Theta/max = "
            f"{np.interp(z_10, z, theta) / theta_max:.3f} and the shear rate {np.interp(z_10, z, gamma):.2f} 1/s "
            f"(at the interface: Theta/max {np.interp(z_i, z, theta) / theta_max:.3f}, shear rate "
            f"{np.interp(z_i, z, gamma):.2f} 1/s)")
    return lines


def bed_profiles(folder: Path) -> dict[str, dict[str, np.ndarray]]:
    """Every run's centre-normal profile of ``profiles.csv`` below the free surface (z >= 0), down to
    the bed's last cell (phi > 0.3): ``z`` [mm], ``phi``, ``u_drum`` [m/s], ``theta`` [m^2/s^2],
    ``gamma`` [1/s]."""
    keys = {"z": "z_mm", "phi": "phi", "u_drum": "u_drum_frame_m_s", "theta": "theta_m2_s2",
            "gamma": "shear_rate_1_s"}
    rows: dict[str, list[list[float]]] = {}
    with open(folder / "profiles.csv") as fh:
        for r in csv.DictReader(fh):
            if float(r["z_mm"]) >= 0:
                rows.setdefault(r["run"], []).append([float(r[k]) for k in keys.values()])
    out = {}
    for run, values in rows.items():
        cols = np.array(values).T
        last = int(np.nonzero(cols[1] > 0.3)[0][-1]) + 1
        out[run] = {name: col[:last] for name, col in zip(keys, cols)}
    return out


def theta_minimum_rows(folder: Path) -> list[str]:
    """004's interface (Theta's smallest value below its maximum on the centre normal), per run."""
    lines = []
    for run, p in bed_profiles(folder).items():
        z, theta = p["z"], p["theta"]
        i_max = int(np.argmax(theta))
        k = i_max + int(np.argmin(theta[i_max:]))
        ratio = theta / theta[i_max]
        below = i_max + int(np.argmax(ratio[i_max:] < 0.1))  # first cell under 10 % (k's ratio is smaller)
        z_hot = z[below - 1] + (ratio[below - 1] - 0.1) / (ratio[below - 1] - ratio[below]) * (z[below] - z[below - 1])
        lines.append(
            f"{run}: Theta/max smallest {ratio[k]:.4f} at {z[k]:.1f} mm of the {z[-1]:.1f} mm bed "
            f"(phi {p['phi'][k]:.4f}, drum-frame speed {p['u_drum'][k] / p['u_drum'][0]:.3f} of the surface's, "
            f"shear rate {p['gamma'][k]:.2f} 1/s); Theta/max {ratio[-1]:.3f} in the bed's last cell; "
            f"Theta/max below 0.1 from {z_hot:.1f} mm")
    return lines


if __name__ == "__main__":
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent
    print("\n".join(creep_rows(folder)))
    print("\n".join(theta_minimum_rows(folder)))
