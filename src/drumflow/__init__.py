"""drumflow: predict and measure granular flow in rotating drums.

The public API is small: :func:`load_case` reads and validates a case file, :func:`run` runs it on
its model and writes the result folder, :func:`regime` and :func:`pattern` give the instant analytic
answers, :func:`measure` measures any source on the same definitions. The command line (``drumflow ...``) calls these same functions.
"""

import importlib
import os
import sys

__version__ = "0.1.0"


def _prefer_openmp_threads() -> None:
    """Numba's threading layer: OpenMP first, then TBB, then the workqueue, unless the user chose
    (``NUMBA_THREADING_LAYER`` / ``NUMBA_THREADING_LAYER_PRIORITY``). On the 2-core benchmark
    machine the DEM step scaled 1.89x from 1 to 2 threads with OpenMP and 1.1-1.6x, varying from run
    to run, with TBB (Numba's first choice when the tbb wheel is present): TBB's work stealing moves
    the static slab blocks between threads (benchmarks/dem_glass20k.py). Set before
    the first parallel kernel runs; the environment variable also reaches worker processes."""
    if "NUMBA_THREADING_LAYER" in os.environ or "NUMBA_THREADING_LAYER_PRIORITY" in os.environ:
        return
    os.environ["NUMBA_THREADING_LAYER_PRIORITY"] = "omp tbb workqueue"
    numba = sys.modules.get("numba")
    config = getattr(numba, "config", None)
    if config is not None:  # numba imported already: its config was read from the environment
        config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]


_prefer_openmp_threads()

#: public name -> the module that defines it, imported on first use (PEP 562), so that
#: ``import drumflow`` loads neither Numba nor matplotlib
_PUBLIC = {"measure": "drumflow.api", "pattern": "drumflow.api", "regime": "drumflow.api", "run": "drumflow.api",
           "Case": "drumflow.case", "CaseError": "drumflow.case", "load_case": "drumflow.case"}


def __getattr__(name):
    if name in _PUBLIC:
        return getattr(importlib.import_module(_PUBLIC[name]), name)
    raise AttributeError(f"module 'drumflow' has no attribute {name!r}")


__all__ = ["Case", "CaseError", "__version__", "load_case", "measure", "pattern", "regime", "run"]
