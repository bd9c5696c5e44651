#!/usr/bin/env bash
# vdem against LAMMPS (GRANULAR) on the same settled 7503-disk bed under the flat punch, the same
# number of steps, the same cores. Prints ns per particle-step of each (median of --repeats runs,
# the codes alternating so load changes hit both), the ratio LAMMPS / vdem, and the ratio of each
# LAMMPS run to the vdem run just before it (a pair shares more of a drifting host's speed than two
# medians do), with the date and the machine.
#
# Two laws (--law):
#   dashpot       like for like: vdem's linear spring-dashpot (normal_law = "linear_dashpot",
#                 restitution e = 1/sqrt(E_r)) with the case's sliding and rolling springs,
#                 against LAMMPS `pair_style granular` hooke + damping tsuji + limit_damping,
#                 tangential linear_history, rolling sds, and fix wall/gran with the same laws.
#                 Both start from the packing's positions and velocities without springs.
#   walton-braun  the paper's hysteretic law in vdem (from the packing's contact history) against
#                 the same LAMMPS deck, which has no such law.
# The deck bench/lammps/in.punch lists what differs between the two runs in each case. vdem runs
# without its energy ledger (`[output] energy_ledger = false`): LAMMPS books no energy by
# mechanism either, and the trajectory is the same bits with or without it.
#
# Two measures per run:
#   loop  = the code's own time-loop wall time (vdem: "... steps in T s"; LAMMPS: "Loop time of T")
#           / (N x steps): what a user waits, noisy on a loaded machine;
#   cpu   = user + sys CPU time of the whole process (setup included: reading the packing or data
#           file, < 1 % at 10,000 steps) / (N x steps): steadier when other jobs share the cores.
#           With 2 threads or ranks it is the sum over both cores.
# With --cores 1,2 each round runs vdem and LAMMPS on 1 core, then on 2, and also prints vdem's
# speed-up, its 1-thread loop time over its 2-thread loop time in the same round.
#
# usage: bench/compare_lammps.sh [--law dashpot|walton-braun] [--steps N] [--cores 1|2|1,2]
#                                [--case km-50|km-0|...] [--repeats R] [--packing FILE]
#                                [--vdem PATH] [--lmp PATH] [--types N] [--work DIR]
#   --law      dashpot (default) or walton-braun, see above
#   --steps    time steps of each run (default 10000; the full case is 54260)
#   --cores    1 (default): vdem --threads 1, LAMMPS serial; 2: vdem --threads 2, LAMMPS
#              `mpirun -np 2` (or `-sf omp -pk omp 2` if that LAMMPS has OPENMP and no mpirun);
#              1,2: both in each round
#   --case     scenes/paper/<case>.toml (default km-50: rolling resistance; km-0: none)
#   --repeats  rounds (default 3)
#   --packing  settled packing (HDF5); default: build-perf/bench-cache/packing-<key>.h5, deposited
#              with `vdem run` if missing (a few minutes)
#   --vdem     the vdem binary (default: build-perf/vdem, else build/vdem)
#   --lmp      the LAMMPS binary (default: lmp on PATH, Debian's `lammps` installed if missing)
#   --types    radius types of the LAMMPS data file, for the per-contact rolling stiffness
#              (default 16; export_packing.py --types)
#   --work     folder for the data file, decks, scenes and logs (default build-perf/compare-lammps)
set -euo pipefail

bench_name=compare_lammps.sh
steps=10000
repeats=3
case_name=km-50
packing=""
vdem=""
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
py=/usr/bin/python3
work="$root/build-perf/compare-lammps"
cores=1
law=dashpot
lmp=""
types=16

bench_option() {
  case "$1" in
    --cores) cores="${2:?--cores needs a value}" ;;
    --law) law="${2:?--law needs a value}" ;;
    --lmp) lmp="${2:?--lmp needs a value}" ;;
    --types) types="${2:?--types needs a value}" ;;
    *) return 1 ;;
  esac
}
bench_parse "$@"
[[ "$cores" == 1 || "$cores" == 2 || "$cores" == 1,2 ]] || die "--cores $cores: expected 1, 2 or 1,2"
[[ "$law" == dashpot || "$law" == walton-braun ]] || die "--law $law: expected dashpot or walton-braun"
[[ "$types" =~ ^[1-9][0-9]*$ ]] || die "--types $types: expected a positive integer"
IFS=, read -r -a core_list <<< "$cores"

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

if [[ -n "$lmp" ]]; then
  [[ -x "$lmp" ]] || die "--lmp $lmp: not an executable"
else
  lmp="$(find_lmp || true)"
fi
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
# The pair style list of `lmp -h` names granular among the others.
sed -n '/^\* Pair styles/,/^\* /p' <<< "$lmp_help" | grep -qw granular ||
  die "$lmp has no pair_style granular (lmp -h, 'Pair styles')"

if ! "$py" -c "import h5py, numpy" 2> /dev/null; then
  echo "installing python3-h5py for $py ..." >&2
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y python3-h5py > /dev/null 2>&1 ||
    die "$py cannot import h5py and apt-get install -y python3-h5py failed"
fi
bench_find_vdem

launcher=()
lmp_accel=()
if [[ " ${core_list[*]} " == *" 2 "* ]]; then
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
duration = $(bench_dt)
EOF
  # vdem run deposits into --out as packing-<deposition key>.h5, or reuses it when the key matches.
  "$vdem" run "$work/deposit.toml" --out "$cache" --threads 0 --overwrite > "$work/deposit.log" 2>&1 ||
    die "deposition failed: see $work/deposit.log"
  packing="$(sed -n 's/.*packing \(.*packing-[0-9a-f]*\.h5\).*/\1/p; s/.*reusing \(.*packing-[0-9a-f]*\.h5\).*/\1/p' "$work/deposit.log" | head -1)"
  [[ -f "$packing" ]] || die "deposition did not name its packing: see $work/deposit.log"
fi
[[ -f "$packing" ]] || die "--packing $packing: no such file"

# --- the case's parameters, the LAMMPS data file and deck variables ------------------------------
"$py" "$here/lammps/case_params.py" "$case_file" > "$work/case.txt" || die "$case_file: see above"
param() { awk -v k="$1" '$1 == k {print $2}' "$work/case.txt"; }
k_rolling="$(param k_rolling)"
rolling=1
awk "BEGIN {exit !($k_rolling > 0)}" || rolling=0
mass_model="$(param mass_model)"
restitution="$(awk -v er="$(param unload_ratio)" 'BEGIN {printf "%.17g", 1 / sqrt(er)}')"
export_args=(--rho "$(param density)" --mass-model "$mass_model" --restitution "$restitution"
  --k-rolling "$([[ $rolling == 1 ]] && echo "$k_rolling" || echo 1)"
  --punch-width "$(param punch_width)" --velocities --types "$types"
  --rolling-coeffs "$work/rolling.coeffs")
# Like for like, vdem starts as LAMMPS does: without the packing's sliding and rolling springs.
[[ "$law" == dashpot ]] && export_args+=(--without-history "$work/packing-without-history.h5")
"$py" "$here/lammps/export_packing.py" "$packing" "$work/bed.data" "${export_args[@]}" \
  > "$work/export.txt" || die "export of $packing failed"
get() { awk -v k="$1" '$1 == k {print $2}' "$work/export.txt"; }
natoms="$(get natoms)"
lmp_vars=(-var data "$work/bed.data" -var steps "$steps" -var rolling "$rolling"
  -var e_tsuji "$(get e_tsuji)" -var k_roll "$(get k_roll)" -var skin "$(get skin)"
  -var per_type 1 -var coeffs "$work/rolling.coeffs"
  -var kn "$(param k_normal)" -var kt "$(param k_tangential)" -var mu "$(param friction)"
  -var mur "$(param rolling_friction)" -var wall_mu "$(param wall_friction)"
  -var sphere "$([[ $mass_model == sphere ]] && echo 1 || echo 0)"
  -var punch_speed "$(param punch_speed)" -var box_right "$(get box_right)"
  -var punch_left "$(get punch_left)" -var punch_right "$(get punch_right)"
  -var punch_bottom "$(get punch_bottom)" -var punch_top "$(get punch_top)")

# --- the vdem scene: the case for `steps` steps, no snapshots ------------------------------------
scene="$work/$case_name-$law-$steps.toml"
vdem_packing="$packing"
if [[ "$law" == dashpot ]]; then
  # The paper's base with the linear spring-dashpot in place of the unload ratio: walls, punch and
  # deposition inherit the law (the deposition is not run: the packing is given).
  base="$work/base-dashpot.toml"
  [[ "$(grep -c '^unload_ratio *=' "$root/scenes/paper/base.toml")" == 1 ]] ||
    die "scenes/paper/base.toml: expected one unload_ratio line to replace by the dashpot"
  sed "s/^unload_ratio *=.*/normal_law = \"linear_dashpot\"\nrestitution = $restitution/" \
    "$root/scenes/paper/base.toml" > "$base"
  grep -q '^unload_ratio' "$case_file" && die "$case_file sets unload_ratio: --law dashpot replaces the base's only"
  bench_case_scene "$scene" "$base"
  vdem_packing="$work/packing-without-history.h5"
else
  bench_case_scene "$scene"
fi
# The scene's last table is [output]: the key lands there.
printf 'energy_ledger = false\n' >> "$scene"

# --- runs --------------------------------------------------------------------------------------
ns() { awk -v t="$1" -v n="$2" -v s="$3" 'BEGIN {printf "%.1f", 1e9 * t / (n * s)}'; }
declare -A vdem_loop vdem_cpu lmp_loop lmp_cpu vdem_t
for r in $(seq 1 "$repeats"); do
  for c in "${core_list[@]}"; do
    times="$("$py" "$here/lammps/timed.py" "$work/vdem-$c-$r.log" -- \
      "$vdem" run "$scene" --packing "$vdem_packing" --threads "$c" --out "$work/vdem" --overwrite)" ||
      die "vdem run failed: see $work/vdem-$c-$r.log"
    cpu="${times#* }"
    line="$(grep -E "particles, [0-9]+ steps in" "$work/vdem-$c-$r.log" | tail -1 || true)"
    n="$(sed -n 's/.*: \([0-9]*\) particles, \([0-9]*\) steps in \([0-9.]*\) s.*/\1/p' <<< "$line")"
    s="$(sed -n 's/.*: \([0-9]*\) particles, \([0-9]*\) steps in \([0-9.]*\) s.*/\2/p' <<< "$line")"
    t="$(sed -n 's/.*: \([0-9]*\) particles, \([0-9]*\) steps in \([0-9.]*\) s.*/\3/p' <<< "$line")"
    [[ -n "$t" && "$s" == "$steps" ]] || die "vdem run did not report $steps steps: see $work/vdem-$c-$r.log"
    vdem_t[$c]+="$t "
    vdem_loop[$c]+="$(ns "$t" "$n" "$s") "
    vdem_cpu[$c]+="$(ns "$cpu" "$n" "$s") "
    echo "run $r, $c core(s): vdem   $n disks, $s steps, loop $t s ($(ns "$t" "$n" "$s") ns/particle-step), cpu $cpu s ($(ns "$cpu" "$n" "$s") ns/particle-step)" >&2

    run=("$lmp")
    [[ "$c" == 2 ]] && run=("${launcher[@]}" "$lmp" "${lmp_accel[@]}")
    times="$(cd "$work" && "$py" "$here/lammps/timed.py" "$work/lammps-$c-$r.log" -- \
      "${run[@]}" -in "$here/lammps/in.punch" -log none "${lmp_vars[@]}")" ||
      die "LAMMPS failed: see $work/lammps-$c-$r.log"
    cpu="${times#* }"
    line="$(grep -E "^Loop time of" "$work/lammps-$c-$r.log" | tail -1 || true)"
    t="$(awk '{print $4}' <<< "$line")"
    s="$(awk '{print $9}' <<< "$line")"
    n="$(awk '{print $12}' <<< "$line")"
    [[ -n "$t" && "$s" == "$steps" && "$n" == "$natoms" ]] ||
      die "LAMMPS did not run $steps steps with $natoms atoms: see $work/lammps-$c-$r.log"
    lmp_loop[$c]+="$(ns "$t" "$n" "$s") "
    lmp_cpu[$c]+="$(ns "$cpu" "$n" "$s") "
    echo "run $r, $c core(s): LAMMPS $n disks, $s steps, loop $t s ($(ns "$t" "$n" "$s") ns/particle-step), cpu $cpu s ($(ns "$cpu" "$n" "$s") ns/particle-step)" >&2
  done
done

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

if [[ "$law" == dashpot ]]; then
  law_text="like for like: linear spring-dashpot (e = $(awk -v e="$restitution" 'BEGIN {printf "%.3f", e}')) in both"
else
  law_text="vdem Walton-Braun (E_r = $(param unload_ratio)), LAMMPS linear spring-dashpot (e = $(awk -v e="$restitution" 'BEGIN {printf "%.3f", e}'))"
fi
cat << EOF
vdem vs LAMMPS, flat punch on the settled bed ($case_name, rolling $([[ $rolling == 1 ]] && echo "on, K^m = $k_rolling" || echo off)), $law_text
date      $(date -u '+%Y-%m-%d %H:%M UTC')
machine   $(nproc) cores, ${cpu_model:-unknown CPU} (family ${cpu_family:-?} model ${cpu_modelno:-?}, $cpu_vec), load average $(cut -d' ' -f1-3 /proc/loadavg)
codes     vdem $rev ($vdem, without its energy ledger); LAMMPS ${lmp_version:-?} ($lmp$([[ ${#launcher[@]} -gt 0 ]] && echo ", 2 cores: ${launcher[*]}")$([[ ${#lmp_accel[@]} -gt 0 ]] && echo " ${lmp_accel[*]}"))
scene     $natoms disks ($mass_model masses, $types radius types in LAMMPS: R* within $(awk -v e="$(get r_eff_error)" 'BEGIN {printf "%.1f", 100 * e}') %), $steps steps of dt = $(bench_dt) s, median of $repeats runs
packing   $packing$([[ "$law" == dashpot ]] && echo " (vdem: without its contact history)")
EOF
for c in "${core_list[@]}"; do
  read -r -a vl <<< "${vdem_loop[$c]}"
  read -r -a vc <<< "${vdem_cpu[$c]}"
  read -r -a ll <<< "${lmp_loop[$c]}"
  read -r -a lc <<< "${lmp_cpu[$c]}"
  # Each LAMMPS run against the vdem run just before it: on a host whose speed drifts from minute
  # to minute, a pair of neighbouring runs shares more of the drift than two medians do.
  paired=()
  for i in "${!vl[@]}"; do paired+=("$(ratio "${ll[$i]}" "${vl[$i]}")"); done
  cat << EOF
$(printf '%-25s' "$c core$([[ $c == 2 ]] && echo s)")loop ns/particle-step   cpu ns/particle-step
vdem                     $(printf '%21s' "$(median "${vl[@]}")")   $(printf '%20s' "$(median "${vc[@]}")")
LAMMPS                   $(printf '%21s' "$(median "${ll[@]}")")   $(printf '%20s' "$(median "${lc[@]}")")
ratio LAMMPS / vdem      $(printf '%21s' "$(ratio "$(median "${ll[@]}")" "$(median "${vl[@]}")")")   $(printf '%20s' "$(ratio "$(median "${lc[@]}")" "$(median "${vc[@]}")")")
runs (loop, vdem)        ${vl[*]}
runs (loop, LAMMPS)      ${ll[*]}
runs (cpu, vdem)         ${vc[*]}
runs (cpu, LAMMPS)       ${lc[*]}
ratio per run pair       ${paired[*]} (loop; median $(median "${paired[@]}"))
EOF
done
# The kinetic energy (translation and rotation) at the last step of the last round's first runs:
# with the same model it agrees to what the bed's chaos makes of the codes' different round-off.
# LAMMPS's rotational part takes I = 2/5 m R^2: with disk masses it is off.
c="${core_list[0]}"
results="$(sed -n 's/.*; results \(.*\.h5\)$/\1/p' "$work/vdem-$c-$repeats.log" | tail -1)"
ke_vdem="$("$py" -c "import h5py, sys; print('%.6g' % h5py.File(sys.argv[1], 'r')['/observables/kinetic/value'][-1])" "$results" 2> /dev/null || echo "?")"
ke_lmp="$(awk -v s="$steps" '$1 == "Step" {on = 1; next} on && $1 == s {printf "%.6g", $3 + $4; exit}' "$work/lammps-$c-$repeats.log")"
echo "kinetic energy at step $steps ($c core$([[ $c == 2 ]] && echo s), round $repeats): vdem ${ke_vdem}, LAMMPS ${ke_lmp:-?} (lbf in)"
if [[ ${#core_list[@]} == 2 ]]; then
  read -r -a t1 <<< "${vdem_t[1]}"
  read -r -a t2 <<< "${vdem_t[2]}"
  speed=()
  for i in "${!t1[@]}"; do speed+=("$(ratio "${t1[$i]}" "${t2[$i]}")"); done
  echo "vdem speed-up, 1 thread / 2 threads per round: ${speed[*]} (loop; median $(median "${speed[@]}"))"
fi
