#!/usr/bin/env bash
# End-to-end check of `rwmi chart`, `rwmi movie` (MP4 and the forced Theora fallback) and
# `rwmi panel`, using charts as stand-in snapshots. Usage: cli_test.sh RWMI_EXECUTABLE
set -euo pipefail
rwmi=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkdir -p "$dir/run/snapshots" "$dir/photos"
echo "step,time,file" > "$dir/run/snapshots/frames.csv"
printf 'x,y\n0,0\n1,1\n2,4\n' > "$dir/d0.csv"
"$rwmi" chart "$dir/d0.csv" --x x --y y --width 161 --height 121 \
  --out "$dir/run/snapshots/frame_00000000.png" > /dev/null
for k in 0 1 2 3; do
  [ "$k" -eq 0 ] || cp "$dir/run/snapshots/frame_00000000.png" "$dir/run/snapshots/frame_0000000$k.png"
  echo "$k,0.$k,frame_0000000$k.png" >> "$dir/run/snapshots/frames.csv"
done
cp "$dir/run/snapshots/frame_00000001.png" "$dir/photos/a.png"
cp "$dir/run/snapshots/frame_00000003.png" "$dir/photos/b.png"
# Bad input: exit code 2 with the key named.
set +e
msg=$("$rwmi" chart "$dir/d0.csv" --x x --y nope --out "$dir/x.png" 2>&1); rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q -- "--y" <<<"$msg" || { echo "bad column not reported: $rc $msg"; exit 1; }
RWMI_FFMPEG=none "$rwmi" movie "$dir/run" --fps 4 | grep -q "Ogg Theora"
[ "$(head -c 4 "$dir/run/movie.ogv")" = "OggS" ]
if command -v ffmpeg > /dev/null; then
  "$rwmi" movie "$dir/run" --fps 4 | grep -q "H.264 MP4"
  [ "$(head -c 8 "$dir/run/movie.mp4" | tail -c 4)" = "ftyp" ]
fi
"$rwmi" panel "$dir/run" --images "$dir/photos" --fps 5 --t0 0.0 --height 100 | grep -q "2 pairs"
[ -s "$dir/run/panels/panel_0000.png" ] && [ -s "$dir/run/panels/panels.png" ]
echo "cli ok"
