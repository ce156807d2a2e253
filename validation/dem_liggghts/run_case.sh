#!/bin/sh
# run_case.sh CASE [CASE ... | all] [options]: the runner run_case.py (LIGGGHTS, drumflow, drumflow
# measure on both; finished steps skipped). See run_case.py --help and README.md.
exec python "$(dirname "$0")/run_case.py" "$@"
