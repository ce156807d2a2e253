"""Contact-law families (LAMMPS GRANULAR's shape): normal, damping, tangential and rolling, each a
package with one module per sub-model, registered in one table per family (:mod:`drumflow.case.contact_registry`, where
an example shows how to add a law). :mod:`.model` combines them into one contact force;
:mod:`.parameters` packs the material into the kernels' parameter vectors; the law codes reach the
kernels as Numba *literals* (:mod:`.dispatch`), so the law is fixed when the step function is
compiled and no law test remains in the hot loop."""
