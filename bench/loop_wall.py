"""CPU time of `octoftc run` through the FMI 2.0 and the FMI 3.0 FMUs, interleaved in one run
(docs/performance.md, "FMI 3.0 closed loop through `octoftc`"), optionally against the FMUs of
another build (a baseline: its `target/fmu` directory, e.g. from a `git worktree` of an older
commit after `cargo xtask fmus --platform linux64`).

Usage (from the workspace root, after `cargo build --release -p octoftc` and `cargo xtask fmus`):

    python3 bench/loop_wall.py [--rounds 21] [--duration 100] [--baseline OTHER/target/fmu]

Every round runs each configuration once (`octoftc run ... --scenario actuator_sensor
--controller proposed --trace-every 0`), in an order that rotates from round to round, and
takes the child's user + system CPU time from getrusage (wall time beside it). Printed: the
median, min and max per configuration and the ratio of medians to the FMI 3.0 baseline (or to
FMI 2.0 without one). The same octoftc binary runs every configuration, so only the FMUs
differ.
"""

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OCTOFTC = os.path.join(ROOT, "target", "release", "octoftc")


def fmus(fmu_dir, fmi):
    sub = fmu_dir if fmi == 2 else os.path.join(fmu_dir, "fmi3")
    plant = os.path.join(sub, "octorotor_plant.fmu")
    ftc = os.path.join(sub, "octorotor_ftc.fmu")
    for path in (plant, ftc):
        if not os.path.isfile(path):
            sys.exit(f"no {path}: run `cargo xtask fmus` in that workspace")
    return ["--fmi", str(fmi), "--plant-fmu", plant, "--controller-fmu", ftc]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=21)
    ap.add_argument("--duration", type=float, default=100.0, help="simulated seconds per run")
    ap.add_argument("--baseline", help="the target/fmu directory of another build")
    args = ap.parse_args()
    if args.rounds < 1 or not args.duration > 0:
        sys.exit("--rounds must be >= 1 and --duration > 0")
    if not os.access(OCTOFTC, os.X_OK):
        sys.exit(f"no {OCTOFTC}: cargo build --release -p octoftc")
    here = os.path.join(ROOT, "target", "fmu")
    configs = {}
    if args.baseline:
        configs["FMI 3.0, baseline"] = fmus(args.baseline, 3)
        configs["FMI 2.0, baseline"] = fmus(args.baseline, 2)
    configs["FMI 2.0"] = fmus(here, 2)
    configs["FMI 3.0"] = fmus(here, 3)
    names = list(configs)
    cpu = {k: [] for k in names}
    wall = {k: [] for k in names}
    with tempfile.TemporaryDirectory() as out:
        for r in range(args.rounds):
            for k in names[r % len(names):] + names[: r % len(names)]:
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                t0 = time.perf_counter()
                subprocess.run(
                    [OCTOFTC, "run", *configs[k], "--scenario", "actuator_sensor",
                     "--controller", "proposed", "--duration", str(args.duration),
                     "--trace-every", "0", "--out", os.path.join(out, "run"), "--force"],
                    check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                wall[k].append(time.perf_counter() - t0)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu[k].append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    base = names[0]
    print(f"{args.rounds} rounds of {args.duration:g} s runs; ratios to '{base}'")
    for k in names:
        m = statistics.median(cpu[k])
        print(f"  {k:18s} CPU median {m:.3f} s (min {min(cpu[k]):.3f}, max {max(cpu[k]):.3f}), "
              f"wall median {statistics.median(wall[k]):.3f} s, ratio {m / statistics.median(cpu[base]):.3f}")


if __name__ == "__main__":
    main()
