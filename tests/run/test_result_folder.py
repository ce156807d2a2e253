"""The result folder a run leaves: hidden temporaries of a killed run are removed by the next run in
the folder, and a run that stops before its end leaves no ``metrics.json`` (not even an older one)."""

from __future__ import annotations

import pytest

from drumflow import api
from drumflow.case import build_case
from drumflow.run.checkpoint import CheckpointMissing


def test_the_next_run_removes_a_killed_runs_temporaries(tmp_path):
    dead_writer = 2**22 + 12345  # above Linux's default pid_max: no such process
    stale = tmp_path / f".metrics.tmp-{dead_writer}-abcd1234.json"
    stale.write_text("{half")
    api.run(build_case({"model": {"kind": "analytic"}, "output": {"figures": False}}), out=tmp_path)
    assert not stale.exists()
    assert (tmp_path / "metrics.json").exists()


def test_a_refused_resume_leaves_no_metrics(tmp_path):
    case = build_case({"model": {"kind": "analytic"}, "output": {"figures": False}})
    api.run(case, out=tmp_path)
    assert (tmp_path / "metrics.json").exists()
    continuum = build_case({"model": {"kind": "continuum", "continuum": {"progress": False}},
                            "output": {"figures": False}})
    with pytest.raises(CheckpointMissing, match="no checkpoint"):
        api.run(continuum, out=tmp_path, resume=True)
    assert not (tmp_path / "metrics.json").exists()
