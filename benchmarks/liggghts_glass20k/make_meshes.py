"""Write the drum meshes for in.glass20k as ASCII STL (:mod:`drumflow.run.stl`): the mantle
(R 75 mm, L 30 mm) and the two end discs, with nseg sides around, in the current folder.

    python make_meshes.py [nseg]
"""

import sys

from drumflow.run.stl import drum_wall_triangles, write_stl

R, L = 0.075, 0.030


def main(nseg=256):
    write_stl("mantle.stl", *drum_wall_triangles(R, L, nseg))
    write_stl("end0.stl", *drum_wall_triangles(R, L, nseg, mantle=False, end_discs=("start",)))
    write_stl("end1.stl", *drum_wall_triangles(R, L, nseg, mantle=False, end_discs=("end",)))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 256)
