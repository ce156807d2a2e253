"""One table of every point's metrics: ``sweep.csv`` and an xarray ``sweep.nc`` with the axes as
dimensions (factorial designs) or a ``point`` dimension (sampled designs), and the sweep's figures."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from drumflow.core.files import atomic_path, write_netcdf
from drumflow.sweep.execute import NOT_DONE
from drumflow.sweep.spec import Sweep


def flatten_metrics(metrics: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Scalar metrics with nested keys joined by ``.`` (``zone_mass_fractions.quasi_solid``);
    lists and non-scalar entries (the pattern's geometry, notes) are left out of the table."""
    flat: dict[str, Any] = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            if key in ("pattern", "estimates"):
                continue
            flat.update(flatten_metrics(value, name + "."))
        elif isinstance(value, (bool, int, float, str)):
            flat[name] = value
    return flat


def _pandas():
    """pandas, imported when a table is made or read (it is slow to import)."""
    import pandas

    return pandas


def read_table(path: Path):
    """``sweep.csv`` as written by :func:`write_tables` (empty cells as NaN, text kept as text)."""
    return _pandas().read_csv(path, keep_default_na=False, na_values=[""])


def table(sweep: Sweep, records: dict[str, dict[str, Any]]):
    """A pandas DataFrame, one row per point in point order."""
    rows = []
    for point in sweep.points:
        record = records.get(point.point_id, {"status": NOT_DONE})
        row: dict[str, Any] = {"point": point.point_id, "status": record.get("status", NOT_DONE)}
        row.update(point.overrides)
        row.update(flatten_metrics(record.get("metrics", {})))
        row["message"] = record.get("message", "")
        rows.append(row)
    return _pandas().DataFrame(rows)


def _var_name(field: str) -> str:
    return field.replace(".", "__")


def dataset(sweep: Sweep, frame):
    """The sweep as an xarray dataset: factorial designs on the grid of their dimensions."""
    import xarray as xr

    skip = {"point", "message", *sweep.fields}
    metric_columns = [c for c in frame.columns if c not in skip]
    if sweep.spec.design.kind == "factorial":
        dim_names = [_var_name(name) for name in sweep.dimensions]
        shape = tuple(len(members[0].grid()) for members in sweep.dimensions.values())
        coords: dict[str, Any] = {}
        for dim, members in zip(dim_names, sweep.dimensions.values()):
            for axis in members:
                coords[_var_name(axis.field)] = (dim, np.asarray(axis.grid()))
        index = [p.grid_index for p in sweep.points]
        data_vars = {}
        for column in metric_columns:
            values = frame[column].to_numpy()
            numeric = _numeric(values)
            grid = np.full(shape, np.nan) if numeric else np.full(shape, "", dtype=object)
            for idx, value in zip(index, values):
                grid[idx] = value if numeric else ("" if value is None or (isinstance(value, float) and math.isnan(value)) else str(value))
            data_vars[_var_name(column)] = (dim_names, grid, {"long_name": column})
        return xr.Dataset(data_vars, coords=coords, attrs={"title": "drumflow sweep", "design": "factorial"})
    coords = {"point": frame["point"].to_numpy()}
    for field in sweep.fields:
        coords[_var_name(field)] = ("point", frame[field].to_numpy())
    data_vars = {}
    for column in metric_columns:
        values = frame[column].to_numpy()
        if _numeric(values):
            data_vars[_var_name(column)] = ("point", values.astype(float), {"long_name": column})
        else:
            data_vars[_var_name(column)] = ("point", np.array(["" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v) for v in values], dtype=object), {"long_name": column})
    return xr.Dataset(data_vars, coords=coords, attrs={"title": "drumflow sweep", "design": "latin_hypercube"})


def _numeric(values: np.ndarray) -> bool:
    for v in values:
        if v is None or (isinstance(v, float) and math.isnan(v)):
            continue
        return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))
    return True


def write_tables(sweep: Sweep, records: dict[str, dict[str, Any]], out: Path):
    """Write ``sweep.csv`` and ``sweep.nc``; returns the DataFrame."""
    frame = table(sweep, records)
    with atomic_path(out / "sweep.csv") as tmp:
        frame.to_csv(tmp, index=False)
    write_netcdf(out / "sweep.nc", dataset(sweep, frame))
    return frame
