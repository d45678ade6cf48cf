"""The runner against fmpy: `octoftc run` against the same closed loop in fmpy (FMU2Slave, the
Gauss–Seidel master of tests/harness.py) and in fmpy's SSP master (simulate_ssp on
target/fmu/octoftc.ssp), plus one 1000-run sweep; ratios of medians from one run.

Usage (workspace root, after `cargo xtask fmus` and `cargo build --release -p octoftc`, with the
test suite's venv, which pins fmpy 0.3.32: python3 -m venv .venv && .venv/bin/pip install -r
tests/requirements.txt):

    .venv/bin/python bench/runner.py [--runs 5] [--sweep-runs 1000]

Every side runs `actuator_sensor` with the proposed controller, h = 1 ms, 25 s:
- octoftc run: the whole process (unzip both FMUs, 25 000 steps, metrics, a 41 MB trace.csv),
  and the same with --trace-every 0 (metrics.json only, the signals recorded in memory);
- fmpy FMU2Slave: extract, instantiate, initialize, 25 000 Gauss–Seidel steps with
  preallocated ctypes arrays recording every output (as tests/harness.ClosedLoop), free;
- fmpy SSP: simulate_ssp with resources/actuator_sensor.ssv (fmpy's own Jacobi loop, one
  getReal/setReal per connector per step, recording the 72 declared connectors).
The three are interleaved so that load drifts hit them alike; `uptime` is printed before and
after, since other work on the machine shows up in every figure.
"""

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
OCTOFTC = os.path.join(ROOT, "target", "release", "octoftc")
FMU_DIR = os.path.join(ROOT, "target", "fmu")
SCENARIO = "actuator_sensor"


def uptime():
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def octoftc_run(out, duration=25.0, trace_every=1):
    t = time.perf_counter()
    subprocess.run([OCTOFTC, "run", "--scenario", SCENARIO, "--controller", "proposed",
                    "--out", out, "--force", "--duration", repr(duration),
                    "--trace-every", str(trace_every)],
                   check=True, capture_output=True)
    return time.perf_counter() - t


def fmpy_loop(parameters):
    """Extract, instantiate, 25 s of the SPEC §9 loop, free: (total, loop only) seconds."""
    from fmpy import extract
    from conftest import ExtractedFmu
    from harness import ClosedLoop

    t = time.perf_counter()
    tmp = tempfile.mkdtemp()
    plant_path = os.path.join(FMU_DIR, "octorotor_plant.fmu")
    ftc_path = os.path.join(FMU_DIR, "octorotor_ftc.fmu")
    plant = ExtractedFmu(plant_path, extract(plant_path, os.path.join(tmp, "p")))
    ftc = ExtractedFmu(ftc_path, extract(ftc_path, os.path.join(tmp, "c")))
    loop = ClosedLoop.start(plant, ftc, parameters, {"controller": 0})
    t_loop = time.perf_counter()
    loop.run(25_000)
    loop_only = time.perf_counter() - t_loop
    loop.free()
    shutil.rmtree(tmp)
    return time.perf_counter() - t, loop_only


def fmpy_ssp(ssp, stop_time=25.0):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv

    t = time.perf_counter()
    simulate_ssp(ssp, stop_time=stop_time, step_size=1e-3,
                 parameter_set=read_ssv(ssp, resource=f"resources/{SCENARIO}.ssv"))
    return time.perf_counter() - t


def scenario_parameters():
    """The plant parameters of the scenario, read from the .ssv octoftc.ssp carries."""
    from fmpy.ssp.ssd import read_ssv

    ps = read_ssv(os.path.join(FMU_DIR, "octoftc.ssp"), resource=f"resources/{SCENARIO}.ssv")
    return {p.name[len("plant."):]: (int(p.value) if p.type == "Integer" else float(p.value))
            for p in ps.parameters}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--sweep-runs", type=int, default=1000)
    args = ap.parse_args()
    ssp = os.path.join(FMU_DIR, "octoftc.ssp")
    parameters = scenario_parameters()
    out = os.path.join(tempfile.mkdtemp(), "run")
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}")
    print(f"before: {uptime()}")
    ours, ours_fixed, loops, ssps, ssps_fixed, untraced = [], [], [], [], [], []
    octoftc_run(out)  # warm the page cache
    for _ in range(args.runs):
        ours.append(octoftc_run(out))
        untraced.append(octoftc_run(out, trace_every=0))
        ours_fixed.append(octoftc_run(out, 0.001))
        loops.append(fmpy_loop(parameters))
        ssps.append(fmpy_ssp(ssp))
        ssps_fixed.append(fmpy_ssp(ssp, 0.001))
    print(f"after the runs: {uptime()}")
    med = statistics.median
    o, lt, ll, s = med(ours), med(x for x, _ in loops), med(y for _, y in loops), med(ssps)
    of, sf, ou = med(ours_fixed), med(ssps_fixed), med(untraced)
    print(f"medians of {args.runs} interleaved runs ({SCENARIO} × proposed, 25 s at 1 ms):")
    print(f"  octoftc run (process, trace.csv written)   {o:8.3f} s")
    print(f"  octoftc run --trace-every 0 (metrics only) {ou:8.3f} s")
    print(f"  octoftc run of one step (fixed costs)      {of:8.3f} s")
    print(f"  fmpy FMU2Slave loop, extract to free       {lt:8.3f} s   ratio {lt / o:6.1f}×")
    print(f"  fmpy FMU2Slave loop, the 25 000 steps only {ll:8.3f} s   ratio {ll / (o - of):6.1f}× against octoftc's run − fixed")
    print(f"  fmpy simulate_ssp                          {s:8.3f} s   ratio {s / o:6.1f}×")
    print(f"  fmpy simulate_ssp against --trace-every 0  {s:8.3f} s   ratio {s / ou:6.1f}×"
          " (neither writes a file; fmpy records 72 signals in memory)")
    print(f"  fmpy simulate_ssp of one step (fixed)      {sf:8.3f} s")
    print(f"  stepping only (25 s − one step): simulate_ssp {s - sf:.3f} s against octoftc "
          f"{o - of:.3f} s (with metrics and trace.csv): ratio {(s - sf) / (o - of):.1f}×")
    if args.sweep_runs:
        sweep_out = os.path.join(tempfile.mkdtemp(), "sweep")
        print(f"before the sweep: {uptime()}")
        t = time.perf_counter()
        subprocess.run([OCTOFTC, "sweep", "--scenario", SCENARIO, "--param", "loe[2]=0.2:0.9",
                        "--param", "fault_time=2:15", "--runs", str(args.sweep_runs),
                        "--seed", "1", "--quiet", "--out", sweep_out], check=True)
        wall = time.perf_counter() - t
        print(f"after the sweep: {uptime()}")
        print(f"  octoftc sweep, {args.sweep_runs} runs of {SCENARIO}: {wall:.1f} s wall")


if __name__ == "__main__":
    main()
