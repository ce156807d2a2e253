"""End-view images rendered from known particles (bright grains on a dark drum with a bright rim,
Gaussian blur and noise) are measured within 1 deg of the particles' own mid-chord angle; the drum
circle is found automatically (the inner edge of the rim); a PNG series goes through measure()."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

from drumflow import api
from drumflow.core.frames import DrumGeometry, ParticleFrames, prepare_frames
from drumflow.measure.image import find_drum_circle, image_surface, render_end_view
from drumflow.measure.measure import analyse_particles
from drumflow.measure.synthetic import synthetic_bed
from drumflow.measure.readers import read_source

R = 0.075
DUMP = Path(__file__).resolve().parents[1] / "data" / "liggghts_drum_20rpm.dump.gz"


@pytest.mark.parametrize("angle", [24.0, 36.0, 44.0])
def test_rendered_bed_angle_within_one_degree(angle):
    fr = synthetic_bed(R, 0.03, 0.3, angle, 0.002, 1.0, 0.01, 0.3, n_frames=1, seed=int(angle))
    g = DrumGeometry(R, length_m=0.03, omega_rad_s=1.0)
    particle_angle = analyse_particles(fr, g).metrics["angle_of_repose_fit_deg"]
    img, true_circle = render_end_view(prepare_frames(fr, g), R, blur_px=1.5, noise=0.08, seed=2)
    c = find_drum_circle(img)
    assert math.hypot(c.cx - true_circle.cx, c.cy - true_circle.cy) < 1.0 and abs(c.r - true_circle.r) < 1.5
    s = image_surface(img, c, R)
    assert abs(s.angle_fit_deg - particle_angle) < 1.0
    assert s.rises_towards_positive_x
    # mirror view (from -z): the same angle, the surface rising the other way
    sm = image_surface(img[:, ::-1], find_drum_circle(img[:, ::-1]), R, mirror=True)
    assert abs(sm.angle_fit_deg - particle_angle) < 1.0 and sm.rises_towards_positive_x


def test_png_series_of_a_liggghts_bed_through_measure(tmp_path):
    fr = read_source(DUMP, timestep_s=2e-5)
    g = DrumGeometry(0.04, length_m=0.02, omega_rad_s=2.0944, axial_center_m=0.01)
    particle_angle = analyse_particles(fr, g).metrics["angle_of_repose_fit_deg"]
    dfr = prepare_frames(fr, g)
    for k, f in enumerate(dfr.frames):
        img, _ = render_end_view(ParticleFrames((f,)), 0.04, blur_px=1.5, noise=0.08, seed=k)
        mpimg.imsave(tmp_path / f"frame_{k:02d}.png", img, cmap="gray", vmin=0, vmax=1)
    m = api.measure(str(tmp_path / "frame_*.png"), out=tmp_path / "out", geometry=DrumGeometry(0.04))
    assert m["source_kind"] == "image" and m["n_frames"] == 5 and m["model"] == "measured"
    assert abs(m["angle_of_repose_deg"] - particle_angle) < 1.0
    assert m["angle_of_repose_stderr_deg"] > 0 and m["regime"] == "rolling"
    assert (tmp_path / "out" / "metrics.json").is_file() and (tmp_path / "out" / "figures" / "image_surface.png").is_file()


def test_given_circle_and_command(tmp_path):
    from drumflow.cli import measure_command

    fr = synthetic_bed(R, 0.03, 0.3, 30.0, 0.002, 1.0, 0.01, 0.3, n_frames=1, seed=30)
    g = DrumGeometry(R, length_m=0.03, omega_rad_s=1.0)
    img, c = render_end_view(prepare_frames(fr, g), R, blur_px=1.5, noise=0.08, seed=3)
    mpimg.imsave(tmp_path / "end.png", img, cmap="gray", vmin=0, vmax=1)
    particle_angle = analyse_particles(fr, g).metrics["angle_of_repose_fit_deg"]
    m = measure_command(str(tmp_path / "end.png"), None, R, "z", None, 10.0, tmp_path / "o", None, None,
                        f"{c.cx},{c.cy},{c.r}")
    assert m["drum_circle_px"] == {"cx": c.cx, "cy": c.cy, "r": c.r}
    assert abs(m["angle_of_repose_deg"] - particle_angle) < 1.0
    with pytest.raises(ValueError, match="--circle '1,2'"):
        measure_command(str(tmp_path / "end.png"), None, R, "z", None, 10.0, tmp_path / "o", None, None, "1,2")
