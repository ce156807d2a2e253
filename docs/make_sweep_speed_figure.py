"""Figure of a speed sweep of the 001 glass drum beside 001 Table I (issue 6).

    drumflow sweep examples/sweep_continuum_speed.toml --out sweep-continuum-speed --workers 2
    python docs/make_sweep_speed_figure.py sweep-continuum-speed docs/figures/sweep_continuum_speed.png
"""

from __future__ import annotations

import sys
from pathlib import Path

#: 001 Table I, dry glass, dynamic angle of repose [deg] at 5, 10, 20 rpm
TABLE_I_GLASS_DRY = {5.0: 31.3, 10.0: 33.7, 20.0: 39.1}


def main(sweep_dir: str, out_png: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    table = pd.read_csv(Path(sweep_dir) / "sweep.csv")
    done = table[table["status"] == "complete"].sort_values("operation.speed_rpm")
    mesh = 1.0 / float(done["cell_size_over_radius"].iloc[0])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(list(TABLE_I_GLASS_DRY), list(TABLE_I_GLASS_DRY.values()), "ks--", label="001 Table I (measured)")
    ax.plot(done["operation.speed_rpm"], done["angle_of_repose_deg"], "o-", color="C0",
            label=f"drumflow sweep, {done['model'].iloc[0]} (l/R = 1/{mesh:.0f})")
    ax.set_xlabel("drum speed [rpm]")
    ax.set_ylabel("dynamic angle of repose [deg]")
    ax.set_title("2 mm glass, dry, 75 mm drum, fill 0.25", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)
    print(f"wrote {out_png}")


if __name__ == "__main__":
    main(*sys.argv[1:3])
