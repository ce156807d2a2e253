"""``measure``: one analysis for every source (particles, continuum fields, images).

Modules: :mod:`.frames` (data model, drum geometry), :mod:`.coarse_grain` (cross-section fields),
:mod:`.surface` (free surface, angles, S-shape), :mod:`.layer` (flowing layer, profile, kinematic
balance), :mod:`.zones` (000's zones, inputs of the analytic pattern), :mod:`.regime` (regime from
the flow), :mod:`.mixing` (Lacey, nearest-neighbour, axial profiles, dispersion, rho_L, radial
segregation), :mod:`.image` (photographs), :mod:`.continuum` (Euler-Euler fields), :mod:`.output`
(fields.nc, figures), :mod:`.measure` (the entry point), :mod:`.command` (``drumflow measure``),
:mod:`.synthetic` (beds with known answers). Definitions: docs/models.md ("Measurement").
"""

from drumflow.core.frames import DrumGeometry, Frame, ParticleFrames, make_frame
from drumflow.measure.measure import Measurement, analyse_particles, measure

__all__ = ["DrumGeometry", "Frame", "ParticleFrames", "make_frame", "Measurement", "analyse_particles", "measure"]
