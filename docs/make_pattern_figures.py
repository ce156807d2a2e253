"""Regenerate the five three-zone flow patterns of seed 000 (Figs. 4a-8a) with drumflow.

    python docs/make_pattern_figures.py

Writes docs/figures/pattern_<n>_psi<psi>_kappa<kappa>.png, prints a table of zone mass fractions,
layer thickness and mean layer velocity, and writes that table into docs/models/analytic-pattern.md
between the markers ``<!-- pattern-table:start -->`` and ``<!-- pattern-table:end -->``.

000 gives psi_omega, kappa, d/2R and phi = 33 deg for its five patterns but no drum radius, no
material density and none of the photographed inputs (alpha_l, R03, h, alpha3). This script takes
R = 0.2 m and a bulk density of 1500 kg/m^3 (the geometry does not depend on it: only p/gamma enters
eqs 8-9), and estimates everything else: the surface angle and mid-layer depth with
drumflow.models.analytic.pattern.heuristic_surface_estimate, the lifting angle with
estimate_lifting_angle and three sections with estimate_inputs. All five figures share one velocity
scale (000 section 5).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from drumflow.models.analytic.pattern import three_zone_pattern
from drumflow.report.pattern_figure import draw_pattern

HERE = Path(__file__).resolve().parent
FIGURES = HERE / "figures"
MODELS_DOC = HERE / "models" / "analytic-pattern.md"

RADIUS_M = 0.2
BULK_DENSITY_KG_M3 = 1500.0
PHI_DEG = 33.0
G = 9.81
#: (psi_omega, kappa, d/2R) of 000 Figs. 4-8
SEED_000_CASES = [(0.1, 0.25, 0.0024), (0.4, 0.3, 0.01), (0.75, 0.35, 0.026), (0.9, 0.4, 0.022), (1.05, 0.45, 0.0024)]


def pattern_for(psi: float, kappa: float, d_over_2r: float):
    omega = psi * math.sqrt(G / RADIUS_M)
    return three_zone_pattern(
        RADIUS_M,
        kappa,
        BULK_DENSITY_KG_M3 * G,
        math.radians(PHI_DEG),
        omega,
        g=G,
        particle_diameter_m=d_over_2r * 2.0 * RADIUS_M,
    )


def layer_length(p) -> float:
    c, d = p.points_xy["C"], p.points_xy["D"]
    return math.hypot(*(c - d))


def fall_height(p) -> float:
    return float(p.points_xy["A"][1] - p.points_xy["C"][1])


def table(patterns, cases) -> str:
    rows = [
        "| # | ψω | κ | d/2R | αl (est.) | surface (est.) | I quasi-solid | II non-free fall | III sliding layer "
        "| h mid (m) | V_x3a upper (m/s) | V_x3a mid (m/s) | V_x3a mean (m/s) | layer CD (m) | fall A→C (m) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for n, (p, (psi, kappa, dr)) in enumerate(zip(patterns, cases), start=1):
        f = p.zone_mass_fractions
        secs = p.sections
        mid = secs[len(secs) // 2]
        vmean = sum(s.mean_velocity_m_s for s in secs) / len(secs)
        rows.append(
            f"| {n} | {psi:g} | {kappa:g} | {dr:g} | {math.degrees(p.alpha_l_rad):.1f}° | "
            f"{math.degrees(p.surface_angle_rad):.1f}° | {f['quasi_solid']:.3f} | {f['free_fall']:.3f} | "
            f"{f['sliding_layer']:.3f} | {mid.section.thickness_m:.4f} | {secs[0].mean_velocity_m_s:.3f} | "
            f"{mid.mean_velocity_m_s:.3f} | {vmean:.3f} | {layer_length(p):.3f} | {fall_height(p):.3f} |"
        )
    return "\n".join(rows)


def main() -> int:
    FIGURES.mkdir(parents=True, exist_ok=True)
    patterns = [pattern_for(*case) for case in SEED_000_CASES]
    # one velocity scale for all five (000 section 5): the largest velocity of any profile is 0.35 R
    vmax = max(max(p.omega_rad_s * RADIUS_M, *(abs(v) for s in p.sections for v in s.velocity_m_s)) for p in patterns)
    scale = 0.35 * RADIUS_M / vmax
    for n, (p, (psi, kappa, dr)) in enumerate(zip(patterns, SEED_000_CASES), start=1):
        out = FIGURES / f"pattern_{n}_psi{psi:g}_kappa{kappa:g}.png"
        title = f"000 Fig. {n + 3}a by drumflow: ψω = {psi:g}, κ = {kappa:g}, d/2R = {dr:g}, R = {RADIUS_M:g} m"
        draw_pattern(p, out, title=title, velocity_scale_m_per_m_s=scale)
        print(f"wrote {out.relative_to(HERE.parent)}")
    text = table(patterns, SEED_000_CASES)
    print()
    print(text)

    # the d/2R trend of section 6 at fixed speed and fill (case 3 with the particle size of case 1)
    coarse = pattern_for(0.75, 0.35, 0.026)
    fine = pattern_for(0.75, 0.35, 0.0024)
    cmp_rows = [
        "| d/2R | h mid (m) | V_x3a mid (m/s) |",
        "|---|---|---|",
    ]
    for label, p in (("0.026", coarse), ("0.0024", fine)):
        mid = p.sections[len(p.sections) // 2]
        cmp_rows.append(f"| {label} | {mid.section.thickness_m:.4f} | {mid.mean_velocity_m_s:.3f} |")
    cmp_text = "\n".join(cmp_rows)
    print()
    print("ψω = 0.75, κ = 0.35 with two particle sizes:")
    print(cmp_text)

    if MODELS_DOC.exists():
        doc = MODELS_DOC.read_text()
        start, end = "<!-- pattern-table:start -->", "<!-- pattern-table:end -->"
        if start in doc and end in doc:
            head, rest = doc.split(start, 1)
            _old, tail = rest.split(end, 1)
            block = f"{start}\n{text}\n\nψω = 0.75, κ = 0.35 with two particle sizes:\n\n{cmp_text}\n{end}"
            tmp = MODELS_DOC.with_suffix(".tmp.md")
            tmp.write_text(head + block + tail)
            tmp.replace(MODELS_DOC)
            print(f"\nupdated the table in {MODELS_DOC.relative_to(HERE.parent)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
