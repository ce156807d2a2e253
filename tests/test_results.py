"""Result-folder writers: atomic replacement, no half-written files, finite metrics only."""

from __future__ import annotations

import json

import pytest

from drumflow.core.files import atomic_path, atomic_write_text, to_json_text, write_json


def test_atomic_write_replaces_the_file_whole(tmp_path):
    target = tmp_path / "metrics.json"
    write_json(target, {"a": 1})
    write_json(target, {"a": 2, "b": [1.5, 2.5]})
    assert json.loads(target.read_text()) == {"a": 2, "b": [1.5, 2.5]}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["metrics.json"]


def test_a_failure_while_writing_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "report.html"
    atomic_write_text(target, "old")
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half of the new")
            raise RuntimeError("interrupted")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.html"]


def test_metrics_refuse_nan_and_infinity():
    with pytest.raises(ValueError, match=r"metrics.zone.x = nan"):
        to_json_text({"zone": {"x": float("nan")}})
    with pytest.raises(ValueError, match="not finite"):
        to_json_text({"v": [1.0, float("inf")]})


def test_written_files_have_the_usual_permissions(tmp_path):
    import os
    import stat

    umask = os.umask(0)
    os.umask(umask)
    path = write_json(tmp_path / "m.json", {"a": 1})
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
