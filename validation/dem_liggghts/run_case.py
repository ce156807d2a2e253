"""Run one or more cases of the drumflow-vs-LIGGGHTS comparison end to end:

1. the wall meshes (``make_meshes.py``, into ``<out>/meshes/``);
2. LIGGGHTS 3.8 on one core: ``liggghts -in in.drum_compare -log ... -var ...`` -> the dump
   ``<out>/<case>/liggghts/particles.dump`` (frames every 0.05 s over the last 1.5 s of turning);
3. drumflow: ``drumflow run cases/<case>.toml --out <out>/<case>/drumflow`` (one thread);
4. ``drumflow measure`` on both, with the same options (``--radius --length --rpm --dt``) and the
   same frames (t = 1.5 ... 3.0 s after the drum starts): the dump, and a .pvd listing drumflow's
   snapshots of that window (``<out>/<case>/drumflow_window.pvd``) -> ``<out>/<case>/measure_liggghts``
   and ``<out>/<case>/measure_drumflow``.

A step whose output exists is skipped (LIGGGHTS: the dump and the marker ``liggghts/finished.json``
this runner writes after a clean run; drumflow: its ``metrics.json``, written only by a finished
run -- an interrupted one is resumed from its checkpoint; measure: ``metrics.json``). Wall times, commands and the LIGGGHTS checks (particles
inserted, atoms lost, frames dumped, throughput) go to ``<out>/<case>/run_record.json``.

    python validation/dem_liggghts/run_case.py slice_10rpm_E5e6 [more cases | all]
    python validation/dem_liggghts/run_case.py all --list          # the cases and their commands

Shortened runs (a smoke test) need their own output root so that they never pass for full ones:

    python validation/dem_liggghts/run_case.py slice_10rpm_E5e6 --out-root /tmp/dl_smoke \
        --settle 0.02 --turn 0.1 --window 0.05
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cases import CASES, FULL, HERE, REPO, Case, Plan, drumflow_toml, liggghts_vars, out_dir, toml_path  # noqa: E402
from make_meshes import write_meshes  # noqa: E402

INPUT = HERE / "in.drum_compare"


def _drumflow_exe() -> list[str]:
    exe = shutil.which("drumflow")
    return [exe] if exe else [sys.executable, "-m", "drumflow"]


def _record(cdir: Path) -> dict:
    p = cdir / "run_record.json"
    return json.loads(p.read_text()) if p.exists() else {}


def _save_record(cdir: Path, rec: dict) -> None:
    """Merge this process's entries into ``run_record.json`` (re-read first: the LIGGGHTS and the
    drumflow step of a case may run in two processes at once)."""
    cdir.mkdir(parents=True, exist_ok=True)
    merged = dict(_record(cdir), **rec)
    tmp = cdir / f"run_record.json.{os.getpid()}.tmp"
    tmp.write_text(json.dumps(merged, indent=1) + "\n")
    tmp.replace(cdir / "run_record.json")


def _run(cmd: list[str], stdout_path: Path, env: dict | None = None) -> tuple[int, float]:
    """Run ``cmd`` (stdout and stderr to ``stdout_path``); (return code, wall seconds)."""
    stdout_path.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with open(stdout_path, "w") as fh:
        rc = subprocess.call([str(c) for c in cmd], stdout=fh, stderr=subprocess.STDOUT, cwd=REPO,
                             env=dict(os.environ, **(env or {})))
    return rc, time.perf_counter() - t0


# ------------------------------------------------------------------ LIGGGHTS
def liggghts_command(case: Case, out_root: Path, plan: Plan) -> list[str]:
    ldir = out_dir(case, out_root) / "liggghts"
    cmd = ["liggghts", "-in", str(INPUT), "-log", str(ldir / "log.liggghts")]
    for k, v in liggghts_vars(case, Path(out_root) / "meshes", ldir / "particles.dump", plan).items():
        cmd += ["-var", k, v]
    return cmd


def liggghts_done(ldir: Path) -> bool:
    """Whether a LIGGGHTS run finished here: its dump and the marker this runner writes after it
    (LIGGGHTS 3.8 writes no closing line to its log)."""
    return (ldir / "particles.dump").exists() and (ldir / "finished.json").exists()


def liggghts_checks(case: Case, ldir: Path, plan: Plan) -> dict:
    """What the log and the dump say: particles inserted, atoms at the end, lost-atom warnings,
    frames dumped, and the throughput of the turning runs."""
    log = (ldir / "log.liggghts").read_text()
    inserted = [int(m) for m in re.findall(r"a total of (\d+) particle templates", log)]
    loops = [(float(t), int(s), int(n)) for t, s, n in
             re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", log)]
    lost = len(re.findall(r"Lost atoms", log))
    with open(ldir / "particles.dump") as fh:
        frames = sum(1 for line in fh if line.startswith("ITEM: TIMESTEP"))
    turning = loops[1:]  # the settling run (with the insertion) first
    psteps = sum(s * n for _, s, n in turning)
    secs = sum(t for t, _, _ in turning)
    out = {"inserted": inserted[-1] if inserted else 0, "requested": case.n_particles,
           "atoms_at_end": loops[-1][2] if loops else 0, "lost_atom_warnings": lost,
           "frames_dumped": frames, "frames_expected": int(round(plan.window_s / plan.frame_s)) + 1,
           "loop_time_s": [t for t, _, _ in loops],
           "particle_steps_per_s_turning": psteps / secs if secs > 0 else None}
    out["ok"] = bool(out["inserted"] == case.n_particles and out["atoms_at_end"] == case.n_particles
                     and lost == 0 and frames == out["frames_expected"])
    return out


def run_liggghts(case: Case, out_root: Path, plan: Plan, rec: dict) -> bool:
    ldir = out_dir(case, out_root) / "liggghts"
    if liggghts_done(ldir):
        print(f"  liggghts: done before ({ldir / 'particles.dump'}), skipped")
        return True
    if shutil.which("liggghts") is None:
        print("  liggghts: not found (apt-get install -y liggghts)")
        return False
    ldir.mkdir(parents=True, exist_ok=True)
    (ldir / "particles.dump").unlink(missing_ok=True)  # a partial dump of an interrupted run
    cmd = liggghts_command(case, out_root, plan)
    print("  liggghts: " + " ".join(cmd))
    rc, wall = _run(cmd, ldir / "screen.txt", env={"OMP_NUM_THREADS": "1"})
    rec["liggghts"] = {"command": cmd, "rc": rc, "wall_s": wall}
    ok = rc == 0 and (ldir / "particles.dump").exists() and "ERROR" not in (ldir / "screen.txt").read_text()
    if ok:
        checks = rec["liggghts"]["checks"] = liggghts_checks(case, ldir, plan)
        (ldir / "finished.json").write_text(json.dumps({"wall_s": wall, "checks": checks}, indent=1) + "\n")
        print(f"  liggghts: {wall:.0f} s; checks {json.dumps(checks)}")
        if not checks["ok"]:
            print("  liggghts: WARNING: a check failed (particles inserted / lost / frames), see run_record.json")
    else:
        print(f"  liggghts: FAILED (rc {rc}), see {ldir / 'screen.txt'}")
    return ok


# ------------------------------------------------------------------ drumflow
def run_drumflow(case: Case, out_root: Path, plan: Plan, rec: dict) -> bool:
    cdir = out_dir(case, out_root)
    ddir = cdir / "drumflow"
    if (ddir / "metrics.json").exists():
        print(f"  drumflow: done before ({ddir}), skipped")
        return True
    if plan == FULL and Path(out_root).resolve() == (HERE / "out").resolve():
        toml = toml_path(case)
    else:  # shortened or elsewhere: a copy of the case with this plan
        toml = cdir / "drumflow_case.toml"
        toml.write_text(drumflow_toml(case, plan, str(ddir)))
    cmd = _drumflow_exe() + ["run", str(toml), "--out", str(ddir)]
    if (ddir / "checkpoints" / "checkpoint.npz").exists():
        cmd.append("--resume")
    print("  drumflow: " + " ".join(cmd))
    rc, wall = _run(cmd, cdir / "drumflow_stdout.txt")
    ok = rc == 0 and (ddir / "metrics.json").exists()
    rec["drumflow"] = {"command": cmd, "rc": rc, "wall_s": wall}
    if ok:
        m = json.loads((ddir / "metrics.json").read_text())
        rec["drumflow"]["model_wall_time_s"] = m.get("wall_time_s")
        log = (ddir / "log.txt").read_text()
        rates = re.findall(r"particles in [0-9.eE+-]+ s = ([0-9.eE+-]+) particle-steps/s", log)
        rate = rec["drumflow"]["particle_steps_per_s_turning"] = float(rates[-1]) if rates else None
        print(f"  drumflow: {wall:.0f} s; turning at {rate} particle-steps/s")
    else:
        tail = (cdir / "drumflow_stdout.txt").read_text().strip().splitlines()[-3:]
        rec["drumflow"]["stopped"] = " | ".join(tail)
        print(f"  drumflow: FAILED (rc {rc}): {' | '.join(tail)}")
    return ok


def drumflow_window_pvd(case: Case, out_root: Path, plan: Plan) -> Path:
    """A .pvd of drumflow's snapshots in the measured window, paths relative to the case folder
    (``drumflow measure <result folder>`` would read every snapshot from t = 0)."""
    cdir = out_dir(case, out_root)
    src = cdir / "drumflow" / "particles" / "particles.pvd"
    sets = ET.parse(src).getroot().findall("./Collection/DataSet")
    eps = 0.25 * plan.frame_s
    keep = [(float(d.get("timestep")), d.get("file")) for d in sets
            if float(d.get("timestep")) >= plan.window_start_s - eps]
    root = ET.Element("VTKFile", type="Collection", version="0.1")
    coll = ET.SubElement(root, "Collection")
    for t, f in sorted(keep):
        ET.SubElement(coll, "DataSet", timestep=repr(t), group="", part="0", file=f"drumflow/particles/{f}")
    path = cdir / "drumflow_window.pvd"
    ET.ElementTree(root).write(path, xml_declaration=True, encoding="utf-8")
    return path


# ------------------------------------------------------------------ measure
def measure_options(case: Case) -> list[str]:
    return ["--radius", repr(0.075), "--length", repr(case.length_m), "--rpm", repr(case.rpm),
            "--dt", f"{case.time_step_s:.3g}"]


def run_measure(case: Case, out_root: Path, plan: Plan, which: str, rec: dict) -> bool:
    cdir = out_dir(case, out_root)
    mdir = cdir / f"measure_{which}"
    if (mdir / "metrics.json").exists():
        print(f"  measure {which}: done before ({mdir}), skipped")
        return True
    source = cdir / "liggghts" / "particles.dump" if which == "liggghts" else drumflow_window_pvd(case, out_root, plan)
    cmd = _drumflow_exe() + ["measure", str(source)] + measure_options(case) + ["--out", str(mdir)]
    print(f"  measure {which}: " + " ".join(cmd))
    rc, wall = _run(cmd, cdir / f"measure_{which}_stdout.txt")
    ok = rc == 0 and (mdir / "metrics.json").exists()
    rec[f"measure_{which}"] = {"command": cmd, "rc": rc, "wall_s": wall}
    if not ok:
        print(f"  measure {which}: FAILED (rc {rc}), see {cdir / f'measure_{which}_stdout.txt'}")
    return ok


def run_case(case: Case, out_root: Path, plan: Plan, steps: set[str]) -> bool:
    cdir = out_dir(case, out_root)
    before = _record(cdir).get("plan")
    if before is not None and before != dict(plan.__dict__):
        print(f"{case.name}: {cdir} holds a run of another plan ({before}); use another --out-root")
        return False
    rec = {"case": case.name, "plan": dict(plan.__dict__)}  # this process's entries, merged on save
    print(f"{case.name}:")
    ok = True
    try:
        if "liggghts" in steps:
            ok &= run_liggghts(case, out_root, plan, rec)
            _save_record(cdir, rec)
        if "drumflow" in steps:
            ok &= run_drumflow(case, out_root, plan, rec)
            _save_record(cdir, rec)
        if "measure" in steps:
            if liggghts_done(cdir / "liggghts"):
                ok &= run_measure(case, out_root, plan, "liggghts", rec)
            if (cdir / "drumflow" / "metrics.json").exists():
                ok &= run_measure(case, out_root, plan, "drumflow", rec)
    finally:
        _save_record(cdir, rec)
    return ok


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Run drumflow-vs-LIGGGHTS comparison cases (see the module docstring).")
    ap.add_argument("cases", nargs="+", help=f"case names or 'all': {', '.join(CASES)}")
    ap.add_argument("--out-root", type=Path, default=None, help="output root (default validation/dem_liggghts/out)")
    ap.add_argument("--settle", type=float, help=f"settling time [s] (default {FULL.settle_s})")
    ap.add_argument("--turn", type=float, help=f"turning time [s] (default {FULL.turn_s})")
    ap.add_argument("--window", type=float, help=f"measured window at the end [s] (default {FULL.window_s})")
    ap.add_argument("--frame", type=float, help=f"frame interval [s] (default {FULL.frame_s})")
    ap.add_argument("--steps", default="liggghts,drumflow,measure", help="which steps (comma-separated)")
    ap.add_argument("--list", action="store_true", help="print the cases and their commands, run nothing")
    a = ap.parse_args(argv)
    names = list(CASES) if a.cases == ["all"] else a.cases
    unknown = [n for n in names if n not in CASES]
    if unknown:
        ap.error(f"unknown case(s) {', '.join(unknown)}; known: {', '.join(CASES)}")
    plan = replace(FULL, **{k: v for k, v in (("settle_s", a.settle), ("turn_s", a.turn), ("window_s", a.window),
                                             ("frame_s", a.frame)) if v is not None})
    if plan != FULL and a.out_root is None:
        ap.error("a shortened plan needs its own --out-root (so it never passes for a full run)")
    if plan.window_s > plan.turn_s:
        ap.error("--window must not exceed --turn")
    out_root = (a.out_root or HERE / "out").resolve()
    if a.list:
        for n in names:
            c = CASES[n]
            print(f"{n}: N {c.n_particles}, L {c.length_m} m, E {c.youngs_modulus_pa:g} Pa, dt {c.time_step_s:g} s, "
                  f"{c.rpm:g} rpm, wall friction {c.wall_friction:g}")
            print("  " + " ".join(liggghts_command(c, out_root, plan)))
        return 0
    if not all((out_root / "meshes" / f).exists() for f in ("mantle_slice.stl", "drum30.stl")):
        write_meshes(out_root / "meshes")
    steps = set(a.steps.split(","))
    results = {n: run_case(CASES[n], out_root, plan, steps) for n in names}
    bad = [n for n, ok in results.items() if not ok]
    print("all done" if not bad else f"FAILED: {', '.join(bad)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
