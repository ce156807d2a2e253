"""Seed 004's trends with kinetic theory on its soybean drum (issue 4): the dynamic angle falls as
the restitution coefficient e rises (0.85-0.95) and rises with speed (5-20 rpm); the granular
temperature rises with e and speed and falls to zero at the active/passive interface.

The 004 set-up (its Table 1 and section 2): 2D drum of 215 mm inner diameter (R = 107.5 mm), fill
18.81 %, soybean d = 6.2 mm, rho_s = 1164 kg/m3 (drumflow's ``soybean`` material, which cites 004
Table 1), air, packing limit 0.6, e = 0.95 and omega = 1.45 rad/s (13.85 rpm) as the base case,
no-slip wall, kinetic theory (transport equation of Theta) + Schaeffer friction, Gidaspow drag.
004's model is 2D: no end-wall friction (``end_walls = "none"``). 004 gives no friction angle: the
material's (atan((mu_s + mu_d)/2) = 27.0 deg, not 004's) is used.

Every run goes through ``drumflow.api.run``; its result folder lands in ``out/<name>/``. From the
mean fields of ``fields.nc`` (averaged from the detected steady state) the script samples the line
through the drum centre normal to the fitted free surface (the angle of the analysis layer,
``angle_of_repose_deg``) and writes ``table.md``, ``table.csv``, ``profiles.csv`` and ``trends.png``.

    python validation/continuum_004_trends/run_trends.py [--mesh 15] [--duration 6] [--only e095_base]
        [--set internal_friction_angle_deg=35 wall=johnson_jackson ...] [--outdir hypotheses/a35]

Out of the default test run (about a minute per case at l/R = 1/15 on 2 cores).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import platform
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
#: where table.md, table.csv, profiles.csv, trends.png and out/ go (``--outdir``)
OUTDIR = HERE
#: the ``--set`` overrides of this invocation (named in table.md's header)
OVERRIDES: dict = {}

#: 004 Table 1 / section 2
R_004 = 0.215 / 2.0
FILL_004 = 0.1881
OMEGA_004 = 1.45  # rad/s
RPM_004 = OMEGA_004 * 60.0 / (2.0 * math.pi)
E_004 = 0.95
PACKING_LIMIT_004 = 0.6

#: name -> (e, rpm); the base case (e 0.95, 1.45 rad/s) belongs to the e sweep only
RUNS = {
    "e085": (0.85, RPM_004),
    "e090": (0.90, RPM_004),
    "e092": (0.92, RPM_004),
    "e095_base": (0.95, RPM_004),
    "rpm05": (0.95, 5.0),
    "rpm10": (0.95, 10.0),
    "rpm20": (0.95, 20.0),
}


#: [model.continuum] of every run unless ``--set`` overrides a key (drumflow's defaults otherwise)
BASE_SETTINGS = {"solid_stress": "kinetic_theory", "frictional": "schaeffer", "granular_temperature": "transport",
                 "wall": "no_slip", "end_walls": "none", "packing_limit": PACKING_LIMIT_004}


def parse_value(text):
    """``--set`` value: bool, int, float or string."""
    low = text.lower()
    if low in ("true", "false"):
        return low == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def case_dict(e, rpm, mesh, duration, out, overrides=None):
    """The case of one run; an override of a numerical key (``cut_cell_merge_alpha``, or spelled
    ``numerics.cut_cell_merge_alpha``) goes into [model.continuum.numerics]."""
    from drumflow.case.continuum import NUMERICS_KEYS

    cont = dict(BASE_SETTINGS)
    cont.update({"restitution_coefficient": e, "cell_size_over_radius": 1.0 / mesh, "duration_s": duration,
                 "stop_at_steady": True, "steady_settle_s": 1.0, "progress": False})
    for key, value in (overrides or {}).items():
        key = key.removeprefix("numerics.")
        if key in NUMERICS_KEYS:
            cont.setdefault("numerics", {})[key] = value
        else:
            cont[key] = value
    return {
        "drum": {"radius_m": R_004},
        "material": {"name": "soybean"},
        "fluid": {"name": "air"},
        "operation": {"speed_rpm": rpm, "fill": FILL_004},
        "model": {"kind": "continuum", "continuum": cont},
        "output": {"directory": str(out)},
    }


# ------------------------------------------------------------------ centre-normal profile
def centre_normal_profile(fields_nc, angle_deg, omega, n_pts=400):
    """Mean fields along the line through the drum centre normal to the free surface (fitted angle
    ``angle_deg``; the drum turns counter-clockwise, so the surface rises to the right and points
    into the bed along n = (sin a, -cos a)). Returns a dict of arrays over the depth z below the
    surface (phi crossing half the bulk value, as the analysis layer) and the zero-velocity
    (active/passive) depth: the first z > 0 where the lab-frame velocity along the surface turns from
    downhill to uphill."""
    import xarray as xr
    from scipy.interpolate import RegularGridInterpolator

    ds = xr.open_dataset(fields_nc)
    x, y = ds["x"].values, ds["y"].values
    get = {k: np.nan_to_num(ds[k].values.astype(float)) for k in
           ("phi_s_mean", "u_s_mean", "v_s_mean", "granular_temperature_mean", "shear_rate_mean")}
    ds.close()
    a = math.radians(angle_deg)
    n = np.array([math.sin(a), -math.cos(a)])
    tdown = np.array([-math.cos(a), -math.sin(a)])
    R = R_004
    t = np.linspace(0.0, R, n_pts)
    pts = np.column_stack([t * n[1], t * n[0]])  # (y, x)
    f = {k: RegularGridInterpolator((y, x), v, bounds_error=False, fill_value=0.0)(pts) for k, v in get.items()}
    phi = get["phi_s_mean"]
    dense = phi[phi > 0.5 * phi.max()]
    phi_b = float(np.median(dense))
    above = np.nonzero(f["phi_s_mean"] >= 0.5 * phi_b)[0]
    if above.size == 0:
        return None
    i_s = int(above[0])
    # linear interpolation of the half-value crossing
    if i_s > 0:
        p0, p1 = f["phi_s_mean"][i_s - 1], f["phi_s_mean"][i_s]
        t_s = t[i_s - 1] + (0.5 * phi_b - p0) / (p1 - p0) * (t[i_s] - t[i_s - 1])
    else:
        t_s = t[0]
    ut = f["u_s_mean"] * tdown[0] + f["v_s_mean"] * tdown[1]  # lab frame, downhill positive
    # drum-frame speed |u - omega x r|
    px, py = pts[:, 1], pts[:, 0]
    udx, udy = f["u_s_mean"] + omega * py, f["v_s_mean"] - omega * px
    z = t - t_s
    z_i = None
    for k in range(i_s, n_pts - 1):
        if ut[k] > 0 >= ut[k + 1]:
            z_i = z[k] + ut[k] / (ut[k] - ut[k + 1]) * (z[k + 1] - z[k])
            break
    return {"z": z, "phi": f["phi_s_mean"], "u_t": ut, "u_drum": np.hypot(udx, udy),
            "theta": f["granular_temperature_mean"], "shear_rate": f["shear_rate_mean"], "z_interface": z_i,
            "z_wall": R - t_s, "phi_b": phi_b, "i_s": i_s}


def profile_numbers(p):
    """Theta numbers of a centre-normal profile: active layer = surface to interface."""
    z, th = p["z"], p["theta"]
    inside = (z >= 0) & (z <= p["z_wall"])
    out = {"theta_max_normal": float(th[inside].max()), "z_theta_max_mm": 1e3 * float(z[inside][np.argmax(th[inside])])}
    zi = p["z_interface"]
    if zi is None:
        return out
    act = inside & (z <= zi)
    pas = inside & (z > zi)
    out["theta_mean_active_normal"] = float(th[act].mean()) if act.any() else float("nan")
    out["theta_at_interface"] = float(np.interp(zi, z, th))
    out["theta_mean_passive_normal"] = float(th[pas].mean()) if pas.any() else float("nan")
    out["theta_interface_over_max"] = out["theta_at_interface"] / out["theta_max_normal"]
    # the shear rate where the velocity turns, over its largest value in the bed: a local Theta
    # (algebraic: ~ gamma_dot^2) can fall to zero at the interface only if the shear does
    gam = p["shear_rate"]
    out["shear_rate_interface_over_max"] = float(np.interp(zi, z, gam)) / float(gam[inside].max())
    return out


def active_cells_theta(fields_nc, omega, frac=0.25, phi_min=0.3):
    """Mean Theta of the cells with phi > phi_min that do not turn with the drum
    (|u - omega x r| > frac |omega| r, the zone-III criterion of the analysis layer)."""
    import xarray as xr

    ds = xr.open_dataset(fields_nc)
    X, Y = np.meshgrid(ds["x"].values, ds["y"].values)
    phi = np.nan_to_num(ds["phi_s_mean"].values)
    u, v = np.nan_to_num(ds["u_s_mean"].values), np.nan_to_num(ds["v_s_mean"].values)
    th = np.nan_to_num(ds["granular_temperature_mean"].values)
    ds.close()
    r = np.hypot(X, Y)
    ud = np.hypot(u + omega * Y, v - omega * X)
    m = (phi > phi_min) & (ud > frac * abs(omega) * r) & (r < R_004)
    dense = (phi > phi_min) & (r < R_004)
    return (float(th[m].mean()) if m.any() else float("nan"), int(m.sum()),
            float(th[dense & ~m].mean()) if (dense & ~m).any() else float("nan"))


def run_one(name, mesh, duration, outdir=HERE, overrides=None):
    from drumflow import api
    from drumflow.case import build_case
    from drumflow.core.result import RunStopped

    e, rpm = RUNS[name]
    out = outdir / "out" / name
    row = {"run": name, "e": e, "rpm": round(rpm, 2), "mesh": f"1/{mesh:g}"}
    t0 = time.time()
    try:
        result = api.run(build_case(case_dict(e, rpm, mesh, duration, out, overrides)))
    except (RunStopped, ValueError, RuntimeError) as exc:
        row.update(status="failed", wall_s=round(time.time() - t0, 1), note=str(exc).splitlines()[0][:200])
        return row, None
    m = result.metrics
    omega = rpm * 2 * math.pi / 60
    row.update(
        status="ok", angle_deg=m.get("angle_of_repose_deg"), angle_midchord_deg=m.get("surface_angle_midchord_deg"),
        angle_std_deg=m.get("angle_of_repose_frame_std_deg"),
        flowing_depth_mm=1e3 * m.get("flowing_depth_m", float("nan")),
        surface_speed_m_s=m.get("surface_velocity_max_m_s"), steady=m.get("steady_state_reached"),
        averaged_from_s=m.get("averaged_from_s"), simulated_s=m.get("simulated_time_s"),
        wall_s=round(time.time() - t0, 1), mass_drift=m.get("solid_mass_drift_relative"),
        regime=m.get("regime"), fill_realised=m.get("fill_realised"),
    )
    fnc = out / "fields.nc"
    th_cells, n_cells, th_rest = active_cells_theta(fnc, omega)
    row.update(theta_mean_active_cells=th_cells, active_cells=n_cells, theta_mean_other_bed_cells=th_rest)
    prof = centre_normal_profile(fnc, row["angle_deg"], omega)
    if prof is not None:
        row.update(profile_numbers(prof))
        row["interface_depth_normal_mm"] = None if prof["z_interface"] is None else 1e3 * prof["z_interface"]
        row["bed_depth_normal_mm"] = 1e3 * prof["z_wall"]
    return row, prof


KEYS = ["run", "e", "rpm", "mesh", "status", "angle_deg", "angle_midchord_deg", "angle_std_deg", "flowing_depth_mm",
        "interface_depth_normal_mm", "bed_depth_normal_mm", "theta_mean_active_normal", "theta_max_normal",
        "z_theta_max_mm", "theta_at_interface", "theta_interface_over_max", "shear_rate_interface_over_max",
        "theta_mean_passive_normal",
        "theta_mean_active_cells", "active_cells", "theta_mean_other_bed_cells", "surface_speed_m_s", "regime",
        "steady", "averaged_from_s", "simulated_s", "wall_s", "mass_drift", "fill_realised", "note"]


def fmt(v, spec):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    return format(v, spec) if isinstance(v, (int, float)) and not isinstance(v, bool) else str(v)


def trend_lines(rows):
    """The four trends of 004, each with the numbers of the runs (monotonic over the sweep)."""
    ok = {r["run"]: r for r in rows if r.get("status") == "ok"}
    es = sorted([r for r in ok.values() if r["run"].startswith("e")], key=lambda r: r["e"])
    ws = sorted([r for r in ok.values() if r["run"].startswith("rpm") or r["run"] == "e095_base"],
                key=lambda r: r["rpm"])
    lines = []

    def mono(seq, sign):
        return len(seq) >= 2 and all(sign * (b - a) > 0 for a, b in zip(seq, seq[1:]))

    def show(rs, key, spec, xkey):
        return ", ".join(f"{fmt(r[xkey], '.2f' if xkey == 'e' else '.1f')}: {fmt(r.get(key), spec)}" for r in rs)

    if len(es) >= 2:
        a = [r["angle_deg"] for r in es]
        lines.append(f"1. angle falls as e rises (004 Fig. 5): {'HOLDS' if mono(a, -1) else 'DOES NOT HOLD'} -- "
                     f"e -> angle [deg]: {show(es, 'angle_deg', '.1f', 'e')}")
    if len(ws) >= 2:
        a = [r["angle_deg"] for r in ws]
        lines.append(f"2. angle rises with speed (004 Fig. 9): {'HOLDS' if mono(a, +1) else 'DOES NOT HOLD'} -- "
                     f"rpm -> angle [deg]: {show(ws, 'angle_deg', '.1f', 'rpm')}")
    for key, lab in (("theta_mean_active_normal", "centre normal, active layer"),
                     ("theta_mean_active_cells", "active cells")):
        if len(es) >= 2 and all(r.get(key) is not None for r in es):
            lines.append(f"3{'a' if key.endswith('normal') else 'b'}. Theta rises with e (004 Figs. 6-7), mean Theta "
                         f"({lab}) [m^2/s^2]: {'HOLDS' if mono([r[key] for r in es], +1) else 'DOES NOT HOLD'} -- "
                         f"{show(es, key, '.3g', 'e')}")
        if len(ws) >= 2 and all(r.get(key) is not None for r in ws):
            lines.append(f"3{'c' if key.endswith('normal') else 'd'}. Theta rises with speed (004 Fig. 10), mean "
                         f"Theta ({lab}) [m^2/s^2]: {'HOLDS' if mono([r[key] for r in ws], +1) else 'DOES NOT HOLD'}"
                         f" -- {show(ws, key, '.3g', 'rpm')}")
    fr = [r for r in ok.values() if r.get("theta_interface_over_max") is not None]
    if fr:
        worst = max(r["theta_interface_over_max"] for r in fr)
        lines.append("4. Theta falls to zero at the active/passive interface (004 Fig. 7): Theta(interface)/max Theta "
                     "on the centre normal = " + ", ".join(f"{r['run']}: {r['theta_interface_over_max']:.3f}" for r in fr)
                     + f" (largest {worst:.3f}); mean Theta below the interface / max: "
                     + ", ".join(f"{r['run']}: {r['theta_mean_passive_normal'] / r['theta_max_normal']:.3f}" for r in fr)
                     + "; shear rate at the interface / max on the normal: "
                     + ", ".join(f"{r['run']}: {r['shear_rate_interface_over_max']:.3f}" for r in fr))
    return lines


def write_table(rows, mesh):
    with open(OUTDIR / "table.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=KEYS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    settings = dict(BASE_SETTINGS)
    settings.update(OVERRIDES)
    lines = [f"Continuum model on the 004 drum (D = 215 mm, fill 18.81 %, soybean 6.2 mm); mesh l/R = 1/{mesh:g}; "
             f"{platform.processor() or platform.machine()}, {time.strftime('%Y-%m-%d')}", "",
             "[model.continuum] (other keys: drumflow's defaults): "
             + ", ".join(f"{k} = {v!r}" for k, v in settings.items()), "",
             "| run | e | rpm | angle [deg] | frame std [deg] | flowing depth [mm] | interface depth, centre normal [mm] | "
             "mean Theta active, normal [m^2/s^2] | max Theta normal [m^2/s^2] | Theta(interface)/max | "
             "shear rate (interface)/max | mean Theta active cells [m^2/s^2] | steady | sim s | wall s | note |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['run']} | {fmt(r['e'], '.2f')} | {fmt(r['rpm'], '.2f')} | {fmt(r.get('angle_deg'), '.1f')} | "
            f"{fmt(r.get('angle_std_deg'), '.1f')} | {fmt(r.get('flowing_depth_mm'), '.1f')} | "
            f"{fmt(r.get('interface_depth_normal_mm'), '.1f')} | {fmt(r.get('theta_mean_active_normal'), '.3g')} | "
            f"{fmt(r.get('theta_max_normal'), '.3g')} | {fmt(r.get('theta_interface_over_max'), '.3f')} | "
            f"{fmt(r.get('shear_rate_interface_over_max'), '.3f')} | {fmt(r.get('theta_mean_active_cells'), '.3g')} | {r.get('steady', '')} | {fmt(r.get('simulated_s'), '.1f')} | "
            f"{fmt(r.get('wall_s'), '.0f')} | {r.get('note', '')} |")
    lines += ["", "Trends (004's own values are only in its Figs. 5, 7, 9, 10; the OCR text gives no numbers):", ""]
    lines += trend_lines(rows)
    (OUTDIR / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines), flush=True)


def write_profiles(profiles):
    with open(OUTDIR / "profiles.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run", "z_mm", "phi", "u_t_lab_m_s", "u_drum_frame_m_s", "theta_m2_s2", "shear_rate_1_s"])
        for name, p in profiles.items():
            keep = (p["z"] >= -0.01) & (p["z"] <= p["z_wall"])
            for k in np.nonzero(keep)[0]:
                w.writerow([name, f"{1e3 * p['z'][k]:.3f}", f"{p['phi'][k]:.4f}", f"{p['u_t'][k]:.5f}",
                            f"{p['u_drum'][k]:.5f}", f"{p['theta'][k]:.5g}", f"{p['shear_rate'][k]:.4g}"])


def read_profiles():
    profiles = {}
    with open(OUTDIR / "profiles.csv") as fh:
        for r in csv.DictReader(fh):
            p = profiles.setdefault(r["run"], {"z": [], "theta": [], "u_t": []})
            p["z"].append(1e-3 * float(r["z_mm"]))
            p["theta"].append(float(r["theta_m2_s2"]))
            p["u_t"].append(float(r["u_t_lab_m_s"]))
    return {k: {kk: np.array(vv) for kk, vv in v.items()} for k, v in profiles.items()}


def write_figure(rows, profiles):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r.get("status") == "ok"]
    es = sorted([r for r in ok if r["run"].startswith("e")], key=lambda r: r["e"])
    ws = sorted([r for r in ok if r["run"].startswith("rpm") or r["run"] == "e095_base"], key=lambda r: r["rpm"])
    fig, ax = plt.subplots(1, 4, figsize=(17, 4.2))
    ax[0].plot([r["e"] for r in es], [r["angle_deg"] for r in es], "o-")
    ax[0].set_xlabel("restitution coefficient e")
    ax[0].set_ylabel("dynamic angle of repose [deg]")
    ax[0].set_title(f"{RPM_004:.2f} rpm (1.45 rad/s)", fontsize=9)
    ax[1].plot([r["rpm"] for r in ws], [r["angle_deg"] for r in ws], "o-", color="C1")
    ax[1].set_xlabel("drum speed [rpm]")
    ax[1].set_ylabel("dynamic angle of repose [deg]")
    ax[1].set_title("e = 0.95", fontsize=9)
    for a, group, title in ((ax[2], es, "Theta on the centre normal, e sweep"),
                            (ax[3], ws, "Theta on the centre normal, speed sweep")):
        for k, r in enumerate(group):
            p = profiles.get(r["run"])
            if p is None:
                continue
            lab = f"e = {r['e']:.2f}" if a is ax[2] else f"{r['rpm']:.1f} rpm"
            keep = p["z"] >= 0
            a.plot(1e3 * p["z"][keep], p["theta"][keep], color=f"C{k}", label=lab)
            zi = r.get("interface_depth_normal_mm")
            if zi is not None and zi != "":
                a.axvline(float(zi), color=f"C{k}", ls="--", lw=0.8)
        a.set_xlim(0, None)
        a.set_ylim(0, None)
        a.set_xlabel("depth below the free surface along the centre normal [mm]")
        a.set_ylabel("granular temperature Theta [m^2/s^2]")
        a.set_title(title + "\n(dashed: zero-velocity depth)", fontsize=9)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUTDIR / "trends.png", dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mesh", type=float, default=15.0, help="R / l")
    ap.add_argument("--duration", type=float, default=6.0, help="longest simulated time per run [s]")
    ap.add_argument("--only", nargs="*", default=None, help="run only these names")
    ap.add_argument("--figure-only", action="store_true", help="redraw trends.png from table.csv and profiles.csv")
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="override a [model.continuum] key of every run (e.g. internal_friction_angle_deg=35; "
                         "a key of [model.continuum.numerics] such as cut_cell_merge_alpha=0.01 goes there)")
    ap.add_argument("--outdir", default=None, help="folder for the tables, profiles, figure and out/ (default: here)")
    args = ap.parse_args()
    global OUTDIR
    if args.outdir:
        OUTDIR = Path(args.outdir).resolve()
        OUTDIR.mkdir(parents=True, exist_ok=True)
    for kv in args.set:
        key, _, val = kv.partition("=")
        OVERRIDES[key.strip()] = parse_value(val.strip())
    if args.figure_only:
        with open(OUTDIR / "table.csv") as fh:
            rows = [{k: (float(v) if k in ("e", "rpm", "angle_deg", "interface_depth_normal_mm") and v else v)
                     for k, v in r.items()} for r in csv.DictReader(fh)]
        write_figure(rows, read_profiles())
        return
    names = args.only or list(RUNS)
    rows, profiles = [], {}
    for name in names:
        row, prof = run_one(name, args.mesh, args.duration, OUTDIR, OVERRIDES)
        rows.append(row)
        if prof is not None:
            profiles[name] = prof
        print(json.dumps(row), flush=True)
        write_table(rows, args.mesh)
        write_profiles(profiles)
    write_figure(rows, profiles)


if __name__ == "__main__":
    main()
