#!/usr/bin/env bash
# CI from nothing (issue 13): does the README's quick start work on a newcomer's
# Debian 12? Makes a fresh Debian 12 root (debootstrap --variant=minbase bookworm,
# from Debian's registry), puts a clean clone of this repository's HEAD in it at
# /work/tubewatch with a read-only copy of ../shared beside it at /work/shared,
# chroots in as root with CI=true and runs there, in this order:
#   demo      bash scripts/demo.sh              the README's quick start, command 1
#   test      bash scripts/test.sh              the README's quick start, command 2
#   anchors   tubewatch_bench got every comparison (Boost.Interval, MPFI, OMPL):
#             a missing one means setup-debian.sh misses something it links
#   ros       bash scripts/test-ros.sh          ROS 1 from Debian, the `ros` tests
#   sanitize  bash scripts/test.sh --sanitize   the tests under ASan + UBSan
#   fuzz      bash scripts/fuzz.sh --ros        every parser's libFuzzer target for 60 s
#             (ASan + UBSan, 2 at a time); a crash, leak, timeout or OOM fails CI
# then prints the wall and CPU time of each phase (debootstrap included) and the
# total (CPU near twice the wall in a build phase: the 2 cores were ours).
#
# What the build and the tests need must come from the project's own scripts
# (scripts/setup-debian.sh): nothing is installed in the root from here. The root
# only gets what a Debian installer writes and debootstrap does not (the
# bookworm-updates and bookworm-security sources, /etc/hosts if absent), the
# machine's local CA certificates (its network's, like resolv.conf) and a
# policy-rc.d that keeps packages from starting services in the chroot.
# Only committed work is tested (the clone is of HEAD); this tree's build/ and
# build-asan/ are neither used nor touched.
#
# Needs root (debootstrap, mount, chroot); installs debootstrap and git on the host
# when missing. The mounts (/proc, /sys read-only, /dev and /dev/pts bound, a
# tmpfs on /dev/shm, /etc/resolv.conf bound read-only) are made in a private mount
# namespace (unshare) when the kernel allows it, so that no one else sees them and
# they vanish even if this script is killed. On every exit path (EXIT, INT, TERM,
# HUP) the processes left inside the root are ended by their ids, everything
# mounted under the root is unmounted (lazily as a last resort) and the root is
# removed, unless TUBEWATCH_KEEP_ROOT=1.
#   bash scripts/ci-fresh-root.sh
#   TUBEWATCH_KEEP_ROOT=1 bash scripts/ci-fresh-root.sh     keep the root (path printed)
#   TUBEWATCH_ROOT_BASE=/tmp bash scripts/ci-fresh-root.sh  where to make it (default /var/tmp)
# Needs 8 GiB free there (the root grows to a few GiB). A root left by a run that
# was killed (its owning process gone) is removed at the start of the next run.
set -euo pipefail

if [[ $(id -u) -ne 0 ]]; then
  echo "ci-fresh-root: must run as root (debootstrap, mount, chroot)" >&2
  exit 2
fi
self=$(readlink -f "$0")
# A private mount namespace: our mounts are ours only, and die with us.
if [[ -z "${TUBEWATCH_CI_NS:-}" ]]; then
  if unshare --mount --propagation private true 2>/dev/null; then
    export TUBEWATCH_CI_NS=private
    exec unshare --mount --propagation private bash "$self" "$@"
  fi
  export TUBEWATCH_CI_NS=shared
  echo "ci-fresh-root: no private mount namespace (unshare refused): mounting in this one" >&2
fi

proj=$(cd "$(dirname "$self")/.." && pwd)
shared="$(dirname "$proj")/shared"
base=${TUBEWATCH_ROOT_BASE:-/var/tmp}
mirror=http://deb.debian.org/debian
need_gib=8

t_start=$(date +%s)
phase_names=()
phase_secs=()
phase_cpu=()
times_file=$(mktemp)
current=""     # the phase running now
current_t0=0
child=""       # the background process being waited for
top=""         # the run's directory: $top/root is the chroot, $top/owner our pid
root=""
keep=${TUBEWATCH_KEEP_ROOT:-0}

log() { echo "ci-fresh-root: $*"; }
mmss() { printf '%dm%02ds' $(( $1 / 60 )) $(( $1 % 60 )); }
# cpu_now: sets cpu to the CPU seconds (user + system) of the processes this shell
# has waited for so far, descendants included. `times` must run in this shell (a
# command substitution would report its own subshell's): into a file.
cpu=0
cpu_now() {
  times >"$times_file"
  cpu=$(awk 'NR == 2 { n = 0; for (i = 1; i <= 2; i++) { split($i, a, /[ms]/); n += a[1] * 60 + a[2] } printf "%d", n }' "$times_file")
}

# Mount points at or under $1 in this namespace, deepest first.
mounts_under() {
  awk -v r="$1" '$5 == r || index($5, r "/") == 1 { print $5 }' /proc/self/mountinfo | sort -r
}
# Processes whose root directory is $1 or under it (started in the chroot).
procs_in() {
  local p r
  for p in /proc/[0-9]*; do
    r=$(readlink "$p/root" 2>/dev/null) || continue
    if [[ "$r" == "$1" || "$r" == "$1"/* ]]; then echo "${p#/proc/}"; fi
  done
}

# Runs "$@" in the background and waits for it, so that a signal is handled at
# once (bash defers traps until a foreground command ends).
run_bg() {
  local rc=0
  "$@" &
  child=$!
  wait "$child" || rc=$?
  child=""
  return "$rc"
}

summary() {
  local rc=$1 i now
  now=$(date +%s)
  log "time per phase (wall; CPU = user + system of everything the phase ran)"
  for i in "${!phase_names[@]}"; do
    printf '  %-12s %5d s  %8s   CPU %5d s\n' "${phase_names[$i]}" "${phase_secs[$i]}" \
      "$(mmss "${phase_secs[$i]}")" "${phase_cpu[$i]}"
  done
  if [[ -n "$current" ]]; then
    printf '  %-12s %5d s  %8s   (did not finish)\n' "$current" $(( now - current_t0 )) "$(mmss $(( now - current_t0 )))"
  fi
  cpu_now
  printf '  %-12s %5d s  %8s   CPU %5d s\n' total $(( now - t_start )) "$(mmss $(( now - t_start )))" "$cpu"
  if [[ $rc -eq 0 ]]; then
    log "PASS"
  else
    log "FAIL${current:+ in phase $current} (exit $rc)"
  fi
}

cleanup() {
  local rc=$? pids m left try
  trap - EXIT INT TERM HUP
  set +e
  if [[ -n "$child" ]]; then kill "$child" 2>/dev/null; fi
  if [[ -n "$top" && -d "$top" ]]; then
    pids=$(procs_in "$top/root" | tr '\n' ' ')
    if [[ -n "${pids// /}" ]]; then
      log "ending the processes left in the root: $pids"
      kill -TERM $pids 2>/dev/null   # word splitting: one id per word
      for _ in 1 2 3 4 5 6 7 8 9 10; do
        [[ -z "$(procs_in "$top/root")" ]] && break
        sleep 0.5
      done
      pids=$(procs_in "$top/root" | tr '\n' ' ')
      if [[ -n "${pids// /}" ]]; then kill -KILL $pids 2>/dev/null; sleep 1; fi
    fi
    for try in 1 2 3; do
      left=$(mounts_under "$top")
      [[ -z "$left" ]] && break
      for m in $left; do
        if [[ $try -lt 3 ]]; then umount "$m" 2>/dev/null; else umount -l "$m"; fi
      done
    done
    left=$(mounts_under "$top")
    if [[ -n "$left" ]]; then
      log "still mounted, root NOT removed: ${left//$'\n'/ }"
      [[ $rc -eq 0 ]] && rc=1
    elif [[ "$keep" == 1 ]]; then
      rm -f "$top/owner"
      log "root kept (TUBEWATCH_KEEP_ROOT=1): $top/root (remove with: rm -rf --one-file-system $top)"
    else
      rm -rf --one-file-system "$top"
    fi
  fi
  summary "$rc"
  rm -f "$times_file"
  exit "$rc"
}
trap cleanup EXIT
trap 'log "interrupted (SIGINT)"; exit 130' INT
trap 'log "terminated (SIGTERM)"; exit 143' TERM
trap 'log "hung up (SIGHUP)"; exit 129' HUP

# phase NAME CMD...: runs CMD, records its time; a failure ends the run (set -e).
phase() {
  local cpu0
  current=$1
  current_t0=$(date +%s)
  cpu_now
  cpu0=$cpu
  shift
  log "=== phase $current: $*"
  "$@"
  phase_names+=("$current")
  phase_secs+=($(( $(date +%s) - current_t0 )))
  cpu_now
  phase_cpu+=($(( cpu - cpu0 )))
  log "=== phase $current done in $(mmss "${phase_secs[-1]}") (CPU ${phase_cpu[-1]} s)"
  current=""
}

# ---------------------------------------------------------------------------
host_tools() {
  local need=()
  command -v debootstrap >/dev/null || need+=(debootstrap)
  command -v git >/dev/null || need+=(git)
  if [[ ${#need[@]} -gt 0 ]]; then
    log "installing on the host: ${need[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
  fi
}

# Roots of earlier runs that were killed: owner gone, nothing mounted, nothing running.
remove_stale_roots() {
  local d o
  for d in "$base"/tubewatch-ci.*; do
    [[ -f "$d/owner" ]] || continue
    o=$(cat "$d/owner" 2>/dev/null || true)
    if [[ -n "$o" ]] && kill -0 "$o" 2>/dev/null; then continue; fi
    if [[ -n "$(mounts_under "$d")" || -n "$(procs_in "$d/root")" ]]; then
      log "stale root $d still mounted or in use: left alone"
      continue
    fi
    log "removing the stale root of a killed run: $d"
    rm -rf --one-file-system "$d"
  done
}

make_dir() {
  local avail_kib
  mkdir -p "$base"
  remove_stale_roots
  avail_kib=$(df -Pk "$base" | awk 'NR == 2 { print $4 }')
  if (( avail_kib < need_gib * 1024 * 1024 )); then
    log "only $(( avail_kib / 1024 / 1024 )) GiB free in $base, need $need_gib (TUBEWATCH_ROOT_BASE=dir to use another place)" >&2
    return 1
  fi
  top=$(mktemp -d "$base/tubewatch-ci.XXXXXX")
  echo $$ >"$top/owner"
  root="$top/root"
  mkdir "$root"
  log "root: $root ($(( avail_kib / 1024 / 1024 )) GiB free in $base)"
}

make_root() {
  if ! run_bg debootstrap --variant=minbase bookworm "$root" "$mirror" >"$top/debootstrap.log" 2>&1; then
    tail -n 40 "$top/debootstrap.log" >&2
    return 1
  fi
  tail -n 1 "$top/debootstrap.log"
}

prepare_root() {
  local head
  # What a Debian installer writes and debootstrap does not.
  cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
EOF
  if [[ ! -s "$root/etc/hosts" ]]; then
    printf '127.0.0.1\tlocalhost\n::1\t\tlocalhost ip6-localhost ip6-loopback\n' >"$root/etc/hosts"
  fi
  # The machine's own trust anchors (an administrator's or a TLS-inspecting egress
  # proxy's CA in /usr/local/share/ca-certificates), as its resolv.conf: part of
  # the network a newcomer's machine sits on, not of the project. ca-certificates
  # (installed by setup-debian.sh with npm) adds them to the root's store; without
  # them npm cannot reach the registry here (SELF_SIGNED_CERT_IN_CHAIN).
  if compgen -G "/usr/local/share/ca-certificates/*.crt" >/dev/null; then
    mkdir -p "$root/usr/local/share/ca-certificates"
    cp /usr/local/share/ca-certificates/*.crt "$root/usr/local/share/ca-certificates/"
  fi
  # No package starts a service in the chroot (it would hold the mounts).
  printf '#!/bin/sh\n# ci-fresh-root: no services in this chroot\nexit 101\n' >"$root/usr/sbin/policy-rc.d"
  chmod 755 "$root/usr/sbin/policy-rc.d"

  # A clean clone of HEAD and a read-only copy of ../shared beside it.
  head=$(git -C "$proj" rev-parse HEAD)
  log "cloning $proj at $head"
  mkdir -p "$root/work"
  run_bg git clone -q --no-hardlinks "$proj" "$root/work/tubewatch"
  git -C "$root/work/tubewatch" checkout -q --detach "$head"
  if [[ ! -d "$shared" ]]; then
    log "no $shared beside the project: the tests that need it would fail under CI=true" >&2
    return 1
  fi
  cp -a "$shared" "$root/work/shared"
  chmod -R a-w "$root/work/shared"

  mount -t proc proc "$root/proc"
  mount -t sysfs -o ro,nosuid,nodev,noexec sysfs "$root/sys"
  mount --bind /dev "$root/dev"
  mount --bind /dev/pts "$root/dev/pts"
  mount -t tmpfs -o nosuid,nodev,mode=1777 tmpfs "$root/dev/shm"
  if [[ -L "$root/etc/resolv.conf" || ! -f "$root/etc/resolv.conf" ]]; then
    rm -f "$root/etc/resolv.conf"
    : >"$root/etc/resolv.conf"
  fi
  mount --bind -o ro /etc/resolv.conf "$root/etc/resolv.conf"
}

# in_root "COMMAND": runs COMMAND in the project's clone inside the root, as root,
# with a login's environment only (nothing of this shell's), CI=true.
root_env=(HOME=/root USER=root LOGNAME=root SHELL=/bin/bash CI=true
          PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin)
for v in TERM ASAN_OPTIONS UBSAN_OPTIONS; do
  if [[ -n "${!v:-}" ]]; then root_env+=("$v=${!v}"); fi
done
in_root() {
  run_bg chroot "$root" /usr/bin/env -i "${root_env[@]}" /bin/bash -c "cd /work/tubewatch && $1" </dev/null
}

# The README's test command built tubewatch_bench with every comparison: an anchor
# left out (bench/CMakeLists.txt says so and goes on) would mean that
# scripts/setup-debian.sh misses something it links (issue 13: OMPL's Boost).
anchors_check='f=build/bench/CMakeFiles/tubewatch_bench.dir/flags.make; m=();
for d in TUBEWATCH_BENCH_HAVE_BOOST TUBEWATCH_BENCH_HAVE_MPFI TUBEWATCH_HAVE_OMPL; do
  grep -q -- "-D$d=1" "$f" || m+=("$d");
done;
if [[ ${#m[@]} -gt 0 ]]; then
  echo "tubewatch_bench was built without ${m[*]}: scripts/setup-debian.sh misses what it links" >&2; exit 1;
fi;
echo "tubewatch_bench has every comparison (Boost.Interval, MPFI, OMPL)"'
check_anchors() { in_root "$anchors_check"; }

# ---------------------------------------------------------------------------
log "project $proj, HEAD $(git -C "$proj" rev-parse --short HEAD 2>/dev/null || echo '?'), mount namespace: $TUBEWATCH_CI_NS"
phase host-tools  host_tools
phase mkdir       make_dir
phase debootstrap make_root
phase prepare     prepare_root
phase demo        in_root "bash scripts/demo.sh"
phase test        in_root "bash scripts/test.sh"
phase anchors     check_anchors
phase ros         in_root "bash scripts/test-ros.sh"
phase sanitize    in_root "bash scripts/test.sh --sanitize"
phase fuzz        in_root "bash scripts/fuzz.sh --ros --build-jobs 2"
