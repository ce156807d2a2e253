"""Every damaged or wrong source a user can give ``drumflow measure`` is one line on stderr, with a
non-zero exit code and no traceback: random bytes or text named .png / .jpg, an empty or truncated
.vtp, an empty folder, a damaged dump. One case also runs as a real process (``python -m drumflow``)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drumflow.cli import app
from drumflow.core.frames import make_frame
from drumflow.run.vtk import write_vtp


def _vtp_bytes(tmp_path: Path) -> bytes:
    rng = np.random.default_rng(1)
    n = 30
    frame = make_frame(0.5, np.arange(n), rng.uniform(-0.01, 0.01, (n, 3)), rng.normal(size=(n, 3)), np.full(n, 1e-3))
    return write_vtp(tmp_path / "whole.vtp", frame).read_bytes()


def _sources(tmp_path: Path) -> dict[str, Path]:
    rng = np.random.default_rng(0)
    out = {}
    for name, data in (("random.png", rng.bytes(4096)), ("text.png", b"this is not a picture\n"),
                       ("random.jpg", rng.bytes(4096)), ("text.jpg", b"nor is this\n" * 20),
                       ("empty.vtp", b""), ("random.dump", rng.bytes(2048))):
        out[name] = tmp_path / name
        out[name].write_bytes(data)
    whole = _vtp_bytes(tmp_path)
    out["truncated_xml.vtp"] = tmp_path / "truncated_xml.vtp"
    out["truncated_xml.vtp"].write_bytes(whole[: len(whole) // 3])
    out["truncated_data.vtp"] = tmp_path / "truncated_data.vtp"  # XML whole, an array's base64 cut short
    text = whole.decode()
    cut = text.index('Name="velocity"')
    start = text.index(">", cut) + 1
    end = text.index("</DataArray>", start)
    out["truncated_data.vtp"].write_text(text[:start] + text[start:start + (end - start) // 2] + text[end:])
    png = tmp_path / "cut.png"  # a real PNG signature, the rest cut off
    png.write_bytes(b"\x89PNG\r\n\x1a\n" + rng.bytes(40))
    out["cut.png"] = png
    empty = tmp_path / "empty_folder"
    empty.mkdir()
    out["empty_folder"] = empty
    return out


CASES = ["random.png", "text.png", "random.jpg", "text.jpg", "cut.png", "empty.vtp", "truncated_xml.vtp",
         "truncated_data.vtp", "empty_folder", "random.dump"]


@pytest.mark.parametrize("name", CASES)
def test_bad_source_is_one_line_without_traceback(tmp_path, name):
    source = _sources(tmp_path)[name]
    res = CliRunner().invoke(app, ["measure", str(source), "--radius", "0.04", "--out", str(tmp_path / "out")])
    assert res.exit_code != 0
    assert isinstance(res.exception, SystemExit), f"unhandled {type(res.exception).__name__}: {res.exception}"
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.output, res.output
    assert source.name in lines[0]  # the message names the file
    assert not (tmp_path / "out" / "metrics.json").exists()


def test_bad_source_in_a_real_process(tmp_path):
    source = _sources(tmp_path)["text.png"]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(Path(__file__).resolve().parents[2] / "src"),
                                                       os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run([sys.executable, "-m", "drumflow", "measure", str(source), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "text.png" in proc.stderr and "not a PNG or JPEG image" in proc.stderr
