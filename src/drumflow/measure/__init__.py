"""``measure``: one analysis for every source (particles, continuum fields, images).

Modules: :mod:`.readers` (the sources, in one table by file kind), :mod:`.coarse_grain`
(cross-section fields), :mod:`.surface` (free surface, both angles, S-shape; its array primitives
in :mod:`drumflow.core.surface`), :mod:`.layer` (flowing layer, profile, kinematic balance),
:mod:`.zones` (000's zones, inputs of the analytic pattern), :mod:`.regime` (regime from the flow),
:mod:`.mixing` (Lacey, nearest-neighbour, axial profiles, dispersion, rho_L, radial segregation),
:mod:`.image` (photographs), :mod:`.continuum` (Euler-Euler fields), :mod:`.result` (the
:class:`Measurement`), :mod:`.measure` (the entry points), :mod:`.command` (``drumflow measure``'s
options), :mod:`.synthetic` (beds with known answers). The measurement writes no file: its result
folder is written by :mod:`drumflow.report.measurement`. Definitions: docs/models/measure.md.
"""

from drumflow.core.frames import DrumGeometry, Frame, ParticleFrames, make_frame
from drumflow.measure.measure import analyse_particles, analyse_source, measure
from drumflow.measure.result import Measurement

__all__ = ["DrumGeometry", "Frame", "ParticleFrames", "make_frame", "Measurement", "analyse_particles",
           "analyse_source", "measure"]
