"""Throughput of the analytic model: one regime call, one pattern call, a 10,000-point regime grid.

Targets (issue 2): a regime call under 5 ms, a pattern call under 50 ms. Prints the machine it ran
on; run with ``python benchmarks/bench_analytic.py``. Timings are best-of-repeats wall times of the
public API functions, after one warm-up call (imports and caches excluded).
"""

from __future__ import annotations

import json
import os
import platform
import timeit

import numpy as np

from drumflow.models.analytic import model, regimes
from drumflow.case import default_case


def cpu_model() -> str:
    """The processor's model name (Linux /proc/cpuinfo), else what platform knows."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def best_time_s(fn, number: int, repeat: int = 5) -> float:
    fn()
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def main() -> None:
    case = default_case()
    regime_s = best_time_s(lambda: model.regime_summary(case), number=200)
    pattern_s = best_time_s(lambda: model.flow_pattern(case), number=20)
    answers_s = best_time_s(lambda: model.analytic_answers(case), number=20)
    froude = np.logspace(-6, 1, 100)
    fill = np.linspace(0.01, 0.99, 100)
    fr_grid, fill_grid = np.meshgrid(froude, fill)
    grid_s = best_time_s(lambda: regimes.classify_regime_grid(fr_grid, fill_grid, 0.4, 0.0133, 0.57), number=10)
    print(f"machine: {cpu_model()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    print(f"regime call (groups + classification): {regime_s * 1e3:8.3f} ms   (target < 5 ms)")
    print(f"pattern call (three-zone, 000):        {pattern_s * 1e3:8.3f} ms   (target < 50 ms)")
    print(f"all analytic answers of a case:        {answers_s * 1e3:8.3f} ms")
    print(f"regime grid, 10,000 points:            {grid_s * 1e3:8.3f} ms   ({1e4 / grid_s:.3g} points/s)")
    print(json.dumps({"case": "analytic_default", "regime_ms": regime_s * 1e3, "pattern_ms": pattern_s * 1e3,
                      "regime_grid_points_per_s": 1e4 / grid_s}))


if __name__ == "__main__":
    main()
