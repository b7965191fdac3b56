#!/usr/bin/env bash
# scripts/compare_scenes.sh OLD_RWMI NEW_RWMI OUTROOT: runs every shipped scene (shortened) with both
# binaries and compares the files they write (summary.json differs by design: not compared).
set -u
old=$1 new=$2 root=$3
scenes="$(cd "$(dirname "$0")/.." && pwd)/pipelines/scenes"
declare -A sets=(
  [default]="--set numerics.end_time=0.004 --set output.every_time=0.002 --set output.render.every=10 --set solute.sources.0.count=200000"
  [dem_pour]="--set numerics.end_time=0.1"
  [dem_pour_AD]="--set numerics.end_time=0.1"
  [lbm_channel_solute]="--set numerics.steps=100 --set output.every_steps=50 --set output.render.every=50"
  [paper_3_1_constant_flow]="--set numerics.end_time=0.004 --set output.every_time=0.002 --set solute.sources.0.count=100000"
  [paper_3_1_no_flow]="--set numerics.end_time=0.004 --set output.every_time=0.002 --set solute.sources.0.count=100000"
)
status=0
for s in "${!sets[@]}"; do
  for v in old new; do
    bin=$old; [ $v = new ] && bin=$new
    rm -rf "$root/$v/$s"; mkdir -p "$root/$v/$s"
    RWMI_FFMPEG=none RWMI_MOVIE_FORMAT=theora "$bin" run "$scenes/$s.json" ${sets[$s]} --threads 2 --out "$root/$v/$s" -q || echo "$s: $v run failed"
  done
  a=$(cd "$root/old/$s" && find . -type f ! -name summary.json ! -name 'movie.*' | sort)
  b=$(cd "$root/new/$s" && find . -type f ! -name summary.json ! -name 'movie.*' | sort)
  if [ "$a" != "$b" ]; then echo "$s: FILE LISTS DIFFER"; diff <(echo "$a") <(echo "$b"); status=1; continue; fi
  same=0 differ=""
  for f in $a; do
    if cmp -s "$root/old/$s/$f" "$root/new/$s/$f"; then same=$((same+1)); else differ="$differ $f"; fi
  done
  echo "$s: $(echo "$a" | wc -l) files, $same byte-identical; differ:${differ:- none}"
done
exit $status
