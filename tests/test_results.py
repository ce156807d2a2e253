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


def test_a_temporary_is_hidden_and_names_its_writer_and_keeps_the_suffix(tmp_path):
    import os
    import re

    with atomic_path(tmp_path / "metrics.json") as tmp:
        assert re.fullmatch(rf"\.metrics\.tmp-{os.getpid()}-[a-z0-9_]{{8}}\.json", tmp.name), tmp.name


def _killed_writer_leaves_a_temporary(folder):
    """A process killed (SIGKILL) while it writes ``folder/fields.nc``: its temporary stays."""
    import subprocess
    import sys

    code = (
        "import sys, time\n"
        "from drumflow.core.files import atomic_path\n"
        f"with atomic_path({str(folder / 'fields.nc')!r}) as tmp:\n"
        "    tmp.write_text('half')\n"
        "    print(tmp, flush=True)\n"
        "    time.sleep(60)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    from pathlib import Path

    leftover = Path(proc.stdout.readline().strip())
    proc.kill()
    proc.wait()
    proc.stdout.close()
    assert leftover.is_file()
    return leftover


def test_the_next_run_removes_the_temporaries_of_a_killed_run_and_keeps_live_ones(tmp_path):
    import os
    import time

    from drumflow.core.files import clean_stale_temporaries

    (tmp_path / "figures").mkdir()
    dead = _killed_writer_leaves_a_temporary(tmp_path)
    dead_in_sub = _killed_writer_leaves_a_temporary(tmp_path / "figures")
    started = time.time()
    live_other = tmp_path / f".case.tmp-{os.getppid()}-abcdefgh.toml"  # the parent is alive
    mine_now = tmp_path / f".log.tmp-{os.getpid()}-abcdefgh.txt"  # this process, writing now
    mine_before = tmp_path / f".report.tmp-{os.getpid()}-abcdefgh.html"  # our pid, but from before
    legacy_old = tmp_path / ".metrics.tmp-k2x9q0ab.json"  # an earlier version's name
    legacy_new = tmp_path / ".speed.tmp-k2x9q0ab.png"
    kept = [tmp_path / "metrics.json", tmp_path / ".hidden", tmp_path / "a.tmp-1-abcdefgh.json"]
    for path in (live_other, mine_now, mine_before, legacy_old, legacy_new, *kept):
        path.write_text("x")
    for path in (mine_before, legacy_old):
        os.utime(path, (started - 100, started - 100))
    os.utime(legacy_new, (started + 1, started + 1))
    removed = clean_stale_temporaries(tmp_path, started_at=started, recursive=False)
    assert set(removed) == {dead, mine_before, legacy_old}
    assert dead_in_sub.exists()  # not recursive: the sub-folder is left as it is
    assert clean_stale_temporaries(tmp_path, started_at=started) == [dead_in_sub]
    for path in (live_other, mine_now, legacy_new, *kept):
        assert path.exists(), path
    assert clean_stale_temporaries(tmp_path / "no-such-folder") == []
