"""The parts of the three-zone flow pattern of Naumenko (2017) ("000"), one module per piece of the
physics; :mod:`drumflow.models.analytic.pattern` assembles them into a
:class:`~drumflow.models.analytic.pattern.FlowPattern` and is the public face.

* :mod:`.bed` -- the bed segment at rest and lifted to A: beta (eq 13), alpha1 (eq 11), delta
  (eq 12), the surface pressure p (eq 10), the band widths a, b (eqs 8-9);
* :mod:`.sliding_line` -- the sliding lines (eqs 6-7) and the composed line AB (steps 9-13);
* :mod:`.layer` -- the sliding layer's sections and velocity profiles (eqs 14-22, steps 18-28);
* :mod:`.free_surface` -- the stream AC of zone II and the straight layer surface CD that keep the
  bed area (step 15);
* :mod:`.zones` -- the layer base and the cut of the bed into zones I, II, III;
* :mod:`.estimates` -- what 000 takes from photographs (alpha_l, sections), estimated;
* :mod:`.polygons` -- polygon areas with the circular wall, cuts of a ring by a polyline;
* :mod:`.checks` -- argument checks with one-line messages.
"""
