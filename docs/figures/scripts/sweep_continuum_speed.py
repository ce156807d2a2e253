"""docs/figures/sweep_continuum_speed.png: the continuum speed sweep beside 001 Table I.

    drumflow sweep examples/sweep_continuum_speed.toml --out sweep-continuum-speed --workers 2
    python docs/figures/scripts/sweep_continuum_speed.py sweep-continuum-speed/sweep.csv
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TABLE_I_GLASS_DRY = {5.0: 31.3, 10.0: 33.7, 20.0: 39.1}  # 001 Table I theta_m [deg]


def main(sweep_csv: str) -> None:
    rows = sorted(csv.DictReader(open(sweep_csv)), key=lambda r: float(r["operation.speed_rpm"]))
    rpm = [float(r["operation.speed_rpm"]) for r in rows]
    fig, ax = plt.subplots(figsize=(6.6, 4.8))
    ax.plot(list(TABLE_I_GLASS_DRY), list(TABLE_I_GLASS_DRY.values()), "ks--", label="001 Table I (measured)")
    ax.plot(rpm, [float(r["angle_of_repose_max_local_deg"]) for r in rows], "o-", color="C0",
            label="drumflow continuum: largest local angle (001's theta_m)")
    ax.plot(rpm, [float(r["angle_of_repose_deg"]) for r in rows], "o:", color="C2",
            label="drumflow continuum: mid-chord fit")
    ax.set_xlabel("drum speed [rpm]")
    ax.set_ylabel("dynamic angle of repose [deg]")
    ax.set_title("2 mm glass, dry, 75 mm drum, fill 0.25, l/R = 1/37.5 (the fitted rows)", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out = Path(__file__).resolve().parents[1] / "sweep_continuum_speed.png"
    fig.savefig(out, dpi=100)


if __name__ == "__main__":
    main(sys.argv[1])
