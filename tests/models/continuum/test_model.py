"""The ``continuum`` model runner (drumflow.models.continuum.model): result folder, resume, guard, schema.

All runs use a tiny mesh (l/R = 1/8: 224 active cells) and 0.2 s of the 001 drum at 10 rpm, with
mu(I) and the 001 eq 11 pressure alone (``pressure_model = "eq11"``, ``e_r_pa = 0.05``): the
cheapest closure set, fixed here so that the runner tests do not move when the model's defaults do.
Progress bars are off.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from drumflow import api
from drumflow.case import CaseError, build_case
from drumflow.models.continuum import model as cm
from drumflow.case.continuum import ContinuumSettings
from drumflow.models.continuum.solver import ContinuumSolver
from drumflow.run.checkpoint import read_checkpoint, write_checkpoint
from drumflow.run.steady import steady_window_start

STABLE = {"cell_size_over_radius": 0.125, "pressure_model": "eq11", "e_r_pa": 0.05, "duration_s": 0.2,
          "output_interval_s": 0.05, "checkpoint_interval_s": 0.05, "progress": False}


def _case(tmp_path, name="res", **over):
    cont = dict(STABLE, **over)
    return build_case({"model": {"kind": "continuum", "continuum": cont},
                       "output": {"directory": str(tmp_path / name), "dpi": 60}})


@pytest.fixture(scope="module")
def full_run(tmp_path_factory):
    """One uninterrupted 0.2 s run (shared by the result-folder and resume tests)."""
    tmp = tmp_path_factory.mktemp("continuum")
    case = _case(tmp, "full")
    out = api.run(case)
    return out


def test_result_folder_has_fields_metrics_and_figures(full_run):
    import xarray as xr

    d = full_run.directory
    names = {p.name for p in d.iterdir()}
    assert {"case.toml", "metrics.json", "fields.nc", "report.html", "log.txt", "figures", "checkpoints",
            "snapshots"} <= names
    assert not [p for p in d.rglob("*") if ".tmp-" in p.name]
    assert {p.name for p in (d / "figures").iterdir()} == {"solid_fraction.png", "speed.png",
                                                          "velocity_profile.png"}
    with xr.open_dataset(d / "fields.nc") as ds:
        for v in ("phi_s", "u_s", "v_s", "u_f", "v_f", "p_f", "p_s", "shear_rate", "inertial_number", "mu"):
            assert ds[v].dims == ("time", "y", "x"), v
            assert ds[v].attrs["units"], v
            assert ds[v + "_mean"].dims == ("y", "x"), v
        # the measured profile through the centre normal to the surface, as drumflow measure writes it
        for v in ("profile_velocity_along_surface", "profile_solid_fraction", "profile_granular_temperature"):
            assert ds[v].dims == ("depth",) and ds[v].attrs["units"], v
        np.testing.assert_allclose(ds["time"].values, [0.0, 0.05, 0.1, 0.15, 0.2], atol=1e-12)
        assert ds["x"].attrs["units"] == "m" and ds["time"].attrs["units"] == "s"
        assert np.isnan(ds["phi_s"].values[:, 0, 0]).all()          # a corner: outside the drum
        assert np.isfinite(ds["phi_s"].values[:, 9, 9]).all()       # the centre: inside
        assert np.nanmax(ds["phi_s"].values) <= 0.635 + 1e-6
    m = json.loads((d / "metrics.json").read_text())
    assert m["model"] == "continuum"
    for key in ("simulated_time_s", "steps", "cells", "cell_size_over_radius", "time_step_mean_s",
                "wall_time_per_simulated_s", "solid_mass_drift_relative", "steady_state_reached", "fill_realised",
                "froude", "psi_omega", "wall_time_s",
                # from the measurement layer (drumflow.measure on the fields)
                "angle_of_repose_deg", "regime", "froude_modified"):
        assert key in m, key
    assert m["simulated_time_s"] == pytest.approx(0.2)
    assert m["cells"] == 224 and m["cell_size_over_radius"] == pytest.approx(0.125)
    assert abs(m["solid_mass_drift_relative"]) < 1e-12
    assert m["steady_state_reached"] is False and "steady_from_s" not in m
    assert m["averaged_from_s"] == pytest.approx(0.1)        # never steady: the second half
    assert abs(m["fill_realised"] - 0.25) < 0.03
    assert m["angle_of_repose_deg"] > 0                        # the surface rises towards +x
    log = (d / "log.txt").read_text()
    assert "mesh l/R = 0.125" in log and "224 active" in log and "realised" in log


def _checkpoint(path):
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files if k != "meta"}
        meta = json.loads(bytes(z["meta"]).decode())
    return arrays, meta


def test_interrupted_and_resumed_equals_uninterrupted(full_run, tmp_path, monkeypatch):
    """Ctrl-C in the middle of a step: the loop finishes the step, writes the checkpoint of that
    instant and stops; a resumed run ends bit-identical to the uninterrupted one (solver state,
    monitors and fields)."""
    import os
    import signal

    import xarray as xr

    case = _case(tmp_path, "broken")
    original = ContinuumSolver.step
    calls = {"n": 0}
    halfway = full_run.metrics["steps"] // 2

    def interrupting(self, dt=None, **kw):
        calls["n"] += 1
        if calls["n"] == halfway:
            os.kill(os.getpid(), signal.SIGINT)  # arrives while the step runs
        return original(self, dt, **kw)

    monkeypatch.setattr(ContinuumSolver, "step", interrupting)
    with pytest.raises(KeyboardInterrupt):
        api.run(case)
    monkeypatch.setattr(ContinuumSolver, "step", original)
    arrays, meta = _checkpoint(tmp_path / "broken" / "checkpoints" / "checkpoint.npz")
    assert int(arrays["steps"]) == halfway and 0.05 < float(arrays["time"]) < 0.2
    assert "SIGINT at t =" in (tmp_path / "broken" / "log.txt").read_text()

    from drumflow.api import with_resume   # what `drumflow run --resume` does

    resumed = api.run(with_resume(case))
    assert resumed.metrics["simulated_time_s"] == pytest.approx(0.2)
    a, ma = _checkpoint(full_run.directory / "checkpoints" / "checkpoint.npz")
    b, mb = _checkpoint(tmp_path / "broken" / "checkpoints" / "checkpoint.npz")
    assert set(a) == set(b)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)
    for k in ("times", "angles", "energies", "n_out", "steady_from_s", "run_steps"):
        assert ma[k] == mb[k], k
    broken = tmp_path / "broken" / "fields.nc"
    with xr.open_dataset(full_run.directory / "fields.nc") as da, xr.open_dataset(broken) as db:
        for v in da.data_vars:
            np.testing.assert_array_equal(da[v].values, db[v].values, err_msg=v)
    assert "resumed from" in (tmp_path / "broken" / "log.txt").read_text()


def test_a_checkpoint_without_the_relaxed_shear_rate_resumes_with_the_shear_rate(full_run, tmp_path):
    """A checkpoint written before the state held ``shear_rate_pressure`` (the relaxed shear rate
    of mu(I)'s shear-induced pressure) is read with it equal to the checkpoint's shear rate; one
    that holds it is read as written."""
    case = _case(tmp_path, "old", pressure_model="eq11_shear")
    setup = cm.build_solver(case, cm.settings_of(case))
    arrays, meta = _checkpoint(full_run.directory / "checkpoints" / "checkpoint.npz")
    arrays["shear_rate"] = np.full_like(arrays["phi"], 3.0)
    arrays["shear_rate_pressure"] = np.full_like(arrays["phi"], 2.0)
    written = tmp_path / "written.npz"
    write_checkpoint(written, arrays, meta)
    cm.restore_state(setup.solver, read_checkpoint(written)[0], str(written))
    assert np.all(setup.solver.state.shear_rate_pressure == 2.0)
    old = tmp_path / "old.npz"
    write_checkpoint(old, {k: v for k, v in arrays.items() if k != "shear_rate_pressure"}, meta)
    cm.restore_state(setup.solver, read_checkpoint(old)[0], str(old))
    assert np.all(setup.solver.state.shear_rate_pressure == 3.0)


def test_guard_stops_on_nan_and_keeps_the_last_good_checkpoint(tmp_path, monkeypatch):
    case = _case(tmp_path, "nan")
    original = ContinuumSolver.step

    def poisoned(self, dt=None, **kw):
        used = original(self, dt, **kw)
        if self.state.steps == 20:
            self.state.us[5, 5] = np.nan
        return used

    monkeypatch.setattr(ContinuumSolver, "step", poisoned)
    with pytest.raises(cm.ContinuumRunError, match=r"NaN or infinity in us .*likely cause.*last good checkpoint"):
        api.run(case)
    arrays, _ = _checkpoint(tmp_path / "nan" / "checkpoints" / "checkpoint.npz")
    assert float(arrays["time"]) == 0.0 and np.isfinite(arrays["us"]).all()
    assert "STOPPED" in (tmp_path / "nan" / "log.txt").read_text()


def test_guard_stops_on_mass_drift(tmp_path):
    case = _case(tmp_path, "drift", guard_mass_drift=1e-30, duration_s=0.05, output_interval_s=0.05)
    with pytest.raises(cm.ContinuumRunError, match="solid mass drifted"):
        api.run(case)


def test_schema_fills_model_continuum_and_rejects_bad_values():
    case = build_case({"model": {"kind": "continuum"}})
    assert isinstance(case.model.continuum, ContinuumSettings)
    assert case.model.continuum.progress is True and case.model.continuum.resume is False
    assert build_case({}).model.continuum is None          # other models carry no continuum table
    again = build_case(case.to_dict())
    assert again.model.continuum == case.model.continuum   # resolved case round-trips
    numerics = build_case({"model": {"kind": "continuum", "continuum": {"numerics": {"courant": 0.5}}}})
    assert "[model.continuum.numerics]" in numerics.to_toml()
    assert build_case(numerics.to_dict()).model.continuum == numerics.model.continuum
    for bad, field in (({"numerics": {"courant": 2.0}}, "model.continuum.numerics.courant"),
                       ({"courant": 0.5}, "model.continuum.courant: a numerical setting, set in "
                                          "[model.continuum.numerics]"),
                       ({"steady_ke_tol": 0.0}, "model.continuum.steady_ke_tol"),
                       ({"checkpoint_interval_s": -1}, "model.continuum.checkpoint_interval_s"),
                       ({"numerics": {"courantt": 0.5}}, "model.continuum.numerics.courantt"),
                       ({"courantt": 0.5}, "model.continuum.courantt")):
        with pytest.raises(CaseError) as err:
            build_case({"model": {"kind": "continuum", "continuum": bad}})
        msg = str(err.value)
        assert "\n" not in msg and msg.startswith(field), msg


def test_a_mesh_too_coarse_for_a_flowing_layer_is_refused_before_any_work():
    """l/R above 1/8 puts the thinnest flowing layer of 001's Table I drums (0.13 R by the mu(I)
    estimate) inside one cell: the case is refused in one line naming the field, the value and the
    coarsest useful mesh; the meshes of the tests and validations (1/8 to 1/37.5) are allowed."""
    for coarse in (0.5, 0.2, 0.13):
        with pytest.raises(CaseError) as err:
            build_case({"model": {"kind": "continuum", "continuum": {"cell_size_over_radius": coarse}}})
        msg = str(err.value)
        assert "\n" not in msg and msg.startswith(f"model.continuum.cell_size_over_radius = {coarse!r}: too coarse")
        assert "l/R = 1/8 (0.125)" in msg
    for fine in (1 / 8, 1 / 10, 1 / 15, 1 / 20, 1 / 37.5):
        case = build_case({"model": {"kind": "continuum", "continuum": {"cell_size_over_radius": fine}}})
        assert case.model.continuum.cell_size_over_radius == fine


def test_numerical_options_reach_the_solver():
    """The keys of [model.continuum.numerics] ``stress_solve``, ``acoustic_courant_implicit``,
    ``max_time_step_s`` and ``shear_pressure_relaxation_time_s`` (defaults by closure: 6, 2.5e-3 s
    and none with kinetic theory; 8, 2e-3 s and sqrt(d/g)/4 with mu(I)'s eq11_shear, none with its
    eq11), ``implicit_pressure_iterations`` and ``implicit_pressure_tolerance`` (5 and 0.01)
    arrive in the solver's options;
    ``cut_cell_merge_alpha`` (default 0.01 with kinetic theory, 0 with mu(I)) in the grid's merged
    groups; out-of-range values are refused. The defaults by closure are the table
    drumflow.case.continuum.CLOSURE_DEFAULTS."""
    def setup(**cont):
        case = build_case({"model": {"kind": "continuum", "continuum": dict(STABLE, **cont)}})
        return cm.build_solver(case, cm.settings_of(case))

    def options(**cont):
        return setup(**cont).solver.opt

    mu = options()
    assert mu.acoustic_courant_implicit == 8.0 and mu.dt_max == 2e-3 and mu.segregated_stress
    assert mu.implicit_pressure_iterations == 5 and mu.implicit_pressure_tolerance == 0.01
    assert mu.pressure_rate_relaxation_time == 0.0   # STABLE's eq11 reads no shear rate
    shear = options(pressure_model="eq11_shear")
    assert shear.pressure_rate_relaxation_time == pytest.approx(0.25 * math.sqrt(2e-3 / 9.80665), rel=1e-12)
    assert options(pressure_model="eq11_shear", numerics={
        "shear_pressure_relaxation_time_s": 0.01}).pressure_rate_relaxation_time == 0.01
    kt = options(solid_stress="kinetic_theory")
    assert kt.acoustic_courant_implicit == 6.0 and kt.dt_max == 2.5e-3 and kt.implicit_pressure_iterations == 5
    assert kt.pressure_rate_relaxation_time == 0.0
    set_ = options(solid_stress="kinetic_theory", numerics={"acoustic_courant_implicit": 1.5, "stress_solve": "coupled",
                                                            "max_time_step_s": 5e-4,
                                                            "implicit_pressure_iterations": 3,
                                                            "implicit_pressure_tolerance": 0.1})
    assert set_.acoustic_courant_implicit == 1.5 and not set_.segregated_stress and set_.dt_max == 5e-4
    assert set_.implicit_pressure_iterations == 3 and set_.implicit_pressure_tolerance == 0.1
    for bad in ({"acoustic_courant_implicit": 9}, {"max_time_step_s": 0.0}, {"cut_cell_merge_alpha": 0.5},
                {"implicit_pressure_iterations": 0}, {"shear_pressure_relaxation_time_s": -1e-3},
                {"implicit_pressure_tolerance": 0.0}):
        with pytest.raises(CaseError, match=f"model.continuum.numerics.{next(iter(bad))}"):
            build_case({"model": {"kind": "continuum", "continuum": {"numerics": bad}}})

    def merged(grid):  # cells whose solid fraction is their group master's
        group = grid.group.ravel()
        return (group >= 0) & (group != np.arange(group.size))

    g = setup(cell_size_over_radius=1 / 37.5, solid_stress="kinetic_theory").grid  # 20 cut cells below 1 %
    alpha = g.alpha.ravel()
    assert merged(g).sum() == 20
    assert np.array_equal(merged(g), (alpha > 0) & (alpha < 0.01))
    assert not merged(setup(cell_size_over_radius=1 / 37.5, solid_stress="kinetic_theory",
                            numerics={"cut_cell_merge_alpha": 0.0}).grid).any()
    assert not merged(setup(cell_size_over_radius=1 / 37.5).grid).any()   # mu(I)
    assert merged(setup(cell_size_over_radius=1 / 37.5, numerics={"cut_cell_merge_alpha": 0.01}).grid).sum() == 20


def test_implicit_solid_pressure_factorises_only_the_bed():
    """The default mu(I) closure (eq 11 + shear-induced pressure) gives the phantom solids in the
    air (phi ~ 1e-10) a small nonzero stiffness; the implicit solid-pressure system couples only
    cells above phi_cfl, so its factorised tiles cover the bed (a quarter fill: about a third of
    the drum's cells) and not the whole drum."""
    case = build_case({"model": {"kind": "continuum",
                                 "continuum": {"cell_size_over_radius": 1 / 20, "progress": False}}})
    setup = cm.build_solver(case, cm.settings_of(case))
    solver = setup.solver
    cm.initial_bed(solver, case, "rigid")
    for _ in range(30):
        solver.step()
    sizes = [entry[0].size for entry in solver._solid_pressure_solver._cache.values()]
    bed = int((setup.grid.active & (solver.state.phi > solver.opt.phi_cfl)).sum())
    assert sizes and max(sizes) < 0.6 * setup.grid.n_active, (sizes, setup.grid.n_active)
    assert max(sizes) >= bed


def test_fill_height_and_steady_window():
    R = 0.075
    assert cm.segment_surface_height(R, 0.5) == pytest.approx(0.0, abs=1e-12)
    y = cm.segment_surface_height(R, 0.25)
    th = math.acos(-y / R)
    assert R * R * (th - math.sin(th) * math.cos(th)) == pytest.approx(0.25 * math.pi * R * R, rel=1e-12)
    t = np.arange(0, 3.01, 0.1)
    ang = 30 * (1 - np.exp(-t / 0.3))
    ke = 1 - np.exp(-t / 0.3)
    assert steady_window_start(t[:8], ang[:8], ke[:8], 1.0, 0.5, 0.05) is None   # still rising
    start = steady_window_start(t, ang, ke, 1.0, 0.5, 0.05)
    assert start == pytest.approx(2.0)
    assert steady_window_start(t, np.full_like(t, np.nan), ke, 1.0, 0.5, 0.05) is None


def test_stop_at_steady_state(tmp_path):
    """Loose tolerances make the spin-up 'steady' after a few outputs: the run stops at steady
    state plus the settle time, records it, and averages from the start of the steady window."""
    case = _case(tmp_path, "steady", duration_s=2.0, steady_window_s=0.05, steady_angle_tol_deg=45.0,
                 steady_ke_tol=0.99, stop_at_steady=True, steady_settle_s=0.05)
    m = api.run(case).metrics
    assert m["steady_state_reached"] is True and m["stopped_at_steady"] is True
    assert m["simulated_time_s"] == pytest.approx(m["steady_detected_at_s"] + 0.05)
    assert m["simulated_time_s"] < 0.5
    assert m["averaged_from_s"] == pytest.approx(m["steady_from_s"])


def test_merged_wall_slivers_are_not_packed_at_20_rpm():
    """The default drum (l/R = 1/37.5) at 20 rpm with kinetic theory from rest, at c dt/h = 4:
    with the cut cells below 1 % merged no cell packs beyond phi = 0.585 over the first 60 steps
    (the bed starts at 0.58) and no solids move faster than 0.3 m/s (the wall: 0.157 m/s); without
    the merging a sliver of alpha 5e-4 at the rising wall is driven past phi = 0.6 by its
    unbalanced face fluxes and its neighbours splash faster than the merged bed ever moves (0.52 m/s
    within 60 steps; 11 m/s at step 60 with a first step capped at 1.5e-3 s instead of 1.525e-3:
    the splash itself is erratic). At the default factor 6 the start from rest bursts either way, a
    burst the run leaves behind (measured: 41.83 deg at 2.5 s, 41.79 at factor 4)."""
    def after(steps, merge):
        case = build_case({"operation": {"speed_rpm": 20.0}, "model": {"kind": "continuum", "continuum": {
            "cell_size_over_radius": 1 / 37.5, "solid_stress": "kinetic_theory", "numerics": {"cut_cell_merge_alpha": merge, "acoustic_courant_implicit": 4.0},
            "progress": False}}})
        setup = cm.build_solver(case, cm.settings_of(case))
        cm.initial_bed(setup.solver, case, "rest")
        phi_max = speed = 0.0
        for _ in range(steps):
            setup.solver.step()
            phi_max = max(phi_max, float(setup.solver.state.phi[setup.grid.active].max()))
            speed = max(speed, setup.solver.max_solid_speed())
        return phi_max, speed

    phi_max, speed = after(60, 0.01)
    assert phi_max < 0.585 and speed < 0.3, (phi_max, speed)
    phi_max, speed = after(60, 0.0)
    assert phi_max > 0.6 and speed > 0.3, (phi_max, speed)


def test_a_result_folder_is_measured_with_its_own_case(full_run, tmp_path):
    """``drumflow measure RESULT_FOLDER`` needs no --case: the folder's case.toml gives the drum
    (without it, continuum fields are refused for want of a drum); the measurement writes fields.nc
    with the profile through the centre normal to the surface, and figures, as for particles."""
    import xarray as xr

    m = api.measure(full_run.directory, out=tmp_path / "measured")
    assert m["source_kind"] == "continuum"
    assert m["omega_rad_s"] == pytest.approx(10.0 * 2 * math.pi / 60)
    assert m["n_frames"] == 5 and math.isfinite(m["angle_of_repose_deg"])
    with xr.open_dataset(tmp_path / "measured" / "fields.nc") as ds:
        for name in ("profile_velocity_along_surface", "profile_solid_fraction", "profile_granular_temperature",
                     "solid_fraction", "zone"):
            assert name in ds, name
        np.testing.assert_allclose(ds["time"].values, [0.0, 0.05, 0.1, 0.15, 0.2], atol=1e-12)
        assert ds["time"].attrs["units"] == "s"
    assert {p.stem for p in (tmp_path / "measured" / "figures").iterdir()} >= {"surface", "velocity", "profile", "zones"}


def test_the_guards_that_alter_the_state_are_counted(full_run, tmp_path):
    """metrics.json counts each guard over the run and over the averaged part (a part of the run),
    with the steps whose implicit pressure missed its tolerance and the mean solves a step;
    the shear-rate cap is a setting: a cap of 1e-3 sqrt(g/d) (0.07 1/s) holds the shear rates of
    the flowing bed, more than ten times as many cells as the default cap (700 1/s)."""
    m = json.loads((full_run.directory / "metrics.json").read_text())
    names = {"shear_rate_capped_cells", "bounded_flux_steps", "wall_normal_removed_cells", "phantom_reset_cells",
             "pressure_unconverged_steps", "rejected_steps"}
    assert set(m["guard_counts"]) == names == set(m["guard_counts_averaged"])
    for name in names:
        assert 0 <= m["guard_counts_averaged"][name] <= m["guard_counts"][name]
    assert m["guard_counts"]["bounded_flux_steps"] <= m["steps"]
    assert m["guard_counts"]["pressure_unconverged_steps"] <= m["steps"]
    assert 1.0 <= m["solid_pressure_solves_per_step"] <= 5.0
    low = api.run(_case(tmp_path, "low_cap", numerics={"shear_rate_cap_factor": 1e-3}))
    m_low = json.loads((low.directory / "metrics.json").read_text())
    assert m_low["guard_counts"]["shear_rate_capped_cells"] > 10 * max(m["guard_counts"]["shear_rate_capped_cells"], 1)
