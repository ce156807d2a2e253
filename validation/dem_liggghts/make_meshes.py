"""Write the LIGGGHTS wall meshes of the drumflow-vs-LIGGGHTS comparison as ASCII STL (stdlib only):

* ``mantle_slice.stl``: the mantle (cylinder surface only, no end caps) of the R = 75 mm drum,
  axis z from 0 to 10 mm -- the periodic slice (LIGGGHTS ``boundary f f p``);
* ``drum30.stl``: the closed 30 mm drum, mantle z = 0 .. 30 mm and both end discs, one mesh so that
  the end walls turn with the mantle (``fix move/mesh ... rotate``).

Both are regular polygons of ``nseg`` sides inscribed in the circle of radius R (256 sides: a facet
1.84 mm wide, about one grain diameter; its middle lies R (1 - cos(pi/256)) = 5.6 um inside the
circle). LIGGGHTS contacts are two-sided, so the facet orientation does not matter.

    python make_meshes.py [--out DIR] [--nseg 256]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

R = 0.075
SLICE_L = 0.010
DRUM30_L = 0.030


def _facet(lines, a, b, c):
    ux, uy, uz = (b[i] - a[i] for i in range(3))
    vx, vy, vz = (c[i] - a[i] for i in range(3))
    n = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    s = math.sqrt(sum(x * x for x in n)) or 1.0
    lines.append(f"facet normal {n[0] / s:e} {n[1] / s:e} {n[2] / s:e}\n outer loop")
    lines += [f"  vertex {p[0]:.9e} {p[1]:.9e} {p[2]:.9e}" for p in (a, b, c)]
    lines.append(" endloop\nendfacet")


def drum_stl(radius: float, length: float, nseg: int, caps: bool, name: str) -> str:
    """The STL text of a cylinder of ``nseg`` sides, axis z from 0 to ``length``, with or without
    the two end discs."""
    ring = [(radius * math.cos(2 * math.pi * k / nseg), radius * math.sin(2 * math.pi * k / nseg))
            for k in range(nseg)]
    lines = [f"solid {name}"]
    for k in range(nseg):
        (x0, y0), (x1, y1) = ring[k], ring[(k + 1) % nseg]
        _facet(lines, (x0, y0, 0.0), (x1, y1, 0.0), (x1, y1, length))
        _facet(lines, (x0, y0, 0.0), (x1, y1, length), (x0, y0, length))
        if caps:
            _facet(lines, (0.0, 0.0, 0.0), (x1, y1, 0.0), (x0, y0, 0.0))
            _facet(lines, (0.0, 0.0, length), (x0, y0, length), (x1, y1, length))
    lines.append(f"endsolid {name}")
    return "\n".join(lines) + "\n"


def write_meshes(out: Path, nseg: int = 256) -> list[Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for fname, length, caps in (("mantle_slice.stl", SLICE_L, False), ("drum30.stl", DRUM30_L, True)):
        path = out / fname
        tmp = path.with_suffix(".stl.tmp")
        tmp.write_text(drum_stl(R, length, nseg, caps, path.stem))
        tmp.replace(path)
        written.append(path)
    return written


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "out" / "meshes"))
    ap.add_argument("--nseg", type=int, default=256)
    a = ap.parse_args()
    for p in write_meshes(Path(a.out), a.nseg):
        print(f"wrote {p}")


if __name__ == "__main__":
    main()
