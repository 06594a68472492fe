#!/usr/bin/env bash
# The 3-D viewer in a real browser (issue 14): a report from a simulated flight,
# opened from file:// in headless Chromium (Debian's, software WebGL), must start
# (data-ready), never report an error, and play (#tw-play: frames drawn, the time
# moving). Exit 77 (ctest: skipped) without chromium, unless CI=true.
#   viewer_in_chromium.sh TUBEWATCH_BINARY WORK_DIR
set -euo pipefail
bin=$1
dir=$2
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z "$browser" ]]; then
  if [[ "${CI:-}" == "true" ]]; then
    echo "FAIL: no chromium on a CI machine (scripts/setup-debian.sh installs it)"
    exit 1
  fi
  echo "SKIP: no chromium here (apt install chromium); the viewer is not checked in a browser"
  exit 77
fi
rm -rf "$dir" && mkdir -p "$dir"
"$bin" fly --seed 3 --out "$dir/flight.csv" >/dev/null
"$bin" monitor --log "$dir/flight.csv" --horizons 1,3 --stride 10 --report "$dir/report" >/dev/null
size=$(stat -c %s "$dir/report/report.html")
echo "report.html: $size bytes"
# The flags of a headless run on a machine with no GPU and a closed network.
"$browser" --headless --no-sandbox --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader \
  --disable-quic --no-first-run --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$dir/profile" --virtual-time-budget=4000 --dump-dom \
  "file://$dir/report/report.html#tw-play" > "$dir/dom.html" 2> "$dir/chromium.log"
root=$(grep -o '<div id="tw-viewer-root"[^>]*>' "$dir/dom.html" || true)
echo "viewer root: $root"
if [[ "$root" != *'data-ready="true"'* ]]; then
  echo "FAIL: the viewer did not start"
  grep -o 'could not start[^<]*' "$dir/dom.html" || true
  exit 1
fi
if [[ "$root" == *'data-error'* ]]; then
  echo "FAIL: the viewer reported an error"
  exit 1
fi
frames=$(sed -n 's/.*data-frames="\([0-9]*\)".*/\1/p' <<< "$root")
# Headless Chromium drives animation frames from virtual time, a few per run:
# two show that the play loop redraws (the tube changing) without an error.
if [[ -z "$frames" || "$frames" -lt 2 ]]; then
  echo "FAIL: it did not play (frames: ${frames:-none})"
  exit 1
fi
echo "PASS: started, played $frames frames"
