"""The ``dem`` model: 3D spheres in a rotating, optionally rocking drum (seed 003: the drum and its
loadings; the contact laws of LIGGGHTS, Di Renzo & Di Maio 2004, and Walton & Braun 1986).

Layout: :mod:`.state` particle arrays; :mod:`.contact` the contact-law families (normal, damping,
tangential, rolling; one module per law, registered in :mod:`drumflow.case.contact_registry`)
combined by :mod:`.contact.model`; :mod:`.walls` the drum as bodies with prescribed motion;
:mod:`.neighbours` cell list, Verlet list and the slabs of the race-free pair loop; :mod:`.fill`
deposition and tagging; :mod:`.config` the engine configuration and its geometry vector;
:mod:`.forces` and :mod:`.wall_forces` the force kernels; :mod:`.integrator` the compiled time loop;
:mod:`.engine` the :class:`~.engine.Engine` that drives them; :mod:`.kinematics` the centre-line
mass balance of a rolling bed; :mod:`.model` the runner. Settings: :mod:`drumflow.case.dem`.
"""
