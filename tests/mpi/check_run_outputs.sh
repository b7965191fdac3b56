#!/usr/bin/env bash
# The command line of a distributed run: `mpirun -np N rwmi run SCENE` against `rwmi run SCENE`.
#   check_run_outputs.sh RWMI COMPARE MPIEXEC RANKS SCENE WORKDIR
# Checks: both exit 0; summary.json says "ranks": N; the .pvd collections list .pvti / .pvtp;
# VTK's parallel readers give the one-rank run's fields and particles (rwmi_compare_outputs),
# also with a subsampled solute cloud; bodies.csv, boundary_height.csv, dispersion.csv and
# profile_z.csv byte-identical where the scene writes them.
set -euo pipefail
rwmi=$1 compare=$2 mpiexec=$3 ranks=$4 scene=$5 work=$6
rm -rf "$work" && mkdir -p "$work"
"$rwmi" run "$scene" --out "$work/serial" --threads 1 --quiet
"$mpiexec" --oversubscribe -np "$ranks" "$rwmi" run "$scene" --out "$work/ranks" --threads 1 \
  > "$work/ranks.log" 2>&1 || { cat "$work/ranks.log"; exit 1; }
grep -q "\"ranks\": $ranks," "$work/ranks/summary.json" ||
  { echo "summary.json does not say \"ranks\": $ranks"; exit 1; }
grep -q 'file="fields_000000.pvti"' "$work/ranks/fields.pvd" || { echo "fields.pvd lists no .pvti"; exit 1; }
grep -q 'file="solute_000000.pvtp"' "$work/ranks/solute.pvd" || { echo "solute.pvd lists no .pvtp"; exit 1; }
pieces=$(ls "$work/ranks"/fields_000000_p*.vti | wc -l)
[ "$pieces" -eq "$ranks" ] || { echo "$pieces pieces for $ranks ranks"; exit 1; }
"$compare" "$work/serial" "$work/ranks"
# The bodies (replicated on every rank) and the section 3.2 / 4 measurements (observers on
# rank 0, from the gathered step): written by rank 0, byte for byte as on one rank.
for f in bodies.csv boundary_height.csv dispersion.csv profile_z.csv; do
  [ -f "$work/serial/$f" ] || continue
  cmp "$work/serial/$f" "$work/ranks/$f" || { echo "$f differs"; exit 1; }
  echo "$f byte-identical"
done
# A subsampled cloud (output.particles.subsample): the same 5000 particles as on one rank.
sub=(--set output.particles.subsample=5000)
"$rwmi" run "$scene" --out "$work/serial_sub" --threads 1 --quiet "${sub[@]}"
"$mpiexec" --oversubscribe -np "$ranks" "$rwmi" run "$scene" --out "$work/ranks_sub" --threads 1 \
  --quiet "${sub[@]}"
"$compare" "$work/serial_sub" "$work/ranks_sub"
