#!/usr/bin/env bash
# What a distributed run cannot do yet is refused before anything is written:
#   check_refusals.sh RWMI MPIEXEC SCENE WORKDIR
# on 2 ranks, the default scene (it has bodies), a numerics.blocks whose product is not the
# rank count and the section 4 measurement (output.dispersion) each exit with code 2, naming
# the key, and leave no output folder.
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
expect_refusal bodies particles
expect_refusal blocks numerics.blocks "$scene" --set 'numerics.blocks=[1,3,1]'
expect_refusal dispersion output.dispersion "$scene" --set 'output.dispersion={"every_steps": 10}'
exit $fail
