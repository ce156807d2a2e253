"""Validation of the continuum model against 001 Table I (dynamic angle of repose, 75 mm drum, 30 mm
long, 2 mm beads, fill 0.25): mu(I) runs of dry glass at 5, 10 and 20 rpm, submerged glass at 10
rpm, POM and steel dry at 10 rpm, plus glass at 10 rpm without end-wall friction (the 2D model
alone) and the kinetic-theory + Schaeffer closure (reported beside, not a target).

Every run goes through ``drumflow.api.run`` (the code path of ``drumflow run``); its result folder
lands in ``out/<name>/``. The script writes ``table.md``, ``table.csv`` and ``table1.png`` here.

    python validation/continuum_table1/run_table1.py [--mesh 20] [--duration 4] [--only glass_dry_10]

Targets (issue 4): each dry angle within 2 deg of Table I; the angle rises with speed; submerged
glass above dry glass at 10 rpm. Out of the default test run (minutes per case).
"""

from __future__ import annotations

import argparse
import csv
import json
import platform
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: 001 Table I, dynamic angle of repose [deg]: (material, fluid) -> {rpm: angle}
TABLE_I = {
    ("pom", "air"): {5: 32.3, 10: 35.2, 20: 41.3},
    ("pom", "water"): {5: 34.4, 10: 40.7, 20: 49.9},
    ("glass", "air"): {5: 31.3, 10: 33.7, 20: 39.1},
    ("glass", "water"): {5: 31.0, 10: 36.0, 20: 42.6},
    ("steel", "air"): {5: 28.6, 10: 30.8, 20: 35.9},
    ("steel", "water"): {5: 26.9, 10: 30.4, 20: 35.6},
}

#: name -> (material, fluid, rpm, extra [model.continuum] settings)
RUNS = {
    "glass_dry_5": ("glass", "air", 5.0, {}),
    "glass_dry_10": ("glass", "air", 10.0, {}),
    "glass_dry_20": ("glass", "air", 20.0, {}),
    "glass_submerged_10": ("glass", "water", 10.0, {}),
    "pom_dry_10": ("pom", "air", 10.0, {}),
    "steel_dry_10": ("steel", "air", 10.0, {}),
    "glass_dry_10_no_end_walls": ("glass", "air", 10.0, {"end_walls": "none"}),
    "glass_dry_10_kinetic_theory": ("glass", "air", 10.0, {"solid_stress": "kinetic_theory",
                                                           "frictional": "schaeffer"}),
}


def case_dict(material, fluid, rpm, extra, mesh, duration, out):
    cont = {"cell_size_over_radius": 1.0 / mesh, "duration_s": duration, "stop_at_steady": True,
            "steady_settle_s": 1.0, "progress": False}
    cont.update(extra)
    return {
        "material": {"name": material},
        "fluid": {"name": fluid},
        "operation": {"speed_rpm": rpm, "fill": 0.25},
        "model": {"kind": "continuum", "continuum": cont},
        "output": {"directory": str(out)},
    }


def run_one(name, mesh, duration):
    from drumflow import api
    from drumflow.case import build_case
    from drumflow.core.result import RunStopped

    material, fluid, rpm, extra = RUNS[name]
    out = HERE / "out" / name
    row = {"run": name, "material": material, "fluid": fluid, "rpm": rpm,
           "table_i_deg": TABLE_I[(material, fluid)].get(int(rpm)), "mesh": f"1/{mesh:g}"}
    t0 = time.time()
    try:
        result = api.run(build_case(case_dict(material, fluid, rpm, extra, mesh, duration, out)))
    except (RunStopped, ValueError) as exc:
        row.update(status="not run", note=str(exc).splitlines()[0][:160])
        return row
    m = result.metrics
    row.update(
        status="ok", angle_deg=m.get("angle_of_repose_deg"), flowing_depth_mm=1e3 * m.get("flowing_depth_m", float("nan")),
        steady=m.get("steady_state_reached"), simulated_s=m.get("simulated_time_s"),
        wall_s=round(time.time() - t0, 1), wall_s_per_sim_s=m.get("wall_time_per_simulated_s"),
        mass_drift=m.get("solid_mass_drift_relative"),
    )
    if row["table_i_deg"] is not None and row["angle_deg"] is not None:
        row["error_deg"] = row["angle_deg"] - row["table_i_deg"]
    return row


def write_table(rows, mesh):
    keys = ["run", "material", "fluid", "rpm", "mesh", "status", "angle_deg", "table_i_deg", "error_deg",
            "flowing_depth_mm", "steady", "simulated_s", "wall_s", "wall_s_per_sim_s", "mass_drift", "note"]
    with open(HERE / "table.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)

    def fmt(v, spec):
        return format(v, spec) if isinstance(v, (int, float)) and v is not None else ("" if v is None else str(v))

    lines = [f"Continuum model (mu(I), end-wall friction) vs 001 Table I; mesh l/R = 1/{mesh:g}; "
             f"{platform.processor() or platform.machine()}, {time.strftime('%Y-%m-%d')}", "",
             "| run | angle [deg] | Table I [deg] | error [deg] | flowing depth [mm] | steady | wall s / sim s | note |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['run']} | {fmt(r.get('angle_deg'), '.1f')} | {fmt(r.get('table_i_deg'), '.1f')} | "
                     f"{fmt(r.get('error_deg'), '+.1f')} | {fmt(r.get('flowing_depth_mm'), '.1f')} | "
                     f"{r.get('steady', '')} | {fmt(r.get('wall_s_per_sim_s'), '.0f')} | {r.get('note', '')} |")
    (HERE / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def write_figure(rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    tab = TABLE_I[("glass", "air")]
    a1.plot(list(tab), list(tab.values()), "ks--", label="001 Table I, dry glass")
    sims = [r for r in rows if r["run"].startswith("glass_dry_") and r["run"][10:].isdigit() and r["status"] == "ok"]
    sims.sort(key=lambda r: r["rpm"])
    a1.plot([r["rpm"] for r in sims], [r["angle_deg"] for r in sims], "o-", color="C0", label="drumflow continuum")
    for r in rows:
        if r["run"] == "glass_dry_10_no_end_walls" and r["status"] == "ok":
            a1.plot([10], [r["angle_deg"]], "v", color="C3", label="continuum, no end-wall friction")
    a1.set_xlabel("drum speed [rpm]")
    a1.set_ylabel("dynamic angle of repose [deg]")
    a1.legend(fontsize=8)
    names = [r["run"] for r in rows if r["status"] == "ok" and r.get("table_i_deg") is not None]
    x = range(len(names))
    sim = [next(r for r in rows if r["run"] == n)["angle_deg"] for n in names]
    ref = [next(r for r in rows if r["run"] == n)["table_i_deg"] for n in names]
    a2.bar([i - 0.2 for i in x], ref, width=0.4, color="0.6", label="001 Table I")
    a2.bar([i + 0.2 for i in x], sim, width=0.4, color="C0", label="drumflow continuum")
    a2.set_xticks(list(x))
    short = {"glass_dry_10_no_end_walls": "glass\n10 rpm\nno end\nwalls"}
    a2.set_xticklabels([short.get(n, n.replace("_submerged", "\nwater").replace("_dry", "\ndry").replace("_", "\n") + " rpm")
                        for n in names], fontsize=7)
    a2.set_ylabel("angle [deg]")
    a2.set_ylim(0, 50)
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "table1.png", dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mesh", type=float, default=20.0, help="R / l (001: 37.5)")
    ap.add_argument("--duration", type=float, default=4.0, help="longest simulated time per run [s]")
    ap.add_argument("--only", nargs="*", default=None, help="run only these names")
    ap.add_argument("--figure-only", action="store_true", help="redraw table1.png from table.csv")
    args = ap.parse_args()
    if args.figure_only:
        with open(HERE / "table.csv") as fh:
            rows = [{k: (float(v) if k in ("rpm", "angle_deg", "table_i_deg") and v else (v or None)) for k, v in r.items()}
                    for r in csv.DictReader(fh)]
        write_figure(rows)
        return
    names = args.only or list(RUNS)
    rows = []
    for name in names:
        row = run_one(name, args.mesh, args.duration)
        rows.append(row)
        print(json.dumps(row), flush=True)
        write_table(rows, args.mesh)
    write_figure(rows)


if __name__ == "__main__":
    main()
