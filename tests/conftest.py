"""Shared pytest fixtures: build and package the fmi2 test FMU.

The FMU is found or built like this:
  1. if the environment variable FMI2_FIXTURE_FMU names an existing file, that file is used;
  2. otherwise `cargo build -p fmi2_fixture` builds the binary and the packaging tool
     `fmi2-pack` (crate fmi2, feature "package") writes
     `<cargo target dir>/fmu-fixture/fmi2_fixture.fmu`, reading modelDescription.xml from the
     binary itself. Cargo's own up-to-date checks keep repeated runs fast.
"""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _cargo(*args, capture=False):
    return subprocess.run(
        ["cargo", *args], cwd=ROOT, check=True, text=True,
        stdout=subprocess.PIPE if capture else None,
    )


def _xtask(*args, capture=False):
    """`cargo xtask ARGS`, or the xtask binary named by OCTOFTC_XTASK (`cargo xtask test` names
    itself, so the suite does not ask cargo to check or rebuild xtask under other settings)."""
    given = os.environ.get("OCTOFTC_XTASK")
    command = [given, *args] if given and pathlib.Path(given).is_file() else ["cargo", "xtask", *args]
    return subprocess.run(
        command, cwd=ROOT, check=True, text=True,
        stdout=subprocess.PIPE if capture else None,
    )


def _target_dir() -> pathlib.Path:
    meta = _cargo("metadata", "--format-version", "1", "--no-deps", capture=True).stdout
    return pathlib.Path(json.loads(meta)["target_directory"])


@pytest.fixture(scope="session")
def fixture_fmu() -> pathlib.Path:
    given = os.environ.get("FMI2_FIXTURE_FMU")
    if given and pathlib.Path(given).is_file():
        return pathlib.Path(given)
    target = _target_dir()
    _cargo("build", "--quiet", "-p", "fmi2_fixture")
    out = target / "fmu-fixture" / "fmi2_fixture.fmu"
    prose = target / "fmu-fixture" / "prose.html"
    prose.parent.mkdir(parents=True, exist_ok=True)
    prose.write_text("<p>Damped spring-mass used to test the fmi2 export layer.</p>\n")
    _cargo(
        "run", "--quiet", "-p", "fmi2", "--features", "package", "--bin", "fmi2-pack", "--",
        "--binary", str(target / "debug" / "libfmi2_fixture.so"),
        "--out", str(out), "--prose", str(prose),
    )
    return out


# ---- the octorotor FMUs --------------------------------------------------------------------


class ExtractedFmu:
    """A packaged FMU, extracted once per session, with its variables by name."""

    def __init__(self, path: pathlib.Path, unzipdir: str):
        from fmpy import read_model_description

        self.path = path
        self.unzipdir = unzipdir
        self.md = read_model_description(str(path))
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.vrs = {v.name: v.valueReference for v in self.md.modelVariables}
        self.outputs = [v.name for v in self.md.modelVariables if v.causality == "output"]


@pytest.fixture(scope="session")
def octorotor_fmu_paths() -> dict:
    """target/fmu/octorotor_{plant,ftc}.fmu. `cargo xtask test` builds them first and names them
    in OCTOROTOR_PLANT_FMU and OCTOROTOR_FTC_FMU; standalone, `cargo xtask fmus` (re)builds
    them (incremental: a no-op when they are up to date)."""
    given = {
        "plant": os.environ.get("OCTOROTOR_PLANT_FMU"),
        "ftc": os.environ.get("OCTOROTOR_FTC_FMU"),
    }
    if all(p and pathlib.Path(p).is_file() for p in given.values()):
        return {k: pathlib.Path(p) for k, p in given.items()}
    _xtask("fmus", "--platform", "linux64")
    fmu_dir = _target_dir() / "fmu"
    return {"plant": fmu_dir / "octorotor_plant.fmu", "ftc": fmu_dir / "octorotor_ftc.fmu"}


@pytest.fixture(scope="session")
def plant_fmu(octorotor_fmu_paths, tmp_path_factory) -> ExtractedFmu:
    from fmpy import extract

    path = octorotor_fmu_paths["plant"]
    return ExtractedFmu(path, extract(str(path), str(tmp_path_factory.mktemp("plant_fmu"))))


@pytest.fixture(scope="session")
def ftc_fmu(octorotor_fmu_paths, tmp_path_factory) -> ExtractedFmu:
    from fmpy import extract

    path = octorotor_fmu_paths["ftc"]
    return ExtractedFmu(path, extract(str(path), str(tmp_path_factory.mktemp("ftc_fmu"))))


@pytest.fixture(scope="session")
def native(tmp_path_factory):
    """native(scenario, controller, duration=None) -> (columns, data, meta): the native loop's
    run, written by `cargo xtask native` and read back (the CSV, ~40 MB for 25 s, is deleted
    once loaded)."""
    import harness

    out_dir = tmp_path_factory.mktemp("native")

    def run(scenario, controller, duration=None):
        out = out_dir / f"{scenario}-{controller}-{duration}.csv"
        args = ["native", "--scenario", scenario, "--controller", controller,
                "--out", str(out)]
        if duration is not None:
            args += ["--duration", repr(duration)]
        _xtask(*args, capture=True)
        loaded = harness.load_native(out)
        out.unlink()
        return loaded

    return run


@pytest.fixture(scope="session")
def xtask():
    """xtask(*args, capture=False): `cargo xtask ARGS` (or OCTOFTC_XTASK's binary) in the
    workspace (check=True)."""
    return _xtask


@pytest.fixture(scope="session")
def cargo():
    """cargo(*args, capture=False): run cargo in the workspace (check=True)."""
    return _cargo


@pytest.fixture(scope="session")
def octoftc_ssp(octorotor_fmu_paths) -> pathlib.Path:
    """target/fmu/octoftc.ssp, written by `cargo xtask fmus` beside the FMUs."""
    path = octorotor_fmu_paths["plant"].parent / "octoftc.ssp"
    if not path.is_file():
        _xtask("fmus", "--platform", "linux64")
    return path


@pytest.fixture(scope="session")
def octoftc(octorotor_fmu_paths, tmp_path_factory):
    """octoftc(*args) -> CompletedProcess: the runner binary (OCTOFTC_BIN, as `cargo xtask test`
    names the one its test build made, or `cargo build -p octoftc`), run with the packaged FMUs."""
    given = os.environ.get("OCTOFTC_BIN")
    if given and pathlib.Path(given).is_file():
        binary = pathlib.Path(given)
    else:
        _cargo("build", "--quiet", "-p", "octoftc")
        binary = _target_dir() / "debug" / "octoftc"
    env = dict(os.environ)
    env["OCTOROTOR_PLANT_FMU"] = str(octorotor_fmu_paths["plant"])
    env["OCTOROTOR_FTC_FMU"] = str(octorotor_fmu_paths["ftc"])

    def run(*args):
        return subprocess.run([str(binary), *args], env=env, check=True, text=True,
                              capture_output=True)

    return run
