#!/usr/bin/env bash
# vdem's performance targets, each measured --repeats times on this machine, as one table:
# the median (and range) of each figure against its target, with the date, CPU, cores and commit.
# On a host whose speed drifts, one command that takes every figure in the same half hour is the
# only fair verdict; the commands it runs are the ones docs/performance.md quotes.
#
#   step      bench_step BM_FusedSteps<PaperModel> advance_ns: one core, the settled 7503-disk bed
#             under the punch, K^m = 50, 54-step advances (what `vdem run` does); target <= 25 ns
#             per particle-step (one full case in <= 10 s). km-0 (no rolling code) is shown beside.
#             With it, BM_LedgerOff<PaperModel> off_over_on: the same advances without the energy
#             ledger (output.energy_ledger = false) over those with it, interleaved in one run,
#             bitwise the same trajectory; target <= 1 (a run without the ledger does not pay
#             for its bookkeeping).
#   threads   bench_step BM_TwoCores speedup_vs_fast: one run on two threads against the faster core
#             alone, bitwise the same trajectory; target >= 1.8. ceiling_vs_fast, what two
#             independent one-core runs give at that moment, is shown beside (the host's ceiling).
#   scaling   bench_step BM_StepScaling max_over_min: cost per particle-step from 1e3 to 1e6 disks;
#             target <= 2.
#   study     `vdem study --scenes scenes/paper` into a fresh folder: the deposition and the seven
#             cases on two cores, the study's own wall time (study_timing.txt, figures excluded);
#             target <= 60 s.
#   like      bench/compare_lammps.sh --law dashpot --cores 1,2 --repeats R (km-50, 10,000 steps):
#             like for like, vdem's linear spring-dashpot against LAMMPS pair granular hooke +
#             tsuji with the same sliding and rolling springs, each round vdem and LAMMPS on one
#             core, then vdem on 2 threads and LAMMPS on 2 MPI ranks. Three rows, each the median
#             of the rounds' ratios (a ratio of two runs taken one after the other): LAMMPS / vdem
#             on one core, target >= 15; on two cores, target >= 20; vdem's own speed-up, its
#             1-thread over its 2-thread time, target >= 1.8.
#   lammps    bench/compare_lammps.sh --law walton-braun --repeats R (one core, km-50, 10,000
#             steps): vdem's Walton-Braun law against the same LAMMPS deck, LAMMPS / vdem per
#             particle-step (ratio of the medians); target >= 15. LAMMPS's own time is a gauge of
#             the host's speed: the targets were set on a host where it took ~350 ns per
#             particle-step (with the deck's disk masses then).
#   busy      bench/busy_core.sh --repeats R (km-50, 10,000 steps of `vdem run`, 1 and 2 threads,
#             quiet and with a CPU-bound loop pinned to core 1): two threads / one thread on the
#             busy machine; target <= 1 (two threads never slower). The quiet ratio is shown beside.
#
# usage: bench/targets.sh [--repeats R] [--only step,threads,scaling,study,like,lammps,busy]
#                         [--build DIR] [--packing FILE] [--lmp PATH] [--work DIR]
#   --repeats  runs of each measurement (default 3)
#   --only     a comma-separated subset (default: all seven)
#   --build    the Release build with bench_step and vdem (default build-perf)
#   --packing  settled packing for bench_step and compare_lammps.sh (default: bench_step's cache)
#   --lmp      the LAMMPS binary for compare_lammps.sh (default: lmp on PATH); the fair baseline
#              is the fastest at hand, e.g. $(bash scripts/build-lammps.sh)/build/lmp
#   --work     folder for the study runs and the raw JSON (default <build>/targets)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
py=/usr/bin/python3

repeats=3
only="step,threads,scaling,study,like,lammps,busy"
build="$root/build-perf"
packing=""
lmp=""
work=""

die() { echo "targets.sh: $*" >&2; exit 1; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --repeats) repeats="${2:?--repeats needs a value}"; shift 2 ;;
    --only) only="${2:?--only needs a value}"; shift 2 ;;
    --build) build="$(cd "${2:?--build needs a value}" 2> /dev/null && pwd)" || die "--build $2: no such folder"; shift 2 ;;
    --packing) packing="${2:?--packing needs a value}"; shift 2 ;;
    --lmp) lmp="${2:?--lmp needs a value}"; shift 2 ;;
    --work) work="${2:?--work needs a value}"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$repeats" =~ ^[1-9][0-9]*$ ]] || die "--repeats $repeats: expected a positive integer"
for m in ${only//,/ }; do
  [[ "$m" =~ ^(step|threads|scaling|study|like|lammps|busy)$ ]] ||
    die "--only: unknown measurement '$m' (expected step, threads, scaling, study, like, lammps or busy)"
done
wants() { [[ ",$only," == *",$1,"* ]]; }
bench="$build/bench/bench_step"
vdem="$build/vdem"
[[ -x "$bench" ]] || die "no $bench: build it first (cmake --build $build --target bench_step vdem_cli)"
[[ -x "$vdem" ]] || die "no $vdem: build it first (cmake --build $build --target bench_step vdem_cli)"
[[ -x "$py" ]] || die "$py is missing (scripts/install-deps.sh installs it)"
if [[ -n "$packing" ]]; then
  [[ -f "$packing" ]] || die "--packing $packing: no such file"
  export VDEM_PACKING="$packing"
fi
work="${work:-$build/targets}"
mkdir -p "$work"

# One benchmark run's counter, from its JSON (bench_step exits non-zero if a check fails).
counter() {  # file benchmark-name-prefix counter
  "$py" - "$@" << 'PY'
import json, sys
path, prefix, name = sys.argv[1:]
for b in json.load(open(path))["benchmarks"]:
    if b["name"].startswith(prefix) and name in b:
        print(b[name]); break
else:
    sys.exit(f"targets.sh: no counter {name} of {prefix} in {path}")
PY
}
stats() {  # values... -> "median min max"
  printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {
    print ((NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2), a[1], a[NR] }'
}
summary() {  # values... -> "median [min-max]"
  local m lo hi
  read -r m lo hi < <(stats "$@")
  awk -v m="$m" -v lo="$lo" -v hi="$hi" 'BEGIN { printf "%.3g [%.3g-%.3g]", m, lo, hi }'
}
verdict() {  # op target values... -> yes/no for the values' median
  local op=$1 t=$2 m _
  shift 2
  read -r m _ < <(stats "$@")
  awk -v v="$m" -v t="$t" -v op="$op" 'BEGIN { ok = (op == "<=") ? v <= t : v >= t; print ok ? "yes" : "no" }'
}
take() {  # array-name json benchmark-name-prefix counter: append the counter's value
  local -n into=$1
  into+=("$(counter "$2" "$3" "$4")")
}
run_bench() {  # filter out.json
  "$bench" --benchmark_filter="$1" --benchmark_format=json > "$2" 2> "$2.log" ||
    die "bench_step --benchmark_filter='$1' failed (see $2.log)"
}

rows=()
row() { rows+=("$(printf '%-44s %-34s %-8s %s' "$1" "$2" "$3" "$4")"); }

step=() step0=() ledger=() ledger_on=() ledger_off=() speed=() ceiling=() spread=() study=() ratio=() ln="" vn=""
for r in $(seq 1 "$repeats"); do
  echo "targets.sh: round $r of $repeats ($(date -u +%H:%M:%S) UTC)" >&2
  if wants step; then
    run_bench 'BM_FusedSteps|BM_LedgerOff' "$work/step.$r.json"
    take step "$work/step.$r.json" 'BM_FusedSteps<PaperModel>' advance_ns
    take step0 "$work/step.$r.json" 'BM_FusedSteps<NoRollingModel>' advance_ns
    take ledger "$work/step.$r.json" 'BM_LedgerOff<PaperModel>' off_over_on
    take ledger_on "$work/step.$r.json" 'BM_LedgerOff<PaperModel>' on_ns
    take ledger_off "$work/step.$r.json" 'BM_LedgerOff<PaperModel>' off_ns
  fi
  if wants threads; then
    run_bench 'BM_TwoCores' "$work/threads.$r.json"
    take speed "$work/threads.$r.json" BM_TwoCores speedup_vs_fast
    take ceiling "$work/threads.$r.json" BM_TwoCores ceiling_vs_fast
  fi
  if wants scaling; then
    run_bench 'BM_StepScaling' "$work/scaling.$r.json"
    take spread "$work/scaling.$r.json" BM_StepScaling max_over_min
  fi
  if wants study; then
    out="$work/study.$r"
    rm -rf "$out"
    "$vdem" study --scenes "$root/scenes/paper" --seeds 1 --out "$out" > "$out.log" 2>&1 ||
      die "vdem study failed (see $out.log)"
    study+=("$(awk '$1 == "wall_time_s" {print $2}' "$out/study_timing.txt")")
    rm -rf "$out"  # ~1 GB of results per run
  fi
done
# compare_lammps.sh's output, the section of `cores` core(s): its line starting with `what`, the
# fields after that label.
section() {  # file cores label
  awk -v c="$2" -v what="$3" '
    $1 ~ /^[0-9]+$/ && ($2 == "core" || $2 == "cores") { on = ($1 == c); next }
    on && index($0, what) == 1 { print substr($0, length(what) + 1); exit }' "$1"
}
pairs() {  # file cores: the rounds' LAMMPS / vdem ratios (loop)
  section "$1" "$2" "ratio per run pair" | sed 's/(.*//'
}
like1=() like2=() like_speed=() like_ns="" like_ns2=""
if wants like; then
  echo "targets.sh: bench/compare_lammps.sh --law dashpot --cores 1,2 --repeats $repeats ($(date -u +%H:%M:%S) UTC)" >&2
  "$here/compare_lammps.sh" --law dashpot --cores 1,2 --repeats "$repeats" --vdem "$vdem" ${lmp:+--lmp "$lmp"} \
    ${packing:+--packing "$packing"} --work "$work/compare-like" > "$work/like.txt" 2> "$work/like.log" ||
    die "compare_lammps.sh --law dashpot failed (see $work/like.log)"
  read -r -a like1 <<< "$(pairs "$work/like.txt" 1)"
  read -r -a like2 <<< "$(pairs "$work/like.txt" 2)"
  read -r -a like_speed <<< "$(sed -n 's/^vdem speed-up, 1 thread \/ 2 threads per round: *\([^(]*\)(.*/\1/p' "$work/like.txt")"
  [[ ${#like1[@]} -gt 0 && ${#like2[@]} -gt 0 && ${#like_speed[@]} -gt 0 ]] ||
    die "compare_lammps.sh --law dashpot: no ratios in $work/like.txt"
  like_ns="vdem $(section "$work/like.txt" 1 vdem | awk '{print $1}') ns, LAMMPS $(section "$work/like.txt" 1 LAMMPS | awk '{print $1}') ns (1 core)"
  like_ns2="vdem $(section "$work/like.txt" 2 vdem | awk '{print $1}') ns, LAMMPS $(section "$work/like.txt" 2 LAMMPS | awk '{print $1}') ns (2 cores)"
fi
if wants lammps; then
  echo "targets.sh: bench/compare_lammps.sh --law walton-braun --repeats $repeats ($(date -u +%H:%M:%S) UTC)" >&2
  "$here/compare_lammps.sh" --law walton-braun --repeats "$repeats" --vdem "$vdem" ${lmp:+--lmp "$lmp"} ${packing:+--packing "$packing"} \
    --work "$work/compare-walton-braun" > "$work/lammps.txt" 2> "$work/lammps.log" ||
    die "compare_lammps.sh --law walton-braun failed (see $work/lammps.log)"
  read -r _ _ _ lr _ < <(grep '^ratio LAMMPS / vdem' "$work/lammps.txt" | sed 's/ratio LAMMPS \/ vdem/x x x/')
  ratio=("$lr")
  read -r _ ln _ < <(grep -E '^LAMMPS +[0-9]' "$work/lammps.txt")
  read -r _ vn _ < <(grep -E '^vdem +[0-9]' "$work/lammps.txt")
fi
busy="" quiet=""
if wants busy; then
  echo "targets.sh: bench/busy_core.sh --repeats $repeats ($(date -u +%H:%M:%S) UTC)" >&2
  "$here/busy_core.sh" --repeats "$repeats" --vdem "$vdem" ${packing:+--packing "$packing"} \
    --work "$work/busy-core" > "$work/busy.txt" 2> "$work/busy.log" ||
    die "busy_core.sh failed (see $work/busy.log)"
  busy="$(sed -n 's/^ratio two threads \/ one thread, busy: *//p' "$work/busy.txt")"
  quiet="$(sed -n 's/^ratio two threads \/ one thread, quiet: *//p' "$work/busy.txt")"
fi

wants step && row "one-core step <= 25 ns (km-50, advance)" "$(summary "${step[@]}") ns" \
  "$(verdict '<=' 25 "${step[@]}")" "km-0: $(summary "${step0[@]}") ns"
wants step && row "without the ledger, off / on <= 1 (km-50)" "$(summary "${ledger[@]}")" \
  "$(verdict '<=' 1 "${ledger[@]}")" "on $(summary "${ledger_on[@]}") ns, off $(summary "${ledger_off[@]}") ns"
wants threads && row "2-core speed-up >= 1.8 (BM_TwoCores)" "$(summary "${speed[@]}")" \
  "$(verdict '>=' 1.8 "${speed[@]}")" "host ceiling: $(summary "${ceiling[@]}")"
wants scaling && row "cost flat within 2x, 1e3..1e6 disks" "$(summary "${spread[@]}") (max/min)" \
  "$(verdict '<=' 2 "${spread[@]}")" ""
wants study && row "deposition + 7 cases <= 60 s, 2 cores" "$(summary "${study[@]}") s" \
  "$(verdict '<=' 60 "${study[@]}")" ""
wants like && row "like for like: LAMMPS / vdem >= 15, 1 core" "$(summary "${like1[@]}") (rounds)" \
  "$(verdict '>=' 15 "${like1[@]}")" "$like_ns"
wants like && row "like for like: 2 ranks / 2 threads >= 20" "$(summary "${like2[@]}") (rounds)" \
  "$(verdict '>=' 20 "${like2[@]}")" "$like_ns2"
wants like && row "vdem 1 thread / 2 threads >= 1.8 (vdem run)" "$(summary "${like_speed[@]}") (rounds)" \
  "$(verdict '>=' 1.8 "${like_speed[@]}")" "like-for-like scene, km-50"
wants lammps && row "Walton-Braun: LAMMPS / vdem >= 15, 1 core" "${ratio[0]} (median of $repeats)" \
  "$(verdict '>=' 15 "${ratio[0]}")" "vdem $vn ns, LAMMPS $ln ns (~350 when the targets were set)"
wants busy && row "2 threads on a busy core never slower than 1" "$busy (2 / 1 threads, median of $repeats)" \
  "$(verdict '<=' 1 "$busy")" "quiet: $quiet"

rev="$(git -C "$root" rev-parse --short HEAD 2> /dev/null || echo unknown)"
git -C "$root" diff --quiet HEAD -- sim kernels contact integrators bench 2> /dev/null || rev="$rev+dirty"
cpu="$(lscpu 2> /dev/null | awk -F: '/Model name/ {gsub(/^ +/, "", $2); m = $2} /CPU family/ {gsub(/^ +/, "", $2); f = $2} /^Model:/ {gsub(/^ +/, "", $2); n = $2} END {printf "%s (family %s model %s)", m, f, n}')"
echo "vdem performance targets: $(date -u '+%Y-%m-%d %H:%M') UTC, $cpu, $(nproc) cores, commit $rev"
echo "each figure: median [range] of $repeats runs; raw output in $work"
for f in "$work/like.txt" "$work/lammps.txt"; do
  if { wants like && [[ $f == */like.txt ]]; } || { wants lammps && [[ $f == */lammps.txt ]]; }; then
    echo "LAMMPS: $(sed -n 's/^codes .*; LAMMPS //p' "$f")"
    break
  fi
done
printf '%-44s %-34s %-8s %s\n' target measured met note
printf '%s\n' "${rows[@]}"
