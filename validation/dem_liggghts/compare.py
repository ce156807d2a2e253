"""Compare drumflow's DEM with LIGGGHTS 3.8 on the cases of ``cases.py``: reads the two
``drumflow measure`` results of every case that has both (``<out>/<case>/measure_liggghts`` and
``measure_drumflow``: ``metrics.json`` and ``fields.nc``), writes the table ``<out>/comparison.md``
and, per case, the two centre-normal velocity profiles ``<out>/<case>/profiles.png``.

    python validation/dem_liggghts/compare.py [--out-root DIR]

Targets, printed next to each case: dynamic angle within 1 deg, flowing depth within 1 particle
diameter, the same regime.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cases import CASES, DIAMETER_M, HERE  # noqa: E402

SOURCES = ("liggghts", "drumflow")
LABELS = {"liggghts": "LIGGGHTS", "drumflow": "drumflow"}
ANGLE_TARGET_DEG = 1.0
DEPTH_TARGET_D = 1.0


def _load(cdir: Path, which: str) -> dict | None:
    p = cdir / f"measure_{which}" / "metrics.json"
    return json.loads(p.read_text()) if p.exists() else None


def _num(m: dict, key: str) -> float | None:
    v = m.get(key)
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def summary(m: dict) -> dict:
    """The compared quantities of one measurement."""
    omega, omega_m = _num(m, "omega_rad_s"), _num(m, "omega_measured_rad_s")
    depth = _num(m, "flowing_depth_m")
    return {
        "angle_deg": _num(m, "angle_of_repose_deg"),
        "angle_stderr_deg": _num(m, "angle_of_repose_stderr_deg"),
        "depth_mm": None if depth is None else 1e3 * depth,
        "depth_d": None if depth is None else depth / DIAMETER_M,
        "regime": m.get("regime"),
        "surface_speed_m_s": _num(m, "surface_velocity_max_m_s"),
        "omega_measured_rad_s": omega_m,
        "slip_ratio": None if (omega_m is None or not omega) else omega_m / omega,
        "n_frames": m.get("n_frames"),
        "n_particles": m.get("n_particles"),
    }


def _f(x, fmt: str) -> str:
    return "–" if x is None else format(x, fmt)


def _diff(a, b):
    return None if a is None or b is None else a - b


def case_rows(name: str, lg: dict, df: dict) -> tuple[list[str], dict]:
    """The three table rows of a case (LIGGGHTS, drumflow, drumflow minus LIGGGHTS) and its verdict."""
    rows = []
    for label, s in (("LIGGGHTS", lg), ("drumflow", df)):
        rows.append(f"| {name} | {label} | {_f(s['angle_deg'], '.2f')} ± {_f(s['angle_stderr_deg'], '.2f')} | "
                    f"{_f(s['depth_mm'], '.1f')} | {_f(s['depth_d'], '.2f')} | {s['regime'] or '–'} | "
                    f"{_f(s['surface_speed_m_s'], '.3f')} | {_f(s['omega_measured_rad_s'], '.3f')} / "
                    f"{_f(s['slip_ratio'], '.2f')} | |")
    da, dd = _diff(df["angle_deg"], lg["angle_deg"]), _diff(df["depth_d"], lg["depth_d"])
    same = lg["regime"] is not None and lg["regime"] == df["regime"]
    checks = {"angle": None if da is None else abs(da) <= ANGLE_TARGET_DEG,
              "depth": None if dd is None else abs(dd) <= DEPTH_TARGET_D, "regime": same}
    mark = lambda ok: "–" if ok is None else ("yes" if ok else "NO")  # noqa: E731
    verdict = (f"angle {mark(checks['angle'])}, depth {mark(checks['depth'])}, regime {mark(checks['regime'])}")
    sa = None
    if lg["angle_stderr_deg"] is not None and df["angle_stderr_deg"] is not None:
        sa = math.hypot(lg["angle_stderr_deg"], df["angle_stderr_deg"])
    rows.append(f"| {name} | **drumflow − LIGGGHTS** | **{_f(da, '+.2f')}** ± {_f(sa, '.2f')} | "
                f"{_f(_diff(df['depth_mm'], lg['depth_mm']), '+.1f')} | **{_f(dd, '+.2f')}** | "
                f"{'same' if same else 'differ'} | "
                f"{_f(_diff(df['surface_speed_m_s'], lg['surface_speed_m_s']), '+.3f')} | "
                f"{_f(_diff(df['omega_measured_rad_s'], lg['omega_measured_rad_s']), '+.3f')} / "
                f"{_f(_diff(df['slip_ratio'], lg['slip_ratio']), '+.2f')} | {verdict} |")
    return rows, checks


def profile_figure(cdir: Path, name: str, metrics: dict[str, dict]) -> Path | None:
    """Both centre-normal profiles (downhill velocity, and velocity into the bed, against the depth
    below the fitted surface line) -> ``<case>/profiles.png``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    import xarray as xr

    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    drawn = False
    for which, colour in zip(SOURCES, ("tab:orange", "tab:blue")):
        nc = cdir / f"measure_{which}" / "fields.nc"
        if not nc.exists():
            continue
        ds = xr.load_dataset(nc)
        if "profile_velocity_along_surface" not in ds:
            continue
        depth_mm = 1e3 * ds["depth"].values
        inside = ds["profile_solid_fraction"].values > 0.05  # the bed (and its surface), not the empty drum
        ut = np.where(inside, ds["profile_velocity_along_surface"].values, np.nan)
        un = np.where(inside, ds["profile_velocity_normal"].values, np.nan)
        label = LABELS[which]
        ax.plot(ut, depth_mm, color=colour, label=f"{label}: along the surface")
        ax.plot(un, depth_mm, color=colour, ls=":", label=f"{label}: into the bed")
        fd = _num(metrics[which], "flowing_depth_centre_m")
        if fd is not None:
            ax.axhline(1e3 * fd, color=colour, ls="--", lw=0.8,
                       label=f"{label}: flowing depth at the centre {1e3 * fd:.1f} mm")
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    ax.axvline(0.0, color="k", lw=0.5)
    ax.invert_yaxis()
    ax.set_xlabel("velocity [m/s] (downhill +)")
    ax.set_ylabel("depth below the fitted surface along the centre normal [mm]")
    ax.set_title(f"{name}: centre-normal profiles (drumflow measure)", fontsize=9)
    ax.legend(fontsize=6)
    path = cdir / "profiles.png"
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def wall_time_rows(out_root: Path) -> list[str]:
    rows = []
    for name, c in CASES.items():
        p = out_root / name / "run_record.json"
        if not p.exists():
            continue
        r = json.loads(p.read_text())
        lg, df = r.get("liggghts", {}), r.get("drumflow", {})
        lrate = lg.get("checks", {}).get("particle_steps_per_s_turning")
        dwall, drate = df.get("wall_s"), df.get("particle_steps_per_s_turning")
        rows.append(f"| {name} | {c.n_particles} | {_f(lg.get('wall_s'), '.0f')} | {_f(lrate, '.3g')} | "
                    f"{_f(dwall, '.0f')} | {_f(drate, '.3g')} | {df.get('stopped', '') if df.get('rc') else ''} |")
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Write <out>/comparison.md and <out>/<case>/profiles.png.")
    ap.add_argument("--out-root", type=Path, default=HERE / "out")
    a = ap.parse_args(argv)
    out = a.out_root
    header = ("| case | source | angle [deg] ± s.e. | depth [mm] | depth [d] | regime | surface speed max [m/s] | "
              "omega measured [rad/s] / slip ratio | targets met (angle ≤ 1 deg, depth ≤ 1 d, same regime) |\n"
              "|---|---|---|---|---|---|---|---|---|")
    rows, verdicts, missing = [], {}, []
    for name, c in CASES.items():
        cdir = out / name
        m = {w: _load(cdir, w) for w in SOURCES}
        if m["liggghts"] is None or m["drumflow"] is None:
            missing.append(f"{name} ({', '.join(w for w in SOURCES if m[w] is None)} missing)")
            continue
        r, checks = case_rows(name, summary(m["liggghts"]), summary(m["drumflow"]))
        rows += r
        verdicts[name] = checks
        fig = profile_figure(cdir, name, m)
        print(f"{name}: {r[-1]}" + (f"\n  wrote {fig}" if fig else ""))
    plans = {json.dumps(json.loads((out / n / "run_record.json").read_text()).get("plan"))
             for n in verdicts if (out / n / "run_record.json").exists()}
    plan_text = ("plan " + "; ".join(sorted(plans))) if plans else "plan unknown"
    lines = ["# drumflow DEM vs LIGGGHTS 3.8: same inputs, one measurement", "",
             "Written by `validation/dem_liggghts/compare.py` from the `drumflow measure` results of "
             "`run_case.py`: both codes' frames of the last `window_s` of `turn_s` of turning, measured with "
             f"the same options ({plan_text}). "
             "Depth: `flowing_depth_m` (largest flowing depth along the surface); surface speed: "
             "`surface_velocity_max_m_s`; slip ratio: the bed's solid-body rotation over the drum's.", "",
             header, *rows, ""]
    n_ok = sum(1 for v in verdicts.values() if all(x is True for x in v.values()))
    lines.append(f"{n_ok} of {len(verdicts)} compared cases meet all three targets (a quantity that one of the "
                 "measurements lacks counts as not met).")
    if missing:
        lines += ["", "Not compared (a measurement missing): " + "; ".join(missing) + "."]
    wt = wall_time_rows(out)
    if wt:
        lines += ["", "## Wall times (one core each)", "",
                  "| case | particles | LIGGGHTS wall [s] | LIGGGHTS particle-steps/s (turning) | drumflow wall [s] | "
                  "drumflow particle-steps/s (turning) | drumflow stopped |", "|---|---|---|---|---|---|---|", *wt]
    path = out / "comparison.md"
    out.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
