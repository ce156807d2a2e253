#!/usr/bin/env bash
# Smoke test of the 003 scripts (about a minute of CPU per case, 2,000 particles, 0.3 s each):
#   validation/dem_003/smoke.sh [SMOKE_DIR] [case ...]     (default /tmp/dem003_smoke, five cases)
# Shortened copies of the cases run through `drumflow run`, then analyse.py with --revolution-s 0.05
# (N = 1..5 placed at 0.05 s steps) so that every analysis runs. Rocking is sped up (Omega 15 and 20:
# one rocking cycle in 0.27 s and 0.2 s) so that the 0.3 s runs hold a whole cycle. Not a result.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
smoke="${1:-/tmp/dem003_smoke}"
shift || true
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(rock_J040_W0 rock_J040_W1 rock_J040_W2 fill_J028_W0 fill_J050_W0)
mkdir -p "$smoke/cases" "$smoke/out"
cd "$root"
for c in "${cases[@]}"; do
  python - "$here/cases/$c.toml" "$smoke/cases/$c.toml" "$smoke/out/$c" <<'PY'
import sys, tomllib, tomli_w
src, dst, out = sys.argv[1:]
c = tomllib.load(open(src, "rb"))
d = c["model"]["dem"]
n0 = d["particle_count"]
d["particle_count"] = 2000
if not src.endswith(("rock_J040_W0.toml", "rock_J040_W1.toml", "rock_J040_W2.toml")):
    c["drum"]["length_m"] *= 2000 / n0          # same fill J in a shorter drum
d["duration_s"] = 0.3
d["snapshot_interval_s"] = 0.02
if d.get("rocking_cycles_per_revolution", 0) > 0:
    d["rocking_cycles_per_revolution"] = min(20.0, 15.0 * d["rocking_cycles_per_revolution"])
c["output"]["directory"] = out
open(dst, "wb").write(tomli_w.dumps(c).encode())
PY
  if [ -f "$smoke/out/$c/metrics.json" ]; then echo "smoke: $c done already"; continue; fi
  /usr/bin/time -f "smoke: $c wall %e s, CPU %U s" drumflow run "$smoke/cases/$c.toml" > "$smoke/out/$c.stdout" 2>&1 \
    || { echo "smoke: $c FAILED"; tail -5 "$smoke/out/$c.stdout"; }
  grep -h "^smoke:\|particle-steps/s" "$smoke/out/$c.stdout" "$smoke/out/$c/log.txt" || true
done
python "$here/analyse.py" --out "$smoke/out" --revolution-s 0.05
