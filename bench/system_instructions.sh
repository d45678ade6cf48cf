#!/usr/bin/env bash
# Instructions per closed-loop step of the flexible-joint robot (issue 21, item 6): a hand-written
# native loop of that one system, the generic native loop of lipsys (lipsys::closed_loop::run),
# and — when target/release/octoftc has `run --system` — the generated plant + controller FMU pair
# through the FMI ABI, FMI 2.0 and 3.0, in one run; target: the pair ≤ 2× the hand-written loop.
#
# Usage (after `cargo build --release -p lipsys --example flexible_joint_native`, and for the
# FMU pair `cargo xtask fmus --platform linux64`, which builds octoftc and the generic FMU
# binaries; needs valgrind):  bench/system_instructions.sh [SHORT_S [LONG_S]]
#
# Each loop runs under callgrind twice, SHORT_S (default 5) and LONG_S (default 10) seconds of
# h = 1 ms; per step = (total instructions of the long run − of the short run) / the steps
# between them, which cancels the setup (reading the files, building the matrices, loading the
# FMUs, writing the results) without naming any symbol. Callgrind counts are deterministic: one
# run of each suffices. The hand-written and generic native loops fly the same scenario (x(0) =
# 0, setpoint 0, fa.u = 0.5 step and a 0.1 / 0.5 Hz sine on theta_m, both from t = 1 s;
# `flexible_joint_native --check` shows they agree); the FMU pair flies `octoftc run`'s own
# defaults for the system. For the pair, where callgrind_annotate finds octoftc's streamed-metrics
# sink (evaluate_streaming::{{closure}}), the per-step count without it is printed too
# (loop_instructions.sh's convention).
set -euo pipefail

short=${1:-5}
long=${2:-10}
root=$(cd "$(dirname "$0")/.." && pwd)
native=$root/target/release/examples/flexible_joint_native
# The runner: $OCTOFTC, else the shipped build `cargo xtask fmus` makes, else target/release's.
octoftc=${OCTOFTC:-$root/target/x86_64-unknown-linux-gnu/release/octoftc}
[ -x "$octoftc" ] || octoftc=$root/target/release/octoftc
# The generic FMU binaries `cargo xtask fmus` stages, unless named already.
export OCTOFTC_LIPSYS_BINARIES=${OCTOFTC_LIPSYS_BINARIES:-$root/target/fmu/lipsys-binaries}
system=$root/examples/systems/flexible_joint.toml
gains=$root/examples/systems/gains/flexible_joint.toml
[ -x "$native" ] ||
  { echo "no $native: cargo build --release -p lipsys --example flexible_joint_native" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
steps() { awk -v d="$1" 'BEGIN { printf "%d", d / 0.001 + 0.5 }'; }
short_steps=$(steps "$short")
long_steps=$(steps "$long")
(( long_steps > short_steps )) || { echo "LONG_S must exceed SHORT_S" >&2; exit 2; }
delta_steps=$(( long_steps - short_steps ))

# Total instructions of a callgrind output file.
total() {
  awk '/^(summary|totals):/ { print $2; exit }' "$1"
}

# The inclusive count of the first line of `callgrind_annotate --inclusive=yes` naming $2, or 0.
inclusive() {
  { grep -F -- "$2" "$1" || true; } | head -1 | awk '{ gsub(",", "", $1); print $1 + 0 }'
}

# callgrind NAME STEPS COMMAND...: runs COMMAND under callgrind into $work/cg.NAME.STEPS.
callgrind() {
  local name=$1 n=$2
  shift 2
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.$name.$n" "$@" \
    >"$work/out.$name.$n" 2>"$work/err.$name.$n"
}

declare -A per_step
# measure NAME LABEL COMMAND-WITH-@STEPS@-OR-@DURATION@...
measure() {
  local name=$1 label=$2
  shift 2
  local n args a
  for n in "$short_steps" "$long_steps"; do
    args=()
    for a in "$@"; do
      a=${a//@STEPS@/$n}
      a=${a//@DURATION@/$(awk -v n="$n" 'BEGIN { printf "%g", n * 0.001 }')}
      a=${a//@OUT@/$work/run.$name.$n}
      args+=("$a")
    done
    callgrind "$name" "$n" "${args[@]}" || {
      echo "$label: failed:" >&2
      cat "$work/err.$name.$n" >&2
      return 1
    }
  done
  local i_short i_long
  i_short=$(total "$work/cg.$name.$short_steps")
  i_long=$(total "$work/cg.$name.$long_steps")
  per_step[$name]=$(( (i_long - i_short) / delta_steps ))
  printf '%-44s %9d instructions per step  (%s − %s total over %d steps)\n' \
    "$label:" "${per_step[$name]}" "$i_long" "$i_short" "$delta_steps"
}

echo "flexible_joint, h = 1 ms, per step = (I(${long} s) − I(${short} s)) / $delta_steps, callgrind"
measure hand "(a) hand-written native loop" "$native" @STEPS@
measure lipsys "(b) generic native loop (lipsys)" "$native" @STEPS@ --lipsys
fmus=()
if [ -x "$octoftc" ] && "$octoftc" run --help 2>/dev/null | grep -q -- '--system'; then
  for fmi in 2 3; do
    if measure "fmi$fmi" "(c) generated FMU pair, FMI $fmi.0" "$octoftc" run --system "$system" \
      --gains "$gains" --fmi "$fmi" --controller proposed --duration @DURATION@ \
      --trace-every 0 --out @OUT@; then
      fmus+=("$fmi")
      sink=()
      for n in "$short_steps" "$long_steps"; do
        callgrind_annotate --inclusive=yes "$work/cg.fmi$fmi.$n" >"$work/inc.fmi$fmi.$n" 2>/dev/null
        sink+=("$(inclusive "$work/inc.fmi$fmi.$n" "octoftc::evaluate::evaluate_streaming::{{closure}} [")")
      done
      if (( sink[1] > 0 )); then
        without=$(( per_step[fmi$fmi] - (sink[1] - sink[0]) / delta_steps ))
        printf '%-44s %9d instructions per step  (the metrics sink, %d per step, left out)\n' \
          "    without octoftc's metrics sink:" "$without" $(( (sink[1] - sink[0]) / delta_steps ))
        per_step[fmi${fmi}_nosink]=$without
      fi
    fi
  done
else
  echo "(c) skipped: $octoftc does not support \`run --system\` (cargo xtask fmus --platform linux64)"
fi
echo "ratios to (a):"
ratio() { awk -v a="$2" -v b="${per_step[hand]}" -v l="$1" 'BEGIN { printf "    %-40s %.3f\n", l, a / b }'; }
ratio "(b) generic native / hand-written" "${per_step[lipsys]}"
for fmi in "${fmus[@]}"; do
  ratio "(c) FMI $fmi.0 pair / hand-written" "${per_step[fmi$fmi]}"
  [ -z "${per_step[fmi${fmi}_nosink]:-}" ] ||
    ratio "    without the metrics sink" "${per_step[fmi${fmi}_nosink]}"
done
