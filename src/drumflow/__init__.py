"""drumflow: predict and measure granular flow in rotating drums.

The public API is small: :func:`load_case` reads and validates a case file, :func:`run` runs it on
its model and writes the result folder, :func:`regime` and :func:`pattern` give the instant analytic
answers, :func:`measure` measures any source on the same definitions. The command line (``drumflow ...``) calls these same functions.
"""

__version__ = "0.1.0"


def _prefer_openmp_threads() -> None:
    """Numba's threading layer: OpenMP first, then TBB, then the workqueue, unless the user chose
    (``NUMBA_THREADING_LAYER`` / ``NUMBA_THREADING_LAYER_PRIORITY``). On the 2-core benchmark
    machine the DEM step scaled 1.89x from 1 to 2 threads with OpenMP and 1.1-1.6x, varying from run
    to run, with TBB (Numba's first choice when the tbb wheel is present): TBB's work stealing moves
    the static slab blocks between threads (benchmarks/dem_glass20k.py, docs/models.md). Set before
    the first parallel kernel runs; the environment variable also reaches worker processes."""
    import os
    import sys

    if "NUMBA_THREADING_LAYER" in os.environ or "NUMBA_THREADING_LAYER_PRIORITY" in os.environ:
        return
    os.environ["NUMBA_THREADING_LAYER_PRIORITY"] = "omp tbb workqueue"
    numba = sys.modules.get("numba")
    config = getattr(numba, "config", None)
    if config is not None:  # numba imported already: its config was read from the environment
        config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]


_prefer_openmp_threads()

from drumflow.api import measure, pattern, regime, run  # noqa: E402
from drumflow.case import Case, CaseError, load_case  # noqa: E402

__all__ = ["Case", "CaseError", "__version__", "load_case", "measure", "pattern", "regime", "run"]
