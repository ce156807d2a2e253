"""Write the LIGGGHTS wall meshes of the drumflow-vs-LIGGGHTS comparison as ASCII STL
(:mod:`drumflow.run.stl`):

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
from pathlib import Path

from drumflow.run.stl import drum_wall_triangles, write_stl

R = 0.075
SLICE_L = 0.010
DRUM30_L = 0.030


def write_meshes(out: Path, nseg: int = 256) -> list[Path]:
    out = Path(out)
    return [write_stl(out / fname, *drum_wall_triangles(R, length, nseg, end_discs=discs))
            for fname, length, discs in (("mantle_slice.stl", SLICE_L, ()),
                                         ("drum30.stl", DRUM30_L, ("start", "end")))]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "out" / "meshes"))
    ap.add_argument("--nseg", type=int, default=256)
    a = ap.parse_args()
    for p in write_meshes(Path(a.out), a.nseg):
        print(f"wrote {p}")


if __name__ == "__main__":
    main()
