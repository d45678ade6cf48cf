"""The two octorotor FMUs as files: fmpy's validation, the archive layout, the shipped binaries'
dynamic dependencies, units and descriptions, and simulate_fmu on each FMU alone."""

import os
import pathlib
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parent.parent

# Real variables that are dimensionless on purpose (factors, scales, mixed-unit signals).
UNITLESS = {
    "octorotor_plant": {f"loe[{i}]" for i in range(1, 5)} | {f"rotor_loe[{i}]" for i in range(1, 9)},
    "octorotor_ftc": {f"delta[{i}]" for i in range(1, 5)}
    | {"rho_bar", "gamma_scale", "sigma_scale", "eta_s", "rho_p", "k_rho", "rho_bar_max", "filter_zeta"}
    | {"envelope_thrust_ratio_min", "envelope_thrust_ratio_max", "envelope_safety_factor"},
}


@pytest.fixture(params=["plant", "ftc"])
def fmu(request, plant_fmu, ftc_fmu):
    return {"plant": plant_fmu, "ftc": ftc_fmu}[request.param]


def test_validate_fmu_reports_no_problems(fmu):
    assert validate_fmu(str(fmu.path)) == []


def test_the_archive_has_the_binary_model_description_documentation_and_resources(fmu):
    identifier = fmu.md.coSimulation.modelIdentifier
    with zipfile.ZipFile(fmu.path) as z:
        names = set(z.namelist())
        xml = z.read("modelDescription.xml").decode()
        doc = z.read("documentation/index.html").decode()
        # `cargo xtask test` packages every default platform and says which; a standalone run
        # packages linux64 only (conftest.py).
        platforms = os.environ.get("OCTOFTC_EXPECT_PLATFORMS", "linux64").split(",")
        suffix = {"linux64": "so", "win64": "dll", "darwin64": "dylib", "aarch64-linux": "so"}
        binaries = {f"binaries/{p}/{identifier}.{suffix[p]}" for p in platforms}
        expected = {"modelDescription.xml", "documentation/index.html"} | binaries
        if identifier == "octorotor_ftc":
            expected.add("resources/gains.toml")
            assert z.read("resources/gains.toml") == (ROOT / "ftc/gains/default.toml").read_bytes()
        assert names == expected
    committed = (ROOT / "modelDescription" / f"{identifier}.xml").read_text()
    assert xml == committed, "the shipped modelDescription.xml is the committed one"
    assert "What the model is" in doc
    for name in ["y[3]", "m"] if identifier == "octorotor_plant" else ["Omega_cmd[1]", "controller"]:
        assert f"<code>{name}</code>" in doc
    assert "rad/s" in doc


def test_the_shipped_binary_needs_only_glibc_s_libraries(fmu):
    identifier = fmu.md.coSimulation.modelIdentifier
    so = pathlib.Path(fmu.unzipdir) / "binaries" / "linux64" / f"{identifier}.so"
    text = subprocess.run(["readelf", "-d", str(so)], check=True, capture_output=True, text=True).stdout
    needed = [line.split("[")[1].split("]")[0] for line in text.splitlines() if "(NEEDED)" in line]
    assert needed, text
    # zig links against the glibc 2.17 stubs, where pthread and dl are libraries of their own.
    allowed = ("libc.so.", "libm.so.", "libpthread.so.", "libdl.so.", "libgcc_s.so.", "ld-linux")
    assert all(lib.startswith(allowed) for lib in needed), needed
    assert not any("blas" in lib or "lapack" in lib for lib in needed)


GLIBC_FLOOR = (2, 17)


def glibc_versions_needed(binary: pathlib.Path) -> list:
    """The GLIBC_x.y versions in the ELF file's version-needs section (what the loader checks)."""
    text = subprocess.run(["readelf", "--version-info", "--wide", str(binary)],
                          check=True, capture_output=True, text=True).stdout
    needs = text.split("Version needs section", 1)
    assert len(needs) == 2, f"{binary} has no version needs:\n{text}"
    names = [w for w in needs[1].split() if w.startswith("GLIBC_")]
    assert "GLIBC_PRIVATE" not in names, binary
    return sorted({tuple(int(n) for n in name[len("GLIBC_"):].split(".")[:2]) for name in names})


def test_every_linux_binary_needs_no_glibc_newer_than_2_17(fmu):
    # Every ELF file in both archives (FMI 2.0 and FMI 3.0) of the FMU: linux64/x86_64-linux and,
    # when cross-built, aarch64-linux (docs/fmi.md, "The glibc floor").
    identifier = fmu.md.coSimulation.modelIdentifier
    fmi3 = pathlib.Path(fmu.path).parent / "fmi3" / f"{identifier}.fmu"
    checked = []
    for archive in [pathlib.Path(fmu.path)] + ([fmi3] if fmi3.exists() else []):
        with zipfile.ZipFile(archive) as z:
            for name in z.namelist():
                if name.startswith("binaries/") and name.endswith(".so"):
                    out = pathlib.Path(fmu.unzipdir).parent / "glibc-check" / archive.stem / name
                    out.parent.mkdir(parents=True, exist_ok=True)
                    out.write_bytes(z.read(name))
                    assert out.read_bytes()[:4] == b"\x7fELF", name
                    newest = glibc_versions_needed(out)[-1]
                    assert newest <= GLIBC_FLOOR, f"{archive.name}:{name} needs GLIBC_{newest}"
                    checked.append(name)
    assert any("/linux64/" in n or "/x86_64-linux/" in n for n in checked), checked


def test_every_variable_is_described_and_every_dimensional_real_has_a_unit(fmu):
    identifier = fmu.md.coSimulation.modelIdentifier
    unitless = UNITLESS[identifier]
    for v in fmu.md.modelVariables:
        assert v.description, f"{v.name} has no description"
        if v.type == "Real":
            if v.name in unitless:
                assert v.unit is None, f"{v.name} is dimensionless"
            else:
                assert v.unit, f"{v.name} has no unit"


def test_no_output_depends_directly_on_an_input(fmu):
    outputs = {u.variable.name: u.dependencies for u in fmu.md.outputs}
    assert set(outputs) == set(fmu.outputs)
    assert all(deps == [] for deps in outputs.values())


def test_the_plant_alone_climbs_as_constant_thrust_predicts(plant_fmu):
    omega = 470.0
    names = [f"Omega[{i}]" for i in range(1, 9)]
    signal = np.array([(0.0,) + (omega,) * 8, (5.0,) + (omega,) * 8],
                      dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    res = simulate_fmu(
        str(plant_fmu.path), stop_time=2.0, output_interval=0.01, input=signal,
        start_values={"sensor_bias[3]": 0.1, "sensor_t0[3]": 1.0},
        output=["x_true[3]", "y[3]", "x_true[1]", "Omega_actual[1]", "Omega_d"],
    )
    t = res["time"]
    assert len(t) == 201 and abs(t[-1] - 2.0) < 1e-12
    m, g, b = 1.64, 9.81, 1e-5
    a = 8 * b * omega**2 / m - g
    # RK4 is exact on a constant acceleration (the printed rotor map gives no torque here).
    assert np.max(np.abs(res["x_true[3]"] - 0.5 * a * t**2)) < 1e-9
    assert np.all(res["x_true[1]"] == 0.0)
    assert np.all(res["Omega_actual[1]"][1:] == omega)
    assert np.all(res["Omega_d"] == 0.0)
    bias = res["y[3]"] - res["x_true[3]"]
    assert np.all(bias[t < 1.0 - 1e-9] == 0.0)
    assert np.max(np.abs(bias[t >= 1.0 - 1e-9] - 0.1)) < 1e-12


@pytest.mark.parametrize("controller, stop_time", [(0, 3.0), (4, 10.0)])
def test_the_controller_alone_runs_on_its_builtin_reference(ftc_fmu, controller, stop_time):
    # Nothing is connected to y or ref. Open loop, the observer-based controllers' fault
    # estimates grow without bound (the "plant" never responds; measured: non-finite at 6.8 s),
    # so the proposed law runs 3 s; the nominal law has no estimator and runs 10 s.
    res = simulate_fmu(
        str(ftc_fmu.path), stop_time=stop_time, output_interval=0.01,
        start_values={"controller": controller},
        output=["Omega_cmd[1]", "x_ref[1]", "u[1]"],
    )
    t = res["time"]
    assert len(t) == round(stop_time / 0.01) + 1
    hover = (1.64 * 9.81 / (8 * 1e-5)) ** 0.5
    assert abs(res["Omega_cmd[1]"][0] - hover) < 1e-9, "hover before the first step (SPEC §9)"
    assert np.all(np.isfinite(res["u[1]"])) and np.max(np.abs(res["u[1]"])) > 0.1
    # The filtered altitude reference follows the SPEC §8 step 0 -> 2 m on [1, 4] s.
    z_ref = res["x_ref[1]"]
    assert np.all(z_ref[t <= 1.0] == 0.0)
    assert np.all(np.diff(z_ref) >= -1e-12)
    if stop_time >= 10.0:
        assert abs(z_ref[-1] - 2.0) < 1e-6
