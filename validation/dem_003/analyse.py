"""Analyse the finished 003 runs (validation/dem_003/out/<case>) and write out/table.md.

    python validation/dem_003/analyse.py                 # every finished run under validation/dem_003/out
    python validation/dem_003/analyse.py --out DIR       # another result root (the smoke test)

What it computes (README.md gives the equations and the agreement rules):

(a) front-to-back re-tagging (003 Fig. 3a; tagged at t = 0.5 s as 003 does): the axial profile of the
    fraction of "red" particles (z > L/2 at the tagging time) after N = 1..5 revolutions (003 Figs.
    11-12), the erf solution of 1D diffusion from a step fitted to each profile (maximum likelihood
    over every particle's colour), and from the widths an axial dispersion coefficient D;
(b) rho_L(z) (003 Fig. 8) over one rocking cycle, with the end values, the phase of their extremes and
    the deviation left when the drum is horizontal again;
(c) side-by-side re-tagging (003 Fig. 3b; tagged at t = 0): end views of the middle slice at
    N = 2, 3, 4 (003 Fig. 10), the slice at 30 mm at N = 2 (003 Fig. 14) with striation counts, and
    the free-surface layer at N = 3 (003 Fig. 9);
(d) the flow at each fill level (003 Figs. 4, 7): drumflow.measure's regime, angle, flowing-layer
    depth on the last revolutions, plus the fraction of the bed in solid-body rotation and the
    fraction that never enters the flowing layer (a stagnant core).

Writes out/table.md (003's statement, drumflow's number or figure, agree or not), out/analysis.json
(every number) and out/figures/*.png. Runs without metrics.json (unfinished) are skipped.
Options: --revolution-s overrides the time of one revolution used to place N = 1..5 (the smoke
test's 0.3 s runs only; the rocking period always comes from the case).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tomllib
from pathlib import Path

import numpy as np
from scipy.optimize import minimize, minimize_scalar
from scipy.special import erf

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent

TAG_REV = 0.125            # 003: front-to-back tags at t = 0.5 s = 1/8 revolution at 15 rpm
N_PROFILES = (1, 2, 3, 4, 5)   # 003 Fig. 11: N = 0 to 5 revolutions
N_VIEWS = (2, 3, 4)            # 003 Fig. 10
FIG14_Z_M = 0.030              # 003 Fig. 14: "cross-sectional slice at x = 30 mm"
MOVING_FRACTION_OF_WALL_SPEED = 0.25   # |v - omega x r| above this x omega R: in the flowing layer
CORE_PRESENT = 0.01            # a stagnant core: at least 1 % of the particles never flow in the window
FLOW_WINDOW_REV = 1.5          # (d): the last 1.5 revolutions, not before t = 1 s


# ---------------------------------------------------------------------------------------- a run
class Run:
    """A finished result folder: its resolved case, metrics, log and particle snapshots."""

    def __init__(self, folder: Path, revolution_s: float | None = None):
        self.folder = folder
        self.name = folder.name
        self.case = tomllib.loads((folder / "case.toml").read_text())
        self.metrics = json.loads((folder / "metrics.json").read_text())
        self.log = (folder / "log.txt").read_text() if (folder / "log.txt").is_file() else ""
        dem = self.case["model"]["dem"]
        self.R = float(self.case["drum"]["radius_m"])
        self.L = float(self.case["drum"]["length_m"])
        self.d = float(self.case["material"]["particle_diameter_m"])
        self.omega = float(self.case["operation"]["speed_rpm"]) * 2 * math.pi / 60
        self.rev_phys = 2 * math.pi / self.omega
        self.rev = revolution_s or self.rev_phys
        self.Omega = float(dem.get("rocking_cycles_per_revolution", 0.0))
        self.beta_deg = float(dem.get("rocking_amplitude_deg", 0.0))
        self.rocking = self.Omega > 0 and self.beta_deg != 0
        self.rock_period = self.rev_phys / self.Omega if self.rocking else None
        self.J = float(self.case["operation"]["fill"])
        self.mu_w = float(self.case["material"]["wall_friction"])
        self.paths = sorted((folder / "particles").glob("snapshot_*.npz"))
        self.times = np.array([float(np.load(p)["time"]) for p in self.paths])
        self.n = int(dem.get("particle_count") or 0)
        self._cache: dict[int, dict] = {}
        first = self.snap(0)
        self.ids = first["ids"]
        self.n = len(self.ids)

    @property
    def t_end(self) -> float:
        return float(self.times[-1])

    def index_at(self, t: float) -> int | None:
        """The snapshot nearest to t, or None when none lies within half a snapshot interval."""
        k = int(np.argmin(np.abs(self.times - t)))
        dt = float(np.median(np.diff(self.times))) if len(self.times) > 1 else 0.0
        return k if abs(self.times[k] - t) <= 0.51 * dt + 1e-9 else None

    def snap(self, k: int, keys=("position", "velocity", "ids")) -> dict:
        if k not in self._cache:
            with np.load(self.paths[k]) as z:
                s = {key: z[key] for key in keys}
                s["time"] = float(z["time"])
            if "ids" in s and hasattr(self, "ids") and not np.array_equal(s["ids"], self.ids):
                raise ValueError(f"{self.name}: snapshot {k} holds other particles than snapshot 0")
            if len(self._cache) > 64:
                self._cache.pop(next(iter(self._cache)))
            self._cache[k] = s
        return self._cache[k]

    def beta(self, t):
        """003 rocking angle [deg] at t (drumflow's law, src/drumflow/models/dem/walls/motion.py)."""
        if not self.rocking:
            return np.zeros_like(np.asarray(t, float))
        f = 1.0 / self.rock_period
        return 0.5 * self.beta_deg * (1 - np.cos(2 * np.pi * f * np.asarray(t, float)))

    def throughput(self) -> dict:
        m = re.search(r"dem: (\d+) steps x (\d+) particles in ([0-9.e+]+) s = ([0-9.e+]+) particle-steps/s", self.log)
        out = {"wall_time_s": self.metrics.get("wall_time_s")}
        if m:
            out.update(steps=int(m.group(1)), particles=int(m.group(2)), stepping_wall_s=float(m.group(3)),
                       particle_steps_per_s=float(m.group(4)))
        return out


def fmt(x, spec=".3g", none="n/a"):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return none
    return format(x, spec)


# ---------------------------------------------------------------------- (a) front-to-back mixing
def erf_profile(z, z0, w):
    """Fraction red at z: the step at z0 spread by 1D diffusion, 1/2 (1 + erf((z - z0) / w)),
    w = 2 sqrt(D tau)."""
    return 0.5 * (1.0 + erf((z - z0) / w))


def fit_erf(z, red, z0_guess, w_guess):
    """Maximum-likelihood (z0, w) of erf_profile for the particles' axial positions z and colours."""
    y = red.astype(float)

    def nll(p):
        q = np.clip(erf_profile(z, p[0], math.exp(p[1])), 1e-9, 1 - 1e-9)
        return -float(np.sum(y * np.log(q) + (1 - y) * np.log(1 - q)))

    best = None
    for w0 in (0.3 * w_guess, w_guess, 3 * w_guess):
        r = minimize(nll, [z0_guess, math.log(w0)], method="Nelder-Mead",
                     options={"xatol": 1e-7, "fatol": 1e-6, "maxiter": 2000})
        if best is None or r.fun < best.fun:
            best = r
    return float(best.x[0]), float(math.exp(best.x[1]))


def series_profile(z, L, D_tau, nterms=200):
    """The same step at L/2 in a closed drum (no flux through the end walls): the cosine series
    1/2 + sum_n a_n cos(n pi z / L) exp(-n^2 pi^2 D tau / L^2), a_n = -2 sin(n pi / 2) / (n pi)."""
    n = np.arange(1, nterms + 1)
    a = -2.0 * np.sin(n * np.pi / 2) / (n * np.pi)
    return 0.5 + np.cos(np.outer(z, n) * np.pi / L) @ (a * np.exp(-(n * np.pi / L) ** 2 * D_tau))


def front_to_back(run: Run) -> dict | None:
    k_tag = run.index_at(TAG_REV * run.rev)
    if k_tag is None:
        return None
    s_tag = run.snap(k_tag)
    red = s_tag["position"][:, 2] > 0.5 * run.L
    t_tag = s_tag["time"]
    nb = max(2, 2 * int(round(run.L / (2 * run.d))))       # bins of about d, L/2 on an edge
    edges = np.linspace(0.0, run.L, nb + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    P = float(red.mean())
    out = {"t_tag_s": t_tag, "bins": nb, "bin_m": run.L / nb, "z_from_interface_m": (centres - 0.5 * run.L).tolist(),
           "N": [], "t_s": [], "fraction_red": [], "counts": [], "z0_m": [], "w_m": [], "D_N_m2_s": [],
           "M_axial": [], "var_dz_m2": []}
    z_tag = s_tag["position"][:, 2]
    for N in (0,) + N_PROFILES:
        k = k_tag if N == 0 else run.index_at(N * run.rev)
        if k is None:
            continue
        s = run.snap(k)
        z = s["position"][:, 2]
        cnt = np.histogram(z, edges)[0]
        cr = np.histogram(z[red], edges)[0]
        frac = np.where(cnt > 0, cr / np.maximum(cnt, 1), np.nan)
        ok = cnt > 0
        s2 = float(np.sum(cnt[ok] * (frac[ok] - P) ** 2) / cnt[ok].sum())
        out["N"].append(N)
        out["t_s"].append(s["time"])
        out["fraction_red"].append(frac.tolist())
        out["counts"].append(cnt.tolist())
        out["M_axial"].append(1.0 - s2 / (P * (1 - P)))
        out["var_dz_m2"].append(float(np.var(z - z_tag)))
        if N == 0:
            out["z0_m"].append(0.5 * run.L)
            out["w_m"].append(0.0)
            out["D_N_m2_s"].append(None)
            continue
        z0, w = fit_erf(z, red, 0.5 * run.L, run.d)
        tau = s["time"] - t_tag
        out["z0_m"].append(z0)
        out["w_m"].append(w)
        out["D_N_m2_s"].append(w * w / (4 * tau))
    Ns = [n for n in out["N"] if n > 0]
    if len(Ns) >= 2:
        tau = np.array(out["t_s"][1:]) - t_tag
        w2 = np.array(out["w_m"][1:]) ** 2 / 4
        slope, icept = np.polyfit(tau, w2, 1)
        out["D_fit_m2_s"] = float(slope)
        out["D_fit_intercept_m2"] = float(icept)
        out["D_origin_m2_s"] = float(np.sum(tau * w2) / np.sum(tau * tau))
        v = np.array(out["var_dz_m2"][1:])
        out["D_msd_m2_s"] = float(0.5 * np.polyfit(tau, v, 1)[0])
        # closed-drum cosine series, one D for all N jointly (maximum likelihood, no shift of z0)
        zs = [run.snap(run.index_at(n * run.rev))["position"][:, 2] for n in Ns]
        taus = tau

        def nll(logD):
            D = math.exp(logD)
            tot = 0.0
            for zz, tt in zip(zs, taus):
                q = np.clip(series_profile(zz, run.L, D * tt), 1e-9, 1 - 1e-9)
                tot -= float(np.sum(red * np.log(q) + (~red) * np.log(1 - q)))
            return tot

        r = minimize_scalar(nll, bounds=(math.log(1e-10), math.log(1e-2)), method="bounded")
        out["D_series_m2_s"] = float(math.exp(r.x))
    elif len(Ns) == 1:
        out["D_fit_m2_s"] = out["D_N_m2_s"][-1]
    return out


# ---------------------------------------------------------------------- (b) linear density
def rho_l(run: Run, k: int, nb: int):
    z = run.snap(k)["position"][:, 2]
    cnt = np.histogram(z, np.linspace(0, run.L, nb + 1))[0].astype(float)
    return cnt / cnt.mean()


def linear_density(run: Run, base: dict | None = None) -> dict:
    """rho_L in bins of about 2 d; for a rocking run the stats of its last whole rocking cycle, the end
    values measured against ``base`` (the Omega = 0 run's mean end values after 1 s: the end bins read
    low at rest because the wall orders the first layer) or against 1 without one."""
    nb = max(4, int(round(run.L / (2 * run.d))))       # drumflow's bins of about 2 d
    stride = max(1, len(run.times) // 400)
    ks = list(range(0, len(run.times), stride))
    rho = np.array([rho_l(run, k, nb) for k in ks])
    t = run.times[ks]
    delta = rho[:, -1] - rho[:, 0]                     # z = L end minus z = 0 end
    out = {"bins": nb, "z_m": ((np.arange(nb) + 0.5) * run.L / nb).tolist(), "t_s": t.tolist(),
           "rho_first": rho[:, 0].tolist(), "rho_last": rho[:, -1].tolist(), "delta": delta.tolist(),
           "max_dev_all": float(np.max(np.abs(rho - 1)))}
    w8a = t <= min(5.5, run.t_end) + 1e-9
    out["max_dev_0_to_5p5s"] = float(np.max(np.abs(rho[w8a] - 1)))
    late = t >= 1.0
    if not late.any():
        late = np.ones(len(t), bool)
    out["delta_mean_after_1s"] = float(delta[late].mean())
    out["delta_std_after_1s"] = float(delta[late].std())
    out["first_mean_after_1s"] = float(rho[late, 0].mean())
    out["last_mean_after_1s"] = float(rho[late, -1].mean())
    bf = base["first_mean_after_1s"] if base else 1.0
    bl = base["last_mean_after_1s"] if base else 1.0
    bd = base["delta_mean_after_1s"] if base else 0.0
    out["baseline"] = {"first": bf, "last": bl, "delta": bd, "delta_std": base["delta_std_after_1s"] if base else None,
                       "from": base.get("name") if base else None}
    if run.rocking:
        T = run.rock_period
        kc = int(math.floor(run.t_end / T + 1e-6))
        if kc >= 1:
            ta, tb = (kc - 1) * T, kc * T
            sel = (t >= ta - 1e-6) & (t <= tb + 1e-6)
            tc, dc = t[sel], delta[sel]
            j = int(np.argmax(np.abs(dc - bd)))
            jf, jl = int(np.argmin(rho[sel, 0])), int(np.argmax(rho[sel, -1]))
            out["cycle"] = {
                "t_start_s": ta, "t_end_s": tb, "period_s": T,
                "delta_at_tau0": float(dc[0]), "delta_at_tau1": float(dc[-1]),
                "delta_max_abs": float(abs(dc[j])), "delta_at_max": float(dc[j]), "tau_of_max": float((tc[j] - ta) / T),
                "rho_first_min": float(rho[sel, 0][jf]), "tau_first_min": float((tc[jf] - ta) / T),
                "rho_last_max": float(rho[sel, -1][jl]), "tau_last_max": float((tc[jl] - ta) / T),
                "rho_first_at_max_tilt": float(rho[sel, 0][j]), "rho_last_at_max_tilt": float(rho[sel, -1][j]),
                "change_first_at_max": float(rho[sel, 0][j] - bf), "change_last_at_max": float(rho[sel, -1][j] - bl),
                "max_dev_at_tau1": float(np.max(np.abs(rho[sel][-1] - 1))),
            }
            taus = np.linspace(0, 1, 9)
            out["cycle"]["profiles"] = {f"{tau:.3f}": rho_l(run, run.index_at(ta + tau * T), nb).tolist()
                                        for tau in taus if run.index_at(ta + tau * T) is not None}
    return out


# ---------------------------------------------------------------------- (c) side-by-side views
def side_by_side_colour(run: Run) -> np.ndarray:
    """'red' = the particles on the x < 0 side at t = 0: seen from -z (as drawn here) the drum turns
    clockwise and they are on the right, as in 003 Fig. 10 (red right, blue left, clockwise)."""
    return run.snap(0)["position"][:, 0] < 0


def striation_stats(run: Run, pos, red, z_m):
    from drumflow.measure.mixing import striations

    c = pos - np.array([0.0, 0.0, 0.5 * run.L])
    st = striations(c, red, run.R, run.d, z0_m=z_m - 0.5 * run.L, slab_half_m=run.d)
    st["slab_particles"] = int(np.sum(np.abs(pos[:, 2] - z_m) <= run.d))
    return st


def side_by_side(run: Run) -> dict:
    red = side_by_side_colour(run)
    out = {"mid": {}, "fig14": None}
    for N in N_VIEWS:
        k = run.index_at(N * run.rev)
        if k is None:
            continue
        pos = run.snap(k)["position"]
        out["mid"][N] = striation_stats(run, pos, red, 0.5 * run.L)
    k = run.index_at(2 * run.rev)
    if k is not None and run.L > FIG14_Z_M + run.d:
        pos = run.snap(k)["position"]
        out["fig14"] = striation_stats(run, pos, red, FIG14_Z_M)
        nb = max(4, int(round(run.L / (2 * run.d))))
        out["fig14"]["rho_L_at_slice"] = float(rho_l(run, k, nb)[min(nb - 1, int(FIG14_Z_M / (run.L / nb)))])
    return out


def draw_slice(ax, run: Run, pos, red, z_m, title):
    sel = np.abs(pos[:, 2] - z_m) <= run.d
    x, y = -pos[sel, 0], pos[sel, 1]           # seen from -z: the drum turns clockwise
    s = (72 * 0.9 * run.d / (2.1 * run.R) * 2.0) ** 2
    ax.scatter(x[~red[sel]], y[~red[sel]], s=s, c="tab:blue", lw=0)
    ax.scatter(x[red[sel]], y[red[sel]], s=s, c="tab:red", lw=0)
    t = np.linspace(0, 2 * np.pi, 200)
    ax.plot(run.R * np.cos(t), run.R * np.sin(t), "k", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlim(-1.05 * run.R, 1.05 * run.R)
    ax.set_ylim(-1.05 * run.R, 1.05 * run.R)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=8)


def surface_layer_view(ax, run: Run, k: int, red):
    """003 Fig. 9: the particles of the free-surface layer seen from above the surface (s along the
    fitted surface line, uphill to the right; z along the axis)."""
    pos = run.snap(k)["position"]
    th = math.radians(run.metrics.get("angle_of_repose_deg", 25.0))
    sign = 1.0 if run.metrics.get("surface_rises_towards", "+x") == "+x" else -1.0
    u = np.array([sign * math.cos(th), math.sin(th)])
    nrm = np.array([-sign * math.sin(th), math.cos(th)])
    s, h = pos[:, :2] @ u, pos[:, :2] @ nrm
    b = 1.5 * run.d
    key = np.floor(s / b).astype(int) * 100000 + np.floor(pos[:, 2] / b).astype(int)
    top = np.full(len(s), -np.inf)
    uniq, inv = np.unique(key, return_inverse=True)
    hmax = np.full(len(uniq), -np.inf)
    np.maximum.at(hmax, inv, h)
    top = hmax[inv]
    sel = h >= top - run.d
    ax.scatter(pos[sel, 2] * 1e3, s[sel] * 1e3, s=4, c=np.where(red[sel], "tab:red", "tab:blue"), lw=0)
    ax.set_xlabel("z along the axis [mm]")
    ax.set_ylabel("s along the surface, uphill + [mm]")
    ax.set_aspect("equal")


# ---------------------------------------------------------------------- (d) the flow at a fill level
def flow(run: Run) -> dict:
    from drumflow.core.frames import DrumGeometry, ParticleFrames, make_frame
    from drumflow.measure.measure import analyse_particles

    t1 = run.t_end
    t0 = max(1.0 if run.rev == run.rev_phys else 0.0, t1 - FLOW_WINDOW_REV * run.rev)
    ks = [k for k in range(len(run.times)) if run.times[k] >= t0 - 1e-9]
    if len(ks) < 3:
        return {}
    v_cut = MOVING_FRACTION_OF_WALL_SPEED * run.omega * run.R
    moving_any = np.zeros(run.n, bool)
    moving_count = np.zeros(run.n)
    vrel_sum = np.zeros(run.n)
    ke = []
    frames = []
    with np.load(run.paths[0]) as z0:
        radius = z0["radius"]
    for k in ks:
        s = run.snap(k)
        p, v = s["position"], s["velocity"]
        vsb = run.omega * np.column_stack([-p[:, 1], p[:, 0], np.zeros(len(p))])
        vr = np.linalg.norm(v - vsb, axis=1)
        mv = vr > v_cut
        moving_any |= mv
        moving_count += mv
        vrel_sum += vr
        ke.append(float(np.sum(v * v)))
        frames.append(make_frame(s["time"], s["ids"] + 1, p, v, radius, None))
    mid = np.abs(run.snap(ks[-1])["position"][:, 2] - 0.5 * run.L) <= 0.25 * run.L
    never = ~moving_any
    p_last = run.snap(ks[-1])["position"]
    out = {"window_s": [run.times[ks[0]], run.times[ks[-1]]], "frames": len(ks), "v_cut_m_s": v_cut,
           "solid_body_fraction": float(1 - moving_count.sum() / (len(ks) * run.n)),
           "core_fraction": float(never.mean()), "core_fraction_mid": float(never[mid].mean()),
           "core_count": int(never.sum()), "ke_cv": float(np.std(ke) / np.mean(ke))}
    if never.any():
        out["core_radius_median_m"] = float(np.median(np.hypot(p_last[never, 0], p_last[never, 1])))
    stride = max(1, len(frames) // 60)
    geom = DrumGeometry(radius_m=run.R, length_m=run.L, omega_rad_s=run.omega, axial_center_m=0.5 * run.L,
                        origin="case")
    try:
        meas = analyse_particles(ParticleFrames(tuple(frames[::stride]), source_kind="drumflow"), geom, tags=False)
        m = meas.metrics
        keep = ("regime", "regime_evidence", "angle_of_repose_deg", "angle_of_repose_frame_std_deg",
                "angle_of_repose_stderr_deg", "flowing_depth_m", "flowing_depth_centre_m", "flowing_layer_frame",
                "surface_s_index_deg", "surface_s_shaped", "surface_half_chord_m", "surface_rises_towards",
                "fill_measured", "omega_measured_rad_s", "surface_velocity_max_m_s", "solid_fraction_bulk",
                "slumping_lower_angle_deg", "slumping_upper_angle_deg", "slumping_period_s")
        out["measure"] = {k: m[k] for k in keep if k in m}
        if "flowing_depth_centre_m" in m and "surface_half_chord_m" in m:
            c = math.sqrt(max(run.R ** 2 - m["surface_half_chord_m"] ** 2, 0.0))
            below = m.get("fill_measured", run.J) > 0.5      # the axis lies below the free surface
            out["geometric_core_radius_m"] = (c - m["flowing_depth_centre_m"]) if below else -(c + m["flowing_depth_centre_m"])
    except Exception as exc:  # keep the trajectory measures; say why the field measures are absent
        out["measure_error"] = f"{type(exc).__name__}: {exc}"
    out["_vrel_mean"] = vrel_sum / len(ks)
    out["_never"] = never
    out["_pos"] = p_last
    return out


# ---------------------------------------------------------------------- figures
def fig_axial_profiles(runs_ftb, path):
    rs = [r for r in runs_ftb if r[1] is not None]
    if not rs:
        return None
    fig, axes = plt.subplots(1, len(rs) + 1, figsize=(3.6 * (len(rs) + 1), 3.4), squeeze=False)
    axes = axes[0]
    for ax, (run, a) in zip(axes, rs):
        zc = np.array(a["z_from_interface_m"]) * 1e3
        cm = plt.cm.viridis(np.linspace(0, 0.9, 6))
        zz = np.linspace(0, run.L, 300)
        for N, fr, z0, w in zip(a["N"], a["fraction_red"], a["z0_m"], a["w_m"]):
            ax.plot(zc, fr, "o", ms=2.5, color=cm[N])
            if N > 0:
                ax.plot((zz - 0.5 * run.L) * 1e3, erf_profile(zz, z0, w), "-", lw=1, color=cm[N], label=f"N = {N}")
            else:
                ax.step(zc, fr, where="mid", lw=0.8, color=cm[0], label="N = 0 (t = 0.5 s)")
        ax.set_title(f"{run.name}: Omega = {run.Omega:g}\nD = {fmt(a.get('D_fit_m2_s'))} m2/s", fontsize=8)
        ax.set_xlabel("distance from initial interface [mm]")
        ax.set_ylabel("fraction red")
        ax.legend(fontsize=6)
    ax = axes[-1]
    for run, a in rs:
        if 5 in a["N"]:
            j = a["N"].index(5)
            ax.plot(np.array(a["z_from_interface_m"]) * 1e3, a["fraction_red"][j], "o-", ms=2.5, label=f"Omega = {run.Omega:g}")
    ax.set_title("N = 5 (003 Fig. 12)", fontsize=8)
    ax.set_xlabel("distance from initial interface [mm]")
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path.name


def fig_linear_density(runs_rho, path):
    if not runs_rho:
        return None
    fig, axes = plt.subplots(2, len(runs_rho), figsize=(3.6 * len(runs_rho), 6.2), squeeze=False)
    for j, (run, b) in enumerate(runs_rho):
        ax = axes[0, j]
        z = np.array(b["z_m"]) * 1e3
        if run.rocking and "cycle" in b:
            cyc = b["cycle"]
            cm = plt.cm.plasma(np.linspace(0, 0.9, len(cyc["profiles"])))
            for c, (tau, prof) in zip(cm, cyc["profiles"].items()):
                ax.plot(z, prof, "o-", ms=2.5, lw=0.8, color=c, label=f"tau = {float(tau):.3g}")
            ax.set_title(f"{run.name}: cycle {cyc['t_start_s']:.3g}-{cyc['t_end_s']:.3g} s", fontsize=8)
        else:
            for tt in np.arange(0, min(5.5, run.t_end) + 1e-9, 0.5 if run.rev == run.rev_phys else run.t_end / 6):
                k = run.index_at(tt)
                if k is not None:
                    ax.plot(z, rho_l(run, k, b["bins"]), "o-", ms=2.5, lw=0.8, label=f"t = {run.times[k]:.2g} s")
            ax.set_title(f"{run.name}: Omega = 0, t = 0-5.5 s", fontsize=8)
        ax.axhline(1, color="k", lw=0.5)
        ax.set_xlabel("z [mm] (beta < 0 lowers z = L)")
        ax.set_ylabel("rho_L")
        ax.legend(fontsize=5, ncol=2)
        ax = axes[1, j]
        t = np.array(b["t_s"])
        ax.plot(t, b["rho_first"], lw=0.8, label="rho_L, z = 0 end bin")
        ax.plot(t, b["rho_last"], lw=0.8, label="rho_L, z = L end bin")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("rho_L of the end bins")
        if run.rocking:
            ax2 = ax.twinx()
            ax2.plot(t, run.beta(t), "k--", lw=0.6)
            ax2.set_ylabel("beta [deg]", fontsize=7)
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path.name


def fig_end_views(runs, path):
    rows = [r for r in runs if any(r.index_at(N * r.rev) is not None for N in N_VIEWS)]
    if not rows:
        return None
    fig, axes = plt.subplots(len(rows), len(N_VIEWS), figsize=(2.6 * len(N_VIEWS), 2.7 * len(rows)), squeeze=False)
    for i, run in enumerate(rows):
        red = side_by_side_colour(run)
        for j, N in enumerate(N_VIEWS):
            k = run.index_at(N * run.rev)
            ax = axes[i, j]
            if k is None:
                ax.axis("off")
                continue
            draw_slice(ax, run, run.snap(k)["position"], red, 0.5 * run.L,
                       f"{run.name}\nN = {N}, middle slice (seen from -z)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path.name


def fig_fig14(runs, path):
    rows = [r for r in runs if r.index_at(2 * r.rev) is not None and r.L > FIG14_Z_M + r.d]
    if not rows:
        return None
    fig, axes = plt.subplots(1, len(rows), figsize=(2.8 * len(rows), 3.0), squeeze=False)
    for ax, run in zip(axes[0], rows):
        draw_slice(ax, run, run.snap(run.index_at(2 * run.rev))["position"], side_by_side_colour(run), FIG14_Z_M,
                   f"{run.name}: Omega = {run.Omega:g}\nN = 2, slice z = 30 mm")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path.name


def fig_fig9(run: Run, path):
    k = run.index_at(3 * run.rev)
    if k is None:
        return None
    fig, ax = plt.subplots(figsize=(6, 3.5))
    surface_layer_view(ax, run, k, side_by_side_colour(run))
    ax.set_title(f"{run.name}: free-surface layer at N = 3 (003 Fig. 9), side-by-side", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path.name


def fig_flow(items, path):
    if not items:
        return None
    fig, axes = plt.subplots(1, len(items), figsize=(3.0 * len(items), 3.3), squeeze=False)
    for ax, (run, f) in zip(axes[0], items):
        p = f["_pos"]
        sel = np.abs(p[:, 2] - 0.5 * run.L) <= 2 * run.d
        sc = ax.scatter(p[sel, 0], p[sel, 1], s=3, c=f["_vrel_mean"][sel], cmap="viridis", vmin=0,
                        vmax=3 * f["v_cut_m_s"], lw=0)
        core = sel & f["_never"]
        ax.scatter(p[core, 0], p[core, 1], s=4, c="k", lw=0)
        t = np.linspace(0, 2 * np.pi, 200)
        ax.plot(run.R * np.cos(t), run.R * np.sin(t), "k", lw=0.8)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        m = f.get("measure", {})
        ax.set_title(f"{run.name} (J = {run.J:g})\n{m.get('regime', '?')}, {fmt(m.get('angle_of_repose_deg'), '.1f')} deg, "
                     f"core {100 * f['core_fraction']:.1f} %", fontsize=7)
    fig.colorbar(sc, ax=list(axes[0]), label="mean |v - omega x r| [m/s]; black: never flowing", shrink=0.8)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path.name


# ---------------------------------------------------------------------- the table
def verdict(ok):
    return "n/a" if ok is None else ("agree" if ok else "disagree")


def build_table(R: dict, runs: dict) -> list[tuple[str, str, str, str]]:
    rows = []

    def A(name):
        return R.get(name, {}).get("a")

    def B(name):
        return R.get(name, {}).get("b")

    def F(name):
        return R.get(name, {}).get("d")

    # ---- (d) the flow at each fill level
    fills = [("fill_J028_W0", 0.28), ("fill_J036_W0", 0.36), ("rock_J040_W0", 0.40), ("fill_J050_W0", 0.50),
             ("x_fill_J050N10k_W0", 0.50), ("x_fill_J066_W0", 0.66)]

    def flowtxt(name):
        f = F(name)
        if not f:
            if name in runs:
                return f"{name}: too short for the last-1.5-revolution window"
            return "not run" + (" (extra case: run_all.sh --extra)" if name.startswith("x_") else "")
        m = f.get("measure", {})
        d = runs[name].d
        fd = m.get("flowing_depth_centre_m")
        return (f"{name}: regime {m.get('regime', '?')}, angle {fmt(m.get('angle_of_repose_deg'), '.1f')} deg "
                f"(frame std {fmt(m.get('angle_of_repose_frame_std_deg'), '.2f')}), layer {fmt(None if fd is None else fd / d, '.1f')} d "
                f"at the centre (max {fmt(None if m.get('flowing_depth_m') is None else m['flowing_depth_m'] / d, '.1f')} d), "
                f"solid-body {100 * f['solid_body_fraction']:.0f} %, never flowing {100 * f['core_fraction']:.2f} %, "
                f"KE CV {f['ke_cv']:.2f}, fill {fmt(m.get('fill_measured'), '.2f')}"
                + ("" if "slumping_upper_angle_deg" not in m else
                   f"; slumps {fmt(m['slumping_upper_angle_deg'], '.1f')} -> {fmt(m.get('slumping_lower_angle_deg'), '.1f')} deg"
                   f" every {fmt(m.get('slumping_period_s'), '.2f')} s"))

    f28 = F("fill_J028_W0")
    rows.append(("Figs. 4b, 7 (J = 0.28)", "slumping: particles at the highest point of the surface collectively slump "
                 "over the bed moving up; a thin layer travels with the rising wall",
                 flowtxt("fill_J028_W0"),
                 verdict(None if not f28 else f28.get("measure", {}).get("regime") == "slumping")))
    f36 = F("fill_J036_W0")
    rows.append(("Fig. 4c (J = 0.36)", "a more regular cascade (than J = 0.28), off-centre recirculation",
                 flowtxt("fill_J036_W0"),
                 verdict(None if not (f36 and f28) else
                         (f36.get("measure", {}).get("regime") in ("rolling", "cascading") and f36["ke_cv"] < f28["ke_cv"]))))
    for name, J in fills[2:]:
        f = F(name)
        ok = None
        if f:
            ok = f.get("measure", {}).get("regime") in ("rolling", "cascading") and f["solid_body_fraction"] >= 0.5
        rows.append((f"Figs. 4d-f (J = {J:g})", "J >= 0.40: orderly solid-body rotation through most of the bed and a "
                     "smooth, continuously flowing cascade (rule: rolling/cascading and >= 50 % of the particle-snapshots "
                     "moving with the drum)", flowtxt(name), verdict(ok)))
    f40 = F("rock_J040_W0")
    fd = None if not f40 else f40.get("measure", {}).get("flowing_depth_centre_m")
    rows.append(("Fig. 4d (J = 0.40)", "the cascade layer is about 4 particles thick (laboratory: 2 to 4) "
                 "(rule: 2-5 d at the mid-chord)",
                 "not run" if not f40 else f"rock_J040_W0: {fmt(None if fd is None else fd / runs['rock_J040_W0'].d, '.1f')} d",
                 verdict(None if fd is None else 2 <= fd / runs["rock_J040_W0"].d <= 5)))
    below = [(n, F(n)) for n in ("fill_J028_W0", "fill_J036_W0", "rock_J040_W0") if F(n)]
    rows.append(("Fig. 4 text (J < 0.50)", "the cascade layer intersects all the solid-body trajectories: no stagnant "
                 f"region (rule: < {100 * CORE_PRESENT:g} % of the particles never flow in the last 1.5 revolutions)",
                 "; ".join(f"{n}: {100 * f['core_fraction']:.2f} %" for n, f in below) or "not run",
                 verdict(None if not below else all(f["core_fraction"] < CORE_PRESENT for _, f in below))))
    for name, text in (("fill_J050_W0", "J = 0.50: a nearly stagnant central core develops"),
                       ("x_fill_J050N10k_W0", "J = 0.50 (10,000 particles, 80 mm): a nearly stagnant central core"),
                       ("x_fill_J066_W0", "J > 0.50 (J = 0.66): a stagnant core; the cascade ends above the stagnation point")):
        f = F(name)
        txt = "not run" + (" (extra case: run_all.sh --extra)" if name.startswith("x_") else "")
        if f:
            gr = f.get("geometric_core_radius_m")
            txt = (f"{name}: never flowing {100 * f['core_fraction']:.2f} % ({100 * f['core_fraction_mid']:.2f} % in the "
                   f"middle half), their median radius {fmt(None if 'core_radius_median_m' not in f else f['core_radius_median_m'] / runs[name].d, '.1f')} d; "
                   f"axis-to-interface core radius {fmt(None if gr is None else gr / runs[name].d, '.1f')} d (negative: none)")
        rows.append(("Fig. 4e-f", text + f" (rule: >= {100 * CORE_PRESENT:g} % never flow)", txt,
                     verdict(None if not f else f["core_fraction"] >= CORE_PRESENT)))
    flat = [(n, F(n)) for n in ("fill_J036_W0", "rock_J040_W0", "fill_J050_W0") if F(n) and F(n).get("measure")]
    rows.append(("Fig. 7", "at higher fills the free surface is consistently flat during rotation; at J = 0.28 its shape and "
                 "slope change over time (rule: no S-shape for J >= 0.36 and the frame-to-frame angle spread largest at 0.28)",
                 "; ".join(f"{n}: S-index {fmt(f['measure'].get('surface_s_index_deg'), '.1f')} deg, angle std "
                           f"{fmt(f['measure'].get('angle_of_repose_frame_std_deg'), '.2f')} deg" for n, f in flat)
                 + (f"; fill_J028_W0: angle std {fmt(f28['measure'].get('angle_of_repose_frame_std_deg'), '.2f')} deg" if f28 and f28.get("measure") else ""),
                 verdict(None if not (flat and f28 and f28.get("measure")) else
                         (not any(f["measure"].get("surface_s_shaped", False) for _, f in flat)
                          and all(f28["measure"].get("angle_of_repose_frame_std_deg", 0) >= f["measure"].get("angle_of_repose_frame_std_deg", 0) for _, f in flat)))))

    # ---- (b) linear density
    b0 = B("rock_J040_W0")
    rows.append(("Fig. 8a (Omega = 0)", "rho_L is constant, about 1 along the axis for all times (t = 0-5.5 s) "
                 "(rule: max |rho_L - 1| <= 0.1, bins of 2 d)",
                 "not run" if not b0 else f"rock_J040_W0: max |rho_L - 1| = {b0['max_dev_0_to_5p5s']:.3f} over 0-5.5 s "
                 f"({b0['bins']} bins; {b0['max_dev_all']:.3f} over the run); end difference rho_L(L) - rho_L(0) = "
                 f"{fmt(b0.get('delta_mean_after_1s'), '.3f')} +- {fmt(b0.get('delta_std_after_1s'), '.3f')}",
                 verdict(None if not b0 else b0["max_dev_0_to_5p5s"] <= 0.1)))
    for name, fig in (("rock_J040_W1", "Fig. 8b (Omega = 1)"), ("rock_J040_W2", "Fig. 8c (Omega = 2)"),
                      ("x_rock_J040_W1p8", "Table 1 (Omega = 1.8)"), ("fill_J050_W2", "Fig. 6 (J = 0.50, Omega = 2)")):
        b = B(name)
        c = None if not b else b.get("cycle")
        if not c:
            if name.startswith("rock_"):
                rows.append((fig, "during rocking rho_L decreases at one end and increases at the other", "not run", "n/a"))
            continue
        bl = b["baseline"]
        base_mean = bl["delta"]
        base_sd = None if bl["delta_std"] is None else max(bl["delta_std"], 1e-3)
        opposite = c["change_first_at_max"] * c["change_last_at_max"] < 0
        big = base_sd is not None and abs(c["delta_at_max"] - base_mean) > 3 * base_sd
        rows.append((fig, "during rocking rho_L decreases at one end of the drum and increases at the other "
                     "(rule: at the largest end difference the two end bins move in opposite directions from their "
                     "Omega = 0 values, by more than 3 std of the Omega = 0 end difference)",
                     f"{name}, cycle {c['t_start_s']:.3g}-{c['t_end_s']:.3g} s: at the largest difference (tau = {c['tau_of_max']:.2f}) "
                     f"rho_L(z=0 end) = {c['rho_first_at_max_tilt']:.3f} ({c['change_first_at_max']:+.3f}), rho_L(z=L end) = "
                     f"{c['rho_last_at_max_tilt']:.3f} ({c['change_last_at_max']:+.3f}) against {bl['from'] or 'no Omega = 0 run'} "
                     f"(end difference {base_mean:.3f} +- {fmt(base_sd, '.3f')})",
                     verdict(opposite and big if base_sd is not None else opposite)))
        if name == "fill_J050_W2":
            continue
        rows.append((fig, "the extremes of rho_L come after mid-cycle, tau > 0.5 (cycle 16-20 s: at 18-19 s)",
                     f"{name}: z=0 end minimum at tau = {c['tau_first_min']:.2f}, z=L end maximum at tau = {c['tau_last_max']:.2f}",
                     verdict(0.5 < c["tau_first_min"] <= 1.0 and 0.5 < c["tau_last_max"] <= 1.0)))
        back = base_sd is not None and abs(c["delta_at_tau1"] - base_mean) > 2 * base_sd
        rows.append((fig, "the bed does not return to the uniform loading when the drum is horizontal again (tau = 1) "
                     "(rule: end difference at tau = 1 beyond 2 std of Omega = 0)",
                     f"{name}: end difference {c['delta_at_tau1']:.3f} at tau = 1 ({c['delta_at_tau0']:.3f} at tau = 0, "
                     f"{c['delta_at_max']:.3f} at its largest); max |rho_L - 1| at tau = 1: {c['max_dev_at_tau1']:.3f}",
                     verdict(back if base_sd is not None else None)))

    # ---- (a) axial mixing
    a = {W: A(n) for W, n in ((0, "rock_J040_W0"), (1, "rock_J040_W1"), (2, "rock_J040_W2"), (1.8, "x_rock_J040_W1p8"))}

    def dtxt(W):
        x = a.get(W)
        if not x:
            return f"Omega = {W:g}: not run"
        ws = ", ".join(f"{w * 1e3:.1f}" for w in x["w_m"][1:])
        return (f"Omega = {W:g}: D = {fmt(x.get('D_fit_m2_s'))} m2/s (closed-drum series {fmt(x.get('D_series_m2_s'))}, "
                f"particle displacements {fmt(x.get('D_msd_m2_s'))}); w_N = 2 sqrt(D tau) = {ws} mm for N = "
                f"{', '.join(str(n) for n in x['N'][1:])}; M_axial(N = {x['N'][-1]}) = {x['M_axial'][-1]:.3f}")

    D = {W: (x.get("D_fit_m2_s") if x else None) for W, x in a.items()}
    rows.append(("Fig. 11a", "Omega = 0: very little axial mixing with increasing N (rule: D below half of D at Omega = 1 and 2)",
                 dtxt(0), verdict(None if None in (D[0], D[1], D[2]) else D[0] < 0.5 * D[1] and D[0] < 0.5 * D[2])))
    for W, fig in ((1, "Fig. 11b"), (2, "Fig. 11c")):
        x = a.get(W)
        ok = None
        if x and len(x["w_m"]) > 2:
            w = np.array(x["w_m"][1:])
            ok = bool(w[-1] > w[0] and np.sum(np.diff(w) < 0) <= 1)
        rows.append((fig, f"Omega = {W}: the axial homogeneity increases with N (rule: w_N grows, at most one step back)",
                     dtxt(W), verdict(ok)))
    M5 = {W: (x["M_axial"][x["N"].index(5)] if x and 5 in x["N"] else None) for W, x in a.items()}
    rows.append(("Fig. 12", "at N = 5 axial mixing is enhanced by rocking: Omega = 1 and 2 depart more from the step than "
                 "Omega = 0 (rule: D and M_axial(5) larger for both)",
                 "; ".join(f"Omega {W:g}: D {fmt(D[W])}, M_axial(5) {fmt(M5[W], '.3f')}" for W in (0, 1, 2)),
                 verdict(None if None in (D[0], D[1], D[2], M5[0], M5[1], M5[2]) else
                         D[1] > D[0] and D[2] > D[0] and M5[1] > M5[0] and M5[2] > M5[0])))
    order = None
    if None not in (D[1], D[2]):
        order = "Omega 1 > Omega 2" if D[1] > D[2] else "Omega 2 > Omega 1"
    rows.append(("Fig. 12 text", "simulations: Omega = 1 gives slightly better mixing than Omega = 2 (experiments, Fig. 13: "
                 "Omega = 2 fastest, then 1.8, 1.0, 0.6, 0)",
                 "not run" if order is None else f"D: {order}" + (f" (Omega 1.8: D {fmt(D[1.8])})" if D.get(1.8) else "")
                 + ("" if None in (M5[1], M5[2]) else f"; M_axial(5): Omega 1 {M5[1]:.3f}, Omega 2 {M5[2]:.3f}"),
                 verdict(None if order is None else order == "Omega 1 > Omega 2")))
    for J, n0, n2 in ((0.28, "fill_J028_W0", "fill_J028_W2"), (0.36, "fill_J036_W0", "fill_J036_W2"),
                      (0.50, "fill_J050_W0", "fill_J050_W2")):
        a0, a2 = A(n0), A(n2)
        N2 = lambda x: None if not x or 2 not in x["N"] else x["w_m"][x["N"].index(2)]  # noqa: E731
        rows.append((f"Conclusions, Table 1 (J = {J:g})", "rocking improves axial mixing over pure rotation "
                     "(rule: erf width after 2 revolutions larger at Omega = 2)",
                     "not run" if not (a0 and a2) else f"w_2 = {fmt(N2(a0) and N2(a0) * 1e3, '.1f')} mm (Omega 0), "
                     f"{fmt(N2(a2) and N2(a2) * 1e3, '.1f')} mm (Omega 2); D {fmt(a0.get('D_fit_m2_s'))} vs {fmt(a2.get('D_fit_m2_s'))}",
                     verdict(None if not (a0 and a2 and N2(a0) and N2(a2)) else N2(a2) > N2(a0))))

    # ---- (c) side-by-side
    c0 = R.get("rock_J040_W0", {}).get("c")
    rows.append(("Fig. 10", "side-by-side loading, N = 2, 3, 4: middle cross-sections agree qualitatively with the "
                 "experiment (figure)",
                 "figures/end_views.png; striations in the middle slice: " + ("; ".join(
                     f"N = {N}: {st.get('count', 0)} (mean width {fmt(st.get('mean_width_m') and st['mean_width_m'] * 1e3, '.1f')} mm)"
                     for N, st in c0["mid"].items()) if c0 else "not run"), "by eye"))
    c1 = R.get("rock_J040_W1", {}).get("c")
    s0 = c0 and c0.get("fig14")
    s1 = c1 and c1.get("fig14")
    ok = None
    if s0 and s1 and s0.get("mean_width_m") and s1.get("mean_width_m"):
        ok = abs(s0["count"] - s1["count"]) <= 1 and s1["mean_width_m"] < s0["mean_width_m"]
    rows.append(("Fig. 14", "slice at x = 30 mm, N = 2: the same number of striations for Omega = 0 and 1, thinner for "
                 "Omega = 1 (rule: counts within 1, mean width smaller)",
                 "not run" if not (s0 and s1) else
                 f"Omega 0: {s0['count']} striations, mean width {fmt(s0.get('mean_width_m') and s0['mean_width_m'] * 1e3, '.1f')} mm; "
                 f"Omega 1: {s1['count']}, {fmt(s1.get('mean_width_m') and s1['mean_width_m'] * 1e3, '.1f')} mm (figures/fig14_slices.png)",
                 verdict(ok)))
    ok = None
    if s0 and s1:
        n0, n1 = s0["slab_particles"], s1["slab_particles"]
        ok = abs(n1 - n0) > 2 * math.sqrt(n0 + n1)
    rows.append(("Fig. 14", "the drum is horizontal again but the material has not levelled out: the slices differ in "
                 "depth (rule: particle counts of the two slices differ by more than 2 Poisson std)",
                 "not run" if not (s0 and s1) else f"particles in the slice: Omega 0 {s0['slab_particles']}, Omega 1 "
                 f"{s1['slab_particles']}; rho_L there {s0['rho_L_at_slice']:.3f} vs {s1['rho_L_at_slice']:.3f}", verdict(ok)))
    rows.append(("Fig. 9", "J = 0.50, 25,000 particles, N = 3: the initially straight red/blue boundary in the cascade "
                 "layer curves near the end walls (material at the walls turns at another rate)",
                 "figures/fig9_surface_layer.png" if "fill_J050_W0" in runs else "not run", "by eye"))
    return rows


# ---------------------------------------------------------------------- main
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE / "out", help="root of the result folders")
    ap.add_argument("--revolution-s", type=float, default=None,
                    help="time of one revolution for N = 1..5 (smoke tests only; default from the case)")
    args = ap.parse_args(argv)
    root = args.out
    runs = {}
    for folder in sorted(p for p in root.iterdir() if p.is_dir() and (p / "metrics.json").is_file()) if root.is_dir() else []:
        if not (folder / "particles").is_dir():
            continue
        runs[folder.name] = Run(folder, args.revolution_s)
    if not runs:
        print(f"no finished runs under {root}", file=sys.stderr)
        return 1
    figdir = root / "figures"
    figdir.mkdir(exist_ok=True)
    results: dict[str, dict] = {}
    for name, run in sorted(runs.items(), key=lambda kv: kv[1].rocking):   # Omega = 0 first: the baselines
        print(f"analysing {name} ({run.n} particles, {len(run.times)} snapshots to t = {run.t_end:.3g} s)", flush=True)
        base = None
        if run.rocking:
            bname = re.sub(r"_W[0-9p]+$", "_W0", name)
            if bname in results:
                base = dict(results[bname]["b"], name=bname)
        results[name] = {"a": front_to_back(run), "b": linear_density(run, base), "c": side_by_side(run), "d": flow(run),
                         "throughput": run.throughput(), "Omega": run.Omega, "J": run.J, "particles": run.n,
                         "overlap_largest_ratio": run.metrics.get("overlap_largest_ratio")}
    figures = []
    rock = [runs[n] for n in sorted(runs) if "rock_" in n]
    figures.append(fig_axial_profiles([(r, results[r.name]["a"]) for r in sorted(rock, key=lambda r: r.Omega)],
                                      figdir / "axial_profiles.png"))
    figures.append(fig_linear_density([(r, results[r.name]["b"]) for r in sorted(rock, key=lambda r: r.Omega)],
                                      figdir / "linear_density.png"))
    figures.append(fig_end_views([runs[n] for n in sorted(runs) if n.startswith(("rock_", "x_fig10"))], figdir / "end_views.png"))
    figures.append(fig_fig14(sorted(rock, key=lambda r: r.Omega), figdir / "fig14_slices.png"))
    if "fill_J050_W0" in runs:
        figures.append(fig_fig9(runs["fill_J050_W0"], figdir / "fig9_surface_layer.png"))
    flows = [(runs[n], results[n]["d"]) for n in sorted(runs, key=lambda n: runs[n].J)
             if runs[n].Omega == 0 and results[n]["d"]]
    figures.append(fig_flow(flows, figdir / "fill_levels.png"))
    rows = build_table(results, runs)
    lines = ["# 003 DEM study: drumflow against the paper", "",
             f"Written by validation/dem_003/analyse.py from {len(runs)} finished runs under `{root}`"
             + (f" (N placed with --revolution-s {args.revolution_s:g}: a smoke test, not a result)" if args.revolution_s else "")
             + ". Rules for 'agree' are in the README.", "",
             "| 003 | 003's statement | drumflow | verdict |", "|---|---|---|---|"]
    for r in rows:
        lines.append("| " + " | ".join(x.replace("|", "/") for x in r) + " |")
    lines += ["", "## Runs", "", "| case | particles | J | Omega | simulated s | wall s | particle-steps/s | largest overlap / radius |",
              "|---|---|---|---|---|---|---|---|"]
    for name, run in runs.items():
        tp = results[name]["throughput"]
        lines.append(f"| {name} | {run.n} | {run.J:g} | {run.Omega:g} | {run.t_end:.3g} | {fmt(tp.get('wall_time_s'), '.0f')} | "
                     f"{fmt(tp.get('particle_steps_per_s'))} | {fmt(results[name]['overlap_largest_ratio'], '.3f')} |")
    lines += ["", "Figures: " + ", ".join(f"`figures/{f}`" for f in figures if f), ""]
    (root / "table.md").write_text("\n".join(lines), encoding="utf-8")

    def clean(x):
        if isinstance(x, dict):
            return {str(k): clean(v) for k, v in x.items() if not str(k).startswith("_")}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        if isinstance(x, np.generic):
            return x.item()
        if isinstance(x, float) and not math.isfinite(x):
            return None
        return x

    (root / "analysis.json").write_text(json.dumps(clean(results), indent=1), encoding="utf-8")
    print(f"wrote {root / 'table.md'}, {root / 'analysis.json'} and {len([f for f in figures if f])} figures in {figdir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
