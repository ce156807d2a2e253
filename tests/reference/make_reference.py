"""Write the reference results that the refactor tests compare with (``tests/data/reference/``).

Each reference is one case run through the public API, its metrics (less the wall-clock ones) and,
for the DEM, the final particle arrays. Rerun only when a physical result is meant to change, and
say so in the commit:

    python tests/reference/make_reference.py [--only default_continuum]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from reference_cases import CASES, comparable_metrics, run_reference  # noqa: E402

DATA = HERE.parent / "data" / "reference"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--only", nargs="*", default=None)
    a = p.parse_args(argv)
    DATA.mkdir(parents=True, exist_ok=True)
    for name in a.only or CASES:
        with tempfile.TemporaryDirectory() as tmp:
            metrics, arrays = run_reference(name, Path(tmp))
        (DATA / f"{name}.json").write_text(json.dumps(comparable_metrics(metrics), indent=1, sort_keys=True) + "\n")
        if arrays:
            np.savez_compressed(DATA / f"{name}.npz", **arrays)
        print(f"{name}: {len(metrics)} metrics{', arrays ' + ', '.join(arrays) if arrays else ''}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
