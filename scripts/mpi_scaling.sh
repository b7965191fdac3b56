#!/usr/bin/env bash
# Strong and weak scaling of distributed runs on this machine (docs/distributed.md):
#   scripts/mpi_scaling.sh [BUILD_DIR] [STEPS]
# The case is tests/benchmarks/mpi/paper_4_fluid_solute.json (the paper's section 4 lattice and
# solute band without bodies). Strong: the whole case on 1 rank x 1 thread, 1 rank x 2 threads,
# 2 ranks x 1 thread (split along z, across the band, and along y, with the halo exchange
# overlapped with the even kernel and without). Weak: half the box (120 x 120 x 90 nodes, 1e6
# particles) on 1 rank x 1 thread against the whole on 2 ranks x 1 thread (split along y). Prints CSV on stdout: one row per run, times
# per lattice step in ms from each run's summary.json (rank 0's stages; the halo exchange and
# the solute hand-over the slowest rank's, inside the fluid and solute stages).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
steps=${2:-100}
scene=tests/benchmarks/mpi/paper_4_fluid_solute.json
rwmi=$build/bin/rwmi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=PASSIVE
half=(--set domain.max=[0.12,0.12,0.09] --set solute.sources.0.min=[0,0,0.045]
  --set solute.sources.0.max=[0.12,0.12,0.046] --set solute.sources.0.count=1000000)

run() {  # NAME RANKS THREADS [overrides...]
  local name=$1 ranks=$2 threads=$3
  shift 3
  local out=$work/$name
  if [ "$ranks" -eq 1 ]; then
    "$rwmi" run "$scene" --out "$out" --threads "$threads" --quiet --set numerics.steps="$steps" "$@"
  else
    mpirun --oversubscribe --bind-to none -np "$ranks" "$rwmi" run "$scene" --out "$out" \
      --threads "$threads" --quiet --set numerics.steps="$steps" "$@"
  fi
  python3 - "$out/summary.json" "$name" "$ranks" "$threads" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
stage = {r["stage"]: r["wall_time_s"] for r in s["stages"]}
n = s["steps"]
d = s.get("distributed", {})
ex = max(d.get("halo_exchanges", 0), 1)
step = sum(v for k, v in stage.items()
           if k in ("fluid", "hydrodynamic force", "dem", "moving boundary", "solute"))
print(f'{sys.argv[2]},{sys.argv[3]},{sys.argv[4]},{n},{1e3 * step / n:.2f},'
      f'{1e3 * stage.get("fluid", 0) / n:.2f},{1e3 * stage.get("solute", 0) / n:.2f},'
      f'{1e3 * d.get("halo_exchange_s", 0) / n:.3f},{d.get("halo_bytes", 0) / ex / 1e6:.3f},'
      f'{1e3 * d.get("solute_migration_s", 0) / n:.3f},{d.get("solute_migrated", 0) / n:.1f}')
PY
}

echo "case,ranks,threads,steps,step_ms,fluid_ms,solute_ms,halo_exchange_ms,halo_MB_per_exchange,solute_handover_ms,solute_sent_per_step"
# A cut across z (the smallest halo) puts the whole solute band (at mid-height) on one rank;
# splitting y (what rwmi chooses, weighing the solute) puts half the band on each.
split_y=(--set numerics.blocks=[1,2,1])
run strong_1x1 1 1
run strong_1x2 1 2
run strong_2x1_z 2 1 --set numerics.blocks=[1,1,2]
run strong_2x1_y 2 1 "${split_y[@]}"
run strong_2x1_y_no_overlap 2 1 "${split_y[@]}" --set numerics.overlap_halo=false
run weak_half_1x1 1 1 "${half[@]}"
run weak_whole_2x1_y 2 1 "${split_y[@]}"
