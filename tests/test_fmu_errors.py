"""Bad calls and bad values: each is fmi2Error with a logged reason, leaves the instance exactly
as it was (a continuation equals that of an instance that never saw the bad call), and never
crashes the host; parameters are refused with a message naming the variable."""

import json
import pathlib
import subprocess
import sys
import textwrap

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error

from harness import Slave

H = 1e-3
TESTS = pathlib.Path(__file__).resolve().parent


def expect_error(call, *args, **kwargs):
    with pytest.raises(FMICallException) as e:
        call(*args, **kwargs)
    assert e.value.status == fmi2Error, f"status {e.value.status}, not fmi2Error"


# ---- the plant and the controller driven alone, with deterministic inputs ------------------


def plant_inputs(k):
    return [450.0 + 5.0 * ((k + i) % 3) for i in range(8)]


def controller_inputs(k):
    y = [0.0] * 12
    y[2] = 1e-4 * k
    y[3] = 1e-3 * ((k % 50) - 25)
    y[8] = 0.1
    return y


CASES = {
    "plant": ("Omega", 8, plant_inputs, {"loe[2]": 0.5, "loe_t0[2]": 0.05, "noise_std[3]": 0.01}),
    "ftc": ("y", 12, controller_inputs, {"controller": 0}),
}


class Driven:
    """An initialized instance stepped with the inputs of its case."""

    def __init__(self, fmu, case, name, slave=None):
        self.base, self.n, self.inputs, parameters = CASES[case]
        self.s = slave if slave is not None else Slave(fmu, name).initialize(parameters)
        self.input_vrs = [self.s.vr(f"{self.base}[{i}]") for i in range(1, self.n + 1)]
        self.output_vrs = [fmu.vrs[n] for n in fmu.outputs]
        self.k = 0

    def run(self, steps):
        for _ in range(steps):
            self.s.slave.setReal(self.input_vrs, self.inputs(self.k))
            self.s.slave.doStep(currentCommunicationPoint=self.k * H, communicationStepSize=H)
            self.k += 1
        return self.s.slave.getReal(self.output_vrs)


@pytest.fixture(params=["plant", "ftc"])
def case(request, plant_fmu, ftc_fmu):
    return request.param, {"plant": plant_fmu, "ftc": ftc_fmu}[request.param]


def test_a_wrong_guid_fails_to_instantiate(case):
    _, fmu = case
    messages = []
    with pytest.raises(Exception, match="Failed to instantiate"):
        Slave(fmu, "wrong-guid", guid="{00000000-0000-0000-0000-000000000000}", messages=messages)
    assert any("GUID" in text for _, _, text in messages), messages
    Slave(fmu, "right-guid").free()  # the library is still usable


def test_out_of_order_calls_are_errors_and_change_nothing(case):
    name, fmu = case
    early = Slave(fmu, "early")
    f = early.slave
    expect_error(f.doStep, currentCommunicationPoint=0.0, communicationStepSize=H)
    expect_error(f.exitInitializationMode)
    expect_error(f.getReal, [fmu.vrs[fmu.outputs[0]]])  # no outputs before initialization
    expect_error(f.terminate)
    assert "Illegal call sequence" in early.log_text()
    # After the errors it initializes and runs exactly as a fresh instance.
    early.initialize(CASES[name][3])
    expect_error(f.enterInitializationMode)
    expect_error(f.exitInitializationMode)
    expect_error(f.setupExperiment, startTime=0.0)
    reference = Driven(fmu, name, "reference")
    assert Driven(fmu, name, "early", slave=early).run(200) == reference.run(200)
    for s in (early, reference.s):
        s.free()


def test_nan_inputs_zero_steps_and_unknown_references_are_errors_that_change_nothing(case):
    name, fmu = case
    good, bad = Driven(fmu, name, "good"), Driven(fmu, name, "bad")
    assert good.run(100) == bad.run(100)
    f, vr_in = bad.s.slave, bad.input_vrs
    t = bad.k * H
    for value in (float("nan"), float("inf"), -float("inf")):
        expect_error(f.setReal, [vr_in[2]], [value])
    expect_error(f.setReal, vr_in[:3], [1.0, float("nan"), 2.0])  # no partial write
    for step in (0.0, -H, float("nan"), float("inf")):
        expect_error(f.doStep, currentCommunicationPoint=t, communicationStepSize=step)
    expect_error(f.doStep, currentCommunicationPoint=t + 0.5, communicationStepSize=H)
    expect_error(f.doStep, currentCommunicationPoint=float("nan"), communicationStepSize=H)
    expect_error(f.getReal, [999_999])
    expect_error(f.getReal, [vr_in[0], 999_999])
    expect_error(f.setReal, [999_999], [1.0])
    expect_error(f.setInteger, [vr_in[0]], [1])  # a Real's vr used as an Integer
    expect_error(f.setReal, [bad.s.vr("m")], [2.0])  # a fixed parameter after initialization
    log = bad.s.log_text()
    for reason in ("not finite", "communicationStepSize", "currentCommunicationPoint",
                   "unknown value reference 999999", "cannot be set"):
        assert reason in log, f"{reason!r} not in the log:\n{log}"
    # The held inputs and the state are untouched: both continue identically.
    assert bad.s.slave.getReal(bad.output_vrs) == good.s.slave.getReal(good.output_vrs)
    assert bad.run(300) == good.run(300)
    good.s.free()
    bad.s.free()


RISKY = textwrap.dedent('''
    """Bad pointers and arguments through the raw C ABI; prints the statuses if it survives."""
    import ctypes, json, sys
    from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p
    from fmpy.fmi2 import defaultCallbacks
    so, guid, vr_real, vr_out = sys.argv[1], sys.argv[2].encode(), int(sys.argv[3]), int(sys.argv[4])
    lib = ctypes.CDLL(so)
    def fn(name, restype, *argtypes):
        f = getattr(lib, name)
        f.restype, f.argtypes = restype, list(argtypes)
        return f
    instantiate = fn("fmi2Instantiate", c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_void_p, c_int, c_int)
    setup = fn("fmi2SetupExperiment", c_int, c_void_p, c_int, c_double, c_double, c_int, c_double)
    enter = fn("fmi2EnterInitializationMode", c_int, c_void_p)
    exit_ = fn("fmi2ExitInitializationMode", c_int, c_void_p)
    do_step = fn("fmi2DoStep", c_int, c_void_p, c_double, c_double, c_int)
    get_real = fn("fmi2GetReal", c_int, c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double))
    set_real = fn("fmi2SetReal", c_int, c_void_p, POINTER(c_uint), c_size_t, POINTER(c_double))
    set_state = fn("fmi2SetFMUstate", c_int, c_void_p, c_void_p)
    free_state = fn("fmi2FreeFMUstate", c_int, c_void_p, POINTER(c_void_p))
    deserialize = fn("fmi2DeSerializeFMUstate", c_int, c_void_p, c_char_p, c_size_t, POINTER(c_void_p))
    logging = fn("fmi2SetDebugLogging", c_int, c_void_p, c_int, c_size_t, POINTER(c_char_p))
    free_instance = fn("fmi2FreeInstance", None, c_void_p)
    cb = byref(defaultCallbacks)
    out = {}
    out["no callbacks"] = instantiate(b"x", 1, guid, None, None, 0, 0) is None
    out["model exchange"] = instantiate(b"x", 0, guid, None, cb, 0, 0) is None
    out["NULL name"] = instantiate(None, 1, guid, None, cb, 0, 0) is None
    c = instantiate(b"risky", 1, guid, None, cb, 0, 0)
    assert c
    assert setup(c, 0, 0.0, 0.0, 0, 0.0) == 0 and enter(c) == 0 and exit_(c) == 0
    vr = (c_uint * 1)(vr_out)
    value = (c_double * 1)()
    out["step on NULL"] = do_step(None, 0.0, 1e-3, 1)
    out["get, NULL vr array"] = get_real(c, None, 1, value)
    out["get, NULL value array"] = get_real(c, vr, 1, None)
    out["set, NULL arrays"] = set_real(c, None, 5, None)
    bogus = ctypes.create_string_buffer(256)
    out["set a foreign FMUstate"] = set_state(c, ctypes.cast(bogus, c_void_p))
    p = c_void_p(ctypes.addressof(bogus))
    out["free a foreign FMUstate"] = free_state(c, byref(p))
    state = c_void_p()
    out["deserialize garbage"] = deserialize(c, b"\\x00" * 200, 200, byref(state))
    out["deserialize NULL"] = deserialize(c, None, 10, byref(state))
    names = (c_char_p * 1)(b"noSuchCategory")
    out["unknown log category"] = logging(c, 1, 1, names)
    out["good step afterwards"] = do_step(c, 0.0, 1e-3, 1)
    free_instance(c)
    free_instance(None)
    print(json.dumps(out))
''')


def test_bad_pointers_through_the_raw_c_abi_never_crash_the_host(case, tmp_path):
    name, fmu = case
    script = tmp_path / "risky.py"
    script.write_text(RISKY)
    identifier = fmu.md.coSimulation.modelIdentifier
    so = pathlib.Path(fmu.unzipdir) / "binaries" / "linux64" / f"{identifier}.so"
    done = subprocess.run(
        [sys.executable, str(script), str(so), fmu.md.guid, "0", str(fmu.vrs[fmu.outputs[0]])],
        capture_output=True, text=True, timeout=60,
    )
    assert done.returncode == 0, f"the host process died:\n{done.stdout}\n{done.stderr}"
    statuses = json.loads(done.stdout.strip().splitlines()[-1])
    assert statuses.pop("good step afterwards") == 0
    for call, result in statuses.items():
        assert result in (True, fmi2Error), f"{call}: {result}"


def test_instances_are_freed_in_any_order_and_the_others_keep_working(plant_fmu, ftc_fmu):
    plants = [Driven(plant_fmu, "plant", f"plant-{i}") for i in range(3)]
    ftcs = [Driven(ftc_fmu, "ftc", f"ftc-{i}") for i in range(3)]
    # An instance freed with FMUstates outstanding frees them too.
    plants[1].s.slave.getFMUstate()
    ftcs[2].s.slave.getFMUstate()
    alive = plants + ftcs
    for victim in (plants[1], ftcs[0], ftcs[2], plants[0], plants[2], ftcs[1]):
        for d in alive:
            d.run(50)
        victim.s.free()
        alive.remove(victim)
        same_kind = [d for d in alive if d.base == victim.base]
        results = [d.run(50) for d in same_kind]
        assert all(r == results[0] for r in results), "identical instances stay identical"


# ---- parameters ------------------------------------------------------------------------


def test_a_negative_mass_is_refused_with_a_message_naming_it(plant_fmu, ftc_fmu):
    for fmu in (plant_fmu, ftc_fmu):
        s = Slave(fmu, "mass")
        s.slave.setupExperiment(startTime=0.0)
        expect_error(s.slave.setReal, [s.vr("m")], [-1.64])
        assert '"m"' in s.log_text() and "outside" in s.log_text(), s.log_text()
        s.free()


def test_a_loss_of_effectiveness_above_one_is_refused_with_a_message_naming_it(plant_fmu):
    s = Slave(plant_fmu, "loe")
    expect_error(s.slave.setReal, [s.vr("loe[1]")], [1.5])
    expect_error(s.slave.setReal, [s.vr("rotor_loe[8]")], [-0.1])
    assert '"loe[1]"' in s.log_text() and '"rotor_loe[8]"' in s.log_text()
    s.free()


def test_a_limit_the_table_cannot_express_fails_initialization_by_name(plant_fmu, ftc_fmu):
    for fmu in (plant_fmu, ftc_fmu):
        s = Slave(fmu, "omega-max")
        s.slave.setupExperiment(startTime=0.0)
        s.set({"Omega_max": 400.0})  # below the hover speed of 448 rad/s
        s.slave.enterInitializationMode()
        expect_error(s.slave.exitInitializationMode)
        assert "`Omega_max`" in s.log_text() and "hover" in s.log_text(), s.log_text()
        # Still in initialization mode: fix the value and go on.
        s.set({"Omega_max": 800.0})
        s.slave.exitInitializationMode()
        s.free()


def test_a_controller_code_outside_0_to_4_is_refused(ftc_fmu):
    s = Slave(ftc_fmu, "code")
    expect_error(s.slave.setInteger, [s.vr("controller")], [5])
    assert '"controller"' in s.log_text()
    s.free()


def test_a_gains_file_for_another_plant_is_refused_unless_allowed(ftc_fmu, xtask, tmp_path):
    plant = tmp_path / "heavier.toml"
    plant.write_text(
        "m = 1.8\ng = 9.81\nIxx = 0.044\nIyy = 0.044\nIzz = 0.088\nJr = 9e-5\n"
        "b = 1e-5\nd = 3e-7\nl = 0.4\nOmega_max = 800.0\n"
    )
    gains = tmp_path / "heavier-gains.toml"
    xtask("gains", "--plant", str(plant), "--out", str(gains), capture=True)

    refused = Slave(ftc_fmu, "refused")
    refused.slave.setupExperiment(startTime=0.0)
    refused.set({"gains_file": str(gains)})
    refused.slave.enterInitializationMode()
    expect_error(refused.slave.exitInitializationMode)
    log = refused.log_text()
    assert f'gains_file = "{gains}"' in log and "m = 1.64 (file: 1.8)" in log, log

    # The file is good for the plant it was made for ...
    matching = Slave(ftc_fmu, "matching").initialize({"gains_file": str(gains), "m": 1.8})
    assert "uncertified" not in matching.log_text()
    # ... and accepted for another with allow_gains_mismatch, logged as uncertified.
    allowed = Slave(ftc_fmu, "allowed").initialize(
        {"gains_file": str(gains), "allow_gains_mismatch": True})
    assert "uncertified" in allowed.log_text()
    for s in (refused, matching, allowed):
        s.free()


def test_the_controller_reads_its_bundled_gains_through_the_resource_location(ftc_fmu):
    s = Slave(ftc_fmu, "bundled").initialize()
    assert "initialised with the bundled gains file" in s.log_text(), s.log_text()
    s.free()
