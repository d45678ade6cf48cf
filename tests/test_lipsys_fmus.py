"""The FMUs `octoftc fmus --system` generates for every example system file (issue 21):
fmpy's validation finds nothing in any of the four FMUs of each, and fmpy's own Gauss–Seidel
closed loop of a generated pair (SPEC §9 order: y → controller, step, u → plant, step), FMI 2.0
through FMU2Slave and FMI 3.0 through FMU3Slave, equals `octoftc run --system`'s trace.csv bit
for bit, with a step actuator fault and a sine sensor fault. The Rust test
runner/tests/system_fmus.rs holds the native side (the FMU pair against lipsys's own loop)."""

import csv
import os
import pathlib
import subprocess

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parent.parent
SYSTEMS = ["flexible_joint", "octorotor_inner", "vtol", "robot_arm"]
DURATION = 3.0
ONSET = 1.0


def system_file(name):
    return ROOT / "examples" / "systems" / f"{name}.toml"


def gains_file(name):
    return ROOT / "examples" / "systems" / "gains" / f"{name}.toml"


@pytest.fixture(scope="session")
def runner(octorotor_fmu_paths):
    """runner(*args, check=True) -> CompletedProcess: octoftc (OCTOFTC_BIN or a debug build)
    with the generic binaries `cargo xtask fmus` staged beside the octorotor FMUs."""
    given = os.environ.get("OCTOFTC_BIN")
    if given and pathlib.Path(given).is_file():
        binary = pathlib.Path(given)
    else:
        subprocess.run(["cargo", "build", "--quiet", "-p", "octoftc"], cwd=ROOT, check=True)
        binary = ROOT / "target" / "debug" / "octoftc"
    env = dict(os.environ)
    env["OCTOFTC_LIPSYS_BINARIES"] = str(octorotor_fmu_paths["plant"].parent / "lipsys-binaries")

    def run(*args, check=True):
        return subprocess.run([str(binary), *map(str, args)], env=env, check=check, text=True,
                              capture_output=True, cwd=ROOT)

    return run


@pytest.fixture(scope="session")
def generated(runner, tmp_path_factory):
    """{system: its `octoftc fmus` folder}."""
    out = {}
    for name in SYSTEMS:
        folder = tmp_path_factory.mktemp("fmus") / name
        runner("fmus", "--system", system_file(name), "--gains", gains_file(name), "--out", folder)
        out[name] = folder
    return out


def archive(folder, name, side, fmi):
    return folder / ("fmi3" if fmi == 3 else "") / f"{name}_{side}.fmu"


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("side", ["plant", "ftc"])
@pytest.mark.parametrize("name", SYSTEMS)
def test_fmpy_validation_is_clean(generated, name, side, fmi):
    path = archive(generated[name], name, side, fmi)
    assert validate_fmu(str(path)) == [], path
    md = read_model_description(str(path))
    assert md.fmiVersion.startswith(f"{fmi}.")
    assert md.coSimulation.modelIdentifier == f"{name}_{side}"


def test_the_ssp_names_both_fmus(generated):
    import zipfile

    for name, folder in generated.items():
        with zipfile.ZipFile(folder / f"{name}.ssp") as z:
            names = set(z.namelist())
            ssd = z.read("SystemStructure.ssd").decode()
        assert {f"resources/{name}_plant.fmu", f"resources/{name}_ftc.fmu"} <= names
        # Every input of each FMU is connected.
        md_ftc = read_model_description(str(archive(folder, name, "ftc", 2)))
        for v in md_ftc.modelVariables:
            if v.causality == "input":
                assert f'endElement="ftc" endConnector="{v.name}"' in ssd or \
                    f'endConnector="{v.name}" endElement="ftc"' in ssd, (name, v.name)


def faults(md):
    """A step on the first actuator channel and a sine on the first faulty sensor, from
    ONSET: the --set list of `octoftc run` and the same as (name, value) pairs."""
    names = [v.name for v in md.modelVariables if v.causality == "parameter"]
    channel = next(n for n in names if n.startswith("fa.") and n.count(".") == 1)
    sensor = next(n for n in names if n.startswith("fs.") and n.count(".") == 1)
    pairs = [(channel, 0.5), (f"{channel}.t0", ONSET),
             (sensor, 0.05), (f"{sensor}.t0", ONSET), (f"{sensor}.freq", 0.5)]
    return pairs


class Slave:
    """One generated FMU through fmpy, FMI 2.0 or 3.0, read and written by name."""

    def __init__(self, path, fmi, tmp):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.type = {v.name: v.type for v in self.md.modelVariables}
        unzip = extract(str(path), str(tmp))
        cls = FMU3Slave if fmi == 3 else FMU2Slave
        self.fmi = fmi
        self.fmu = cls(guid=self.md.guid, unzipDirectory=unzip,
                       modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName="x")
        self.fmu.instantiate()

    def start(self, parameters, duration):
        if self.fmi == 2:
            self.fmu.setupExperiment(startTime=0.0, stopTime=duration)
        for name, value in parameters:
            if self.type[name] in ("Integer", "Int32"):
                (self.fmu.setInt32 if self.fmi == 3 else self.fmu.setInteger)(
                    [self.vr[name]], [int(value)])
            else:
                self.set([name], [value])
        if self.fmi == 3:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=duration)
        else:
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def get(self, names):
        vrs = [self.vr[n] for n in names]
        return list(self.fmu.getFloat64(vrs) if self.fmi == 3 else self.fmu.getReal(vrs))

    def set(self, names, values):
        vrs = [self.vr[n] for n in names]
        (self.fmu.setFloat64 if self.fmi == 3 else self.fmu.setReal)(vrs, list(values))

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("name", SYSTEMS)
def test_fmpy_closed_loop_equals_octoftc_run(generated, runner, tmp_path, name, fmi):
    folder = generated[name]
    plant = Slave(archive(folder, name, "plant", fmi), fmi, tmp_path / "plant")
    ftc = Slave(archive(folder, name, "ftc", fmi), fmi, tmp_path / "ftc")
    pairs = faults(plant.md)
    out = tmp_path / "run"
    sets = [a for n, v in pairs for a in ("--set", f"{n}={v!r}")]
    runner("run", "--system", system_file(name), "--gains", gains_file(name), "--fmi", fmi,
           "--duration", DURATION, *sets, "--out", out)
    with open(out / "trace.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], [[float(x) for x in r] for r in rows[1:]]
    h = rows[1][0]
    steps = len(rows)
    assert steps == round(DURATION / h)

    def outputs(md):
        return [v.name for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Float64")]

    sensors = [v.name for v in ftc.md.modelVariables if v.causality == "input"]
    plant_out = outputs(plant.md)
    ftc_out = outputs(ftc.md)
    # The commands; a plant's other inputs (the disturbances zeta.<d>) stay at their start.
    inputs = [v.name for v in plant.md.modelVariables if v.causality == "input" and v.name in ftc_out]
    assert inputs, "the controller commands the plant"
    plant.start(pairs, DURATION)
    ftc.start([("controller", 0)], DURATION)
    compared = [c for c in header if c in plant_out or c in ftc_out]
    # Every state, sensor, command and estimate is in the trace (fa./fs. are the true faults).
    assert len(compared) == len(header) - 1 - sum(c.startswith(("fa.", "fs.")) for c in header)
    index = {c: i for i, c in enumerate(header)}
    mismatches = []
    for k, row in enumerate(rows):
        t = k * h
        p = dict(zip(plant_out, plant.get(plant_out)))
        ftc.set(sensors, [p[s] for s in sensors])
        ftc.step(t, h)
        c = dict(zip(ftc_out, ftc.get(ftc_out)))
        plant.set(inputs, [c[u] for u in inputs])
        seen = {**p, **c}
        for col in compared:
            if seen[col] != row[index[col]]:
                mismatches.append((t, col, seen[col], row[index[col]]))
        plant.step(t, h)
        if len(mismatches) > 5:
            break
    plant.close()
    ftc.close()
    assert mismatches == [], mismatches[:5]
    # The faults were on, and estimated: the run is not a trivial zero trajectory.
    fa_hat = [c for c in header if c.startswith("fa_hat.")][0]
    assert abs(rows[-1][index[fa_hat]] - 0.5) < 0.1


def test_gains_of_another_system_are_refused_and_nothing_is_written(runner, tmp_path):
    out = tmp_path / "fmus"
    done = runner("fmus", "--system", system_file("flexible_joint"), "--gains",
                  gains_file("vtol"), "--out", out, check=False)
    assert done.returncode != 0
    assert "vtol.toml" in done.stderr
    assert not out.exists()
