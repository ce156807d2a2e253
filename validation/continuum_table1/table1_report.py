"""``run_table1.py table``: the 18-row table (``table.md``, ``table.csv``) and its figure
(``table1.png``) from the variants' ``results/<variant>.csv``.

The main variant is 001's mesh l/R = 1/37.5 (``mesh37.5``); beside it the default case's mesh
(``mesh15``), half the time step (``mesh37.5_dt0.5``) and a refined mesh (``mesh50``), each given as
the change of theta_m from the main variant. Rows in ``drumflow.case.calibration.FITTED_ROWS`` are
marked fitted; the others are held out and summarised apart.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

MAIN = "mesh37.5"
BESIDE = {"mesh15": "l/R 1/15", "mesh37.5_dt0.5": "dt/2", "mesh50": "l/R 1/50"}


def _num(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _fmt(value, spec: str) -> str:
    return "" if not math.isfinite(value) else format(value, spec)


def summary(errors: list[float]) -> tuple[float, float, int]:
    """(mean absolute error, largest absolute error, count) of the finite errors."""
    e = [abs(x) for x in errors if math.isfinite(x)]
    return (sum(e) / len(e), max(e), len(e)) if e else (math.nan, math.nan, 0)


def write_report(here: Path, rows: dict, extras: dict, read_results, machine: str) -> dict:
    from drumflow.case.calibration import FITTED_ROWS
    from drumflow.models.analytic.scaling import table_i_entry

    variants = {v: {r["row"]: r for r in read_results(v)} for v in [MAIN, *BESIDE]}
    main = variants[MAIN]
    fitted = {f"{m}_{c}_{int(rpm)}" for m, c, rpm in FITTED_ROWS}
    out_rows = []
    for name in [*rows, *extras]:
        r = main.get(name)
        if r is None:
            continue
        entry = table_i_entry(r["material"], r["condition"], float(r["rpm"]))
        ref = entry.angle_of_repose_deg
        theta = _num(r.get("theta_m_deg"))
        fit = _num(r.get("fit_deg"))
        rec = {"row": name, "role": "fitted" if name in fitted else ("beside" if name in extras else "held out"),
               "table_i_deg": ref, "table_i_sigma_deg": entry.scatter_deg,
               "theta_m_deg": theta, "theta_m_error_deg": theta - ref, "fit_deg": fit, "fit_error_deg": fit - ref,
               "frame_std_deg": _num(r.get("frame_std_deg")), "flowing_depth_mm": _num(r.get("flowing_depth_mm")),
               "regime": r.get("regime", ""), "steady": r.get("steady", ""), "simulated_s": _num(r.get("simulated_s")),
               "wall_s": _num(r.get("wall_s")), "status": r.get("status", "")}
        windows = json.loads(r["windows"]) if r.get("windows") else {}
        rec.update({f"theta_m_{k}": v for k, v in windows.items() if k.startswith("W")})
        for v in BESIDE:
            other = variants[v].get(name)
            rec[f"delta_{v}_deg"] = _num(other.get("theta_m_deg")) - theta if other else math.nan
            rec[f"delta_fit_{v}_deg"] = _num(other.get("fit_deg")) - fit if other else math.nan
        out_rows.append(rec)

    keys = list(out_rows[0]) if out_rows else []
    for rec in out_rows:
        keys += [k for k in rec if k not in keys]
    with open(here / "table.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(out_rows)

    held = [r for r in out_rows if r["role"] == "held out"]
    fit_rows = [r for r in out_rows if r["role"] == "fitted"]
    stats = {
        "held_out_theta_m": summary([r["theta_m_error_deg"] for r in held]),
        "held_out_fit": summary([r["fit_error_deg"] for r in held]),
        "held_out_dry_theta_m": summary([r["theta_m_error_deg"] for r in held if "_dry_" in r["row"]]),
        "held_out_submerged_theta_m": summary([r["theta_m_error_deg"] for r in held if "_submerged_" in r["row"]]),
        "held_out_submerged_fit": summary([r["fit_error_deg"] for r in held if "_submerged_" in r["row"]]),
        "held_out_slow_theta_m": summary([r["theta_m_error_deg"] for r in held if not r["row"].endswith("_20")]),
        "held_out_20_theta_m": summary([r["theta_m_error_deg"] for r in held if r["row"].endswith("_20")]),
        "fitted_theta_m": summary([r["theta_m_error_deg"] for r in fit_rows]),
        "fitted_fit": summary([r["fit_error_deg"] for r in fit_rows]),
        "dt_half": summary([r["delta_mesh37.5_dt0.5_deg"] for r in out_rows]),
        "mesh50": summary([r["delta_mesh50_deg"] for r in out_rows]),
        "mesh15": summary([r["delta_mesh15_deg"] for r in out_rows]),
    }
    lines = [
        f"Continuum model (mu(I) + eq 11 shear pressure, end-wall friction) against 001 Table I, l/R = 1/37.5; "
        f"{machine}.",
        "",
        "| row | role | Table I [deg] | theta_m [deg] | error | fit [deg] | error | flowing depth [mm] | regime | steady "
        "| dt/2 | l/R 1/50 | l/R 1/15 |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in out_rows:
        lines.append(
            f"| {r['row']} | {r['role']} | {r['table_i_deg']:.1f} ± {r['table_i_sigma_deg']:.1f} | "
            f"{_fmt(r['theta_m_deg'], '.2f')} | {_fmt(r['theta_m_error_deg'], '+.2f')} | {_fmt(r['fit_deg'], '.2f')} | "
            f"{_fmt(r['fit_error_deg'], '+.2f')} | {_fmt(r['flowing_depth_mm'], '.1f')} | {r['regime']} | {r['steady']} | "
            f"{_fmt(r['delta_mesh37.5_dt0.5_deg'], '+.2f')} | {_fmt(r['delta_mesh50_deg'], '+.2f')} | "
            f"{_fmt(r['delta_mesh15_deg'], '+.2f')} |")
    lines += ["", "| summary | mean abs [deg] | largest abs [deg] | rows |", "|---|---|---|---|"]
    names = {"held_out_theta_m": "held out, theta_m", "held_out_fit": "held out, mid-chord fit",
             "held_out_dry_theta_m": "held out dry, theta_m",
             "held_out_submerged_theta_m": "held out submerged, theta_m",
             "held_out_submerged_fit": "held out submerged, mid-chord fit",
             "held_out_slow_theta_m": "held out at 5 and 10 rpm, theta_m",
             "held_out_20_theta_m": "held out at 20 rpm, theta_m",
             "fitted_theta_m": "fitted rows, theta_m", "fitted_fit": "fitted rows, mid-chord fit",
             "dt_half": "change at dt/2 (theta_m)", "mesh50": "change at l/R 1/50 (theta_m)",
             "mesh15": "change at l/R 1/15 (theta_m)"}
    for k, (mean, big, n) in stats.items():
        lines.append(f"| {names[k]} | {_fmt(mean, '.2f')} | {_fmt(big, '.2f')} | {n} |")
    wkeys = [k for k in keys if k.startswith("theta_m_W")]
    if wkeys:
        lines += ["", "Max-local angle [deg] against the half-width W of the local plane (time-averaged steady surface):",
                  "", "| row | " + " | ".join(k[len('theta_m_'):] for k in wkeys) + " |",
                  "|---|" + "---|" * len(wkeys)]
        for r in out_rows:
            lines.append(f"| {r['row']} | " + " | ".join(_fmt(_num(r.get(k)), '.2f') for k in wkeys) + " |")
    (here / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    _figure(here / "table1.png", out_rows, stats)
    return stats


def _figure(path: Path, out_rows: list[dict], stats: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.6))
    style = {("fitted", "dry"): ("s", "C1", "C1"), ("held out", "dry"): ("o", "C0", "C0"),
             ("held out", "submerged"): ("o", "C0", "white"), ("beside", "dry"): ("v", "C3", "C3")}
    for (role, condition), (marker, colour, face) in style.items():
        rs = [r for r in out_rows if r["role"] == role and f"_{condition}_" in r["row"] and math.isfinite(r["theta_m_deg"])]
        if rs:
            a1.errorbar([r["table_i_deg"] for r in rs], [r["theta_m_deg"] for r in rs],
                        xerr=[r["table_i_sigma_deg"] for r in rs], yerr=[r["frame_std_deg"] for r in rs],
                        fmt=marker, color=colour, markerfacecolor=face, capsize=2, label=f"{role}, {condition}")
    finite = [r["theta_m_deg"] for r in out_rows if math.isfinite(r["theta_m_deg"])]
    lo, hi = 22, max(52, math.ceil(max(finite, default=50) + 2))
    a1.plot([lo, hi], [lo, hi], "k-", lw=0.8)
    a1.fill_between([lo, hi], [lo - 1, hi - 1], [lo + 1, hi + 1], color="0.85", label="±1 deg")
    a1.set_xlim(lo, hi)
    a1.set_ylim(lo, hi)
    a1.set_xlabel("001 Table I theta_m [deg] (± its scatter)")
    a1.set_ylabel("drumflow continuum theta_m [deg] (± frame std)")
    mean, big, n = stats["held_out_theta_m"]
    a1.set_title(f"held out: mean |error| {mean:.2f} deg, largest {big:.2f} deg ({n} rows)", fontsize=9)
    a1.legend(fontsize=8, loc="upper left")
    a1.grid(alpha=0.3)
    table = [r for r in out_rows if r["role"] != "beside"]
    x = range(len(table))
    a2.axhline(0, color="k", lw=0.8)
    a2.bar([i - 0.2 for i in x], [r["theta_m_error_deg"] for r in table], width=0.4, color="C0", label="theta_m (max local)")
    a2.bar([i + 0.2 for i in x], [r["fit_error_deg"] for r in table], width=0.4, color="C2", label="mid-chord fit")
    a2.errorbar(list(x), [0] * len(table), yerr=[r["table_i_sigma_deg"] for r in table], fmt="none", ecolor="0.5",
                capsize=2, label="Table I scatter")
    a2.set_xticks(list(x))
    a2.set_xticklabels([r["row"].replace("_submerged_", " sub ").replace("_dry_", " dry ") + ("*" if r["role"] == "fitted" else "")
                        for r in table], rotation=70, fontsize=7)
    a2.set_ylabel("model - Table I [deg]")
    a2.set_title("error per row (* fitted)", fontsize=9)
    a2.legend(fontsize=7)
    a2.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp, dpi=110)
    tmp.replace(path)
    plt.close(fig)
