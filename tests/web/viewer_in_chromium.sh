#!/usr/bin/env bash
# The 3-D viewer in a real browser (issue 14): the demo's report, opened from
# file:// in headless Chromium (Debian's, software WebGL), must
#   - start (data-ready) with no error: no console.error, no uncaught exception or
#     rejection (the page counts them on the viewer's root, data-errors) and no
#     "Uncaught" in Chromium's console log;
#   - paint its 3-D canvas (#tw-selftest: pixels read after a draw), and a slider
#     step to a later tube must change the tube drawn and the pixels;
#   - play (#tw-play: frames drawn);
#   - give a screenshot that is not blank (written as the artefact demo-report.png).
# Exit 77 (ctest: skipped) without chromium, unless CI=true.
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
"$bin" demo --out "$dir/demo" >/dev/null  # the README's demo, seed 1
report="$dir/demo/report.html"
size=$(stat -c %s "$report")
echo "demo report: $size bytes"
fail=0
if (( size > 2000000 )); then echo "FAIL: the demo report is over 2 MB (issue 14's target)"; fail=1; fi
# The flags of a headless run on a machine with no GPU and a closed network.
flags=(--headless --no-sandbox --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader
       --disable-quic --no-first-run --disable-background-networking --disable-component-update --disable-sync
       --enable-logging=stderr --v=0 --user-data-dir="$dir/profile")
check_root() {  # $1: the DOM dump; prints the viewer's root element
  local root
  root=$(grep -o '<div id="tw-viewer-root"[^>]*>' "$1" || true)
  echo "$root"
}
"$browser" "${flags[@]}" --virtual-time-budget=4000 --dump-dom "file://$report#tw-selftest" \
  > "$dir/selftest.html" 2> "$dir/selftest.log"
root=$(check_root "$dir/selftest.html")
echo "self-test root: $root"
[[ "$root" == *'data-ready="true"'* ]] || { echo "FAIL: the viewer did not start"; fail=1; }
[[ "$root" != *'data-errors'* ]] || { echo "FAIL: the page reported errors"; fail=1; }
if grep -q "Uncaught" "$dir/selftest.log"; then echo "FAIL: an uncaught error in the console"; grep "Uncaught" "$dir/selftest.log"; fail=1; fi
json=$(sed -n 's/.*data-selftest="\([^"]*\)".*/\1/p' <<< "$root" | sed 's/&quot;/"/g')
echo "self-test: $json"
python3 - "$json" <<'PY' || fail=1
import json, sys
r = json.loads(sys.argv[1] or "{}")
problems = []
if not r.get("painted", 0) > 0.05: problems.append(f"a blank 3-D canvas (painted share {r.get('painted')})")
if not r.get("tube_changed"): problems.append("a slider step did not change the tube drawn")
if not r.get("pixels_changed"): problems.append("a slider step did not change the pixels")
for p in problems: print("FAIL:", p)
sys.exit(1 if problems else 0)
PY
# Headless Chromium drives animation frames from virtual time, a few per run:
# two show that the play loop redraws without an error. Up to three runs: on a
# loaded machine (CI, 2026-12-25, tests two at a time) one run drew a single frame
# (7 when quiet); a play loop that is broken fails all three.
for attempt in 1 2 3; do
  "$browser" "${flags[@]}" --virtual-time-budget=4000 --dump-dom "file://$report#tw-play" \
    > "$dir/play.html" 2> "$dir/play.log"
  root=$(check_root "$dir/play.html")
  frames=$(sed -n 's/.*data-frames="\([0-9]*\)".*/\1/p' <<< "$root")
  [[ "$root" == *'data-errors'* ]] && break
  [[ -n "$frames" && "$frames" -ge 2 ]] && break
  echo "play run $attempt: ${frames:-no} frames"
done
if [[ -z "$frames" || "$frames" -lt 2 || "$root" == *'data-errors'* ]]; then
  echo "FAIL: it did not play cleanly (frames: ${frames:-none}; root: $root)"
  fail=1
fi
"$browser" "${flags[@]}" --virtual-time-budget=4000 --window-size=1200,1400 \
  --screenshot="$dir/demo-report.png" "file://$report" > /dev/null 2> "$dir/screenshot.log" || true
python3 - "$dir/demo-report.png" <<'PY' || fail=1
import struct, sys, zlib
# A PNG's pixels with the standard library (8-bit RGB or RGBA, no interlace).
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, w = 8, b"", 0
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
        assert depth == 8 and colour in (2, 6) and interlace == 0, "unexpected PNG format"
        bpp = 3 if colour == 2 else 4
    elif kind == b"IDAT":
        idat += body
    pos += 12 + n
raw = zlib.decompress(idat)
stride = w * bpp
prev = bytearray(stride)
painted = colourful = 0
for y in range(h):
    f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - bpp] if i >= bpp else 0
        b = prev[i]
        c = prev[i - bpp] if i >= bpp else 0
        if f == 1: line[i] = (line[i] + a) & 255
        elif f == 2: line[i] = (line[i] + b) & 255
        elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    for x in range(0, stride, bpp):
        r, g, bl = line[x], line[x + 1], line[x + 2]
        if min(r, g, bl) < 235: painted += 1
        if max(r, g, bl) - min(r, g, bl) > 40: colourful += 1
    prev = line
share, colour_share = painted / (w * h), colourful / (w * h)
print(f"screenshot {sys.argv[1]}: {w}x{h}, {share:.3f} painted, {colour_share:.4f} in colour")
if share < 0.02 or colour_share < 0.001:
    print("FAIL: the screenshot is blank")
    sys.exit(1)
PY
# A mission's report: its plans and events on the same viewer, no error.
"$bin" mission --seed 1 --report "$dir/mission" >/dev/null 2>&1
"$browser" "${flags[@]}" --virtual-time-budget=3000 --dump-dom "file://$dir/mission/report.html#tw-selftest" \
  > "$dir/mission.html" 2> "$dir/mission.log"
root=$(check_root "$dir/mission.html")
echo "mission report root: $root"
if [[ "$root" != *'data-ready="true"'* || "$root" == *'data-errors'* ]]; then
  echo "FAIL: the mission report's viewer did not start cleanly"
  fail=1
fi
[[ $fail == 0 ]] || exit 1
echo "PASS: started without errors, painted, a slider step changed the tube, played $frames frames; screenshot $dir/demo-report.png"
