#!/usr/bin/env bash
# A decomposition a distributed run cannot take is refused before anything is written:
#   check_refusals.sh RWMI MPIEXEC SCENE WORKDIR
# on 2 ranks, a numerics.blocks whose product is not the rank count, and blocks thinner than
# the coupled halo (bodies in the fluid: 3 layers, so 6 nodes per block; coupled.json next to
# SCENE with 10 nodes along z split in two -- 5 nodes would do without bodies) each exit with
# code 2, naming the key, and leave no output folder.
set -uo pipefail
rwmi=$1 mpiexec=$2 scene=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
fail=0
expect_refusal() {  # NAME KEY ARGS...
  local name=$1 key=$2
  shift 2
  "$mpiexec" --oversubscribe -np 2 "$rwmi" run "$@" --out "$work/$name" > "$work/$name.log" 2>&1
  local code=$?
  if [ "$code" -ne 2 ]; then echo "$name: exit $code, expected 2"; fail=1; fi
  if ! grep -q "invalid input at '$key'" "$work/$name.log"; then
    echo "$name: no message naming '$key'"; cat "$work/$name.log"; fail=1
  fi
  if [ -e "$work/$name" ]; then echo "$name: the output folder was created"; fail=1; fi
  echo "$name: exit $code, $(grep -m1 "invalid input" "$work/$name.log")"
}
small_source='[{"type": "box", "min": [0.002, 0, 0.002], "max": [0.030, 0.016, 0.008], "count": 2000}]'
expect_refusal blocks numerics.blocks "$scene" --set 'numerics.blocks=[1,3,1]'
expect_refusal thin_coupled_blocks numerics.blocks "$(dirname "$scene")/coupled.json" \
  --set 'numerics.blocks=[1,1,2]' --set 'domain.max=[0.032,0.016,0.010]' \
  --set 'particles.bodies=[{"shape": "sphere", "material": "resin", "position": [0.016, 0.008, 0.005]}]' \
  --set "solute.sources=$small_source"
grep -q "at least 6 nodes per block on axis z" "$work/thin_coupled_blocks.log" ||
  { echo "thin_coupled_blocks: the message does not give the coupled halo's 6 nodes"; fail=1; }
# The same blocks without bodies (two halo layers, 4 nodes per block) are accepted.
"$mpiexec" --oversubscribe -np 2 "$rwmi" run "$scene" --set 'numerics.blocks=[1,1,2]' \
  --set 'domain.max=[0.032,0.016,0.010]' --set "solute.sources=$small_source" \
  --set numerics.steps=2 --out "$work/thin_fluid_blocks" > "$work/thin_fluid_blocks.log" 2>&1 ||
  { echo "thin_fluid_blocks: refused"; cat "$work/thin_fluid_blocks.log"; fail=1; }
exit $fail
