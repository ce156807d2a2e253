"""Theta and the drum-frame speed over the depth of the bed on the centre normal, for runs of one
or several sweeps side by side (004 Fig. 7 plots Theta over the depth; its interface is where Theta is
zero, its passive bed turns as a rigid body).

Each FOLDER holds a sweep's ``profiles.csv`` (``run_trends.py --outdir``); LABEL names it in the
legend (default: the folder's name). Left: Theta over its maximum on the normal; right: the
drum-frame speed |u - omega x r| over its value at the free surface (0 where the bed turns with the
drum). Depth from the free surface (phi crossing half the bulk value).

    python validation/continuum_004_trends/theta_depth.py FOLDER[=LABEL] ... [--run e095_base ...] --out PNG
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np


def read_profile(folder: Path, run: str) -> dict[str, np.ndarray] | None:
    """The run's centre-normal profile below the free surface (z >= 0, down to the bed's last cell
    with phi > 0.3), or None if the sweep has no such run."""
    rows = []
    with open(folder / "profiles.csv") as fh:
        for r in csv.DictReader(fh):
            if r["run"] == run:
                rows.append([float(r[k]) for k in ("z_mm", "phi", "u_drum_frame_m_s", "theta_m2_s2")])
    if not rows:
        return None
    z, phi, u_drum, theta = np.array(rows)[np.array(rows)[:, 0] >= 0].T
    last = int(np.nonzero(phi > 0.3)[0][-1]) + 1
    return {"z": z[:last], "theta": theta[:last], "u_drum": u_drum[:last]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folders", nargs="+", metavar="FOLDER[=LABEL]")
    ap.add_argument("--run", nargs="+", default=["e095_base"], help="run names in each profiles.csv")
    ap.add_argument("--out", required=True, help="PNG to write")
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 4), sharey=True)
    for item in args.folders:
        path, _, name = item.partition("=")
        for run in args.run:
            prof = read_profile(Path(path), run)
            if prof is None:
                continue
            label = (name or Path(path).name) + (f" {run}" if len(args.run) > 1 else "")
            a.plot(prof["theta"] / prof["theta"].max(), prof["z"], label=label)
            b.plot(prof["u_drum"] / prof["u_drum"][0], prof["z"], label=label)
    a.set_xlabel("Theta / max Theta on the normal")
    b.set_xlabel("drum-frame speed / its value at the surface")
    a.set_ylabel("depth below the free surface [mm]")
    a.invert_yaxis()
    for ax in (a, b):
        ax.set_xlim(0.0, 1.05)
        ax.grid(alpha=0.3)
    a.legend(fontsize=8)
    fig.suptitle(f"004 drum, {', '.join(args.run)}: centre normal (mean fields)", fontsize=10)
    fig.tight_layout()
    out = Path(args.out)
    tmp = out.with_name(out.stem + ".part.png")
    fig.savefig(tmp, dpi=120)
    tmp.replace(out)
    print(out)


if __name__ == "__main__":
    main()
