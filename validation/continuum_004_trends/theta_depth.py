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
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from creep_depth import bed_profiles  # noqa: E402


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
        profiles = bed_profiles(Path(path))
        for run in args.run:
            prof = profiles.get(run)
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
