"""The cases of the drumflow-vs-LIGGGHTS comparison, in one table: every parameter of a case is
here once, and both inputs are made from it -- the drumflow case file (``cases/<name>.toml``,
written by ``python cases.py``) and the ``-var`` values of the one LIGGGHTS input
(``in.drum_compare``, see :func:`liggghts_vars`).

    python validation/dem_liggghts/cases.py      # (re)writes cases/*.toml
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
CASE_DIR = HERE / "cases"

# ---- shared by every case
RADIUS_M = 0.075
DIAMETER_M = 0.002
DENSITY_KG_M3 = 2363.0
POISSON = 0.3
RESTITUTION = 0.9          # particle-particle and particle-wall
FRICTION_PP = 0.5
ROLLING_FRICTION = 0.1     # CDT, particle-particle and particle-wall
SKIN_M = 1e-3
GRAVITY_M_S2 = 9.81

#: drumflow's longest settling (it stops earlier once the charge is quiet)
DRUMFLOW_SETTLE_MAX_S = 1.0

SLICE_L_M = 0.010
DRUM30_L_M = 0.030
SLICE_N = 6594             # a third of the 30 mm drum's 19,782 (benchmarks/liggghts_glass20k)
DRUM30_N = 19782


@dataclass(frozen=True)
class Plan:
    """The run plan: settle at rest, then turn for ``turn_s``; the frames every ``frame_s`` over
    the last ``window_s`` are measured (t = turn_s - window_s ... turn_s, time 0 = drum starts)."""

    settle_s: float = 0.3
    turn_s: float = 2.0
    window_s: float = 1.0
    frame_s: float = 0.05

    @property
    def window_start_s(self) -> float:
        return self.turn_s - self.window_s


FULL = Plan()


@dataclass(frozen=True)
class Case:
    name: str
    geometry: str          # "slice" (10 mm, periodic along the axis) or "drum30" (30 mm, rotating end walls)
    youngs_modulus_pa: float
    time_step_s: float
    rpm: float
    wall_friction: float
    note: str

    @property
    def length_m(self) -> float:
        return SLICE_L_M if self.geometry == "slice" else DRUM30_L_M

    @property
    def n_particles(self) -> int:
        return SLICE_N if self.geometry == "slice" else DRUM30_N

    @property
    def end_walls(self) -> str:
        return "periodic" if self.geometry == "slice" else "rotating"

    @property
    def mesh_name(self) -> str:
        return "mantle_slice.stl" if self.geometry == "slice" else "drum30.stl"


CASES: dict[str, Case] = {c.name: c for c in (
    Case("slice_10rpm_E5e6", "slice", 5e6, 2e-5, 10.0, 0.6, "the reference slice"),
    Case("slice_20rpm_E5e6", "slice", 5e6, 2e-5, 20.0, 0.6, "twice the speed"),
    Case("slice_10rpm_E5e7", "slice", 5e7, 8e-6, 10.0, 0.6, "ten times stiffer"),
    Case("slice_20rpm_E5e7", "slice", 5e7, 8e-6, 20.0, 0.6, "stiffer, twice the speed"),
    Case("drum30_10rpm_E5e6", "drum30", 5e6, 2e-5, 10.0, 0.6, "the whole 30 mm drum, end walls turning with it"),
    Case("slice_20rpm_wall0.15", "slice", 5e6, 2e-5, 20.0, 0.15, "smooth wall: the bed should slip"),
    Case("slice_20rpm_wall1.0", "slice", 5e6, 2e-5, 20.0, 1.0, "rough wall: the bed should roll"),
)}


def out_dir(case: Case, out_root: Path | None = None) -> Path:
    return Path(out_root if out_root is not None else HERE / "out") / case.name


def toml_path(case: Case) -> Path:
    return CASE_DIR / f"{case.name}.toml"


def drumflow_toml(case: Case, plan: Plan = FULL, output_directory: str | None = None) -> str:
    """The drumflow case file of ``case`` under ``plan``."""
    out = output_directory or f"validation/dem_liggghts/out/{case.name}/drumflow"
    return f"""\
# drumflow-vs-LIGGGHTS comparison, case {case.name} ({case.note}); written by
# validation/dem_liggghts/cases.py from the same table as the LIGGGHTS run (in.drum_compare).
# Run it (and LIGGGHTS, and the measurements) with: python validation/dem_liggghts/run_case.py {case.name}
[drum]
radius_m = {RADIUS_M!r}
length_m = {case.length_m!r}
end_walls = "{case.end_walls}"

[material]
name = "glass"
particle_diameter_m = {DIAMETER_M!r}
particle_density_kg_m3 = {DENSITY_KG_M3!r}
youngs_modulus_pa = {case.youngs_modulus_pa:.3g}
poisson_ratio = {POISSON!r}
restitution_coefficient = {RESTITUTION!r}
sliding_friction = {FRICTION_PP!r}
wall_friction = {case.wall_friction!r}
rolling_friction = {ROLLING_FRICTION!r}

[operation]
speed_rpm = {case.rpm!r}
gravity_m_s2 = {GRAVITY_M_S2!r}

[model]
kind = "dem"

[model.dem]
normal_law = "hertz"
tangential_law = "mindlin"
rolling_law = "cdt"
damping = "restitution"
wall_restitution = {RESTITUTION!r}
wall_rolling_friction = {ROLLING_FRICTION!r}
particle_count = {case.n_particles}
time_step_s = {case.time_step_s:.3g}
neighbour_skin_m = {SKIN_M!r}
# settling: the drum at rest until the charge is quiet, at most settle_max_time_s (drumflow
# deposits a loose gas whose speeds are capped while it settles, so it needs longer than LIGGGHTS's
# fixed {plan.settle_s!r} s; both start turning from rest)
settle_max_time_s = {DRUMFLOW_SETTLE_MAX_S!r}
duration_s = {plan.turn_s!r}
snapshot_interval_s = {plan.frame_s!r}
checkpoint_interval_s = 0.5
tagging = "none"
threads = 1
progress = false

[output]
directory = "{out}"
"""


def liggghts_vars(case: Case, mesh_dir: Path, dump_path: Path, plan: Plan = FULL) -> dict[str, str]:
    """The ``-var`` values of ``in.drum_compare`` for ``case`` under ``plan``."""
    L = case.length_m
    if case.geometry == "slice":
        zbc, zlo, zhi, ilo, ihi = "p", 0.0, L, 0.0, L  # periodic box = the slice
    else:
        zbc, zlo, zhi, ilo, ihi = "f", -0.002, L + 0.002, 0.0002, L - 0.0002  # clear of the end discs
    v = dict(N=case.n_particles, E=f"{case.youngs_modulus_pa:.3g}", dt=f"{case.time_step_s:.3g}", rpm=case.rpm,
             muw=case.wall_friction, mesh=Path(mesh_dir) / case.mesh_name, zbc=zbc, zlo=zlo, zhi=zhi, ilo=ilo,
             ihi=ihi, tsettle=plan.settle_s, tspin=plan.window_start_s, twindow=plan.window_s,
             tframe=plan.frame_s, dump=dump_path)
    return {k: str(x) for k, x in v.items()}


def write_tomls() -> list[Path]:
    CASE_DIR.mkdir(exist_ok=True)
    paths = []
    for c in CASES.values():
        p = toml_path(c)
        p.write_text(drumflow_toml(c))
        paths.append(p)
    return paths


if __name__ == "__main__":
    for p in write_tomls():
        print(f"wrote {p.relative_to(REPO)}")
