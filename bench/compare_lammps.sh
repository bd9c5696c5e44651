#!/usr/bin/env bash
# vdem against LAMMPS (GRANULAR) on the same settled 7503-disk bed under the flat punch, the same
# number of steps, the same cores. Prints ns per particle-step of each (median of --repeats runs,
# the two codes alternating so load changes hit both) and the ratio LAMMPS / vdem, with the date
# and machine, and the ratio of each LAMMPS run to the vdem run just before it (a pair shares more
# of a drifting host's speed than two medians do). The LAMMPS deck (bench/lammps/in.punch) lists
# every difference of model.
#
# Two measures per run:
#   loop  = the code's own time-loop wall time (vdem: "... steps in T s"; LAMMPS: "Loop time of T")
#           / (N x steps): what a user waits, noisy on a loaded machine;
#   cpu   = user + sys CPU time of the whole process (setup included: reading the packing or data
#           file, < 1 % at 10,000 steps) / (N x steps): steadier when other jobs share the cores.
#           With 2 threads or ranks it is the sum over both cores.
#
# usage: bench/compare_lammps.sh [--steps N] [--cores 1|2] [--case km-50|km-0|...] [--repeats R]
#                                [--packing FILE] [--vdem PATH] [--work DIR]
#   --steps    time steps of each run (default 10000; the full case is 54260)
#   --cores    1 (default): vdem --threads 1, LAMMPS serial; 2: vdem --threads 2, LAMMPS
#              `mpirun -np 2` (or `-sf omp -pk omp 2` if that LAMMPS has OPENMP and no mpirun)
#   --case     scenes/paper/<case>.toml (default km-50: rolling resistance; km-0: none)
#   --packing  settled packing (HDF5); default: build-perf/bench-cache/packing-<key>.h5, deposited
#              with `vdem run` if missing (a few minutes)
#   --vdem     the vdem binary (default: build-perf/vdem, else build/vdem)
#   --work     folder for the data file, decks, scenes and logs (default build-perf/compare-lammps)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
py=/usr/bin/python3

steps=10000
cores=1
case_name=km-50
repeats=3
packing=""
vdem=""
work="$root/build-perf/compare-lammps"

die() { echo "compare_lammps.sh: $*" >&2; exit 1; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --steps) steps="${2:?--steps needs a value}"; shift 2 ;;
    --cores) cores="${2:?--cores needs a value}"; shift 2 ;;
    --case) case_name="${2:?--case needs a value}"; shift 2 ;;
    --repeats) repeats="${2:?--repeats needs a value}"; shift 2 ;;
    --packing) packing="${2:?--packing needs a value}"; shift 2 ;;
    --vdem) vdem="${2:?--vdem needs a value}"; shift 2 ;;
    --work) work="${2:?--work needs a value}"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$steps" =~ ^[1-9][0-9]*$ ]] || die "--steps $steps: expected a positive integer"
[[ "$repeats" =~ ^[1-9][0-9]*$ ]] || die "--repeats $repeats: expected a positive integer"
[[ "$cores" == 1 || "$cores" == 2 ]] || die "--cores $cores: expected 1 or 2"
case_file="$root/scenes/paper/$case_name.toml"
[[ -f "$case_file" ]] || die "no case file $case_file (cases: $(ls "$root/scenes/paper" | grep -v base.toml | sed 's/\.toml//' | tr '\n' ' '))"

# --- tools -------------------------------------------------------------------------------------
as_root() {
  if [[ $(id -u) -eq 0 ]]; then "$@"
  elif command -v sudo > /dev/null && sudo -n true 2> /dev/null; then sudo -n "$@"
  else return 1; fi
}

find_lmp() {
  for b in lmp lmp_serial lmp_mpi lammps; do
    if command -v "$b" > /dev/null; then command -v "$b"; return 0; fi
  done
  return 1
}

lmp="$(find_lmp || true)"
if [[ -z "$lmp" ]]; then
  command -v apt-cache > /dev/null || die "LAMMPS is not installed and this system has no apt: install LAMMPS (GRANULAR package) and put lmp on PATH"
  cand="$(apt-cache policy lammps 2> /dev/null | awk '/Candidate:/ {print $2}')"
  if [[ -z "$cand" || "$cand" == "(none)" ]]; then
    die "LAMMPS is not installed and apt has no 'lammps' candidate (apt-cache policy lammps): run 'apt-get update' or enable Debian main"
  fi
  echo "installing Debian's lammps $cand (apt-get install -y lammps) ..." >&2
  if ! as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y lammps > "${TMPDIR:-/tmp}/compare_lammps-apt.log" 2>&1; then
    die "apt-get install -y lammps failed (root or passwordless sudo needed); log: ${TMPDIR:-/tmp}/compare_lammps-apt.log"
  fi
  lmp="$(find_lmp || true)"
  [[ -n "$lmp" ]] || die "package lammps installed but no lmp/lmp_serial binary on PATH (dpkg -L lammps | grep bin/)"
fi
lmp_help="$("$lmp" -h 2> /dev/null || true)"
grep -q "GRANULAR" <<< "$lmp_help" || die "$lmp lacks the GRANULAR package (lmp -h, 'Installed packages')"

if ! "$py" -c "import h5py, numpy" 2> /dev/null; then
  echo "installing python3-h5py for $py ..." >&2
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y python3-h5py > /dev/null 2>&1 ||
    die "$py cannot import h5py and apt-get install -y python3-h5py failed"
fi

if [[ -z "$vdem" ]]; then
  for b in "$root/build-perf/vdem" "$root/build/vdem"; do
    [[ -x "$b" ]] && { vdem="$b"; break; }
  done
fi
[[ -n "$vdem" && -x "$vdem" ]] || die "no vdem binary (build it: cmake --build build-perf --target vdem_cli, or pass --vdem)"

launcher=()
lmp_accel=()
if [[ "$cores" == 2 ]]; then
  if command -v mpirun > /dev/null; then
    launcher=(mpirun -np 2)
    [[ $(id -u) -eq 0 ]] && launcher+=(--allow-run-as-root)
    grep -qi "open mpi" <<< "$(mpirun --version 2> /dev/null || true)" && launcher+=(--oversubscribe --bind-to none)
  elif grep -q "/omp" <<< "$lmp_help"; then
    lmp_accel=(-sf omp -pk omp 2)
  else
    die "--cores 2: no mpirun and $lmp has no OPENMP styles (install openmpi-bin)"
  fi
fi

mkdir -p "$work"
work="$(cd "$work" && pwd)"

# --- the packing ---------------------------------------------------------------------------------
if [[ -z "$packing" ]]; then
  cache="$root/build-perf/bench-cache"
  mkdir -p "$cache"
  cat > "$work/deposit.toml" << EOF
base = "$root/scenes/paper/base.toml"
name = "deposit-only"
[run]
duration = 1.843e-5
EOF
  # vdem run deposits into --out as packing-<deposition key>.h5, or reuses it when the key matches.
  "$vdem" run "$work/deposit.toml" --out "$cache" --threads 0 --overwrite > "$work/deposit.log" 2>&1 ||
    die "deposition failed: see $work/deposit.log"
  packing="$(sed -n 's/.*packing \(.*packing-[0-9a-f]*\.h5\).*/\1/p; s/.*reusing \(.*packing-[0-9a-f]*\.h5\).*/\1/p' "$work/deposit.log" | head -1)"
  [[ -f "$packing" ]] || die "deposition did not name its packing: see $work/deposit.log"
fi
[[ -f "$packing" ]] || die "--packing $packing: no such file"

# --- the LAMMPS data file and deck variables -----------------------------------------------------
k_rolling="$(sed -n 's/^k_rolling *= *\([0-9.eE+-]*\).*/\1/p' "$case_file" | head -1)"
k_rolling="${k_rolling:-50}"
wall_mu="$(awk '/^\[contact.particle_wall\]/ {w=1; next} /^\[/ {w=0} w && /^friction/ {print $3}' "$case_file" | head -1)"
wall_mu="${wall_mu:-0}"
width="$(awk '/^\[punch\]/ {w=1; next} /^\[/ {w=0} w && /^width/ {print $3}' "$case_file" | head -1)"
width="${width:-1.0}"
rolling=1
awk "BEGIN {exit !($k_rolling > 0)}" || rolling=0
"$py" "$here/lammps/export_packing.py" "$packing" "$work/bed.data" --k-rolling "$( [[ $rolling == 1 ]] && echo "$k_rolling" || echo 1)" \
  --punch-width "$width" > "$work/export.txt" || die "export of $packing failed"
get() { awk -v k="$1" '$1 == k {print $2}' "$work/export.txt"; }
natoms="$(get natoms)"
lmp_vars=(-var data "$work/bed.data" -var steps "$steps" -var rolling "$rolling"
  -var e_tsuji "$(get e_tsuji)" -var k_roll "$(get k_roll)" -var skin "$(get skin)"
  -var punch_left "$(get punch_left)" -var punch_right "$(get punch_right)"
  -var punch_bottom "$(get punch_bottom)" -var punch_top "$(get punch_top)" -var wall_mu "$wall_mu")

# --- the vdem scene: the paper case for `steps` steps, no snapshots ----------------------------------
for t in run output; do
  grep -q "^\[$t\]" "$case_file" && die "$case_file has a [$t] table: the script appends its own"
done
dt=1.843e-5
scene="$work/$case_name-$steps.toml"
{
  sed "s#^base *= *\"base.toml\"#base = \"$root/scenes/paper/base.toml\"#" "$case_file"
  echo
  echo "[run]"
  echo "duration = $(awk -v n="$steps" -v dt="$dt" 'BEGIN {printf "%.10g", n * dt}')"
  echo "[output]"
  echo "snapshot_indentations = []"
  # One snapshot at the end: vdem run fails writing the XDMF of a file without snapshots.
  echo "snapshot_every = $(awk -v n="$steps" -v dt="$dt" 'BEGIN {printf "%.10g", n * dt}')"
  echo "contacts = false"
} > "$scene"

# --- runs --------------------------------------------------------------------------------------
ns() { awk -v t="$1" -v n="$2" -v s="$3" 'BEGIN {printf "%.1f", 1e9 * t / (n * s)}'; }
vdem_loop=() vdem_cpu=() lmp_loop=() lmp_cpu=()
for r in $(seq 1 "$repeats"); do
  times="$("$py" "$here/lammps/timed.py" "$work/vdem-$r.log" -- \
    "$vdem" run "$scene" --packing "$packing" --threads "$cores" --out "$work/vdem" --overwrite)" ||
    die "vdem run failed: see $work/vdem-$r.log"
  cpu="${times#* }"
  line="$(grep -E "particles, [0-9]+ steps in" "$work/vdem-$r.log" | tail -1 || true)"
  n="$(sed -n 's/.*: \([0-9]*\) particles, \([0-9]*\) steps in \([0-9.]*\) s.*/\1/p' <<< "$line")"
  s="$(sed -n 's/.*: \([0-9]*\) particles, \([0-9]*\) steps in \([0-9.]*\) s.*/\2/p' <<< "$line")"
  t="$(sed -n 's/.*: \([0-9]*\) particles, \([0-9]*\) steps in \([0-9.]*\) s.*/\3/p' <<< "$line")"
  [[ -n "$t" && "$s" == "$steps" ]] || die "vdem run did not report $steps steps: see $work/vdem-$r.log"
  vdem_loop+=("$(ns "$t" "$n" "$s")")
  vdem_cpu+=("$(ns "$cpu" "$n" "$s")")
  echo "run $r: vdem   $n disks, $s steps, loop $t s (${vdem_loop[-1]} ns/particle-step), cpu $cpu s (${vdem_cpu[-1]} ns/particle-step)" >&2

  times="$(cd "$work" && "$py" "$here/lammps/timed.py" "$work/lammps-$r.log" -- \
    "${launcher[@]}" "$lmp" "${lmp_accel[@]}" -in "$here/lammps/in.punch" -log none "${lmp_vars[@]}")" ||
    die "LAMMPS failed: see $work/lammps-$r.log"
  cpu="${times#* }"
  line="$(grep -E "^Loop time of" "$work/lammps-$r.log" | tail -1 || true)"
  t="$(awk '{print $4}' <<< "$line")"
  s="$(awk '{print $9}' <<< "$line")"
  n="$(awk '{print $12}' <<< "$line")"
  [[ -n "$t" && "$s" == "$steps" && "$n" == "$natoms" ]] ||
    die "LAMMPS did not run $steps steps with $natoms atoms: see $work/lammps-$r.log"
  lmp_loop+=("$(ns "$t" "$n" "$s")")
  lmp_cpu+=("$(ns "$cpu" "$n" "$s")")
  echo "run $r: LAMMPS $n disks, $s steps, loop $t s (${lmp_loop[-1]} ns/particle-step), cpu $cpu s (${lmp_cpu[-1]} ns/particle-step)" >&2
done

median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2f", a / b}'; }
vl="$(median "${vdem_loop[@]}")" vc="$(median "${vdem_cpu[@]}")"
# Each LAMMPS run against the vdem run just before it: on a host whose speed drifts from minute
# to minute, a pair of neighbouring runs shares more of the drift than two medians do.
paired=()
for i in "${!vdem_loop[@]}"; do paired+=("$(ratio "${lmp_loop[$i]}" "${vdem_loop[$i]}")"); done
ll="$(median "${lmp_loop[@]}")" lc="$(median "${lmp_cpu[@]}")"
lmp_version="$(sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - \(.*\)$/\1/p' <<< "$lmp_help" | head -1)"
cpu_model="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)"
# Family and model tell apart CPUs that share a model name ("AMD EPYC": a Zen 3 with AVX2 and a
# Zen 5 with AVX-512 gave vdem steps 2x apart), and the widest vectors it has.
cpu_family="$(sed -n 's/^cpu family[[:space:]]*: //p' /proc/cpuinfo | head -1)"
cpu_modelno="$(sed -n 's/^model[[:space:]]*: //p' /proc/cpuinfo | head -1)"
cpu_flags=" $(sed -n 's/^flags[[:space:]]*: //p' /proc/cpuinfo | head -1) "
if [[ $cpu_flags == *" avx512f "* ]]; then cpu_vec=AVX-512
elif [[ $cpu_flags == *" avx2 "* ]]; then cpu_vec=AVX2
else cpu_vec="no AVX2"; fi
rev="$(git -C "$root" rev-parse --short HEAD 2> /dev/null || echo unknown)"
git -C "$root" diff --quiet HEAD -- sim kernels contact integrators 2> /dev/null || rev="$rev+dirty"

cat << EOF
vdem vs LAMMPS, flat punch on the settled bed ($case_name, rolling $([[ $rolling == 1 ]] && echo "on, K^m = $k_rolling" || echo off))
date      $(date -u '+%Y-%m-%d %H:%M UTC')
machine   $(nproc) cores, ${cpu_model:-unknown CPU} (family ${cpu_family:-?} model ${cpu_modelno:-?}, $cpu_vec), load average $(cut -d' ' -f1-3 /proc/loadavg)
codes     vdem $rev ($vdem); LAMMPS ${lmp_version:-?} ($lmp$([[ ${#launcher[@]} -gt 0 ]] && echo ", ${launcher[*]}")$([[ ${#lmp_accel[@]} -gt 0 ]] && echo " ${lmp_accel[*]}"))
scene     $natoms disks, $steps steps of dt = $dt s, $cores core(s), median of $repeats runs
packing   $packing
                         loop ns/particle-step   cpu ns/particle-step
vdem                     $(printf '%21s' "$vl")   $(printf '%20s' "$vc")
LAMMPS                   $(printf '%21s' "$ll")   $(printf '%20s' "$lc")
ratio LAMMPS / vdem      $(printf '%21s' "$(ratio "$ll" "$vl")")   $(printf '%20s' "$(ratio "$lc" "$vc")")
runs (loop, vdem)        ${vdem_loop[*]}
runs (loop, LAMMPS)      ${lmp_loop[*]}
runs (cpu, vdem)         ${vdem_cpu[*]}
runs (cpu, LAMMPS)       ${lmp_cpu[*]}
ratio per run pair       ${paired[*]} (loop; median $(median "${paired[@]}"))
EOF
