#!/usr/bin/env bash
# What replicating the bodies on every rank costs (docs/distributed.md, "Bodies"):
#   scripts/mpi_bodies.sh [BUILD_DIR] [STEPS]
# The paper's section 4 oscillator, reduced (pipelines/scenes/paper_4_oscillator_quick.json:
# 60 x 60 x 90 nodes, 100 DEM sub-steps per lattice step, solute every second step), with 50
# and 200 stones (particles.fill.0.count), on 1 rank x 1 thread and 2 ranks x 1 thread. Prints
# CSV on stdout: one row per run, rank 0's stage times per lattice step in ms (dt = 0.8 ms). The fluid, the
# moving boundary and the solute are split over the ranks; the DEM is not (every rank moves
# every body), so its row is the same on 1 and 2 ranks.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
steps=${2:-20}
scene=pipelines/scenes/paper_4_oscillator_quick.json
rwmi=$build/bin/rwmi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=PASSIVE
export OMPI_MCA_btl_vader_single_copy_mechanism=none
echo "bodies,ranks,fluid_ms,hydrodynamic_ms,dem_ms,moving_boundary_ms,solute_ms,dem_us_per_body_substep"
for bodies in 50 200; do
  for ranks in 1 2; do
    out=$work/b${bodies}_r${ranks}
    args=(run "$scene" --out "$out" --threads 1 --quiet --set numerics.end_time="$(python3 -c "print($steps * 0.0008)")"
      --set "particles.fill.0.count=$bodies" --set 'output.render.enabled=false')
    if [ "$ranks" -eq 1 ]; then
      "$rwmi" "${args[@]}" > /dev/null
    else
      mpirun --oversubscribe --bind-to none -np "$ranks" "$rwmi" "${args[@]}" > /dev/null
    fi
    python3 - "$out/summary.json" "$bodies" "$ranks" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
stage = {r["stage"]: r["wall_time_s"] for r in s["stages"]}
n = s["steps"]
ms = lambda k: 1e3 * stage.get(k, 0.0) / n
dem_steps = s["bodies"]["dem_steps"]
bodies = int(sys.argv[2])
per_body = 1e6 * stage.get("dem", 0.0) / (dem_steps * bodies)
print(f"{bodies},{sys.argv[3]},{ms('fluid'):.2f},{ms('hydrodynamic force'):.3f},{ms('dem'):.2f},"
      f"{ms('moving boundary'):.3f},{ms('solute'):.2f},{per_body:.3f}")
PY
  done
done
