"""A run stopped by SIGINT (Ctrl-C) or SIGTERM at any moment of its loop keeps a checkpoint of one
consistent instant, and ``--resume`` from it ends exactly where the uninterrupted run ends: the DEM's
particles bit for bit (same seed, one thread), the continuum's fields identically. A run stopped
before its end leaves no ``metrics.json``; ``--resume`` without a checkpoint stops with one line."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import tomli_w

DEM_CASE = {
    "drum": {"radius_m": 0.03, "length_m": 0.008, "end_walls": "periodic"},
    "material": {"name": "glass", "particle_diameter_m": 0.003, "youngs_modulus_pa": 5e6},
    "operation": {"speed_rpm": 20.0, "fill": 0.3},
    "model": {"kind": "dem", "dem": {"particle_count": 300, "duration_s": 0.4, "snapshot_interval_s": 0.05,
                                     "checkpoint_interval_s": 0.01, "settle_max_time_s": 0.3, "threads": 1,
                                     "progress": False, "random_seed": 7}},
    "output": {"figures": False},
}
CONTINUUM_CASE = {
    "material": {"name": "steel"},
    "operation": {"speed_rpm": 10.0, "fill": 0.25},
    "model": {"kind": "continuum", "continuum": {"cell_size_over_radius": 0.1, "duration_s": 0.8,
                                                 "checkpoint_interval_s": 0.02, "progress": False,
                                                 "stop_at_steady": False}},
    "output": {"figures": False},
}
WALL_CLOCK = ("wall_time_s", "wall_time_per_simulated_s", "drumflow_version")


def _drumflow(*args, **kwargs):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.Popen([sys.executable, "-m", "drumflow", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, **kwargs)


def _case_file(tmp_path: Path, data: dict, name: str) -> Path:
    path = tmp_path / f"{name}.toml"
    path.write_text(tomli_w.dumps(data))
    return path


def _interrupt_after_checkpoints(case: Path, out: Path, sig: int, writes: int) -> subprocess.CompletedProcess:
    """Start a run, send ``sig`` once its checkpoint has been rewritten ``writes`` times."""
    proc = _drumflow("run", str(case), "--out", str(out))
    ckpt = out / "checkpoints" / "checkpoint.npz"
    seen, last = 0, None
    deadline = time.monotonic() + 600
    while seen < writes and proc.poll() is None and time.monotonic() < deadline:
        stamp = ckpt.stat().st_mtime_ns if ckpt.exists() else None
        if stamp is not None and stamp != last:
            seen, last = seen + 1, stamp
        time.sleep(0.02)
    assert proc.poll() is None, "the run ended before it could be interrupted: make it longer"
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=600)
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr)


def _finish(case: Path, out: Path, *extra: str) -> dict:
    proc = _drumflow("run", str(case), "--out", str(out), *extra)
    stdout, stderr = proc.communicate(timeout=900)
    assert proc.returncode == 0, stderr
    metrics = json.loads((out / "metrics.json").read_text())
    return {k: v for k, v in metrics.items() if k not in WALL_CLOCK}


def _interrupted_run_resumes_to_the_same_end(tmp_path: Path, data: dict, sig: int, writes: int, snapshots: str) -> None:
    """Run ``data`` whole; run it again, signalled with ``sig`` after ``writes`` checkpoints, and
    resume it: the metrics and every snapshot file's arrays are equal, bit for bit."""
    case = _case_file(tmp_path, data, "case")
    reference = _finish(case, tmp_path / "whole")
    stopped = _interrupt_after_checkpoints(case, tmp_path / "cut", sig, writes)
    assert stopped.returncode == 130, stopped.stderr
    assert "Traceback" not in stopped.stderr and "--resume" in stopped.stderr
    assert not (tmp_path / "cut" / "metrics.json").exists()
    resumed = _finish(case, tmp_path / "cut", "--resume")
    assert resumed == reference
    for whole in sorted((tmp_path / "whole" / snapshots).glob("*.npz")):
        with np.load(whole) as a, np.load(tmp_path / "cut" / snapshots / whole.name) as b:
            for key in a.files:
                np.testing.assert_array_equal(a[key], b[key], err_msg=f"{whole.name}: {key}")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_dem_resumes_bit_identically_after_a_signal(tmp_path, sig):
    _interrupted_run_resumes_to_the_same_end(tmp_path, DEM_CASE, sig, writes=3, snapshots="particles")


def test_continuum_resumes_to_identical_fields_after_sigint(tmp_path):
    _interrupted_run_resumes_to_the_same_end(tmp_path, CONTINUUM_CASE, signal.SIGINT, writes=4, snapshots="snapshots")


def test_resume_without_a_checkpoint_stops_with_one_line(tmp_path):
    case = _case_file(tmp_path, CONTINUUM_CASE, "continuum")
    proc = _drumflow("run", str(case), "--out", str(tmp_path / "empty"), "--resume")
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode != 0
    lines = [line for line in stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "no checkpoint" in lines[0], stderr
    assert not (tmp_path / "empty" / "metrics.json").exists()
