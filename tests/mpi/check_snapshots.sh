#!/usr/bin/env bash
# Snapshots of a distributed run, composited on rank 0 from every rank's part:
#   check_snapshots.sh RWMI MPIEXEC RANKS SCENE WORKDIR
# The same scene with output.render (every 100 steps, all 20 000 solute points drawn) on one
# rank and on RANKS ranks: every PNG and frames.csv is byte-identical.
set -euo pipefail
rwmi=$1 mpiexec=$2 ranks=$3 scene=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
render=(--set 'output.render={"every": 100, "size": [320, 240], "solute_points": 20000}')
"$rwmi" run "$scene" --out "$work/serial" --threads 1 --quiet "${render[@]}"
"$mpiexec" --oversubscribe -np "$ranks" "$rwmi" run "$scene" --out "$work/ranks" --threads 1 \
  --quiet "${render[@]}"
frames=0
for f in "$work"/serial/snapshots/*; do
  cmp "$f" "$work/ranks/snapshots/$(basename "$f")" || { echo "differs: $(basename "$f")"; exit 1; }
  frames=$((frames + 1))
done
[ "$frames" -ge 5 ] || { echo "only $frames snapshot files"; exit 1; }
[ ! -e "$work/ranks/snapshots/frame_00000000_p0001.png" ] || { echo "a rank wrote its own frame"; exit 1; }
echo "$frames snapshot files byte-identical to the run on one rank"
