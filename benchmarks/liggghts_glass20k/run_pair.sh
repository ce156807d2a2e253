#!/usr/bin/env bash
# LIGGGHTS and drumflow on the glass20k drum, back to back on this machine (RESULTS.md).
#
#   benchmarks/liggghts_glass20k/run_pair.sh [WORKDIR]      (default /tmp/glass20k_pair)
#
# 1. drumflow's settled charge is rebuilt (benchmarks/.cache/glass20k_settled.npz; not timed);
# 2. LIGGGHTS 3.8.0 runs in.glass20k on one core (its timed part is the last "Loop time");
# 3. benchmarks/dem_glass20k.py times 5,000 steps on 1 thread and on all threads.
# The load average is written before each timed part. Run nothing else meanwhile.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
work="${1:-/tmp/glass20k_pair}"
mkdir -p "$work"
cp "$here/in.glass20k" "$work/"
cd "$work"
python "$here/make_meshes.py"
python "$here/../dem_glass20k.py" --rebuild-cache --steps 200 > rebuild.log 2>&1
echo "before LIGGGHTS: $(cat /proc/loadavg)"
liggghts -in in.glass20k -log log.liggghts > liggghts.stdout 2>&1
timed=$(grep "Loop time" log.liggghts | tail -1)
echo "LIGGGHTS: $timed"
echo "before drumflow: $(cat /proc/loadavg)"
python "$here/../dem_glass20k.py" --steps 5000 | tee drumflow.log | grep -E "^threads|^peak"
