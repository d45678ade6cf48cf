"""octoftc.ssp (SSP 1.0, written by `cargo xtask fmus`) in fmpy's SSP master against
`octoftc run`.

fmpy 0.3.32's master (`fmpy.ssp.simulation.simulate_ssp`) steps every component with the
inputs of the previous communication point and only then copies outputs to inputs (Jacobi),
starting every connector at 0.0. Against octoftc's Gauss–Seidel loop (SPEC §9) that is a
different discretisation of the same closed loop: the plant's rotor commands arrive one step
(1 ms) later, and in the first step the plant gets Ω = 0 instead of hover (a 1 ms free fall,
Δż = −g·1 ms), which the controller then corrects. So the two agree to a stated tolerance, not
bit for bit. Measured over 25 s (proposed controller): max |Δz| = 2.3e-4 m, max |Δφ| = 6.5e-5
rad, max |Δx|, |Δy| ≤ 4.3e-6 m, and the RMS z error after 5.5 s within 1.6e-5 relative; the
tolerances below are about 4× those."""

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd, read_ssv

PAPER_SCENARIOS = ["fault_free", "actuator", "actuator_sensor"]
# (trace column, SSP connector, tolerance)
POSITION_TOLERANCE = [
    ("x_true[1]", 2e-5), ("x_true[2]", 2e-5), ("x_true[3]", 1e-3),
    ("x_true[4]", 3e-4), ("x_true[5]", 3e-4), ("x_true[6]", 3e-4),
]
RMS_RELATIVE_TOLERANCE = 1e-4


def test_the_ssp_validates_and_declares_the_closed_loop(octoftc_ssp):
    ssd = read_ssd(str(octoftc_ssp))  # validates against the SSP 1.0 schema
    components = {c.name: c for c in ssd.system.elements}
    assert set(components) == {"plant", "ftc"}
    assert components["plant"].source == "resources/octorotor_plant.fmu"
    inputs = {(c.parent.name, c.name) for e in components.values() for c in e.connectors
              if c.kind == "input"}
    ends = {(c.endElement, c.endConnector) for c in ssd.system.connections}
    assert inputs == ends, "every declared input is connected, and only once"
    assert len(ssd.system.connections) == 20
    for scenario in PAPER_SCENARIOS:
        parameters = read_ssv(str(octoftc_ssp), resource=f"resources/{scenario}.ssv").parameters
        assert parameters and all(p.name.startswith("plant.") for p in parameters)
        assert all(p.type in ("Real", "Integer") for p in parameters), "no Booleans"


def trace(octoftc, tmp_path, scenario):
    out = tmp_path / scenario
    octoftc("run", "--scenario", scenario, "--controller", "proposed", "--out", str(out))
    with open(out / "trace.csv") as f:
        columns = f.readline().strip().split(",")
    return columns, np.loadtxt(out / "trace.csv", delimiter=",", skiprows=1)


@pytest.mark.parametrize("scenario", PAPER_SCENARIOS)
def test_fmpys_ssp_master_runs_the_paper_scenario_as_octoftc_run_does_within_the_tolerance(
        octoftc_ssp, octoftc, tmp_path, scenario):
    columns, data = trace(octoftc, tmp_path, scenario)
    parameters = read_ssv(str(octoftc_ssp), resource=f"resources/{scenario}.ssv")
    result = simulate_ssp(str(octoftc_ssp), stop_time=25.0, step_size=1e-3,
                          parameter_set=parameters)
    # fmpy sums t += h, so it may take one step more; row k holds the outputs after step k,
    # i.e. the plant at t_{k+1}.
    n = data.shape[0] - 1
    assert result.shape[0] >= n
    assert np.allclose(result["time"][:n], data[:n, 0], rtol=0, atol=1e-9)
    report = {}
    for column, tolerance in POSITION_TOLERANCE:
        ssp = result[f"plant.{column}"][:n]
        run = data[1:n + 1, columns.index(column)]
        difference = float(np.max(np.abs(ssp - run)))
        report[column] = difference
        assert difference <= tolerance, f"{scenario}: {column} differs by {difference:.3e}"
    # The parameter set was applied: the sensor faults (functions of time alone) agree to the
    # round-off of fmpy's summed time, the actuator faults (−w ⊙ u_p) to the tolerance.
    for i in range(1, 13):
        column = f"fs_true[{i}]"
        difference = float(np.max(np.abs(result[f"plant.{column}"][:n]
                                         - data[1:n + 1, columns.index(column)])))
        assert difference <= 1e-9, f"{scenario}: {column} differs by {difference:.3e}"
    for i in range(1, 5):
        column = f"fa_true[{i}]"
        run = data[1:n + 1, columns.index(column)]
        difference = float(np.max(np.abs(result[f"plant.{column}"][:n] - run)))
        report[column] = difference
        assert difference <= 0.05 * float(np.max(np.abs(run))) + 1e-9, \
            f"{scenario}: {column} differs by {difference:.3e}"
    # The metric the paper's claims are judged on agrees.
    t, z_ref = data[:, 0], data[:, columns.index("ref[3]")]
    after = t >= 5.5 - 1e-9
    z_run = data[:, columns.index("x_true[3]")]
    z_ssp = np.concatenate([[0.0], result["plant.x_true[3]"][:n]])
    rms_run = np.sqrt(np.mean((z_run[after] - z_ref[after]) ** 2))
    rms_ssp = np.sqrt(np.mean((z_ssp[after] - z_ref[after]) ** 2))
    relative = abs(rms_ssp / rms_run - 1)
    print(f"{scenario}: " + ", ".join(f"max |Δ{k}| = {v:.2e}" for k, v in report.items())
          + f"; RMS z after 5.5 s {rms_run:.6f} (run) against {rms_ssp:.6f} (SSP), "
          f"relative {relative:.1e}")
    assert relative <= RMS_RELATIVE_TOLERANCE


def test_the_first_step_is_where_the_jacobi_master_differs(octoftc_ssp, octoftc, tmp_path):
    """The stated cause of the difference: before any step, fmpy's connectors are 0.0, so in
    its first step the plant integrates with Ω = 0 (free fall) where octoftc gives it the
    controller's hover command; after 1 ms ż differs by about −g·h."""
    columns, data = trace(octoftc, tmp_path, "fault_free")
    result = simulate_ssp(str(octoftc_ssp), stop_time=0.002, step_size=1e-3,
                          parameter_set=read_ssv(str(octoftc_ssp),
                                                 resource="resources/fault_free.ssv"))
    vz_ssp = result["plant.x_true[9]"][0]
    vz_run = data[1, columns.index("x_true[9]")]
    assert abs((vz_ssp - vz_run) - (-9.81e-3)) < 1e-4, (vz_ssp, vz_run)
