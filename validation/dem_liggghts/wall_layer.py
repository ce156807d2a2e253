"""Diagnosis: how the layers next to the drum wall move, in any particle source.

For the frames of a source (a LIGGGHTS dump, a drumflow .pvd, ...), in the lower half of the drum
(y < 0), three layers by the distance of the particle centre from the wall: L1 (r > R - 1.2 a, the
spheres touching the wall), L2 (the next, R - 3.2 a < r <= R - 1.2 a) and L3 (R - 6 a < r <=
R - 3.2 a). Per layer: the median tangential speed over the drum's at that radius, u / (Omega r)
(1 = carried with the drum, < 1 = slipping back), and the median spin about the axis over the
drum's, omega_z / Omega (1 = turning with the drum; >> 1 = rolling on the wall like a ball bearing).

    python validation/dem_liggghts/wall_layer.py SOURCE --radius 0.075 --rpm 10 [--dt 2e-5] [--frames 5]
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from drumflow.measure.readers import read_source


def layer_table(frames, radius_m: float, omega_rad_s: float) -> list[str]:
    rows = []
    for f in frames:
        p, v, w = f.position, f.velocity, f.omega
        a = float(np.median(f.radius))
        r = np.hypot(p[:, 0], p[:, 1])
        ut = (p[:, 0] * v[:, 1] - p[:, 1] * v[:, 0]) / r
        cells = []
        R = radius_m
        for lo, hi, name in ((R - 1.2 * a, R, "L1"), (R - 3.2 * a, R - 1.2 * a, "L2"), (R - 6 * a, R - 3.2 * a, "L3")):
            s = (r > lo) & (r <= hi) & (p[:, 1] < 0)
            cells.append(f"{name}: n={int(s.sum())} u/(Omega r)={np.median(ut[s] / (omega_rad_s * r[s])):.2f} "
                         f"omega_z/Omega={np.median(w[s, 2]) / omega_rad_s:.1f}")
        rows.append(f"t={f.time:.4g} " + "; ".join(cells))
    return rows


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("source")
    p.add_argument("--radius", type=float, required=True)
    p.add_argument("--rpm", type=float, required=True)
    p.add_argument("--dt", type=float, default=None)
    p.add_argument("--frames", type=int, default=5)
    a = p.parse_args(argv)
    frames = list(read_source(a.source, timestep_s=a.dt).frames)
    step = max(1, len(frames) // a.frames)
    for row in layer_table(frames[::-1][::step][::-1][-a.frames:], a.radius, a.rpm * math.pi / 30.0):
        print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
