"""Calibration: the case parameters that make a model match measured targets.

The calibration file::

    base_case = "glass.toml"            # optional; [base] is laid over it
    [base]
    model = { kind = "analytic" }

    [[parameter]]                       # what is fitted, within bounds
    field = "material.mu_d"
    lower = 0.45
    upper = 0.95

    [[target]]                          # what is matched: a metric of a run of the base case
    metric = "angle_of_repose_deg"      # with the fields in `set` changed
    value = 33.7
    sigma = 1.0                         # its uncertainty; the weight is 1/sigma^2
    set = { "operation.speed_rpm" = 10 }

    [[target]]                          # or every listed metric of a measure result folder
    measured = "photo-measure/"         # (its metrics.json, e.g. of a photographed drum)
    metrics = ["angle_of_repose_deg"]
    sigma = 1.0
    set = { "operation.speed_rpm" = 20 }

    [optimiser]
    population = 12                     # individuals per parameter (scipy's popsize)
    max_generations = 40
    seed = 0

Misfit: chi^2 = sum_k ((model_k - target_k) / sigma_k)^2 over the targets.

Optimiser (documented choice): differential evolution (Storn & Price 1997) as implemented by
:func:`scipy.optimize.differential_evolution`, strategy ``best1bin``, with ``updating="deferred"`` so
that each generation is one batch of cases evaluated together -- one vectorised call for the
analytic model, one set of parallel Dask runs for the simulation models -- and no local polish (a
polish would evaluate one point at a time). A point whose run fails gets a penalty misfit of
``PENALTY`` and the search goes on.

Sensitivity: at the best parameters, central differences of every target with a step of 1 % of each
parameter's range, reported as d(target)/d(parameter) and normalised as
(range of the parameter) * d(target)/d(parameter) / sigma -- the change, in standard deviations of
the target, that sweeping the parameter over its bounds would make.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from drumflow.case import CaseError, build_case, case_error_from, read_toml
from drumflow.core.files import atomic_write_text, write_json
from drumflow.report.figures import new_figure, save_figure
from drumflow.sweep.evaluate import CaseEvaluator
from drumflow.sweep.execute import BATCH_MODELS
from drumflow.sweep.spec import apply_overrides, base_case_data

PENALTY = 1e12


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Parameter(_Strict):
    field: str = Field(pattern=r"^[a-z_]+(\.[a-z_0-9]+)+$")
    lower: float
    upper: float

    @model_validator(mode="after")
    def _bounds(self) -> "Parameter":
        if not self.upper > self.lower:
            raise ValueError(f"parameter {self.field!r}: upper = {self.upper!r} must exceed lower = {self.lower!r}")
        return self


class Target(_Strict):
    metric: str | None = None
    value: float | None = None
    measured: str | None = None
    metrics: list[str] | None = None
    sigma: float = Field(1.0, gt=0)
    set: dict[str, Any] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _one_kind(self) -> "Target":
        direct = self.metric is not None and self.value is not None
        from_folder = self.measured is not None and bool(self.metrics)
        if direct == from_folder:
            raise ValueError("target: give either metric and value, or measured and metrics")
        return self


class Optimiser(_Strict):
    population: int = Field(12, ge=4, le=200)
    max_generations: int = Field(40, ge=1, le=10_000)
    tolerance: float = Field(1e-8, gt=0)
    #: stop when the spread (standard deviation) of the population's chi^2 is at most
    #: absolute_tolerance + tolerance |mean chi^2| (scipy's atol and tol)
    absolute_tolerance: float = Field(0.0, ge=0)
    seed: int = 0


class Execution(_Strict):
    mode: str = Field("auto", pattern="^(auto|batch|runs)$")
    threads_per_worker: int = Field(1, ge=1)


class CalibrationSpec(_Strict):
    base_case: str | None = None
    base: dict[str, Any] = Field(default_factory=dict)
    parameter: list[Parameter] = Field(min_length=1)
    target: list[Target] = Field(min_length=1)
    optimiser: Optimiser = Field(default_factory=Optimiser)
    execution: Execution = Field(default_factory=Execution)


@dataclass(frozen=True)
class TargetValue:
    """One scalar target: a metric of the base case with ``set`` applied."""

    metric: str
    value: float
    sigma: float
    set: dict[str, Any]

    @property
    def label(self) -> str:
        where = ", ".join(f"{k.split('.')[-1]}={v}" for k, v in self.set.items())
        return f"{self.metric} ({where})" if where else self.metric


@dataclass(frozen=True)
class CalibrationResult:
    parameters: dict[str, float]
    misfit: float
    targets: list[dict[str, Any]]
    sensitivity: dict[str, dict[str, float]]
    sensitivity_normalised: dict[str, dict[str, float]]
    generations: int
    evaluations: int
    history: list[float]
    converged: bool
    message: str

    def to_dict(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _load_spec(path: Path) -> tuple[CalibrationSpec, dict[str, Any], list[TargetValue]]:
    return spec_from_data(read_toml(path, "calibration file"), path.parent)


def spec_from_data(raw: dict[str, Any], directory: Path = Path(".")):
    """Validate calibration data: the spec, the base case data and the scalar targets."""
    try:
        spec = CalibrationSpec.model_validate(raw)
    except ValidationError as exc:
        raise CaseError("calibration: " + str(case_error_from(exc))) from None
    base = base_case_data(spec.base_case, spec.base, directory)
    build_case(base)
    targets: list[TargetValue] = []
    for i, target in enumerate(spec.target):
        if target.metric is not None:
            targets.append(TargetValue(target.metric, float(target.value), target.sigma, target.set))
            continue
        metrics_path = directory / target.measured / "metrics.json"
        if not metrics_path.is_file():
            raise CaseError(f"target[{i}].measured = {target.measured!r}: no metrics.json in it")
        measured = json.loads(metrics_path.read_text(encoding="utf-8"))
        for name in target.metrics:
            if not isinstance(measured.get(name), (int, float)):
                raise CaseError(f"target[{i}]: {metrics_path} has no numeric metric {name!r}")
            targets.append(TargetValue(name, float(measured[name]), target.sigma, target.set))
    for p in spec.parameter:  # each fitted field must exist and accept its bounds
        for bound in (p.lower, p.upper):
            try:
                build_case(apply_overrides(base, {p.field: bound}))
            except CaseError as exc:
                raise CaseError(f"parameter {p.field!r} = {bound!r}: {exc}") from None
    return spec, base, targets


def _case_data(base, spec: CalibrationSpec, targets: list[TargetValue], x: np.ndarray) -> list[dict[str, Any]]:
    overrides = {p.field: float(v) for p, v in zip(spec.parameter, x)}
    return [apply_overrides(base, {**t.set, **overrides}) for t in targets]


def _model_values(evaluator, base, spec, targets, xs: list[np.ndarray]) -> np.ndarray:
    """Model value of every target at every parameter vector: shape (len(xs), len(targets)); NaN
    where the run failed or did not give the metric."""
    data = [d for x in xs for d in _case_data(base, spec, targets, x)]
    metrics = evaluator.evaluate(data)
    values = np.full((len(xs), len(targets)), np.nan)
    for n, m in enumerate(metrics):
        i, k = divmod(n, len(targets))
        if m is not None and isinstance(m.get(targets[k].metric), (int, float)):
            values[i, k] = m[targets[k].metric]
    return values


def _misfit(values: np.ndarray, targets: list[TargetValue]) -> np.ndarray:
    observed = np.array([t.value for t in targets])
    sigma = np.array([t.sigma for t in targets])
    chi2 = np.sum(((values - observed) / sigma) ** 2, axis=-1)
    return np.where(np.isfinite(chi2), chi2, PENALTY)


def calibrate(source: str | Path | dict, out: str | Path, scheduler: str | None = None,
              workers: int | None = None, directory: Path | None = None) -> CalibrationResult:
    """Run a calibration (file path or data) and write ``out/calibration.json``,
    ``out/calibrated_case.toml`` and ``out/figures/``."""
    from scipy.optimize import differential_evolution

    if isinstance(source, dict):
        spec, base, targets = spec_from_data(source, directory or Path("."))
    else:
        spec, base, targets = _load_spec(Path(source))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    kind = build_case(base).model.kind
    mode = spec.execution.mode
    if mode == "auto":
        mode = "batch" if kind in BATCH_MODELS else "runs"
    if mode == "batch" and kind not in BATCH_MODELS:
        raise ValueError(f"execution.mode = 'batch': the {kind!r} model has no batch evaluator")
    bounds = [(p.lower, p.upper) for p in spec.parameter]
    history: list[float] = []

    with CaseEvaluator(mode, out, scheduler=scheduler, workers=workers,
                       threads_per_worker=spec.execution.threads_per_worker) as evaluator:

        def batch_map(func, population):
            xs = [np.asarray(x, dtype=float) for x in population]
            return list(_misfit(_model_values(evaluator, base, spec, targets, xs), targets))

        def record(intermediate_result):
            history.append(float(intermediate_result.fun))

        result = differential_evolution(
            _unused_objective, bounds, strategy="best1bin", popsize=spec.optimiser.population,
            maxiter=spec.optimiser.max_generations, tol=spec.optimiser.tolerance,
            atol=spec.optimiser.absolute_tolerance, seed=spec.optimiser.seed,
            polish=False, updating="deferred", workers=batch_map, callback=record, init="latinhypercube",
        )
        best = np.asarray(result.x, dtype=float)
        span = np.array([p.upper - p.lower for p in spec.parameter])
        steps = 0.01 * span
        probes = [best]
        for j in range(len(best)):
            for sign in (+1, -1):
                x = best.copy()
                x[j] = np.clip(x[j] + sign * steps[j], spec.parameter[j].lower, spec.parameter[j].upper)
                probes.append(x)
        values = _model_values(evaluator, base, spec, targets, probes)
        evaluations = evaluator.evaluations
    fitted = values[0]
    sensitivity: dict[str, dict[str, float]] = {}
    normalised: dict[str, dict[str, float]] = {}
    for j, p in enumerate(spec.parameter):
        up, down = probes[1 + 2 * j], probes[2 + 2 * j]
        derivative = (values[1 + 2 * j] - values[2 + 2 * j]) / (up[j] - down[j])
        sensitivity[p.field] = {t.label: _finite(d) for t, d in zip(targets, derivative)}
        normalised[p.field] = {t.label: _finite(d * span[j] / t.sigma) for t, d in zip(targets, derivative)}
    rows = [
        {"target": t.label, "metric": t.metric, "set": t.set, "value": t.value, "sigma": t.sigma,
         "model": _finite(v), "residual_sigma": _finite((v - t.value) / t.sigma)}
        for t, v in zip(targets, fitted)
    ]
    calibration = CalibrationResult(
        parameters={p.field: float(v) for p, v in zip(spec.parameter, best)},
        misfit=float(_misfit(fitted[None, :], targets)[0]),
        targets=rows, sensitivity=sensitivity, sensitivity_normalised=normalised,
        generations=int(result.nit), evaluations=int(evaluations), history=history,
        converged=bool(result.success), message=str(result.message),
    )
    write_json(out / "calibration.json", calibration.to_dict())
    calibrated_case = build_case(apply_overrides(base, calibration.parameters))
    atomic_write_text(out / "calibrated_case.toml", calibrated_case.to_toml())
    _figures(calibration, out / "figures")
    return calibration


def _unused_objective(x):  # pragma: no cover - differential_evolution maps through `workers`
    raise RuntimeError("evaluated through the batch map")


def _finite(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def _figures(calibration: CalibrationResult, directory: Path) -> None:
    """The targets beside the calibrated model, and the convergence."""
    rows = calibration.targets
    fig = new_figure(max(6.0, 1.1 * len(rows) + 2), 4.2)
    ax = fig.subplots()
    x = np.arange(len(rows))
    ax.errorbar(x, [r["value"] for r in rows], yerr=[r["sigma"] for r in rows], fmt="o", color="k",
                capsize=4, label="target (±sigma)")
    ax.plot(x, [np.nan if r["model"] is None else r["model"] for r in rows], "s", color="#dd8452",
            label="calibrated model")
    ax.set_xticks(x, [r["target"] for r in rows], rotation=20, ha="right", fontsize=8)
    ax.set_ylabel("value")
    params = ", ".join(f"{k.split('.')[-1]} = {v:.4g}" for k, v in calibration.parameters.items())
    ax.set_title(f"calibration: {params}; chi^2 = {calibration.misfit:.3g}", fontsize=10)
    ax.legend()
    ax.grid(alpha=0.3)
    save_figure(fig, directory / "targets.png")
    if calibration.history:
        fig = new_figure(5.5, 3.5)
        ax = fig.subplots()
        ax.semilogy(np.arange(1, len(calibration.history) + 1), np.maximum(calibration.history, 1e-300), "o-")
        ax.set_xlabel("generation")
        ax.set_ylabel("best chi^2")
        ax.grid(alpha=0.3)
        save_figure(fig, directory / "convergence.png")
