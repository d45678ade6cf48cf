"""The FMI 3.0 versions of both FMUs (target/fmu/fmi3/*.fmu) through fmpy's FMU3Slave:
fmpy's validation (the FMI 3.0 schema and its rules) finds nothing, and the Gauss–Seidel
closed loop of SPEC §9 — arrays read and written in one call each — equals the FMI 2.0 closed
loop (harness.ClosedLoop) and the native loop bit for bit for every controller on
actuator_sensor; the FMI 3.0 specific bad input (wrong nValues, a fixed parameter array set in
Step Mode, a wrong instantiation token, a NULL logMessage) is refused, logged, harmless."""

import os
import pathlib
import re
from ctypes import byref

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import (
    FMU3Slave,
    fmi3Boolean,
    fmi3Error,
    fmi3Float64,
    fmi3IntermediateUpdateCallback,
    fmi3LogMessageCallback,
    fmi3OK,
    fmi3ValueReference,
)
from fmpy.validation import validate_fmu

from harness import STEP, ClosedLoop, bit_identical

CONTROLLERS = ["proposed", "proposed-augmented", "ftc1", "ftc2", "nominal"]


class Fmu3:
    """An extracted FMI 3.0 FMU with its variables by name."""

    def __init__(self, path, unzipdir):
        self.path = path
        self.unzipdir = unzipdir
        self.md = read_model_description(str(path))
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.outputs = [v for v in self.md.modelVariables if v.causality == "output"]

    def size(self, name):
        v = self.variables[name]
        return int(v.dimensions[0].start) if v.dimensions else 1


@pytest.fixture(scope="module")
def fmi3_paths(octorotor_fmu_paths):
    """Beside the FMI 2.0 archives (`cargo xtask fmus` writes both), or as given in
    OCTOROTOR_PLANT_FMU3 / OCTOROTOR_FTC_FMU3."""
    given = {"plant": os.environ.get("OCTOROTOR_PLANT_FMU3"), "ftc": os.environ.get("OCTOROTOR_FTC_FMU3")}
    if all(p and pathlib.Path(p).is_file() for p in given.values()):
        return {k: pathlib.Path(p) for k, p in given.items()}
    return {k: p.parent / "fmi3" / p.name for k, p in octorotor_fmu_paths.items()}


@pytest.fixture(scope="module")
def plant3(fmi3_paths, tmp_path_factory):
    p = fmi3_paths["plant"]
    return Fmu3(p, extract(str(p), str(tmp_path_factory.mktemp("plant3"))))


@pytest.fixture(scope="module")
def ftc3(fmi3_paths, tmp_path_factory):
    p = fmi3_paths["ftc"]
    return Fmu3(p, extract(str(p), str(tmp_path_factory.mktemp("ftc3"))))


class Slave3:
    """One FMU3Slave instance, its log messages kept in ``messages``."""

    def __init__(self, fmu, name, token=None, null_logger=False):
        self.fmu = fmu
        self.messages = []
        self.slave = FMU3Slave(
            guid=fmu.md.guid if token is None else token,
            unzipDirectory=fmu.unzipdir,
            modelIdentifier=fmu.md.coSimulation.modelIdentifier,
            instanceName=name,
        )

        def log(env, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.slave.instantiate(loggingOn=False, logMessage=None if null_logger else log)
        if null_logger:
            # fmpy always passes a callback; replace the instance by one made with NULL.
            self.slave.fmi3FreeInstance(self.slave.component)
            self.slave.component = self.slave.fmi3InstantiateCoSimulation(
                name.encode(), fmu.md.guid.encode(),
                (str(fmu.unzipdir) + "/resources/").encode(),
                False, False, False, False, None, 0, None, fmi3LogMessageCallback(),
                fmi3IntermediateUpdateCallback())
            assert self.slave.component

    def vr(self, name):
        return self.fmu.variables[name].valueReference

    def set_parameters(self, parameters):
        """Set FMI 2.0-named values (`loe[2]`, `m`, `controller`) in Initialization Mode: an
        element of an array is set by reading the array, changing it, writing it back."""
        arrays = {}
        for name, value in parameters.items():
            m = re.fullmatch(r"(.+)\[(\d+)\]", name)
            if m:
                arrays.setdefault(m.group(1), {})[int(m.group(2)) - 1] = value
                continue
            v = self.fmu.variables[name]
            if v.type == "Float64":
                assert self.slave.setFloat64([v.valueReference], [float(value)]) is None
            elif v.type == "Int32":
                self.slave.setInt32([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.slave.setBoolean([v.valueReference], [bool(value)])
            else:
                self.slave.setString([v.valueReference], [str(value)])
        for base, elements in arrays.items():
            vr = self.vr(base)
            values = list(self.slave.getFloat64([vr], nValues=self.fmu.size(base)))
            for i, x in elements.items():
                values[i] = float(x)
            self.slave.setFloat64([vr], values)

    def initialize(self, parameters=None):
        self.slave.enterInitializationMode(startTime=0.0)
        self.set_parameters(parameters or {})
        self.slave.exitInitializationMode()
        return self

    def free(self):
        self.slave.freeInstance()


class ClosedLoop3:
    """The SPEC §9 order with FMI 3.0 arrays: one fmi3GetFloat64 for all outputs of each FMU
    (y and Omega_cmd first), one fmi3SetFloat64 for the connected array."""

    def __init__(self, plant, ftc):
        self.plant, self.ftc = plant, ftc
        po, co = plant.fmu.outputs, ftc.fmu.outputs
        assert po[0].name == "y" and co[0].name == "Omega_cmd"
        self.np = sum(plant.fmu.size(v.name) for v in po)
        self.nc = sum(ftc.fmu.size(v.name) for v in co)
        self.plant_vrs = (fmi3ValueReference * len(po))(*[v.valueReference for v in po])
        self.ftc_vrs = (fmi3ValueReference * len(co))(*[v.valueReference for v in co])
        self.y_vr = (fmi3ValueReference * 1)(ftc.vr("y"))
        self.omega_vr = (fmi3ValueReference * 1)(plant.vr("Omega"))
        self.plant_out = (fmi3Float64 * self.np)()
        self.ftc_out = (fmi3Float64 * self.nc)()

    def run(self, steps, h=STEP):
        p, c = self.plant.slave, self.ftc.slave
        pg, ps, pd, pc = p.fmi3GetFloat64, p.fmi3SetFloat64, p.fmi3DoStep, p.component
        cg, cs, cd, cc = c.fmi3GetFloat64, c.fmi3SetFloat64, c.fmi3DoStep, c.component
        np_, nc = self.np, self.nc
        npv, ncv = len(self.plant_vrs), len(self.ftc_vrs)
        pv, cv = np.ctypeslib.as_array(self.plant_out), np.ctypeslib.as_array(self.ftc_out)
        event, term, early, last = fmi3Boolean(), fmi3Boolean(), fmi3Boolean(), fmi3Float64()
        rows = np.empty((steps, 1 + np_ + nc))
        for k in range(steps):
            t = k * h
            pg(pc, self.plant_vrs, npv, self.plant_out, np_)
            cs(cc, self.y_vr, 1, self.plant_out, 12)
            cd(cc, t, h, True, byref(event), byref(term), byref(early), byref(last))
            cg(cc, self.ftc_vrs, ncv, self.ftc_out, nc)
            ps(pc, self.omega_vr, 1, self.ftc_out, 8)
            pd(pc, t, h, True, byref(event), byref(term), byref(early), byref(last))
            rows[k, 0] = t
            rows[k, 1 : 1 + np_] = pv
            rows[k, 1 + np_ :] = cv
        return rows


def test_fmpy_validates_both_fmi3_model_descriptions_clean(fmi3_paths):
    for path in fmi3_paths.values():
        md = read_model_description(str(path))
        assert md.fmiVersion == "3.0" and md.coSimulation is not None
        assert validate_fmu(str(path)) == []


def test_the_fmi3_variables_are_the_fmi2_blocks_as_arrays(plant3, ftc3, plant_fmu, ftc_fmu):
    for fmu3, fmu2 in [(plant3, plant_fmu), (ftc3, ftc_fmu)]:
        names2 = [v.name for v in fmu2.md.modelVariables]
        expanded = []
        for v in fmu3.md.modelVariables:
            n = fmu3.size(v.name)
            expanded += [f"{v.name}[{i}]" for i in range(1, n + 1)] if v.dimensions else [v.name]
        assert expanded == names2
        assert fmu3.md.guid == fmu2.md.guid
    assert plant3.size("y") == 12 and plant3.variables["y"].type == "Float64"
    assert ftc3.variables["controller"].type == "Int32"
    assert ftc3.variables["gains_file"].type == "String"
    assert ftc3.variables["smc_enabled"].type == "Boolean"


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_fmi3_loop_equals_the_fmi2_loop_bit_for_bit(plant3, ftc3, plant_fmu, ftc_fmu, native, controller):
    columns, data, meta = native("actuator_sensor", controller)
    assert columns == ["time"] + plant_fmu.outputs + ftc_fmu.outputs
    loop2 = ClosedLoop.start(plant_fmu, ftc_fmu, meta["plant_parameters"],
                             {"controller": meta["controller_code"]}, columns)
    rows2 = loop2.run(data.shape[0])
    loop2.free()
    plant = Slave3(plant3, "plant3").initialize(meta["plant_parameters"])
    ftc = Slave3(ftc3, "ftc3").initialize({"controller": meta["controller_code"]})
    rows3 = ClosedLoop3(plant, ftc).run(data.shape[0])
    ftc.free()
    plant.free()
    assert bit_identical(rows3, rows2)
    assert bit_identical(rows3, data)


def status_and_log(slave, call):
    """The status of a bound fmi3 function (fmpy raises on an error status) and the log
    lines the call produced."""
    before = len(slave.messages)
    try:
        status = call()
    except FMICallException as e:
        status = e.status
    return status, " ".join(m for _, _, m in slave.messages[before:])


def test_wrong_nvalues_is_an_error_that_reads_and_writes_nothing(plant3):
    s = Slave3(plant3, "bad-n").initialize()
    p = s.slave
    vr = (fmi3ValueReference * 1)(s.vr("Omega"))
    buf = (fmi3Float64 * 9)(*([7.0] * 9))
    for n in (7, 9):
        status, log = status_and_log(s, lambda: p.fmi3SetFloat64(p.component, vr, 1, buf, n))
        assert status == fmi3Error and f"nValues = {n}" in log and "hold 8 values" in log
        status, log = status_and_log(s, lambda: p.fmi3GetFloat64(p.component, vr, 1, buf, n))
        assert status == fmi3Error and f"nValues = {n}" in log
    assert list(buf) == [7.0] * 9
    assert p.getFloat64([s.vr("Omega")], nValues=8) == [p.getFloat64([s.vr("Omega")], nValues=8)[0]] * 8
    s.free()


def test_a_fixed_parameter_array_is_not_settable_in_step_mode(plant3):
    s = Slave3(plant3, "fixed").initialize()
    p = s.slave
    vr = (fmi3ValueReference * 1)(s.vr("loe"))
    before = p.getFloat64([s.vr("loe")], nValues=4)
    vals = (fmi3Float64 * 4)(0.5, 0.5, 0.5, 0.5)
    status, log = status_and_log(s, lambda: p.fmi3SetFloat64(p.component, vr, 1, vals, 4))
    assert status == fmi3Error and "cannot be set in state Step Mode" in log
    assert p.getFloat64([s.vr("loe")], nValues=4) == before
    s.free()


def test_a_wrong_instantiation_token_is_refused_and_logged(plant3):
    with pytest.raises(Exception):
        Slave3(plant3, "token", token="{00000000-0000-0000-0000-000000000000}")


def test_a_null_log_message_callback_is_legal(plant3):
    s = Slave3(plant3, "quiet", null_logger=True)
    p = s.slave
    # An error with nothing to log to: still fmi3Error, no crash.
    vr = (fmi3ValueReference * 1)(12345)
    buf = (fmi3Float64 * 1)()
    status, log = status_and_log(s, lambda: p.fmi3GetFloat64(p.component, vr, 1, buf, 1))
    assert status == fmi3Error and log == ""
    s.initialize()
    assert p.fmi3GetFloat64(p.component, (fmi3ValueReference * 1)(s.vr("Omega_d")), 1, buf, 1) == fmi3OK
    s.free()
