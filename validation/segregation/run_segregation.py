"""Validation of drumflow's binary-mixture models: radial segregation in rolling drums, on the
continuum model's two forms (the segregation equation on mu(I), ``*_continuum``; the two-fluid
kinetic theory of 002 eqs 21-28, ``*_two_fluid``) and on the DEM, measured one way.

Rows (case files in this folder; each row runs one case file on one model):

* ``size_001drum_*``: 50/50 glass of 1.5 and 3 mm in 001's 75 mm x 30 mm drum, 10 rpm, fill 0.3,
  loaded mixed (``size_glass_1.5_3mm.toml``); ``size_001drum_two_fluid_shared_theta`` with one
  granular temperature for both species;
* ``density_001drum_*``: 50/50 2 mm steel and glass in the same drum
  (``density_steel_glass_2mm.toml``);
* ``rong2020_*``: 50/50 glass of 1.5 and 3 mm (2600 kg/m3) in the 150 mm x 10 mm drum of 002's
  study [21], the same case file on the three models (``rong2020_drum_glass_1.5_3mm.toml``);
* ``rong2020_density_*``: 50/50 2 mm steel and glass in the same drum, on the three models
  (``rong2020_drum_steel_glass_2mm.toml``).

Every run goes through ``drumflow.api.run`` (the code path of ``drumflow run``) into
``out/<row>/``. A folder that holds a finished run of the same resolved case is read, not rerun.

    python validation/segregation/run_segregation.py run [--only ROW ...]
    python validation/segregation/run_segregation.py table     # results/segregation.csv, table.md, segregation.png
    python validation/segregation/run_segregation.py convergence   # the two-fluid size row: half dt, finer mesh

From ``drumflow measure`` of each run's folder (``out/<row>/measured/metrics.json``, the
measurement layer's ``mixing``; the same call for both models): the radial segregation index
``I_r`` (the first species' excess in the core holding half the solids), its time series, the
time to 90 % of its steady value (the time to a steady core), the steady index (mean and standard
deviation over the last quarter of the run), and the first species' share along the centre
normal to the surface (the core's shape, with depth).
"""

from __future__ import annotations

import argparse
import copy
import csv
import json
import math
import shutil
import tomllib
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
OUT = HERE / "out"
RESULTS = HERE / "results"

#: the continuum model's two-fluid kinetic theory of the mixture (002 eqs 21-28) in place of the
#: segregation equation: kinetic theory + Schaeffer friction for the mixture's flow
TWO_FLUID = {"solid_stress": "kinetic_theory", "mixture_model": "two_fluid"}

#: row -> (case file, model kind, settings of [model.continuum] over the case file's)
ROWS: dict[str, tuple[str, str, dict]] = {
    "size_001drum_continuum": ("size_glass_1.5_3mm.toml", "continuum", {}),
    "size_001drum_two_fluid": ("size_glass_1.5_3mm.toml", "continuum", TWO_FLUID),
    "size_001drum_two_fluid_shared_theta": ("size_glass_1.5_3mm.toml", "continuum",
                                            dict(TWO_FLUID, mixture_granular_temperature="shared")),
    "density_001drum_continuum": ("density_steel_glass_2mm.toml", "continuum", {}),
    "density_001drum_two_fluid": ("density_steel_glass_2mm.toml", "continuum", TWO_FLUID),
    "rong2020_continuum": ("rong2020_drum_glass_1.5_3mm.toml", "continuum", {}),
    "rong2020_two_fluid": ("rong2020_drum_glass_1.5_3mm.toml", "continuum", TWO_FLUID),
    "rong2020_dem": ("rong2020_drum_glass_1.5_3mm.toml", "dem", {}),
    "rong2020_density_continuum": ("rong2020_drum_steel_glass_2mm.toml", "continuum", {}),
    "rong2020_density_two_fluid": ("rong2020_drum_steel_glass_2mm.toml", "continuum", TWO_FLUID),
    "rong2020_density_dem": ("rong2020_drum_steel_glass_2mm.toml", "dem", {}),
}


def row_case(row: str):
    """The resolved case of a row: its case file with ``[model] kind`` set to the row's model and
    the row's continuum settings over the file's."""
    from drumflow.case import build_case

    name, kind, continuum = ROWS[row]
    data = tomllib.loads((HERE / name).read_text(encoding="utf-8"))
    data = copy.deepcopy(data)
    data["model"]["kind"] = kind
    data["model"].setdefault("continuum", {}).update(continuum)
    data.setdefault("output", {})["figures"] = True
    return build_case(data)


def model_label(row: str) -> str:
    """``dem``, ``continuum (segregation eq.)`` or ``continuum (two-fluid, <temperature> Theta)``."""
    kind, continuum = ROWS[row][1], ROWS[row][2]
    if kind != "continuum":
        return kind
    if continuum.get("mixture_model") != "two_fluid":
        return "continuum (segregation eq.)"
    return f"continuum (two-fluid, {continuum.get('mixture_granular_temperature', 'per_species')} Theta)"


def _same_case(written: dict, wanted: dict) -> bool:
    """The two resolved cases are the same run: equal but for the output section (which names the
    folder) and the settings of the model that does not run (one case file holds both)."""
    def run_part(case: dict) -> dict:
        part = {k: v for k, v in case.items() if k != "output"}
        model = dict(part.get("model", {}))
        for other in ("continuum", "dem"):
            if other != model.get("kind"):
                model.pop(other, None)
        part["model"] = model
        return part

    return run_part(written) == run_part(wanted)


def run_row(row: str) -> Path:
    """Run a row unless its folder holds a finished run of the same case; returns the folder."""
    from drumflow.api import run

    case = row_case(row)
    folder = OUT / row
    done = folder / "metrics.json"
    if done.is_file() and _same_case(tomllib.loads((folder / "case.toml").read_text(encoding="utf-8")), case.to_dict()):
        print(f"{row}: finished run found in {folder}")
        return folder
    if folder.exists():
        shutil.rmtree(folder)
    print(f"{row}: running {ROWS[row][0]} on the {model_label(row)} model")
    run(case, out=folder)
    return folder


def measured(row: str) -> dict:
    """The metrics of ``drumflow measure`` on the row's result folder (``out/<row>/measured/``,
    measured again when the run is newer): every output from the start, the same command for both
    models."""
    from drumflow.api import measure

    folder = OUT / row
    path = folder / "measured" / "metrics.json"
    if not path.is_file() or path.stat().st_mtime < (folder / "metrics.json").stat().st_mtime:
        measure(folder, out=folder / "measured", figures=False)
    return json.loads(path.read_text(encoding="utf-8"))


def summarise(row: str, metrics: dict) -> dict:
    """The row's figures from its metrics (module docstring)."""
    mix = metrics["mixing"]
    series = mix["radial_segregation_series"]
    t = np.asarray(series["time_s"], float)
    index = np.asarray(series["index"], float)
    last = t >= t[0] + 0.75 * (t[-1] - t[0])
    steady = float(np.mean(index[last]))
    reach = np.nonzero(index >= 0.9 * steady)[0] if steady > 0 else np.nonzero(index <= 0.9 * steady)[0]
    along = mix.get("share_a_along_centre_normal", {})
    share = np.asarray(along.get("share_a", [math.nan]), float)
    return {
        "row": row, "case": ROWS[row][0], "model": model_label(row),
        "simulated_s": float(t[-1]),
        "steady_index": steady, "steady_index_std": float(np.std(index[last])),
        "time_to_90pct_s": float(t[reach[0]] - t[0]) if reach.size else math.nan,
        "share_a_surface": float(share[0]), "share_a_max": float(np.max(share)),
        "share_a_deepest": float(share[-1]),
        "angle_of_repose_max_local_deg": metrics.get("angle_of_repose_max_local_deg", math.nan),
        "angle_of_repose_fit_deg": metrics.get("angle_of_repose_deg", math.nan),
        "flowing_depth_m": metrics.get("flowing_depth_m", math.nan),
        "regime": metrics.get("regime", ""),
    }


def table() -> None:
    """results/segregation.csv, table.md and segregation.png from the rows that have run."""
    kept = {}
    if (RESULTS / "segregation.csv").is_file():
        with open(RESULTS / "segregation.csv", newline="", encoding="utf-8") as fh:
            kept = {r["row"]: r for r in csv.DictReader(fh)}
    rows, metrics = [], {}
    for row in ROWS:
        if not (OUT / row / "metrics.json").is_file():
            if row in kept:  # a row run before, whose result folder is gone: its line is kept
                print(f"{row}: no run in {OUT / row}; its line of results/segregation.csv is kept")
                line = {k: (v if k in ("row", "case", "model", "regime") else float(v)) for k, v in kept[row].items()}
                rows.append(dict(line, model=model_label(row)))
            else:
                print(f"{row}: no run in {OUT / row}")
            continue
        metrics[row] = measured(row)
        run_metrics = json.loads((OUT / row / "metrics.json").read_text(encoding="utf-8"))
        rows.append(dict(summarise(row, metrics[row]), wall_time_s=run_metrics.get("wall_time_s", math.nan)))
    if not rows:
        return
    RESULTS.mkdir(exist_ok=True)
    with open(RESULTS / "segregation.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    lines = ["| row | model | simulated [s] | steady I_r | time to 90 % [s] | share of a: surface / largest / deepest "
             "| theta_m / fit [deg] | flowing depth [mm] | regime | wall time [s] |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['row']} | {r['model']} | {r['simulated_s']:.1f} | {r['steady_index']:.3f} +- "
                     f"{r['steady_index_std']:.3f} | {r['time_to_90pct_s']:.1f} | {r['share_a_surface']:.2f} / "
                     f"{r['share_a_max']:.2f} / {r['share_a_deepest']:.2f} | "
                     f"{r['angle_of_repose_max_local_deg']:.2f} / {r['angle_of_repose_fit_deg']:.2f} | "
                     f"{1e3 * r['flowing_depth_m']:.1f} | {r['regime']} | {r['wall_time_s']:.0f} |")
    (HERE / "table.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    print("\n".join(lines))
    # the figure shows the rows run in out/: all of them in segregation.png, else segregation_partial.png
    figure(metrics, HERE / ("segregation.png" if len(metrics) == len(ROWS) else "segregation_partial.png"))


def figure(metrics: dict, path: Path) -> None:
    """The radial index against time, the share of a along the centre normal, and the core-shell
    maps of the rong2020 rows, into ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    maps = [row for row in ("rong2020_continuum", "rong2020_two_fluid", "rong2020_dem") if row in metrics]
    fig, axes = plt.subplots(1, 2 + len(maps), figsize=(4.2 * (2 + len(maps)), 3.8))
    for row, m in metrics.items():
        s = m["mixing"]["radial_segregation_series"]
        axes[0].plot(s["time_s"], s["index"], label=row)
        along = m["mixing"].get("share_a_along_centre_normal")
        if along:
            axes[1].plot(1e3 * np.asarray(along["depth_m"]), along["share_a"], label=row)
    axes[0].set(xlabel="t [s]", ylabel="radial segregation index I_r", title="core formation")
    axes[1].set(xlabel="depth below the surface on the centre normal [mm]", ylabel="share of species a",
                title="core shape (last output)", ylim=(0, 1))
    axes[0].legend(fontsize=7)
    for ax, row in zip(axes[2:], maps):
        x, y, share = share_map(row)
        im = ax.pcolormesh(1e3 * x, 1e3 * y, share.T, vmin=0, vmax=1, cmap="coolwarm", shading="auto")
        ax.set_aspect("equal")
        ax.set(title=f"{row}: share of the 1.5 mm beads", xlabel="x [mm]", ylabel="y [mm]")
        fig.colorbar(im, ax=ax, shrink=0.8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def share_map(row: str):
    """(x, y, share [x, y]) of the first species over the cross-section at the last output, on the
    measurement grid: the continuum's fields, the DEM's particles coarse-grained by species (the
    measurement layer's functions for both)."""
    import xarray as xr

    from drumflow.measure.coarse_grain import CrossSectionGrid, default_kernel_width
    from drumflow.measure.mixing import species_fractions
    from drumflow.run.snapshots import load_particle_snapshots

    case = row_case(row)
    d = case.material.particle_diameter_m
    grid = CrossSectionGrid(case.drum.radius_m, 0.5 * d)
    c = grid.centers
    if ROWS[row][1] == "continuum":
        from scipy.interpolate import RegularGridInterpolator

        ds = xr.open_dataset(OUT / row / "fields.nc")
        X, Y = np.meshgrid(c, c, indexing="ij")
        pts = np.stack([Y, X], -1)
        out = []
        for name in ("solid_fraction_a", "solid_fraction_b"):
            v = np.nan_to_num(ds[name].isel(time=-1).values)
            out.append(RegularGridInterpolator((ds["y"].values, ds["x"].values), v, bounds_error=False,
                                               fill_value=0.0)(pts))
        pa, pb = out
    else:
        frames = load_particle_snapshots(OUT / row / "particles", max_frames=2)
        last = frames.frames[-1]
        is_a = last.type == np.min(last.type)
        pa, pb = species_fractions(last, is_a, grid, default_kernel_width(d, case.drum.length_m, 1), case.drum.length_m)
    total = pa + pb
    with np.errstate(invalid="ignore", divide="ignore"):
        share = np.where(total > 0.1, pa / total, np.nan)
    return c, c, share


#: the numerical check of the two-fluid size row: 8 s on 001's mesh, at half the time step and on a
#: finer mesh (settings of [model.continuum] over the row's)
CONVERGENCE = {
    "reference": {},
    "half_time_step": {"numerics": {"courant": 0.4, "max_time_step_s": 1.25e-3, "acoustic_courant_implicit": 3.0}},
    "mesh_1_50": {"cell_size_over_radius": 0.02},
}
CONVERGENCE_ROW = "size_001drum_two_fluid"


def convergence() -> None:
    """``out/convergence/<variant>/``: the two-fluid size row for 8 s per :data:`CONVERGENCE`
    variant; prints each variant's steady index (mean over 4-8 s), largest share of a and theta_m."""
    from drumflow.api import measure, run
    from drumflow.case import build_case

    print("| variant | steady I_r (4-8 s) | largest share of a | theta_m [deg] |")
    print("|---|---|---|---|")
    for name, over in CONVERGENCE.items():
        data = row_case(CONVERGENCE_ROW).to_dict()
        cont = data["model"]["continuum"]
        cont["duration_s"] = 8.0
        over = copy.deepcopy(over)
        cont.setdefault("numerics", {}).update(over.pop("numerics", {}))
        cont.update(over)
        folder = OUT / "convergence" / name
        data["output"] = {"directory": str(folder), "figures": False}
        if not (folder / "metrics.json").is_file():
            run(build_case(data))
        measure(folder, out=folder / "measured", figures=False)
        mix = json.loads((folder / "measured" / "metrics.json").read_text(encoding="utf-8"))["mixing"]
        t = np.asarray(mix["radial_segregation_series"]["time_s"], float)
        index = np.asarray(mix["radial_segregation_series"]["index"], float)
        run_metrics = json.loads((folder / "metrics.json").read_text(encoding="utf-8"))
        print(f"| {name} | {float(np.mean(index[t >= 4.0])):.4f} | "
              f"{max(mix['share_a_along_centre_normal']['share_a']):.3f} | "
              f"{run_metrics['angle_of_repose_max_local_deg']:.2f} |", flush=True)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run the rows that have no finished run of their case")
    r.add_argument("--only", nargs="+", choices=list(ROWS), help="these rows only")
    sub.add_parser("table", help="results/segregation.csv, table.md and segregation.png")
    sub.add_parser("convergence", help="the two-fluid size row at half the time step and on a finer mesh")
    args = p.parse_args(argv)
    if args.command == "convergence":
        convergence()
        return 0
    if args.command == "run":
        for row in args.only or list(ROWS):
            run_row(row)
    table()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
