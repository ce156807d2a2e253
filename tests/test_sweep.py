"""Sweeps: design expansion, batch = ordinary runs, Dask execution, resumption and fault tolerance."""

from __future__ import annotations

import json
import os
import signal
import threading
import time

import numpy as np
import pytest

from drumflow.case import CaseError, build_case
from drumflow.sweep import run_sweep, sweep_from_data
from drumflow.sweep.spec import apply_overrides


def _spec(axes, **extra):
    return {"base": {"output": {"figures": False}}, "axis": axes, **extra}


def test_factorial_design_is_the_product_and_pairs_vary_together():
    sweep = sweep_from_data(_spec([
        {"field": "operation.speed_rpm", "values": [5, 10, 20]},
        {"field": "material.mu_s", "values": [0.30, 0.35], "pair": "friction"},
        {"field": "material.mu_d", "values": [0.60, 0.70], "pair": "friction"},
        {"field": "operation.fill", "linear": {"start": 0.2, "stop": 0.4, "num": 3}},
    ]))
    assert len(sweep.points) == 3 * 2 * 3  # the pair is one dimension
    pairs = {(p.overrides["material.mu_s"], p.overrides["material.mu_d"]) for p in sweep.points}
    assert pairs == {(0.30, 0.60), (0.35, 0.70)}
    assert sorted({p.overrides["operation.fill"] for p in sweep.points}) == pytest.approx([0.2, 0.3, 0.4])


def test_latin_hypercube_puts_one_point_in_every_stratum_of_every_axis():
    n = 50
    sweep = sweep_from_data(_spec(
        [{"field": "operation.speed_rpm", "linear": {"start": 1, "stop": 51, "num": 2}},
         {"field": "operation.fill", "log": {"start": 0.01, "stop": 0.5, "num": 2}}],
        design={"kind": "latin_hypercube", "samples": n, "seed": 3},
    ))
    speed = np.array([p.overrides["operation.speed_rpm"] for p in sweep.points])
    strata = np.floor((speed - 1) / 50 * n).astype(int)
    assert sorted(strata) == list(range(n))  # one sample per equal-width stratum
    fill = np.array([p.overrides["operation.fill"] for p in sweep.points])
    log_strata = np.floor(np.log(fill / 0.01) / np.log(50) * n).astype(int)
    assert sorted(log_strata) == list(range(n))  # log axis: equal strata in log space


@pytest.mark.parametrize("axes, needle", [
    ([{"field": "operation.sped_rpm", "values": [1, 2]}], "operation.sped_rpm: unknown key"),
    ([{"field": "operation.fill", "values": [0.1], "pair": "a"},
      {"field": "operation.speed_rpm", "values": [1, 2], "pair": "a"}], "paired axes need equal lengths"),
    ([{"field": "operation.fill"}], "exactly one of values, linear, log"),
])
def test_invalid_sweep_stops_before_any_work(axes, needle):
    with pytest.raises(CaseError, match=needle):
        sweep_from_data(_spec(axes))


def test_batch_evaluation_equals_ordinary_analytic_runs():
    from drumflow.models.analytic.batch import evaluate_batch
    from drumflow.models.analytic.model import analytic_answers, analytic_metrics

    cases = [build_case(apply_overrides({}, o)) for o in (
        {"operation.speed_rpm": 3.0, "operation.fill": 0.3},
        {"operation.speed_rpm": 25.0, "material.name": "steel", "fluid.name": "water"},
        {"operation.speed_rpm": 150.0, "operation.fill": 0.2, "drum.radius_m": 0.3},
    )]
    for case, batch in zip(cases, evaluate_batch(cases)):
        single = analytic_metrics(analytic_answers(case))
        for key, value in batch.items():
            assert single[key] == (pytest.approx(value, rel=1e-12) if isinstance(value, float) else value), key


def test_analytic_sweep_of_10000_points_is_batched_and_a_rerun_does_nothing(tmp_path):
    spec = _spec([{"field": "operation.speed_rpm", "log": {"start": 0.05, "stop": 200, "num": 100}},
                  {"field": "operation.fill", "linear": {"start": 0.01, "stop": 0.99, "num": 100}}])
    first = run_sweep(sweep_from_data(spec), tmp_path, progress=False)
    assert first.mode == "batch" and first.points_run == 10_000 and first.counts == {"complete": 10_000}
    assert {"slumping", "rolling", "cascading", "cataracting", "centrifuging"} <= set(first.frame["regime"])
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "sweep.nc")
    assert ds["froude"].dims == ("operation__speed_rpm", "operation__fill")
    # Fr = omega^2 R / g on the grid
    omega = ds["operation__speed_rpm"].values * 2 * np.pi / 60
    assert np.allclose(ds["froude"].values[:, 0], omega**2 * 0.075 / 9.80665)
    assert (tmp_path / "figures" / "regime_map.png").is_file()
    second = run_sweep(sweep_from_data(spec), tmp_path, progress=False)
    assert second.points_run == 0 and len(second.frame) == 10_000


def test_runs_on_dask_record_failures_and_resume(tmp_path):
    spec = _spec([{"field": "operation.fill", "values": [0.2, 0.3, 1.2]}],
                 execution={"mode": "runs"})
    result = run_sweep(sweep_from_data(spec), tmp_path, workers=2, progress=False)
    assert result.counts == {"complete": 2, "failed": 1}
    failed = result.frame[result.frame["status"] == "failed"].iloc[0]
    assert "operation.fill = 1.2" in failed["message"]
    for pid in ("p000000", "p000001"):  # ordinary result folders
        folder = tmp_path / "points" / pid
        assert json.loads((folder / "status.json").read_text())["status"] == "complete"
        assert (folder / "metrics.json").is_file() and (folder / "case.toml").is_file()
    # an interrupted point (no status.json) is run again; finished ones are not
    (tmp_path / "points" / "p000001" / "status.json").unlink()
    again = run_sweep(sweep_from_data(spec), tmp_path, workers=1, progress=False)
    assert again.points_run == 1 and again.counts == {"complete": 2, "failed": 1}
    assert run_sweep(sweep_from_data(spec), tmp_path, workers=1, progress=False).points_run == 0


def test_a_killed_worker_does_not_lose_points(tmp_path):
    from dask.distributed import Client, LocalCluster

    spec = _spec([{"field": "operation.speed_rpm", "linear": {"start": 4, "stop": 26, "num": 12}}],
                 execution={"mode": "runs", "point_figures": True, "max_retries": 3})
    sweep = sweep_from_data(spec)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:  # closed again: the sweep connects with its own client
            pids = list(client.run(os.getpid).values())
        killed = []

        def kill_one_worker_after_the_first_point():
            deadline = time.time() + 120
            while time.time() < deadline and not list((tmp_path / "points").glob("*/status.json")):
                time.sleep(0.05)
            finished_before_kill = len(list((tmp_path / "points").glob("*/status.json")))
            os.kill(pids[0], signal.SIGKILL)
            killed.append(finished_before_kill)

        killer = threading.Thread(target=kill_one_worker_after_the_first_point, daemon=True)
        killer.start()
        result = run_sweep(sweep, tmp_path, scheduler=cluster.scheduler_address, progress=False)
        killer.join(timeout=5)
    assert killed, "the worker was not killed"
    assert killed[0] < 12, "the sweep had finished before the worker was killed"
    remaining = [p for p in sweep.points if (tmp_path / "points" / p.point_id / "status.json").is_file()]
    assert len(remaining) == 12
    assert result.counts == {"complete": 12}


def _statuses(folder):
    return {p.parent.name: json.loads(p.read_text()) for p in (folder / "points").glob("*/status.json")}


def test_ctrl_c_keeps_the_finished_points_and_a_rerun_does_the_others(tmp_path):
    """Ctrl-C at a terminal reaches the sweep and its worker processes at once: the points finished
    by then stay finished, none is recorded as failed (today: 'ConnectionPool is closed'), and the
    same sweep run again does only the points not done."""
    import psutil

    from drumflow.sweep import SweepInterrupted

    spec = _spec([{"field": "operation.speed_rpm", "linear": {"start": 4, "stop": 26, "num": 12}}],
                 execution={"mode": "runs", "point_figures": True})
    sweep = sweep_from_data(spec)
    sent = []

    def ctrl_c_after_the_first_point():
        deadline = time.time() + 120
        while time.time() < deadline and not list((tmp_path / "points").glob("*/status.json")):
            time.sleep(0.02)
        sent.append(len(_statuses(tmp_path)))
        for child in psutil.Process().children(recursive=True):  # the workers, as a terminal would
            child.send_signal(signal.SIGINT)
        os.kill(os.getpid(), signal.SIGINT)

    interrupter = threading.Thread(target=ctrl_c_after_the_first_point, daemon=True)
    interrupter.start()
    with pytest.raises(SweepInterrupted, match=r"sweep interrupted: \d+ of 12 points finished"):
        run_sweep(sweep, tmp_path, workers=2, progress=False)
    interrupter.join(timeout=5)
    assert sent and sent[0] < 12, "the sweep had finished before Ctrl-C"
    finished = _statuses(tmp_path)
    assert finished and len(finished) < 12
    assert {r["status"] for r in finished.values()} == {"complete"}, finished
    written = {pid: (tmp_path / "points" / pid / "status.json").stat().st_mtime_ns for pid in finished}
    table = (tmp_path / "sweep.csv").read_text()
    assert "ConnectionPool" not in table and "failed" not in table
    assert table.count("not_done") == 12 - len(finished)

    again = run_sweep(sweep, tmp_path, workers=2, progress=False)
    assert again.points_run == 12 - len(finished) and again.counts == {"complete": 12}
    for pid, mtime in written.items():  # the finished points were not run again
        assert (tmp_path / "points" / pid / "status.json").stat().st_mtime_ns == mtime
    assert not [p for p in tmp_path.rglob("*") if ".tmp-" in p.name]


def test_a_point_does_not_use_the_cluster_inside_its_run(tmp_path, monkeypatch):
    """Inside a point Dask's scheduler is the synchronous one: xarray's NetCDF write takes a local
    lock, not a distributed one through a scheduler that may be shutting down."""
    from dask.distributed import Client, LocalCluster
    from xarray.backends.locks import get_dask_scheduler

    from drumflow import api
    from drumflow.sweep.execute import read_status, run_point
    from drumflow.sweep.spec import Point

    seen = []

    def fake_run(case, out):
        seen.append(get_dask_scheduler())
        return api.RunOutput(out, {"model": "analytic"})

    monkeypatch.setattr(api, "run", fake_run)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            outside = client.submit(get_dask_scheduler, pure=False).result()
            record = client.submit(run_point, {}, Point(0, {}, None), str(tmp_path / "p"), False).result()
    assert outside == "distributed" and seen == ["threaded"]
    assert record["status"] == "complete" and read_status(tmp_path / "p") == record


def test_a_status_file_that_is_not_a_finished_record_is_not_done(tmp_path):
    from drumflow.sweep.execute import read_status

    (tmp_path / "status.json").write_text('{"status": "running"}')
    assert read_status(tmp_path) is None
    (tmp_path / "status.json").write_text('{"status": "comp')  # a torn file of another writer
    assert read_status(tmp_path) is None
    (tmp_path / "status.json").write_text('{"status": "failed", "message": "invalid case: x"}')
    assert read_status(tmp_path)["status"] == "failed"


def test_a_sweep_removes_the_temporaries_a_killed_earlier_run_left_in_its_folder(tmp_path):
    import subprocess
    import sys

    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()  # a writer that no longer runs
    (tmp_path / "figures").mkdir()
    left = [tmp_path / f".sweep.tmp-{gone.pid}-abcdefgh.csv",
            tmp_path / "figures" / f".regime_map.tmp-{gone.pid}-abcdefgh.png"]
    for path in left:
        path.write_text("half")
    spec = _spec([{"field": "operation.fill", "values": [0.2, 0.3]}], execution={"mode": "batch"})
    run_sweep(sweep_from_data(spec), tmp_path, progress=False)
    assert not [p for p in tmp_path.rglob("*") if ".tmp-" in p.name]
