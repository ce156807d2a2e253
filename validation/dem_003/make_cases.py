"""Write the case files of the 003 (Moakher, Shinbrot & Muzzio 2000) DEM study.

    python validation/dem_003/make_cases.py        # rewrites validation/dem_003/cases/*.toml

Every case is written from one table (CASES) and one template (case_dict), so the choices made for
all of them are in one place; README.md explains each.

Drum: 003 "a horizontal drum mixer with a diameter of 126 mm" (Table 2: D = 106; 126 mm), radius
63 mm; the critical speed 003 quotes, 119 rpm, is sqrt(g/R) for R = 63 mm (so 126 mm is the
diameter). Lengths: 003 states them for 10,000 particles ("the length of the vessel varies to
corresponding values of 142, 119, 102, 80, and 62 mm" for J = 0.28, 0.36, 0.40, 0.50, 0.66) and for
the 25,000-particle J = 0.50 drum ("the mixer length is equivalent to 53 particle diameters",
200 mm). The packing they imply, phi = N (pi/6) d^3 / (J pi R^2 L), is 0.570, 0.529, 0.556, 0.567,
0.554 and 0.566.
"""

from __future__ import annotations

import math
from pathlib import Path

import tomli_w

HERE = Path(__file__).resolve().parent
CASES_DIR = HERE / "cases"
OUT_DIR = "validation/dem_003/out"

D_P = 3.78e-3            # 003 Table 2 particle diameter [m]
R_DRUM = 0.063           # 003: 126 mm diameter
REV_S = 4.0              # one revolution at 15 rpm [s]

#: name -> (J, particle count, length [m], Omega, duration [s], snapshot interval [s], extra settings,
#:          radius [m], core (run by default) or extra, what it is for)
CASES = {
    # ---- rocking and axial mixing (003 Figs. 8, 10-12, 14): J = 0.40, 10,000 particles, 5 revolutions
    "rock_J040_W0": (0.40, 10_000, 0.102, 0.0, 5 * REV_S, 0.1, {}, R_DRUM, "core",
                     "Figs. 8a, 10, 11a, 12, 14a; Fig. 4d (J = 0.40)"),
    "rock_J040_W1": (0.40, 10_000, 0.102, 1.0, 5 * REV_S, 0.1, {}, R_DRUM, "core", "Figs. 8b, 11b, 12, 14b"),
    "rock_J040_W2": (0.40, 10_000, 0.102, 2.0, 5 * REV_S, 0.1, {}, R_DRUM, "core", "Figs. 8c, 11c, 12"),
    # ---- the flow at each fill level (003 Figs. 4, 7), 2 revolutions (3 for fill_J050_W0: Fig. 9 is at N = 3)
    "fill_J028_W0": (0.28, 10_000, 0.142, 0.0, 2 * REV_S, 0.05, {}, R_DRUM, "core", "Fig. 4b, Fig. 7 (slumping)"),
    "fill_J028_W2": (0.28, 10_000, 0.142, 2.0, 2 * REV_S, 0.05, {}, R_DRUM, "core", "Table 1 (J = 0.28, Omega = 2)"),
    "fill_J036_W0": (0.36, 10_000, 0.119, 0.0, 2 * REV_S, 0.05, {}, R_DRUM, "core", "Fig. 4c"),
    "fill_J036_W2": (0.36, 10_000, 0.119, 2.0, 2 * REV_S, 0.05, {}, R_DRUM, "core", "Table 1 (J = 0.36, Omega = 2)"),
    "fill_J050_W0": (0.50, 25_000, 0.200, 0.0, 3 * REV_S, 0.05, {}, R_DRUM, "core",
                     "Table 1 J = 0.50 (25,000 particles, 53 d); Fig. 9 (N = 3); Fig. 4e"),
    "fill_J050_W2": (0.50, 25_000, 0.200, 2.0, 2 * REV_S, 0.05, {}, R_DRUM, "core", "Table 1 (J = 0.50, Omega = 2); Fig. 6"),
    # ---- extras (run_all.sh --extra): other 003 runs the comparison can use
    "x_fill_J050N10k_W0": (0.50, 10_000, 0.080, 0.0, 2 * REV_S, 0.05, {}, R_DRUM, "extra", "Fig. 4e as 003 ran it (10,000 particles, 80 mm)"),
    "x_fill_J066_W0": (0.66, 10_000, 0.062, 0.0, 2 * REV_S, 0.05, {}, R_DRUM, "extra", "Fig. 4f (J = 0.66, stagnant core)"),
    "x_rock_J040_W1p8": (0.40, 10_000, 0.102, 1.8, 5 * REV_S, 0.1, {}, R_DRUM, "extra", "Table 1 (Omega = 1.8)"),
    "x_fig10_D106_W0": (None, 10_000, 0.140, 0.0, 4 * REV_S, 0.1, {}, 0.053, "extra",
                        "Fig. 10 (the one 106 mm simulation; 106 x 140 mm vessel of the experiment)"),
    "x_fill_J050_muw04_W0": (0.50, 25_000, 0.200, 0.0, 2 * REV_S, 0.05, {"wall_friction": 0.4}, R_DRUM, "extra",
                             "Table 2 mu_w = 0.4 (003 does not say which run)"),
}


def fill_of(n: int, length_m: float, radius_m: float, phi: float = 0.556) -> float:
    """The bulk fill J of n spheres of 003 in a drum, at the packing 003's lengths imply (0.556)."""
    return n * math.pi / 6 * D_P**3 / (phi * math.pi * radius_m**2 * length_m)


def case_dict(name: str) -> dict:
    J, n, length, omega_rock, duration, snap, material_extra, radius, _, purpose = CASES[name]
    if J is None:
        J = round(fill_of(n, length, radius), 3)
    rocking = omega_rock > 0
    return {
        "drum": {"radius_m": radius, "length_m": length, "end_walls": "rotating"},
        "material": {
            "name": "glass_3.78mm",       # 003 Table 2: d = 3.78 mm, rho_p = 2500, e = 0.85, mu_p 0.4, mu_w 1.0
            "particle_diameter_m": D_P,
            "particle_density_kg_m3": 2500.0,
            "restitution_coefficient": 0.85,
            "sliding_friction": 0.4,
            "wall_friction": material_extra.get("wall_friction", 1.0),
            "rolling_friction": 0.0,
            "packing_fraction": 0.556,    # implied by 003's lengths (used for nothing: particle_count is given)
        },
        "operation": {"speed_rpm": 15.0, "fill": J},
        "model": {
            "kind": "dem",
            "dem": {
                "normal_law": "linear",
                "latching_spring": True,                  # Walton & Braun 1986, K2 = K1 / e^2
                "normal_force_coefficient_k1": 2000.0,    # Table 2, k = K1 m g / d = 367 N/m
                "tangential_law": "linear_history",
                "tangential_normal_stiffness_ratio": 0.7,  # Table 2 K0/K1
                "rolling_law": "none",
                "particle_count": n,
                "tagging": "front_to_back",               # analyse.py re-tags from positions
                "rocking_amplitude_deg": -10.0 if rocking else 0.0,
                "rocking_cycles_per_revolution": omega_rock,
                "duration_s": duration,
                "snapshot_interval_s": snap,
                "checkpoint_interval_s": 1.0,
                "threads": 1,
                "progress": False,
            },
        },
        "output": {"directory": f"{OUT_DIR}/{name}"},
    }


def header(name: str) -> str:
    J, n, length, omega_rock, duration, snap, _, radius, group, purpose = CASES[name]
    return (f"# 003 DEM study, case {name} ({group}): {purpose}.\n"
            f"# {n} spheres of 3.78 mm, drum D = {2000 * radius:.0f} mm x L = {1000 * length:.0f} mm, 15 rpm, "
            f"Omega = {omega_rock:g}, {duration / REV_S:g} revolutions.\n"
            f"# Written by validation/dem_003/make_cases.py; run: drumflow run validation/dem_003/cases/{name}.toml\n")


def main() -> None:
    CASES_DIR.mkdir(exist_ok=True)
    for name in CASES:
        (CASES_DIR / f"{name}.toml").write_text(header(name) + tomli_w.dumps(case_dict(name)), encoding="utf-8")
    print(f"wrote {len(CASES)} cases to {CASES_DIR}")


if __name__ == "__main__":
    main()
