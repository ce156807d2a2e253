"""The cases whose results the layout refactor must not change, and how each one is run.

``default_continuum``: the built-in default case (continuum, mu(I), l/R = 1/37.5) as ``drumflow run``
runs it. ``table1_steel_coarse``: 001 Table I's steel row at 10 rpm on a coarse mesh (l/R = 1/10)
for 0.6 s. ``analytic_default``: the default drum on the analytic model (regime, 001 scalings, 000's
three-zone pattern). ``dem_small``: 300 spheres in a periodic slice for 0.05 s after settling, with
the final positions, velocities and angular velocities.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

#: metrics that measure the machine, not the physics
WALL_CLOCK_KEYS = ("wall_time_s", "wall_time_per_simulated_s", "drumflow_version")


def comparable_metrics(metrics: dict) -> dict:
    """The metrics less the wall-clock ones."""
    return {k: v for k, v in metrics.items() if k not in WALL_CLOCK_KEYS}


    return api.resolve(None).model_dump(mode="json")


def _case(name: str, out: Path):
    from drumflow import api
    from drumflow.case import build_case

    if name == "default_continuum":
        return api.resolve(None).model_copy(update={"output": api.resolve(None).output.model_copy(
            update={"directory": str(out), "figures": False})})
    if name == "table1_steel_coarse":
        return build_case({
            "material": {"name": "steel"}, "fluid": {"name": "air"},
            "operation": {"speed_rpm": 10.0, "fill": 0.25},
            "model": {"kind": "continuum", "continuum": {"cell_size_over_radius": 0.1, "duration_s": 0.6,
                                                         "progress": False}},
            "output": {"directory": str(out), "figures": False}})
    if name == "analytic_default":
        return build_case({"model": {"kind": "analytic"}, "output": {"directory": str(out), "figures": False}})
    if name == "dem_small":
        return build_case({
            "drum": {"radius_m": 0.03, "length_m": 0.008, "end_walls": "periodic"},
            "material": {"name": "glass", "particle_diameter_m": 0.003, "youngs_modulus_pa": 5e6},
            "operation": {"speed_rpm": 20.0, "fill": 0.3},
            "model": {"kind": "dem", "dem": {"particle_count": 300, "duration_s": 0.05, "snapshot_interval_s": 0.01,
                                             "settle_max_time_s": 0.3, "threads": 1, "progress": False,
                                             "random_seed": 7}},
            "output": {"directory": str(out), "figures": False}})
    raise KeyError(name)


CASES = ("default_continuum", "table1_steel_coarse", "analytic_default", "dem_small")


def run_reference(name: str, out: Path) -> tuple[dict, dict]:
    """(metrics, final particle arrays or {}) of reference case ``name`` run into ``out``."""
    from drumflow import api

    case = _case(name, out)
    result = api.run(case)
    arrays = {}
    if name == "dem_small":
        snaps = sorted((out / "particles").glob("snapshot_*.npz"))
        with np.load(snaps[-1]) as z:
            arrays = {k: z[k] for k in ("ids", "position", "velocity", "angular_velocity", "radius")}
    if name == "analytic_default":
        pattern = api.pattern(case)
        result.metrics["pattern_metrics"] = {k: v for k, v in pattern.items() if k not in WALL_CLOCK_KEYS}
    return dict(result.metrics), arrays


def assert_metrics_equal(actual, expected, rtol: float, path: str = "") -> None:
    """Every number within ``rtol`` (relative, with an absolute floor of ``rtol``), every other value
    equal, the same keys."""
    if isinstance(expected, dict):
        assert isinstance(actual, dict), path
        assert sorted(actual) == sorted(expected), f"{path}: keys {sorted(set(actual) ^ set(expected))}"
        for k in expected:
            assert_metrics_equal(actual[k], expected[k], rtol, f"{path}.{k}")
    elif isinstance(expected, list):
        assert len(actual) == len(expected), path
        for i, (a, e) in enumerate(zip(actual, expected)):
            assert_metrics_equal(a, e, rtol, f"{path}[{i}]")
    elif isinstance(expected, bool) or not isinstance(expected, (int, float)):
        assert actual == expected, f"{path}: {actual!r} != {expected!r}"
    else:
        assert math.isclose(actual, expected, rel_tol=rtol, abs_tol=rtol), f"{path}: {actual!r} != {expected!r}"
