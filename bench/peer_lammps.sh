#!/usr/bin/env bash
# Side-by-side explicit-step benchmark against LAMMPS on the table-2 WLC+POW sheet, one core.
#   bench/peer_lammps.sh [BUILD_DIR=build] [STEPS=20000]
# build/bench/peer_sheet writes the matrix-only sheet (atoms, bonds, one tabulated bond law per
# group of springs with the same law, from mesowall's own spring law) and times mesowall's
# springs-only velocity-Verlet step on it and its full step on the full sheet; LAMMPS (Debian's
# `lammps`, installed here if missing: a benchmark dependency only) runs the same sheet with
# bond_style table and fix nve. Prints particle-steps/s of each, their ratios, and this core's
# limits (docs/dpd-engine.md "Peer benchmark"). Rates are per CPU second of one process.
set -euo pipefail
build=${1:-build}
steps=${2:-20000}
if ! command -v lmp >/dev/null 2>&1; then
  echo "peer_lammps: installing Debian's lammps (benchmark only)" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -q >&2
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends lammps >&2
fi
[ -x "$build/bench/peer_sheet" ] || { echo "peer_lammps: build $build/bench/peer_sheet first (-DMESOWALL_BUILD_BENCHMARKS=ON)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/bench/peer_sheet" "$out" "$steps" > "$out/mesowall.txt"
(cd "$out" && OMP_NUM_THREADS=1 lmp -in in.sheet -var steps "$steps" -log log.lammps -screen none)
get() { awk -v k="$1" '$1 == k { print $2 }' "$out/mesowall.txt"; }
loop=$(grep -m1 "^Loop time of" "$out/log.lammps")
# "Loop time of T on 1 procs for N steps with M atoms"
# LAMMPS's loop time is wall time; scaled by its "% CPU use" line to CPU time, like mesowall's.
cpu_use=$(grep -m1 "% CPU use" "$out/log.lammps" | awk '{print $1}' | tr -d '%')
lammps_t=$(echo "$loop" | awk -v c="$cpu_use" '{print $4 * c / 100}')
lammps_atoms=$(echo "$loop" | awk '{print $(NF-1)}')
python3 - "$lammps_t" "$lammps_atoms" "$steps" "$(get mesowall_springs_rate)" \
  "$(get mesowall_full_rate)" "$(get particles_springs)" "$(get particles_full)" \
  "$(get bond_types)" "$(get triad_bandwidth_GBps)" "$(get bytes_per_particle_step_springs)" \
  "$(get bandwidth_limit_rate)" "$(get arithmetic_limit_rate)" <<'PY'
import sys
lt, la, steps, ms, mf, np_s, np_f, types, bw, bytes_, bwlim, arlim = sys.argv[1:]
lammps = float(la) * float(steps) / float(lt)
ms, mf, bwlim, arlim = float(ms), float(mf), float(bwlim), float(arlim)
print(f"sheet: {np_s} matrix particles, {types} bond types (springs only); full sheet {np_f} particles")
print(f"LAMMPS springs-only (bond_style table, fix nve)   {lammps:12.4g} particle-steps/s")
print(f"mesowall springs-only (WLC+POW, velocity Verlet)  {ms:12.4g} particle-steps/s  ratio {ms / lammps:.2f}")
print(f"mesowall full step (all terms, table-2 sheet)      {mf:12.4g} particle-steps/s  ratio to LAMMPS springs-only {mf / lammps:.2f}")
print(f"limits on this core: triad bandwidth {float(bw):.2f} GB/s, {bytes_} B per springs-only particle-step"
      f" -> {bwlim:.3g}/s if streamed from memory (the sheet fits in cache: not binding);"
      f" scalar spring-law arithmetic (no SIMD) -> {arlim:.3g}/s")
print(f"springs-only at {ms / arlim:.0%} (mesowall, SIMD kernels) and {lammps / arlim:.0%} (LAMMPS) of the scalar arithmetic rate")
PY
