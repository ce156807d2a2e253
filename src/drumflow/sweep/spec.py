"""The sweep file: a base case, axes, a design -- and the list of points it expands to.

```toml
base_case = "glass.toml"          # optional, relative to the sweep file; [base] is laid over it
[base]
model = { kind = "analytic" }

[[axis]]
field = "operation.speed_rpm"     # a dotted case field
values = [5, 10, 20]              # explicit values ...

[[axis]]
field = "operation.fill"
linear = { start = 0.1, stop = 0.5, num = 5 }   # ... or a linear range, or log = {start, stop, num}

[[axis]]
field = "material.mu_s"
values = [0.30, 0.35]
pair = "friction"                 # axes with the same pair vary together (equal lengths)

[design]
kind = "factorial"                # or "latin_hypercube" with samples and seed
```

A factorial design is the product of the axes (paired axes count as one); a Latin hypercube draws
``samples`` points with one stratum per sample on every axis (scipy.stats.qmc.LatinHypercube, seeded):
continuous over ``[start, stop]`` for ranges (log-uniform for ``log``), one of the listed values for
``values`` axes. Every point is validated as a case before any work; an invalid combination is a
failed point with its message, not a stopped sweep.
"""

from __future__ import annotations

import copy
import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from drumflow.case import CaseError, build_case, case_error_from, read_toml


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Range(_Strict):
    """``num`` values from ``start`` to ``stop`` inclusive."""

    start: float
    stop: float
    num: int = Field(ge=1, le=1_000_000)


class Axis(_Strict):
    """One swept case field: explicit ``values``, a ``linear`` range or a ``log`` range."""

    field: str = Field(pattern=r"^[a-z_]+(\.[a-z_0-9]+)+$", description="dotted case field, e.g. operation.speed_rpm")
    values: list[Any] | None = None
    linear: Range | None = None
    log: Range | None = None
    pair: str | None = Field(None, description="axes with the same pair name vary together")

    @model_validator(mode="after")
    def _one_kind(self) -> "Axis":
        given = [k for k in ("values", "linear", "log") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"axis {self.field!r}: give exactly one of values, linear, log (got {given or 'none'})")
        if self.values is not None and not self.values:
            raise ValueError(f"axis {self.field!r}: values must not be empty")
        if self.log is not None and (self.log.start <= 0 or self.log.stop <= 0):
            raise ValueError(f"axis {self.field!r}: log range needs start and stop > 0")
        return self

    @property
    def name(self) -> str:
        return self.field

    def grid(self) -> list[Any]:
        """The axis values of a factorial design."""
        if self.values is not None:
            return list(self.values)
        if self.linear is not None:
            return np.linspace(self.linear.start, self.linear.stop, self.linear.num).tolist()
        return np.geomspace(self.log.start, self.log.stop, self.log.num).tolist()

    def sample(self, unit: np.ndarray) -> list[Any]:
        """Values at unit-interval coordinates ``unit`` (a Latin-hypercube column)."""
        if self.values is not None:
            index = np.minimum((unit * len(self.values)).astype(int), len(self.values) - 1)
            return [self.values[i] for i in index]
        if self.linear is not None:
            return (self.linear.start + unit * (self.linear.stop - self.linear.start)).tolist()
        lo, hi = math.log(self.log.start), math.log(self.log.stop)
        return np.exp(lo + unit * (hi - lo)).tolist()


class Design(_Strict):
    kind: Literal["factorial", "latin_hypercube"] = "factorial"
    samples: int | None = Field(None, ge=1, le=10_000_000, description="number of points (latin_hypercube)")
    seed: int = 0

    @model_validator(mode="after")
    def _samples(self) -> "Design":
        if self.kind == "latin_hypercube" and self.samples is None:
            raise ValueError("design.samples: required for kind = 'latin_hypercube'")
        return self


class Execution(_Strict):
    """How the points run."""

    mode: Literal["auto", "runs", "batch"] = Field(
        "auto",
        description="runs: every point an ordinary run with its result folder; batch: one vectorised "
        "evaluation (analytic model only, no point folders, no three-zone pattern); auto: batch when the "
        "model offers it and the sweep has more than batch_threshold points",
    )
    batch_threshold: int = Field(200, ge=0)
    max_retries: int = Field(2, ge=0, le=20, description="retries of a point whose worker died")
    point_figures: bool = Field(False, description="write each point's figures (slow for many points)")
    threads_per_worker: int = Field(1, ge=1, le=256, description="threads of each worker (Numba threads)")


class SweepSpec(_Strict):
    base_case: str | None = None
    base: dict[str, Any] = Field(default_factory=dict)
    axis: list[Axis] = Field(min_length=1)
    design: Design = Field(default_factory=Design)
    execution: Execution = Field(default_factory=Execution)

    @model_validator(mode="after")
    def _pairs(self) -> "SweepSpec":
        fields = [a.field for a in self.axis]
        if len(set(fields)) != len(fields):
            raise ValueError(f"axis: a field is swept twice: {fields}")
        if self.design.kind == "factorial":
            for name, members in _groups(self.axis).items():
                lengths = {len(a.grid()) for a in members}
                if len(lengths) > 1:
                    raise ValueError(f"axis pair {name!r}: paired axes need equal lengths, got {sorted(lengths)}")
        return self


def _groups(axes: list[Axis]) -> dict[str, list[Axis]]:
    """Axes grouped into design dimensions: a pair is one dimension, a lone axis its own."""
    groups: dict[str, list[Axis]] = {}
    for axis in axes:
        groups.setdefault(axis.pair or axis.field, []).append(axis)
    return groups


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its id, the case fields it sets, and its design indices."""

    index: int
    overrides: dict[str, Any]
    grid_index: tuple[int, ...] | None  # position in the factorial grid, None for sampled designs

    @property
    def point_id(self) -> str:
        return f"p{self.index:06d}"


@dataclass(frozen=True)
class Sweep:
    """A validated sweep: the base case data, the design dimensions, the points."""

    spec: SweepSpec
    base_data: dict[str, Any]
    dimensions: dict[str, list[Axis]]
    points: list[Point]

    @property
    def fields(self) -> list[str]:
        return [a.field for a in self.spec.axis]


def expand_points(spec: SweepSpec) -> tuple[dict[str, list[Axis]], list[Point]]:
    """The design dimensions and the points of a sweep spec."""
    dims = _groups(spec.axis)
    points: list[Point] = []
    if spec.design.kind == "factorial":
        grids = {name: [a.grid() for a in members] for name, members in dims.items()}
        sizes = [len(g[0]) for g in grids.values()]
        for i, index in enumerate(itertools.product(*(range(n) for n in sizes))):
            overrides = {}
            for (name, members), k in zip(dims.items(), index):
                for axis, values in zip(members, grids[name]):
                    overrides[axis.field] = values[k]
            points.append(Point(i, overrides, tuple(index)))
        return dims, points
    from scipy.stats import qmc

    unit = qmc.LatinHypercube(d=len(dims), seed=spec.design.seed).random(spec.design.samples)
    columns: dict[str, list[Any]] = {}
    for j, members in enumerate(dims.values()):
        for axis in members:
            columns[axis.field] = axis.sample(unit[:, j])
    for i in range(spec.design.samples):
        points.append(Point(i, {f: columns[f][i] for f in columns}, None))
    return dims, points


def apply_overrides(base: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """A deep copy of case data ``base`` with dotted ``overrides`` set."""
    data = copy.deepcopy(base)
    for dotted, value in overrides.items():
        *parents, key = dotted.split(".")
        target = data
        for part in parents:
            target = target.setdefault(part, {})
        target[key] = value.item() if isinstance(value, np.generic) else value
    return data


def _deep_merge(into: dict[str, Any], extra: dict[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(into)
    for key, value in extra.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def base_case_data(base_case: str | None, inline: dict[str, Any], directory: Path) -> dict[str, Any]:
    """The base case of a sweep or calibration: the file ``base_case`` (relative to ``directory``),
    if any, with the inline ``[base]`` table laid over it."""
    data = {} if base_case is None else read_toml(directory / base_case, f"base_case = {base_case!r}: file")
    return _deep_merge(data, inline)


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep file (and its base case) before any work."""
    path = Path(path)
    return sweep_from_data(read_toml(path, "sweep file"), path.parent)


def sweep_from_data(raw: dict[str, Any], directory: Path = Path(".")) -> Sweep:
    """A validated :class:`Sweep` from the data of a sweep file."""
    try:
        spec = SweepSpec.model_validate(raw)
    except ValidationError as exc:
        raise CaseError("sweep: " + str(case_error_from(exc))) from None
    base_data = base_case_data(spec.base_case, spec.base, directory)
    build_case(base_data)  # the base itself must be a valid case
    dims, points = expand_points(spec)
    # a swept field must exist in the schema: check on the first point, naming the field
    if points:
        try:
            build_case(apply_overrides(base_data, points[0].overrides))
        except CaseError as exc:
            if "unknown key" in str(exc):
                raise CaseError(f"sweep axis: {exc}") from None
    return Sweep(spec, base_data, dims, points)
