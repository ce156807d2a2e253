"""Validation of the continuum model against 001 Table I: all 18 rows (POM, glass, steel; dry and
submerged; 5, 10, 20 rpm) of the dynamic angle of repose theta_m in 001's drum (R = 75 mm, L = 30 mm,
fill 0.25, 2 mm beads), plus two runs reported beside (glass dry at 10 rpm without end-wall
friction, and with kinetic theory + Schaeffer).

Every run goes through ``drumflow.api.run`` (the code path of ``drumflow run``) with the case's
defaults -- the calibrated values of ``drumflow.case.calibration`` included -- and lands in
``out/<variant>/<row>/``. A variant is one set of numerics:

    python validation/continuum_table1/run_table1.py run --variant mesh37.5           # 001's mesh
    python validation/continuum_table1/run_table1.py run --variant mesh15 --mesh 15   # the default case's
    python validation/continuum_table1/run_table1.py run --variant mesh37.5_dt0.5 --dt-factor 0.5
    python validation/continuum_table1/run_table1.py run --variant mesh50 --mesh 50
    python validation/continuum_table1/run_table1.py table        # table.md, table.csv, table1.png

``--only ROW ...`` runs a subset; ``--set key=value`` adds a ``[model.continuum]`` setting
(``numerics.key=value`` one of its numerics table, ``fluid.key=value`` one of ``[fluid]``); a row
whose folder holds a finished run of the same resolved case (its ``case.toml``, calibrations
included) is read, not rerun; a folder of another case is cleared and run again. ``--dt-factor f``
multiplies every time-step limit (the Courant number, the acoustic Courant number of the implicit
solid pressure, the largest step). Each row's result is also written to ``results/<variant>.csv``
(committed), which ``table`` reads.

Angles: ``angle_of_repose_max_local_deg`` is 001's definition (the largest angle of the local free
surface plane; straight lines over windows of half-width W = max(3 d, L/5) along the chord, L the
half-chord), ``angle_of_repose_deg`` the mid-chord fit. ``windows`` lists, per row, the max-local
angle for W = 2, 3, 5, 8 d and L/5 on the run's time-averaged surface.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import platform
import shutil
import time
from pathlib import Path

from drumflow.models.analytic.scaling import CHEN2024_TABLE_I, table_i_entry

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"

#: row name -> (material, condition, rpm, extra [model.continuum] settings): the 18 rows of 001
#: Table I (drumflow.models.analytic.scaling.CHEN2024_TABLE_I)
ROWS = {f"{e.material}_{e.condition}_{e.rotation_speed_rpm:g}": (e.material, e.condition, e.rotation_speed_rpm, {})
        for e in CHEN2024_TABLE_I}
EXTRAS = {
    "glass_dry_10_no_end_walls": ("glass", "dry", 10.0, {"end_walls": "none"}),
    "glass_dry_10_kinetic_theory": ("glass", "dry", 10.0, {"solid_stress": "kinetic_theory", "frictional": "schaeffer"}),
}
ALL = {**ROWS, **EXTRAS}
#: half-widths of the local-plane windows studied, in grain diameters
WINDOWS_D = (2.0, 3.0, 5.0, 8.0)


def case_dict(row: str, mesh: float, duration: float, dt_factor: float, sets: dict, out: Path) -> dict:
    material, condition, rpm, extra = ALL[row]
    cont = {"cell_size_over_radius": 1.0 / mesh, "duration_s": duration, "stop_at_steady": True,
            "steady_settle_s": 1.0, "progress": False}
    cont.update(extra)
    numerics = {k.split(".", 1)[1]: v for k, v in sets.items() if k.startswith("numerics.")}
    cont.update({k: v for k, v in sets.items() if not k.startswith(("numerics.", "fluid."))})
    fluid = {k.split(".", 1)[1]: v for k, v in sets.items() if k.startswith("fluid.")}
    if numerics:
        cont["numerics"] = numerics
    if dt_factor != 1.0:
        from drumflow.case.continuum import CLOSURE_DEFAULTS, ContinuumNumerics

        base = ContinuumNumerics()
        stress = cont.get("solid_stress", "mu_i")
        num = {}
        for key in ("courant", "max_time_step_s", "acoustic_courant_implicit"):
            value = getattr(base, key)
            if value is None:
                value = CLOSURE_DEFAULTS[key].get(stress, CLOSURE_DEFAULTS[key]["mu_i"])
            num[key] = dt_factor * value
        cont["numerics"] = {**num, **numerics}
    return {
        "material": {"name": material},
        "fluid": {"name": table_i_entry(material, condition, rpm).fluid, **fluid},
        "operation": {"speed_rpm": rpm, "fill": 0.25},
        "model": {"kind": "continuum", "continuum": cont},
        "output": {"directory": str(out)},
    }


def window_study(folder: Path, case, metrics: dict) -> dict:
    """Max-local angle [deg] of the time-averaged steady surface of the run of ``case`` in
    ``folder`` (its ``metrics``) for each window half-width."""
    import xarray as xr

    from drumflow.core.frames import DrumGeometry
    from drumflow.core.surface import max_local_angle
    from drumflow.measure.coarse_grain import bulk_solid_fraction
    from drumflow.measure.continuum import continuum_fields
    from drumflow.measure.surface import fit_chord, surface_heights

    d = case.material.particle_diameter_m
    with xr.open_dataset(folder / "fields.nc") as ds:
        ds = ds.sel(time=ds["time"] >= metrics.get("averaged_from_s", 0.0) - 1e-9).load()
    f = continuum_fields(ds, DrumGeometry.from_case(case), d)
    ys = surface_heights(f.solid_fraction, f.grid.centers, 0.5 * bulk_solid_fraction(f.solid_fraction))
    chord = fit_chord(f.grid.centers, ys, case.drum.radius_m)
    h = case.drum.radius_m * case.model.continuum.cell_size_over_radius
    out = {"half_chord_mm": 1e3 * chord.half_chord_m, "cell_mm": 1e3 * h}
    for w in WINDOWS_D:
        out[f"W{w:g}d"] = math.degrees(max_local_angle(f.grid.centers, ys, chord, w * d))
    out["W_L/5"] = math.degrees(max_local_angle(f.grid.centers, ys, chord, chord.half_chord_m / 5))
    out["W_default_d"] = max(3.0 * d, chord.half_chord_m / 5) / d
    return out


def _finished_with(folder: Path, case) -> bool:
    """Whether ``folder`` holds a finished run of exactly ``case`` (its resolved case.toml, every
    default and calibration filled in): only then are its results reused."""
    try:
        return (folder / "metrics.json").exists() and (folder / "case.toml").read_text() == case.to_toml()
    except OSError:
        return False


def run_row(row: str, variant: str, mesh: float, duration: float, dt_factor: float, sets: dict) -> dict:
    from drumflow import api
    from drumflow.case import build_case
    from drumflow.core.result import RunStopped

    material, condition, rpm, _ = ALL[row]
    folder = HERE / "out" / variant / row
    rec = {"row": row, "variant": variant, "material": material, "condition": condition, "rpm": rpm,
           "table_i_deg": table_i_entry(material, condition, rpm).angle_of_repose_deg, "mesh": mesh,
           "dt_factor": dt_factor,
           "sets": json.dumps(sets, sort_keys=True)}
    case = build_case(case_dict(row, mesh, duration, dt_factor, sets, folder))
    if not _finished_with(folder, case):
        shutil.rmtree(folder, ignore_errors=True)  # a run of another case (older defaults) is not resumed
        t0 = time.time()
        try:
            api.run(case)
        except (RunStopped, ValueError) as exc:
            rec.update(status="stopped", note=str(exc).splitlines()[0][:200])
            return rec
        rec["wall_s"] = round(time.time() - t0, 1)
    m = json.loads((folder / "metrics.json").read_text())
    rec.update(
        status="ok", theta_m_deg=m.get("angle_of_repose_max_local_deg"), fit_deg=m.get("angle_of_repose_deg"),
        frame_std_deg=m.get("angle_of_repose_frame_std_deg"), flowing_depth_mm=1e3 * m.get("flowing_depth_m", math.nan),
        regime=m.get("regime"), steady=m.get("steady_state_reached"), simulated_s=m.get("simulated_time_s"),
        time_step_mean_s=m.get("time_step_mean_s"), wall_s_per_sim_s=m.get("wall_time_per_simulated_s"),
        mass_drift=m.get("solid_mass_drift_relative"), cells=m.get("cells"),
    )
    rec.setdefault("wall_s", m.get("wall_time_s"))
    rec["windows"] = json.dumps({k: round(v, 3) for k, v in window_study(folder, case, m).items()})
    return rec


KEYS = ["row", "variant", "material", "condition", "rpm", "mesh", "dt_factor", "sets", "status", "table_i_deg",
        "theta_m_deg", "fit_deg", "frame_std_deg", "flowing_depth_mm", "regime", "steady", "simulated_s",
        "time_step_mean_s", "wall_s", "wall_s_per_sim_s", "mass_drift", "cells", "windows", "note"]


def save_results(variant: str, recs: list[dict]) -> None:
    """Merge ``recs`` into ``results/<variant>.csv`` (under a lock: two runners may share a variant)."""
    import fcntl
    import os

    RESULTS.mkdir(exist_ok=True)
    path = RESULTS / f"{variant}.csv"
    with open(RESULTS / f".{variant}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        old = {r["row"]: r for r in read_results(variant)}
        old.update({r["row"]: r for r in recs})
        tmp = path.with_suffix(f".csv.{os.getpid()}.tmp")
        with open(tmp, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=KEYS, extrasaction="ignore")
            w.writeheader()
            w.writerows([old[k] for k in ALL if k in old])
        tmp.replace(path)


def read_results(variant: str) -> list[dict]:
    path = RESULTS / f"{variant}.csv"
    if not path.exists():
        return []
    with open(path) as fh:
        return list(csv.DictReader(fh))


def cmd_run(args) -> None:
    sets = {}
    for item in args.set or []:
        key, value = item.split("=", 1)
        sets[key] = json.loads(value) if value[:1] in "0123456789-[{tf\"" else value
    rows = args.only or (list(ALL) if args.extras else list(ROWS))
    for row in rows:
        rec = run_row(row, args.variant, args.mesh, args.duration, args.dt_factor, sets)
        save_results(args.variant, [rec])
        print(json.dumps(rec), flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run rows of one variant")
    r.add_argument("--variant", required=True, help="name of the numerics variant (out/<variant>, results/<variant>.csv)")
    r.add_argument("--mesh", type=float, default=37.5, help="R / l (001: 37.5)")
    r.add_argument("--dt-factor", type=float, default=1.0, help="multiply every time-step limit")
    r.add_argument("--duration", type=float, default=6.0, help="longest simulated time per run [s]")
    r.add_argument("--set", nargs="*", help="extra [model.continuum] key=value")
    r.add_argument("--only", nargs="*", help="rows to run")
    r.add_argument("--extras", action="store_true", help="also the two runs reported beside")
    sub.add_parser("table", help="table.md, table.csv and table1.png from results/")
    args = ap.parse_args()
    if args.command == "run":
        cmd_run(args)
    else:
        from table1_report import write_report

        write_report(HERE, ROWS, EXTRAS, read_results, machine())


def machine() -> str:
    """The CPU model and core count, for the table's heading."""
    import os

    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores, each run on one core"



if __name__ == "__main__":
    main()
