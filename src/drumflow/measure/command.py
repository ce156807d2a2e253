"""``drumflow measure SOURCE [--case CASE.toml | --radius R --axis z --center X,Y --rpm N] --out DIR``

The options of the command, parsed into a drum geometry and an image circle
(:func:`geometry_from_options`, :func:`parse_circle`); the command itself is
:func:`drumflow.cli.measure_command`. Bad input raises :class:`drumflow.case.CaseError` or
ValueError with a one-line message.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Optional

from drumflow.case import load_case
from drumflow.core.frames import AXES, DrumGeometry
from drumflow.measure.image import Circle


def parse_center(text: Optional[str]) -> tuple[float, float]:
    """'X,Y' [m] -> (x, y); ValueError naming the value otherwise."""
    if text is None:
        return (0.0, 0.0)
    parts = text.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return (float(parts[0]), float(parts[1]))
    except ValueError:
        raise ValueError(f"--center {text!r}: must be two numbers 'X,Y' in metres") from None


def parse_circle(text: Optional[str]):
    """'CX,CY,R' [px] -> :class:`drumflow.measure.image.Circle` (None when not given)."""
    if text is None:
        return None
    try:
        cx, cy, r = (float(v) for v in text.split(","))
    except ValueError:
        raise ValueError(f"--circle {text!r}: must be three numbers 'CX,CY,R' in pixels") from None
    if not r > 0:
        raise ValueError(f"--circle {text!r}: the radius must be positive")
    return Circle(cx, cy, r)


def geometry_from_options(case: Optional[Path], radius: Optional[float], axis: str, center: Optional[str],
                          rpm: Optional[float], length: Optional[float] = None) -> Optional[DrumGeometry]:
    """The drum geometry of the command's options: the case (its radius, length and speed; axis and
    centre from the options) with any option overriding it; None when neither is given (then the
    geometry is inferred from the data)."""
    if axis not in AXES:
        raise ValueError(f"--axis {axis!r}: must be one of {', '.join(AXES)} (gravity is -y)")
    c = parse_center(center)
    if case is not None:
        cs = load_case(case)
        geom = DrumGeometry.from_case(cs, center=c, axis=axis)
        upd = {}
        if radius is not None:
            upd["radius_m"] = radius
        if rpm is not None:
            upd["omega_rad_s"] = rpm * 2 * math.pi / 60.0
        if length is not None:
            upd["length_m"] = length
        if upd:
            geom = replace(geom, **upd)
        return geom
    if radius is None:
        if rpm is not None or center is not None or length is not None:
            raise ValueError("--radius missing: give --radius R (m) with --rpm/--center/--length, or --case")
        return None
    if not radius > 0:
        raise ValueError(f"--radius {radius!r}: must be a positive length in metres")
    return DrumGeometry(radius_m=radius, center=c, axis=axis, length_m=length,
                        omega_rad_s=None if rpm is None else rpm * 2 * math.pi / 60.0, origin="options")
