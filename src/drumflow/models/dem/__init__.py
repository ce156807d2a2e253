"""The ``dem`` model: 3D spheres in a rotating, optionally rocking drum (seed 003).

Layout (ARCHITECTURE.md): :mod:`.state` particle arrays; :mod:`.contact` the contact-law families
(normal, damping, tangential, rolling) combined by :mod:`.contact.model`; :mod:`.walls` the drum as
bodies with prescribed motion; :mod:`.neighbours` cell list + Verlet list; :mod:`.fill` deposition and
tagging; :mod:`.engine` the specialised step function and the time loop; :mod:`.model` the runner
``run_dem(case, log)``; :mod:`.settings` the ``[model.dem]`` schema.
"""
