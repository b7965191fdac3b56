#!/usr/bin/env bash
# ParaView opens a 2-rank run's parallel series (label full: needs `scripts/dev full`'s ParaView).
#   check_paraview.sh RWMI MPIEXEC SCENE WORKDIR
# Checks, from pvbatch's own reading of fields.pvd (.pvti) and solute.pvd (.pvtp): every output
# time is there; each time has the whole lattice (32 x 16 x 24 nodes) and all 20 000 particles;
# the nodes' concentration times dx^3 sums to the scene's 1e-6 kg (to 1e-5: float32 values);
# the contour screenshot is not empty.
set -euo pipefail
rwmi=$1 mpiexec=$2 scene=$3 work=$4
pythonpath=${RWMI_PARAVIEW_PYTHONPATH:-/opt/rwmi/paraview-python/usr/lib/python3/dist-packages}
if ! command -v pvbatch > /dev/null || [ ! -f "$pythonpath/paraview/simple.py" ]; then
  echo "ParaView not installed (scripts/dev full installs it): skipped"
  exit 0
fi
rm -rf "$work" && mkdir -p "$work"
"$mpiexec" --oversubscribe -np 2 "$rwmi" run "$scene" --out "$work/run" --threads 1 --quiet
out=$(cd "$work/run" && PYTHONPATH="$pythonpath" xvfb-run -a pvbatch \
  "$(dirname "$0")/check_paraview.py" fields.pvd solute.pvd "$work/contour.png" 2>&1)
result=$(echo "$out" | grep RWMI_RESULT | sed 's/^RWMI_RESULT //')
[ -n "$result" ] || { echo "$out"; exit 1; }
echo "$result"
python3 - "$result" "$work/contour.png" <<'PY'
import json, sys, zlib, struct
r = json.loads(sys.argv[1])
ok = len(r["times"]) == 4
ok &= all(p == 32 * 16 * 24 for p in r["points"])
ok &= all(n == 20000 for n in r["particles"])
ok &= all(abs(m - 1e-6) < 1e-11 for m in r["masses"])
print("times", r["times"], "masses", r["masses"])
sys.exit(0 if ok else 1)
PY
[ -s "$work/contour.png" ] || { echo "no screenshot"; exit 1; }
