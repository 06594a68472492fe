#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang, -fsanitize=fuzzer,address,undefined)
# in build-fuzz/ and runs each, a few at a time; exits non-zero when any target finds
# a crash, a sanitizer report, a leak, a timeout (> 1 s for one input) or an
# out-of-memory (> 1 GiB), and prints per target the executions it made.
#   bash scripts/fuzz.sh                    60 s per target, 2 targets at a time (3 in a
#                                           last round that would hold only one)
#   bash scripts/fuzz.sh --seconds 300      300 s per target
#   bash scripts/fuzz.sh --runs 10000000    10^7 executions per target (the long job;
#                                           with --seconds too, whichever comes first)
# Other options:
#   --jobs N         targets run at the same time (default 2: the 2-core CI machine)
#   --targets a,b    only these (names without fuzz_: scene,model,mission,flight_log,
#                    path_csv,tello_state,ulog,certificate, and rosbag)
#   --ros            also the rosbag reader (fuzz_rosbag; builds with TUBEWATCH_ROS)
#   --max-len N      largest input in bytes (default 4096; 16384 for rosbag, whose
#                    bag header record alone is 4096 bytes)
#   --build-dir DIR  default build-fuzz
#   --build-jobs N   parallel compile jobs (default 1)
#   --no-build       use the targets already built (the ctest entries do)
# Seeds: the files of examples/ and ../shared/data (read in place, never copied into
# the tree) plus a few derived in the build dir at run time (the tubewatch CSV form of
# the authors' flight, path CSVs from their way points, Tello state datagrams). Each
# target keeps the inputs it finds in DIR/fuzz/corpus/<target>/ (reused by the next
# run); findings go to DIR/fuzz/artifacts/<target>/, logs to DIR/fuzz/logs/.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=""
runs=""
jobs=2
max_len=""
ros=0
build_dir=build-fuzz
build_jobs=1
build=1
# The order they run in: the three with the smallest, fastest inputs last (see the
# runs below).
all_targets=(scene model mission ulog certificate flight_log path_csv tello_state)
targets=("${all_targets[@]}")
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --targets) IFS=, read -r -a targets <<<"$2"; shift 2 ;;
    --max-len) max_len="$2"; shift 2 ;;
    --ros) ros=1; shift ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --build-jobs) build_jobs="$2"; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [[ -z "$seconds" && -z "$runs" ]]; then seconds=60; fi
if [[ $ros -eq 1 && " ${targets[*]} " != *" rosbag "* ]]; then
  # Before the three light ones, so that they still end the list.
  ordered=()
  for t in "${targets[@]}"; do
    if [[ "$t" == flight_log ]]; then ordered+=(rosbag); fi
    ordered+=("$t")
  done
  [[ " ${ordered[*]} " == *" rosbag "* ]] || ordered+=(rosbag)
  targets=("${ordered[@]}")
fi
for t in "${targets[@]}"; do
  if [[ "$t" == rosbag ]]; then ros=1; continue; fi
  if [[ ! " ${all_targets[*]} " == *" $t "* ]]; then
    echo "fuzz.sh: unknown target '$t' (expected one of: ${all_targets[*]} rosbag)" >&2
    exit 2
  fi
done

shared=../shared/data
out="$build_dir/fuzz"

# --- build -------------------------------------------------------------------
if [[ $build -eq 1 ]]; then
  ros_opts=(-DTUBEWATCH_ROS=OFF)
  if [[ $ros -eq 1 ]]; then
    bash scripts/setup-debian.sh --fuzz --ros
    ros_opts=(-DTUBEWATCH_ROS=ON -DPython3_EXECUTABLE=/usr/bin/python3)  # as scripts/test-ros.sh
  else
    bash scripts/setup-debian.sh --fuzz
  fi
  mkdir -p "$build_dir"
  # -O1 and line tables: libFuzzer's usual trade-off (fast enough, stack traces
  # with files and lines; full -g only adds variables, and compile time in CI);
  # no -DNDEBUG, so an assert() reached by an input is a finding too.
  CC=clang CXX=clang++ cmake -S . -B "$build_dir" -DTUBEWATCH_FUZZ=ON \
    -DTUBEWATCH_BUILD_TESTS=OFF -DTUBEWATCH_BUILD_BENCH=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" "${ros_opts[@]}" \
    >"$build_dir/fuzz-configure.log" 2>&1 || { cat "$build_dir/fuzz-configure.log" >&2; exit 1; }
  build_targets=()
  for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
  echo "fuzz: building ${build_targets[*]} in $build_dir (log: $build_dir/fuzz-build.log)" >&2
  cmake --build "$build_dir" -j"$build_jobs" --target "${build_targets[@]}" \
    >"$build_dir/fuzz-build.log" 2>&1 || { tail -n 60 "$build_dir/fuzz-build.log" >&2; exit 1; }
fi

# --- seed corpora (derived seeds are rebuilt at every run) ----------------------
mkdir -p "$out/seeds" "$out/logs"
seed_dirs() {  # the read-only seed folders of target $1, one a line
  local s="$out/seeds/$1"
  rm -rf "$s"  # this target's only: another run (ctest -j) may be reading its own
  mkdir -p "$s"
  case "$1" in
    scene)
      echo examples/scenes; echo examples/missions
      if [[ -f ros/tests/live_scene.yaml ]]; then cp ros/tests/live_scene.yaml "$s/"; fi
      ;;
    model) echo examples/models ;;
    mission) echo examples/missions ;;
    flight_log)
      if [[ -d "$shared/tello-u2is" ]]; then
        echo "$shared/tello-u2is"
        local f
        for f in command data1; do
          [[ -f "$shared/tello-u2is/$f.txt" ]] || continue
          head -n 12 "$shared/tello-u2is/$f.txt" >"$s/$f-head.txt"
          # The same rows in tubewatch's own CSV (header, canonical column order),
          # without and with the truth columns, and with CRLF line ends.
          awk -F, 'BEGIN { print "t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index" }
                   { print $11","$4","$5","$6","$1","$2","$3","$7","$8","$9","$10 }' \
            "$s/$f-head.txt" >"$s/$f-tubewatch.csv"
          awk -F, 'BEGIN { print "t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index,true_x,true_y,true_z" }
                   { print $11","$4","$5","$6","$1","$2","$3","$7","$8","$9","$10","$4","$5","$6 }' \
            "$s/$f-head.txt" >"$s/$f-truth.csv"
          sed 's/$/\r/' "$s/$f-tubewatch.csv" >"$s/$f-crlf.csv"
        done
      fi
      ;;
    path_csv)
      if [[ -d "$shared/tello-u2is" ]]; then
        echo "$shared/tello-u2is"
        local f
        for f in trajectory start_destination obstacles; do
          [[ -f "$shared/tello-u2is/$f.txt" ]] || continue
          { echo "x,y,z"; cat "$shared/tello-u2is/$f.txt"; } >"$s/$f.csv"
        done
      fi
      ;;
    tello_state)
      # The datagram of the Tello SDK 2.0 guide's format (tello/tello_state.hpp),
      # with its missing colon after vgy, and variants.
      printf 'mid:-1;x:-100;y:-100;z:-100;mpry:0,0,0;pitch:0;roll:0;yaw:0;vgx:0;vgy0;vgz:0;templ:60;temph:63;tof:10;h:0;bat:87;baro:12.34;time:0;agx:-3.00;agy:1.00;agz:-999.00;\r\n' >"$s/sdk20.txt"
      printf 'pitch:1;roll:-2;yaw:45; vgx:3;vgy:-4;vgz:0;templ:70;temph:72;tof:87;h:80;bat:55;baro:101.5;time:12;agx:10.00;agy:-5.00;agz:-1001.00;\r\n' >"$s/no-pad.txt"
      printf 'h:80;bat:55;' >"$s/short.txt"
      ;;
    ulog)
      # Small valid ULog files cut from PX4's sample logs, and their first 8 KB.
      if [[ -d "$shared/px4-ulog" ]]; then
        /usr/bin/python3 fuzz/make_ulog_seeds.py "$s" "$shared"/px4-ulog/*.ulg >&2 ||
          echo "fuzz: could not write the ULog seeds; fuzzing ulog from nothing" >&2
      fi
      ;;
    certificate)
      # A short certificate as plan --certify writes it (three periods of its
      # tube), and the same for a start taken over in flight (sent_before).
      local head='{"format": "tubewatch-certificate-1", "certified": true, "model": "narrow", "scene": "u2is",
 "path": [[-0.8, 0.8, 1.0], [-0.2, 0.6, 1.1], [-0.917, -0.92, 1.0]],
 "start_box": [[-0.802, -0.798], [0.798, 0.802], [0.998, 1.002]],
 "start_velocity": [[-0.05, 0.05], [-0.05, 0.05], [-0.05, 0.05]],
 "sensor_box_m": 0.002, "start_time_s": 0.0, "max_flight_s": 60.0, "max_branches": 64,
 "closed_loop_set": "zonotope",'
      local tail='
 "pi": {"kp": 1.8, "ki": 0.0, "saturation": 0.8, "rate_hz": 95.0, "reach_margin": 0.2,
        "final_margin": 0.18, "intermediate_spacing": 0.25},
 "flight_time_s": 13.66, "clearance_m": 0.176, "max_branches_seen": 3,
 "steps": [{"t": [0.0, 0.0105], "box": [[-0.803, -0.797], [0.797, 0.803], [0.997, 1.003]], "branches": 1},
           {"t": [0.0105, 0.021], "box": [[-0.804, -0.796], [0.796, 0.804], [0.996, 1.004]], "branches": 1},
           {"t": [0.021, 0.0315], "box": [[-0.805, -0.795], [0.795, 0.805], [0.995, 1.005]], "branches": 2}]}'
      printf '%s%s\n' "$head" "$tail" >"$s/hover.json"
      printf '%s\n "sent_before": [{"t": -0.3, "u": [[0.1, 0.1], [0.0, 0.0], [0.0, 0.0]]}, {"t": 0.0, "u": [[0.2, 0.21], [-0.01, 0.0], [0.0, 0.0]]}],%s\n' \
        "$head" "$tail" >"$s/in-flight.json"
      printf '{"format": "tubewatch-certificate-1", "certified": false, "reason": "collision possible"}\n' >"$s/refused.json"
      ;;
    rosbag)
      # Small bags of the authors' first rows, written by rosbag's Python API.
      if [[ -f "$shared/tello-u2is/command.txt" ]]; then
        /usr/bin/python3 fuzz/make_rosbag_seeds.py "$shared/tello-u2is/command.txt" "$s" >&2 ||
          echo "fuzz: could not write the rosbag seeds; fuzzing rosbag from nothing" >&2
      fi
      ;;
  esac
  echo "$s"
}

# --- runs ------------------------------------------------------------------
# ASan's defaults keep 256 MiB of freed memory in quarantine and a 30-frame stack
# per allocation: yaml-cpp allocates a node per scalar, so most of a YAML target's
# time went to page faults and stack unwinding (2x fewer executions) and its RSS
# to ~500 MiB within a minute, half the 1 GiB limit. 64 MiB still holds far more
# than one input ever frees (use-after-free stays detected); 12 frames still reach
# the parser from yaml-cpp. Options already in ASAN_OPTIONS come after, and win.
export ASAN_OPTIONS="quarantine_size_mb=64:malloc_context_size=12${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
limits=(-print_final_stats=1)
[[ -n "$runs" ]] && limits+=("-runs=$runs")
[[ -n "$seconds" ]] && limits+=("-max_total_time=$seconds")

run_one() {  # target; writes logs/<t>.log and logs/<t>.rc
  local t="$1" bin="$out/fuzz_$1"
  local corpus="$out/corpus/$t" art="$out/artifacts/$t"
  mkdir -p "$corpus" "$art"
  local dirs=()
  mapfile -t dirs < <(seed_dirs "$t")
  local rc=0
  # The first folder is the writable corpus; the seed folders after it are only read.
  local len="$max_len"
  if [[ -z "$len" && ( "$t" == rosbag || "$t" == ulog ) ]]; then len=16384; elif [[ -z "$len" ]]; then len=4096; fi
  # rosbag reads files only, so fuzz_rosbag writes each input to a file and opens it
  # as a bag: on a tmpfs (/dev/shm) when there is one. (Its leak check, once off
  # because rosbag's plugin unload set it off at nearly every input, is back on:
  # the target now keeps the plugin loaded, fuzz/fuzz_rosbag.cpp says how.)
  local tmp="${TMPDIR:-/tmp}"
  if [[ "$t" == rosbag && -d /dev/shm && -w /dev/shm ]]; then tmp=/dev/shm; fi
  TMPDIR="$tmp" "$bin" -max_len="$len" -rss_limit_mb=1024 -timeout=1 "${limits[@]}" \
    -dict="fuzz/$t.dict" -artifact_prefix="$art/" "$corpus" "${dirs[@]}" \
    >"$out/logs/$t.log" 2>&1 || rc=$?
  echo "$rc" >"$out/logs/$t.rc"
}

for t in "${targets[@]}"; do
  if [[ ! -x "$out/fuzz_$t" ]]; then
    echo "fuzz: $out/fuzz_$t is not built (run without --no-build)" >&2
    exit 1
  fi
  rm -f "$out/logs/$t.rc" "$out/logs/$t.log"
done
together=""
if [[ -z "$runs" && ${#targets[@]} -gt $jobs && $((${#targets[@]} % jobs)) -eq 1 ]]; then
  together=" (the last $((jobs + 1)) together)"
fi
echo "fuzz: ${targets[*]}: ${runs:+$runs runs}${runs:+${seconds:+ or }}${seconds:+$seconds s} each, $jobs at a time$together" >&2
start=$(date +%s)
running=0
n=${#targets[@]}
idx=0
for t in "${targets[@]}"; do
  # Timed runs (CI): when one target would be left alone for a last round (9 targets,
  # 2 at a time), it joins the round before, so 3 run at once for that round: each
  # still runs its full time, the phase is one round (60 s) shorter. They are the
  # lightest targets (the list's order): inputs of a few bytes to a few KB that run
  # in microseconds, far from the 1 s limit with 2/3 of a core each. (More at once
  # did starve: a 22 ms certificate input hit the 1 s limit with five jobs on two
  # cores.) The long job (--runs) keeps `jobs` at a time.
  joins=0
  if [[ -z "$runs" && $idx -eq $((n - 1)) && $n -gt $jobs && $((n % jobs)) -eq 1 ]]; then joins=1; fi
  if [[ $running -ge $jobs && $joins -eq 0 ]]; then
    wait -n || true
    running=$((running - 1))
  fi
  run_one "$t" &
  running=$((running + 1))
  idx=$((idx + 1))
done
wait || true

# --- summary -----------------------------------------------------------------
final_stat() {  # the stat $2 of libFuzzer's final stats in log $1
  sed -n "s/^stat::$2: *//p" "$1" | tail -n 1
}
failed=0
printf '%-12s %-9s %12s %10s %8s %7s  %s\n' target result executions "exec/s" "rss MiB" corpus finding
for t in "${targets[@]}"; do
  log="$out/logs/$t.log"
  rc=$(cat "$out/logs/$t.rc" 2>/dev/null || echo "?")
  result=ok
  finding=""
  if [[ "$rc" != 0 ]]; then
    failed=1
    if grep -q "ERROR: libFuzzer: timeout" "$log"; then result=timeout
    elif grep -q "ERROR: libFuzzer: out-of-memory" "$log"; then result=oom
    elif grep -q "ERROR: LeakSanitizer" "$log"; then result=leak
    elif grep -q "runtime error:" "$log"; then result=ubsan
    elif grep -q "ERROR: AddressSanitizer" "$log"; then result=asan
    else result="crash"
    fi
    finding=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
    [[ -n "$finding" ]] || finding="rc $rc, see $log"
  fi
  corpus_n=$(find "$out/corpus/$t" -type f | wc -l)
  printf '%-12s %-9s %12s %10s %8s %7s  %s\n' "$t" "$result" \
    "$(final_stat "$log" number_of_executed_units)" "$(final_stat "$log" average_exec_per_sec)" \
    "$(final_stat "$log" peak_rss_mb)" "$corpus_n" "$finding"
done
echo "fuzz: done in $(( $(date +%s) - start )) s; logs in $out/logs/" >&2
if [[ $failed -ne 0 ]]; then
  echo "fuzz: FAILED: a target found a crash, a sanitizer report, a leak, a timeout or an OOM (reproduce: $out/fuzz_<target> <finding>)" >&2
  exit 1
fi
