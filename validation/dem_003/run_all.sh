#!/usr/bin/env bash
# Run the 003 cases that have not finished, one after the other, then analyse.py.
#
#   validation/dem_003/run_all.sh               # the core cases (README "Cases"), then the analysis
#   validation/dem_003/run_all.sh --extra       # the core cases and the extra ones (x_*)
#   validation/dem_003/run_all.sh CASE ...      # only these (names of validation/dem_003/cases/*.toml)
#   validation/dem_003/run_all.sh --no-analyse ...
#
# A case whose result folder (validation/dem_003/out/<case>) holds metrics.json is finished and
# skipped; one that holds a checkpoint but no metrics.json (stopped or killed) is resumed with
# `drumflow run --resume`. Each attempt appends "case, start, wall seconds, exit status" to
# out/wall_times.tsv; its output goes to out/<case>.run.log. Needs `drumflow` on PATH (the venv).
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"
core=(rock_J040_W0 rock_J040_W1 rock_J040_W2 fill_J028_W0 fill_J028_W2 fill_J036_W0 fill_J036_W2 fill_J050_W0 fill_J050_W2)
extra=(x_fill_J050N10k_W0 x_fill_J066_W0 x_rock_J040_W1p8 x_fig10_D106_W0 x_fill_J050_muw04_W0)
analyse=1
cases=()
for a in "$@"; do
  case "$a" in
    --extra) cases+=("${core[@]}" "${extra[@]}") ;;
    --no-analyse) analyse=0 ;;
    -h|--help) sed -n 2,13p "$0"; exit 0 ;;
    *) cases+=("$a") ;;
  esac
done
[ ${#cases[@]} -gt 0 ] || cases=("${core[@]}")
out="$here/out"
mkdir -p "$out"
[ -f "$out/wall_times.tsv" ] || printf "case\tstart\twall_s\texit_status\n" > "$out/wall_times.tsv"
failed=0
for c in "${cases[@]}"; do
  toml="$here/cases/$c.toml"
  dir="$out/$c"
  if [ ! -f "$toml" ]; then echo "run_all: no case $toml"; failed=1; continue; fi
  if [ -f "$dir/metrics.json" ]; then echo "run_all: $c finished already, skipped"; continue; fi
  opt=()
  [ -f "$dir/checkpoints/checkpoint.npz" ] && opt=(--resume)
  echo "run_all: $c ${opt[*]:-} ($(date -Iseconds))"
  start=$(date +%s.%N)
  drumflow run "$toml" "${opt[@]}" > "$out/$c.run.log" 2>&1
  rc=$?
  end=$(date +%s.%N)
  wall=$(python -c "print(f'{$end - $start:.0f}')")
  printf "%s\t%s\t%s\t%s\n" "$c" "$(date -d @"${start%.*}" -Iseconds)" "$wall" "$rc" >> "$out/wall_times.tsv"
  grep -h "particle-steps/s" "$dir/log.txt" 2>/dev/null | tail -1
  if [ $rc -ne 0 ]; then echo "run_all: $c FAILED (exit $rc), see $out/$c.run.log"; tail -3 "$out/$c.run.log"; failed=1; fi
  echo "run_all: $c took $wall s"
done
if [ $analyse -eq 1 ]; then
  python "$here/analyse.py" --out "$out" || failed=1
fi
exit $failed
