#!/usr/bin/env bash
# Checkpoints per rank and a distributed restart:
#   check_restart.sh RWMI MPIEXEC RANKS SCENE WORKDIR
# A run of 300 steps in one go, and a run of 200 steps (checkpoints every 100) continued with
# --restart to 300, both on RANKS ranks, with snapshots: every piece of the last output step,
# the .pvd lists and every snapshot (the observers resumed on rank 0) are byte-identical, each rank kept its own checkpoints (ranks/r<rank>/checkpoints/),
# and a restart on another rank count is refused with exit 2.
set -euo pipefail
rwmi=$1 mpiexec=$2 ranks=$3 scene=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
run() { "$mpiexec" --oversubscribe -np "$1" "$rwmi" run "$scene" --threads 1 --quiet "${@:2}"; }
checkpoint=(--set 'output.checkpoint={"every_steps": 100}'
  --set 'output.render={"every": 100, "size": [160, 120], "solute_points": 20000}')
run "$ranks" --out "$work/whole" "${checkpoint[@]}"
run "$ranks" --out "$work/cut" "${checkpoint[@]}" --set numerics.steps=200
for r in $(seq 0 $((ranks - 1))); do
  d=$(printf "%s/cut/ranks/r%04d/checkpoints/step_00000200" "$work" "$r")
  [ -f "$d/state.bin" ] || { echo "no checkpoint of rank $r: $d"; exit 1; }
done
run "$ranks" --restart "$work/cut" "${checkpoint[@]}" --set numerics.steps=300
for f in "$work"/whole/fields_000300* "$work"/whole/solute_000300* "$work"/whole/*.pvd \
  "$work"/whole/snapshots/frame_* "$work"/whole/snapshots/frames.csv \
  $(ls "$work"/whole/bodies.csv "$work"/whole/particle*_000300.vtp 2>/dev/null); do
  cmp "$f" "$work/cut/${f#"$work"/whole/}" || { echo "differs: ${f#"$work"/whole/}"; exit 1; }
done
echo "the restarted run's step-300 pieces, .pvd lists and snapshots equal the run in one go"
other=$((ranks == 2 ? 4 : 2))
set +e
run "$other" --restart "$work/cut" --set numerics.steps=400 > "$work/other.log" 2>&1
code=$?
set -e
[ "$code" -eq 2 ] || { echo "restart on $other ranks: exit $code, expected 2"; cat "$work/other.log"; exit 1; }
grep -m1 "invalid input" "$work/other.log"
