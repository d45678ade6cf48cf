#!/usr/bin/env bash
# Instructions per closed-loop step through the FMI ABI, FMI 2.0 against FMI 3.0, in one run
# (docs/performance.md, "FMI 3.0 closed loop through `octoftc`").
#
# Usage (from the workspace root, after `cargo build --release -p octoftc` and
# `cargo xtask fmus`; needs valgrind):  bench/loop_instructions.sh [DURATION_S]
#
# Each standard: `octoftc run --fmi N` of actuator_sensor / proposed for DURATION_S seconds
# (default 5, i.e. 5 000 steps) under callgrind. Per step = (Session::run_with − the streamed
# metrics' sink evaluate_streaming::{{closure}}, both inclusive) / steps: the closed-loop step
# as docs/performance.md counts it. Also printed: the FMUs' get / set / doStep functions,
# inclusive, per step (both FMUs together; callgrind merges the two libraries' equal names).
set -euo pipefail

duration=${1:-5}
root=$(cd "$(dirname "$0")/.." && pwd)
octoftc=$root/target/release/octoftc
[ -x "$octoftc" ] || { echo "no $octoftc: cargo build --release -p octoftc" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
steps=$(awk -v d="$duration" 'BEGIN { printf "%d", d / 0.001 + 0.5 }')

# The inclusive count of the first line of `callgrind_annotate --inclusive=yes` naming $2.
inclusive() {
  grep -F -- "$2" "$1" | head -1 | awk '{ gsub(",", "", $1); print $1 }'
}

declare -A per_step
for fmi in 2 3; do
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.$fmi" "$octoftc" run --fmi "$fmi" \
    --scenario actuator_sensor --controller proposed --duration "$duration" --trace-every 0 \
    --out "$work/run$fmi" >/dev/null 2>"$work/err$fmi" ||
    { cat "$work/err$fmi" >&2; exit 1; }
  callgrind_annotate --inclusive=yes "$work/cg.$fmi" >"$work/inc.$fmi" 2>/dev/null
  run_with=$(inclusive "$work/inc.$fmi" "octoftc::master::Session::run_with [")
  sink=$(inclusive "$work/inc.$fmi" "octoftc::evaluate::evaluate_streaming::{{closure}} [")
  per_step[$fmi]=$(( (run_with - sink) / steps ))
  echo "FMI $fmi.0: ${per_step[$fmi]} instructions per step (run_with $run_with, sink $sink, $steps steps)"
  if [ "$fmi" = 2 ]; then names="fmi2GetReal fmi2SetReal fmi2DoStep"; else names="fmi3GetFloat64 fmi3SetFloat64 fmi3DoStep"; fi
  for f in $names; do
    n=$(inclusive "$work/inc.$fmi" ":$f [")
    echo "    $f: $(( n / steps )) per step"
  done
done
awk -v a="${per_step[3]}" -v b="${per_step[2]}" 'BEGIN { printf "FMI 3.0 / FMI 2.0: %.3f\n", a / b }'
