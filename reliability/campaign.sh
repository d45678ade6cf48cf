#!/usr/bin/env bash
# The long reliability campaign (docs/reliability.md): outside CI, on the nightly toolchain.
#
#   reliability/campaign.sh build            # ASan + coverage builds of both FMUs and the fuzzer
#   reliability/campaign.sh fuzz SECONDS [FLAGS]  # libFuzzer, coverage-guided, under AddressSanitizer
#                                                 # (FLAGS: more libFuzzer flags, e.g. -len_control=0)
#   reliability/campaign.sh replay DIR|FILE  # re-run a corpus or reproducers (no mutation)
#
# STD=fmi3 before any of these fuzzes the FMI 3.0 ABI of the same binaries instead (the target
# call_sequence_fmi3, its own corpus target/reliability/corpus-fmi3 and crash directory).
#
# Everything is niced; libFuzzer stops an input above 4 GB RSS or 20 s. The corpus is kept in
# target/reliability/corpus (gitignored), crashes go to target/reliability/libfuzzer-crashes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
target=x86_64-unknown-linux-gnu
asan_dir=$root/target/asan
so_dir=$asan_dir/$target/release
case "${STD:-fmi2}" in
    fmi2) name=call_sequence; suffix= ;;
    fmi3) name=call_sequence_fmi3; suffix=-fmi3 ;;
    *) echo "STD must be fmi2 or fmi3, not ${STD}" >&2; exit 2 ;;
esac
fuzzer=$root/reliability/fuzz/target/$target/release/$name
corpus=$root/target/reliability/corpus$suffix
crashes=$root/target/reliability/libfuzzer-crashes$suffix

# The flags cargo-fuzz gives the fuzz target, for the FMU cdylibs the target dlopens: without
# them libFuzzer would see no coverage inside the FMUs and ASan would check none of their
# memory accesses.
asan_flags="-Zsanitizer=address -Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares -Cdebug-assertions -Coverflow-checks --cfg fuzzing"

build() {
    (cd "$root" && RUSTFLAGS="$asan_flags" nice -n 10 cargo +nightly build --release \
        -p fmu-plant -p fmu-controller --lib --target "$target" --target-dir "$asan_dir")
    # --export-dynamic: the ASan runtime is linked into the fuzzer executable only, and the
    # dlopened FMU binaries resolve __asan_* and __sanitizer_cov_* from it.
    (cd "$root/reliability" && RUSTFLAGS="-Clink-arg=-Wl,--export-dynamic" nice -n 10 \
        cargo +nightly fuzz build --fuzz-dir fuzz "$name")
}

run() {
    mkdir -p "$corpus" "$crashes"
    OCTOFTC_PLANT_SO=$so_dir/liboctorotor_plant.so OCTOFTC_FTC_SO=$so_dir/liboctorotor_ftc.so \
        nice -n 10 "$fuzzer" -rss_limit_mb=4096 -timeout=20 -max_len=4096 \
        -artifact_prefix="$crashes/" -print_final_stats=1 "$@"
}

case "${1:-}" in
    build) build ;;
    fuzz) seconds=${2:-600}; shift $(( $# < 2 ? $# : 2 )); run -max_total_time="$seconds" "$@" "$corpus" ;;
    replay) shift; run -runs=0 "$@" ;;
    *) sed -n '2,10p' "$0"; exit 2 ;;
esac
