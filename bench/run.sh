#!/usr/bin/env bash
# cubepack benchmark: a bed of N cubes (27-sphere clumps) in a 10L x 10L box, floor vibrated along z at
# 50 Hz with Gamma = 2; timed with cubepack (1 and 2 threads) and LIGGGHTS 3.8.0 (1 and 2 MPI ranks).
# See bench/README.md.
#
# usage: bash bench/run.sh [--quick] [--n N] [--settle-only]
#   --quick        N = 500 only, 2000 steps (smoke test)
#   --n N          only this bed size, 500 or 2000 (default: both, and cubepack's rows of the 64-sphere
#                  cube at N = 2000 and of N = 20 000)
#   --settle-only  only build the LIGGGHTS beds (cached in $W/liggghts), time nothing
# env:   W             work folder (default /tmp/cubepack-bench): beds, logs, results.csv
#        CUBEPACK_BENCH use this driver binary instead of building build/bench/vibration_bench
#        CUBEPACK_BEFORE a second driver binary (e.g. of an older commit) timed on every cubepack row too, as
#                      code=before, and compared in the ratios
#        LIGGGHTS_TIMEOUT  limit per timed LIGGGHTS run in seconds (default 3600; settling: 4 times that)
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
HERE=$REPO/bench/liggghts
W=${W:-/tmp/cubepack-bench}
TMO=${LIGGGHTS_TIMEOUT:-3600}
MPIRUN=(mpirun --allow-run-as-root --oversubscribe -np)

QUICK=0; SETTLE_ONLY=0; ONLY_N=""
while [ $# -gt 0 ]; do
  case $1 in
    --quick) QUICK=1 ;;
    --settle-only) SETTLE_ONLY=1 ;;
    --n) [ $# -ge 2 ] && { [ "$2" = 500 ] || [ "$2" = 2000 ]; } ||
           { echo "run.sh: --n takes 500 or 2000" >&2; exit 2; }
         ONLY_N=$2; shift ;;
    -h|--help) sed -n '2,12p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done

if [ $QUICK = 1 ]; then NS=(500); else NS=(500 2000); fi
[ -n "$ONLY_N" ] && NS=("$ONLY_N")
steps_for() { if [ $QUICK = 1 ]; then echo 2000; elif [ "$1" = 500 ]; then echo 10000; else echo 4000; fi; }
# LIGGGHTS phase A: top of the pour region (m) and settle steps per N.
pour_top_for()     { if [ "$1" = 500 ]; then echo 0.4; else echo 1.45; fi; }
settle_steps_for() { if [ "$1" = 500 ]; then echo 40000; else echo 80000; fi; }

die() { echo "run.sh: error: $*" >&2; exit 1; }
say() { echo "== $*"; }

mkdir -p "$W/liggghts"
RESULTS=$W/results.txt      # RESULT lines of this run
: > "$RESULTS"

# ---------------------------------------------------------------- 1. tools and build
install_liggghts() {
  if command -v liggghts > /dev/null && command -v mpirun > /dev/null; then return; fi
  say "installing LIGGGHTS and Open MPI (Debian packages)"
  local sudo=""; [ "$(id -u)" = 0 ] || sudo=sudo
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends liggghts openmpi-bin
  command -v liggghts > /dev/null || die "liggghts still missing after apt-get install"
  command -v mpirun > /dev/null || die "mpirun still missing after apt-get install"
}

CPB=${CUBEPACK_BENCH:-}
BEFORE=${CUBEPACK_BEFORE:-}
build_cubepack() {
  if [ -n "$CPB" ]; then
    [ -x "$CPB" ] || die "CUBEPACK_BENCH=$CPB is not an executable"
    say "cubepack driver: $CPB (not built)"; return
  fi
  say "building cubepack's bench driver (log: $W/build.log)"
  if ! { cmake -S "$REPO" -B "$REPO/build" -DCMAKE_BUILD_TYPE=Release &&
         cmake --build "$REPO/build" -j2 --target vibration_bench; } > "$W/build.log" 2>&1; then
    tail -n 30 "$W/build.log" >&2
    die "building vibration_bench failed (full log: $W/build.log)"
  fi
  CPB=$REPO/build/bench/vibration_bench
  [ -x "$CPB" ] || die "build succeeded but $CPB is missing"
}

# ---------------------------------------------------------------- LIGGGHTS geometry and beds
GEO=$W/liggghts/geometry
write_geometry() {   # cube template (27 spheres, d = L/3, 3x3x3 lattice) and the floor mesh
  mkdir -p "$GEO"
  awk 'BEGIN { L = 0.01; r = L / 6
               for (i = -1; i <= 1; i++) for (j = -1; j <= 1; j++) for (k = -1; k <= 1; k++)
                 printf "%.10f %.10f %.10f %.10f\n", i * L / 3, j * L / 3, k * L / 3, r }' > "$GEO/cube27.txt"
  awk 'BEGIN { h = 0.05
               print "solid floor"
               tri(-h, -h, h, -h, h, h); tri(-h, -h, h, h, -h, h)
               print "endsolid floor" }
       function tri(x1, y1, x2, y2, x3, y3) {
               print "  facet normal 0 0 1"; print "    outer loop"
               printf "      vertex %g %g 0\n      vertex %g %g 0\n      vertex %g %g 0\n", x1, y1, x2, y2, x3, y3
               print "    endloop"; print "  endfacet" }' > "$GEO/floor.stl"
}

# A bed is named by a hash of everything it depends on, so editing the scripts re-settles.
bed_for() {
  local n=$1 key
  key=$( { cat "$HERE/model.lig" "$HERE/settle.lig" "$GEO/cube27.txt" "$GEO/floor.stl"
           echo "$n $(pour_top_for "$n") $(settle_steps_for "$n")"; } | sha1sum | cut -c1-10)
  echo "$W/liggghts/bed-n$n-$key.restart"
}

lig() {   # lig TIMEOUT NP LOGBASE liggghts-args...   (screen output to LOGBASE.screen, log to LOGBASE.log)
  local tmo=$1 np=$2 base=$3; shift 3
  local rc=0
  ( cd "$W/liggghts" &&
    timeout "$tmo" "${MPIRUN[@]}" "$np" liggghts -nocite -log "$base.log" -screen "$base.screen" "$@" ) \
      > "$base.out" 2>&1 || rc=$?
  if [ $rc != 0 ]; then
    tail -n 20 "$base.screen" "$base.out" >&2 2>/dev/null || true
    [ $rc = 124 ] && die "LIGGGHTS timed out after ${tmo}s: $* (see $base.log)"
    die "LIGGGHTS failed (exit $rc): $* (see $base.log)"
  fi
  if grep -q '^ERROR' "$base.log" "$base.screen" 2>/dev/null; then
    grep -h '^ERROR' "$base.screen" >&2 || true
    die "LIGGGHTS reported an error (see $base.log)"
  fi
}

settle_liggghts() {
  local n=$1 bed; bed=$(bed_for "$n")
  if [ -s "$bed" ]; then say "LIGGGHTS N=$n: cached settled bed $bed"; return; fi
  local t0=$SECONDS est="~1 min"; [ "$n" = 2000 ] && est="~8 min"
  say "LIGGGHTS N=$n: settling a new bed, $(settle_steps_for "$n") steps on 1 core ($est on an idle machine; cached afterwards in $W/liggghts)"
  local base=$W/liggghts/settle-n$n
  lig $((4 * TMO)) 1 "$base" -in "$HERE/settle.lig" -var N "$n" -var H "$(pour_top_for "$n")" \
      -var STEPS "$(settle_steps_for "$n")" -var OUT "$bed.tmp" -var DIR "$HERE" -var GEO "$GEO"
  local line; line=$(grep '^SETTLED ' "$base.log" | tail -n 1) || die "no SETTLED line in $base.log"
  local bodies; bodies=$(kv "$line" bodies)
  [ "$bodies" = "$n" ] || die "LIGGGHTS inserted $bodies cubes, not $n (pour region too small? see $base.log)"
  [ -s "$bed.tmp" ] || die "LIGGGHTS wrote no restart file (see $base.log)"
  mv "$bed.tmp" "$bed"
  echo "   settled in $((SECONDS - t0)) s: $line"
  awk -v v="$(kv "$line" vmax)" 'BEGIN { exit !(v > 0.25) }' &&
    echo "   warning: the fastest sphere still moves at $(kv "$line" vmax) m/s (bed not fully at rest)"
  return 0
}

kv() {   # kv "LINE" KEY: the value of KEY=value in LINE (empty if absent)
  local tok
  for tok in $1; do
    case $tok in "$2="*) echo "${tok#*=}"; return 0 ;; esac
  done
  echo ""
}

check_result() {   # a RESULT line must have every field, numeric where it should be
  local line=$1 k v
  for k in code n threads steps wall_s body_steps_per_s sphere_steps_per_s phi_start phi_end; do
    v=$(kv "$line" $k)
    [ -n "$v" ] || { echo "missing $k"; return 1; }
    if [ $k != code ]; then
      [[ $v =~ ^[-+]?[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$ ]] || { echo "$k=$v is not a number"; return 1; }
    fi
  done
}

# ---------------------------------------------------------------- 2. timed runs
run_cubepack() {   # run_cubepack N THREADS STEPS [SPHERES_PER_EDGE [TILES]]  (env DRIVER, CODE: which binary, as what)
  local n=$1 t=$2 s=$3 edge=${4:-3} tiles=${5:-}
  local drv=${DRIVER:-$CPB} code=${CODE:-cubepack}
  local log=$W/$code-n$n-e$edge-t$t.log
  local note=""; [ "$t" = 1 ] && note="; it settles and caches its bed first if it has none"
  say "$code N=$n spheres/edge=$edge threads=$t steps=$s${tiles:+ tiles=$tiles} (log: $log$note)"
  local rc=0
  "$drv" --n "$n" --threads "$t" --steps "$s" --work "$W" --spheres-per-edge "$edge" ${tiles:+--tile $tiles} > "$log" 2>&1 || rc=$?
  if [ $rc != 0 ]; then tail -n 20 "$log" >&2; die "cubepack driver failed (exit $rc), see $log"; fi
  local line; line=$(grep '^RESULT ' "$log" | tail -n 1) || die "no RESULT line from the cubepack driver (see $log)"
  line=${line/code=cubepack/code=$code}
  local why; why=$(check_result "$line") || die "bad RESULT line from cubepack ($why): $line"
  [ "$(kv "$line" code)" = "$code" ] && [ "$(kv "$line" n)" = "$n" ] && [ "$(kv "$line" threads)" = "$t" ] &&
    [ "$(kv "$line" steps)" = "$s" ] || die "cubepack RESULT does not match the run (N=$n threads=$t steps=$s): $line"
  echo "   $line"
  echo "$line" >> "$RESULTS"
}

run_liggghts() {   # run_liggghts N RANKS STEPS
  local n=$1 np=$2 s=$3 bed; bed=$(bed_for "$n")
  local base=$W/liggghts/vibrate-n$n-np$np
  say "LIGGGHTS N=$n ranks=$np steps=$s (log: $base.log)"
  lig "$TMO" "$np" "$base" -in "$HERE/vibrate.lig" -var IN "$bed" -var N "$n" -var STEPS "$s" -var DIR "$HERE" -var GEO "$GEO"
  local wall p0 p1 b0 b1
  wall=$(awk -v s="$s" '/^Loop time of/ && $9 == s { w = $4 } END { print w }' "$base.log")
  [ -n "$wall" ] || die "no 'Loop time of ... for $s steps' line in $base.log"
  p0=$(awk '/^PHI_START/ { print $2 }' "$base.log"); p1=$(awk '/^PHI_END/ { print $2 }' "$base.log")
  b0=$(kv "$(grep '^PHI_START' "$base.log")" bodies); b1=$(kv "$(grep '^PHI_END' "$base.log")" bodies)
  [ "$b0" = "$n" ] && [ "$b1" = "$n" ] || die "LIGGGHTS has $b0 cubes at the start and $b1 at the end, not $n (see $base.log)"
  local line
  line=$(awk -v n="$n" -v np="$np" -v s="$s" -v w="$wall" -v p0="$p0" -v p1="$p1" 'BEGIN {
           printf "RESULT code=liggghts n=%d threads=%d steps=%d wall_s=%.4f body_steps_per_s=%.5g sphere_steps_per_s=%.5g phi_start=%.4f phi_end=%.4f\n",
                  n, np, s, w, n * s / w, 27 * n * s / w, p0, p1 }')
  local why; why=$(check_result "$line") || die "bad LIGGGHTS result ($why): $line"
  echo "   $line"
  echo "$line" >> "$RESULTS"
}

# ---------------------------------------------------------------- 3. report
report() {
  local csv=$W/results.csv
  echo "code,n,threads,steps,wall_s,body_steps_per_s,sphere_steps_per_s,phi_start,phi_end,spheres,cpu_s,bytes_per_cube" > "$csv"
  while read -r line; do
    local row="" k v
    for k in code n threads steps wall_s body_steps_per_s sphere_steps_per_s phi_start phi_end spheres cpu_s bytes_per_cube; do
      v=$(kv "$line" $k); [ $k = spheres ] && [ -z "$v" ] && v=27
      row+="${row:+,}$v"
    done
    echo "$row" >> "$csv"
  done < "$RESULTS"

  echo
  echo "Results ($(nproc) cores; load average at the start: $LOAD0; at the end: $(cut -d' ' -f1-3 /proc/loadavg))"
  awk -F, 'NR == 1 { printf "%-9s %3s %6s %8s %6s %9s %9s %13s %15s %11s %9s\n", "code", "sph", "N", "thr/rk", "steps", "wall s",
                     "cpu s", "body-steps/s", "sphere-steps/s", "phi st/end", "B/cube"; next }
           { printf "%-9s %3d %6d %8d %6d %9.3f %9s %13.4g %15.4g %5.3f/%5.3f %9s\n", $1, $10, $2, $3, $4, $5, $11, $6, $7, $8, $9, $12 }' "$csv"

  echo
  echo "Ratios measured in this run (sphere-steps/s; before: \$CUBEPACK_BEFORE):"
  awk -F, 'NR > 1 { v[$1 "," $10 "," $2 "," $3] = $7; ns[$2] = 1; codes[$1] = 1 }
           function r(a, b) { return (a == "" || b == "" || b == 0) ? "n/a" : sprintf("%.2f", a / b) }
           END {
             split("500 2000", order, " ")
             for (i = 1; i <= 2; i++) {
               n = order[i]; if (!(("liggghts,27," n ",1") in v)) continue
               printf "  N=%-5d cubepack/LIGGGHTS throughput (> 1: cubepack faster) at 1 core: %s, at 2 cores: %s\n", n,
                      r(v["cubepack,27," n ",1"], v["liggghts,27," n ",1"]), r(v["cubepack,27," n ",2"], v["liggghts,27," n ",2"])
               printf "  N=%-5d speed-up 2 cores/1 core: cubepack %s, LIGGGHTS %s\n", n,
                      r(v["cubepack,27," n ",2"], v["cubepack,27," n ",1"]), r(v["liggghts,27," n ",2"], v["liggghts,27," n ",1"])
             }
             for (t = 1; t <= 2; t++)
               printf "  cubepack cost per sphere-step at N=2000 over N=500 (1: linear scaling), %d thread%s: %s; N=20000 over N=2000: %s\n",
                      t, (t > 1 ? "s" : ""), r(v["cubepack,27,500," t], v["cubepack,27,2000," t]), r(v["cubepack,27,2000," t], v["cubepack,27,20000," t])
             printf "  64-sphere cube, N=2000: speed-up 2 cores/1 core %s\n", r(v["cubepack,64,2000,2"], v["cubepack,64,2000,1"])
             if ("before" in codes)
               for (k in v) {
                 split(k, f, ",")
                 if (f[1] != "cubepack" || !(("before," f[2] "," f[3] "," f[4]) in v)) continue
                 printf "  cubepack now/before, %d spheres, N=%d, %d thread%s: %s\n", f[2], f[3], f[4], (f[4] > 1 ? "s" : ""),
                        r(v[k], v["before," f[2] "," f[3] "," f[4]])
               }
           }' "$csv" | sort
  echo
  echo "RESULT lines: $csv"
}

# ---------------------------------------------------------------- main
LOAD0=$(cut -d' ' -f1-3 /proc/loadavg)
[ "$(nproc)" -ge 2 ] || echo "warning: $(nproc) core(s): the 2-thread/2-rank runs will be oversubscribed"
install_liggghts
write_geometry
for n in "${NS[@]}"; do settle_liggghts "$n"; done
[ $SETTLE_ONLY = 1 ] && { say "beds ready in $W/liggghts"; exit 0; }
build_cubepack
for n in "${NS[@]}"; do
  s=$(steps_for "$n")
  for t in 1 2; do
    run_cubepack "$n" "$t" "$s"
    [ -n "$BEFORE" ] && DRIVER=$BEFORE CODE=before run_cubepack "$n" "$t" "$s"
  done
  for np in 1 2; do run_liggghts "$n" "$np" "$s"; done
done
# cubepack only: the default job's 64-sphere cube and material at N = 2000, and N = 20 000 (5 x 2 copies of
# the settled N = 2000 bed side by side in a 50L x 20L box).
if [ $QUICK = 0 ] && [ -z "$ONLY_N" ]; then
  for t in 1 2; do
    run_cubepack 2000 "$t" 2000 4
    [ -n "$BEFORE" ] && DRIVER=$BEFORE CODE=before run_cubepack 2000 "$t" 2000 4
  done
  for t in 1 2; do
    run_cubepack 20000 "$t" 400 3 "5 2"
    [ -n "$BEFORE" ] && DRIVER=$BEFORE CODE=before run_cubepack 20000 "$t" 400 3 "5 2"
  done
fi
report
