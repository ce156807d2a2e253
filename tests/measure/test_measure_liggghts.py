"""A real LIGGGHTS 3.8.0 dump (validation/liggghts_drum/in.drum: R = 0.04 m, L = 0.02 m, 3000
spheres of 2 mm, 20 rpm, 5 frames 0.05 s apart after 3 s) read and measured; the same particles
written as VTK (.pvd + .vtp, and .vtu) read back and measured with identical results."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from drumflow.cli import measure_command
from drumflow.core.frames import DrumGeometry
from drumflow.measure.measure import measure
from drumflow.measure.readers import read_source
from drumflow.run.vtk import write_particle_series

DUMP = Path(__file__).resolve().parents[1] / "data" / "liggghts_drum_20rpm.dump.gz"
GEOM = DrumGeometry(0.04, length_m=0.02, omega_rad_s=20 * 2 * math.pi / 60, axial_center_m=0.01)


@pytest.fixture(scope="module")
def frames():
    return read_source(DUMP, timestep_s=2e-5)


def test_dump_is_read(frames):
    assert len(frames) == 5 and frames.source_kind == "lammps_dump"
    np.testing.assert_allclose(frames.times, [3.0, 3.05, 3.1, 3.15, 3.2])
    f = frames.frames[0]
    assert f.n == 3000 and np.allclose(f.radius, 0.001) and f.omega is not None


def test_dump_is_measured_consistently(frames):
    m = measure(frames, GEOM)
    assert m["model"] == "measured" and m["source_kind"] == "lammps_dump"
    # a rolling bed of friction-0.5 glass-like spheres: angle between 20 and 40 deg, flat surface
    assert 20.0 < m["angle_of_repose_deg"] < 40.0
    assert m["angle_of_repose_max_local_deg"] >= m["angle_of_repose_deg"] - 0.5
    assert m["regime"] == "rolling"
    # mass conservation (steady flow): the downhill flux through the centre normal equals the uphill
    assert m["kinematic_balance"]["flux_down_m2_s"] == pytest.approx(m["kinematic_balance"]["flux_up_m2_s"], rel=0.1)
    # a layer a few to ten particle diameters deep
    assert 2 * 0.002 < m["flowing_depth_m"] < 10 * 0.002
    # the bed near the wall turns with the drum's sense
    assert m["omega_measured_rad_s"] > 0 and m["surface_rises_towards"] == "+x"
    assert m["fill_measured"] == pytest.approx(3000 * (4 / 3) * math.pi * 1e-9 / (m["solid_fraction_bulk"] * math.pi * 0.04**2 * 0.02), rel=0.05)


@pytest.mark.parametrize("kind", ["vtp", "vtu"])
def test_vtk_copy_gives_identical_results(tmp_path, frames, kind):
    pvd = write_particle_series(tmp_path, frames, kind=kind)
    back = read_source(pvd)
    a = measure(frames, GEOM)
    b = measure(back, GEOM)
    for key in ("angle_of_repose_deg", "angle_of_repose_max_local_deg", "flowing_depth_m", "surface_velocity_max_m_s",
                "zone_mass_fractions", "kinematic_balance", "regime", "omega_measured_rad_s"):
        assert a[key] == b[key], key


def test_the_analytic_pattern_is_built_from_the_rolling_drum_and_matches_its_zones(frames):
    """000's pattern from the inputs measured on the rolling LIGGGHTS drum (internal friction = its
    measured angle, 31.8 deg, grain density assumed): it builds, and its sliding layer holds the
    measured layer's share of the bed within 0.05 (0.325 against 0.354), with no non-free fall."""
    m = measure(frames, GEOM)
    assert "pattern_note" not in m
    assert any("angle of repose" in a for a in m["pattern_inputs"]["assumed"])
    pat, meas = m["pattern_zone_mass_fractions"], m["zone_mass_fractions"]
    assert pat["sliding_layer"] == pytest.approx(meas["sliding_layer"], abs=0.05)
    assert pat["free_fall"] < 0.01 and meas["free_fall"] < 0.005


def test_measure_command_writes_the_result_folder(tmp_path):
    out = tmp_path / "res"
    m = measure_command(str(DUMP), None, 0.04, "z", None, 20.0, out, 0.02, 2e-5)
    metrics = json.loads((out / "metrics.json").read_text())
    spec = {"drumflow_version", "model", "regime", "froude", "psi_omega", "angle_of_repose_deg", "flowing_depth_m",
            "surface_velocity_max_m_s", "zone_mass_fractions", "simulated_time_s", "wall_time_s"}
    assert spec <= set(metrics) and metrics["source_kind"] == "lammps_dump"
    assert set(metrics["zone_mass_fractions"]) == {"quasi_solid", "free_fall", "sliding_layer"}
    # the drum rolls: nothing is detached from the bed, so there is no non-free fall (zone II)
    assert metrics["regime"] == "rolling" and metrics["zone_mass_fractions"]["free_fall"] < 0.005
    assert metrics["simulated_time_s"] == pytest.approx(0.2)
    assert {p.stem for p in (out / "figures").iterdir()} >= {"surface", "velocity", "profile", "zones"}
    import xarray as xr

    with xr.open_dataset(out / "fields.nc") as ds:
        assert ds["solid_fraction"].attrs["units"] == "1" and ds["velocity_x"].attrs["units"] == "m s-1"
    assert not [p for p in out.rglob("*") if ".tmp-" in p.name]
    assert m["angle_of_repose_deg"] == metrics["angle_of_repose_deg"]


def test_command_errors_are_one_line(tmp_path):
    with pytest.raises(ValueError, match="--center 'a,b'"):
        measure_command(str(DUMP), None, 0.04, "z", "a,b", 20.0, tmp_path)
    with pytest.raises(ValueError, match="--axis 'y'"):
        measure_command(str(DUMP), None, 0.04, "y", None, 20.0, tmp_path)
    with pytest.raises(ValueError, match="outside the drum radius 0.03 m"):
        measure_command(str(DUMP), None, 0.03, "z", None, 20.0, tmp_path, 0.02, 2e-5)
    from drumflow.case import CaseError

    with pytest.raises(CaseError):
        measure_command(str(DUMP), tmp_path / "missing.toml", None, "z", None, None, tmp_path)


def test_case_file_gives_geometry(tmp_path):
    case = tmp_path / "c.toml"
    case.write_text("[drum]\nradius_m = 0.04\nlength_m = 0.02\n[operation]\nspeed_rpm = 20.0\n[material]\nparticle_diameter_m = 0.002\n")
    m = measure_command(str(DUMP), case, None, "z", None, None, tmp_path / "o", None, 2e-5)
    assert m["geometry"]["source"] == "case" and m["omega_rad_s"] == pytest.approx(20 * 2 * math.pi / 60)
    assert "froude_modified" in m


def test_geometry_inferred_when_not_given(frames):
    # no radius, no speed: R = largest centre distance + particle radius, omega from the bed itself
    m = measure(frames)
    assert m["geometry"]["source"] == "inferred from the data"
    assert 0.039 < m["geometry"]["radius_m"] <= 0.0401
    assert m["omega_source"].startswith("measured") and m["omega_rad_s"] == m["omega_measured_rad_s"] > 0
    given = measure(frames, GEOM)
    assert abs(m["angle_of_repose_deg"] - given["angle_of_repose_deg"]) < 0.3


def test_same_bed_along_x_axis_measures_the_same(frames):
    # the drum turned so its axis is x: source (x, y, z) = (z_d, y_d, -x_d); centre given as (z, y)
    from drumflow.core.frames import ParticleFrames, make_frame

    turned = ParticleFrames(tuple(
        make_frame(f.time, f.id, np.column_stack([f.position[:, 2], f.position[:, 1], -f.position[:, 0]]),
                   np.column_stack([f.velocity[:, 2], f.velocity[:, 1], -f.velocity[:, 0]]), f.radius, f.type)
        for f in frames.frames))
    a = measure(frames, GEOM)
    b = measure(turned, DrumGeometry(0.04, axis="x", length_m=0.02, omega_rad_s=GEOM.omega_rad_s, axial_center_m=0.01))
    assert b["angle_of_repose_deg"] == pytest.approx(a["angle_of_repose_deg"], abs=1e-9)
    assert b["flowing_depth_m"] == pytest.approx(a["flowing_depth_m"], abs=1e-9)


def test_faster_liggghts_drum_is_cascading_and_slower_rolling(frames):
    # the same drum at 60 rpm (Fr = 0.16; in.drum with omega 6.2832, 100000 + 10000 steps, last 2
    # frames): an S-shaped surface, steeper than at 20 rpm (angle rises with speed, 004)
    fast = read_source(DUMP.parent / "liggghts_drum_60rpm_2frames.dump.gz", timestep_s=2e-5)
    m60 = measure(fast, DrumGeometry(0.04, length_m=0.02, omega_rad_s=2 * math.pi, axial_center_m=0.01))
    m20 = measure(frames, GEOM)
    assert m60["regime"] == "cascading" and m60["surface_s_index_deg"] > 5.0
    assert m20["regime"] == "rolling" and m20["surface_s_index_deg"] < 2.0
    assert m60["angle_of_repose_deg"] > m20["angle_of_repose_deg"] + 2.0


def test_without_timestep_no_time_in_seconds_is_claimed():
    m = measure(read_source(DUMP), GEOM)
    assert "simulated_time_s" not in m and m["time_unit"].startswith("timestep number")


def test_measure_command_is_typer_shaped(tmp_path):
    # registered on a throw-away typer app, as cli.py will do: options parse and run
    import typer
    from typer.testing import CliRunner

    app = typer.Typer()
    app.command("measure")(measure_command)
    app.command("noop")(lambda: None)
    res = CliRunner().invoke(app, ["measure", str(DUMP), "--radius", "0.04", "--length", "0.02", "--rpm", "20",
                                   "--dt", "2e-5", "--out", str(tmp_path / "cli")])
    assert res.exit_code == 0, res.output
    assert json.loads((tmp_path / "cli" / "metrics.json").read_text())["regime"] == "rolling"
    bad = CliRunner().invoke(app, ["measure", str(DUMP), "--radius", "0.03", "--out", str(tmp_path / "x")])
    assert bad.exit_code != 0 and "outside the drum radius" in str(bad.exception)
