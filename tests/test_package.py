"""The package stands alone: a wheel built from the sources, installed outside the
repository, runs a named scene with its own packaged scenes and materials; a study's
own params/ folder comes before the packaged defaults."""

import shutil
import subprocess
import sys

import pytest
import xarray as xr
from conftest import ROOT

from solver.output import run_parameters


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The wheel's contents alone in a folder put first on the path (the dependencies
    come from the test environment; the repository is not on the path)."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(ROOT / name, src)
    shutil.copytree(ROOT / "solver", src / "solver",
                    ignore=shutil.ignore_patterns("__pycache__"))
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                        "--no-build-isolation", "-q", "-w", str(tmp / "dist"), str(src)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    (wheel,) = (tmp / "dist").glob("*.whl")
    site = tmp / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q",
                        "--target", str(site), str(wheel)], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    work = tmp / "elsewhere"
    work.mkdir()
    return site, work


def in_site(site, work, *args):
    env = {"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin", "HOME": str(work),
           "NUMBA_CACHE_DIR": str(work / ".numba")}
    return subprocess.run([sys.executable, *args], cwd=work, env=env, capture_output=True,
                          text=True, timeout=600)


def test_wheel_runs_a_named_scene_outside_the_repository(installed):
    site, work = installed
    r = in_site(site, work, "-c", "import solver; print(solver.__file__)")
    assert r.returncode == 0 and r.stdout.startswith(str(site)), r.stdout + r.stderr
    r = in_site(site, work, "-m", "solver", "run", "settled_bed", "--out", "out", "--dp",
                "0.02", "--t-end", "0.02", "--no-progress")
    assert r.returncode == 0, r.stderr[-2000:]
    with xr.open_dataset(work / "out" / "run.nc") as ds:
        params = run_parameters(ds)
        assert params["sediment.material"] == "pvc"  # the packaged materials table
        assert params["sediment.friction_angle_deg"] == 31.0
    r = in_site(site, work, "-m", "solver", "--version")
    assert r.returncode == 0 and r.stdout.split()[-1] == __import__("solver").__version__


def test_study_params_come_before_the_packaged_scene(installed):
    site, work = installed
    scenes = work / "params" / "scenes"
    scenes.mkdir(parents=True)
    text = (ROOT / "solver" / "data" / "scenes" / "still_water.yaml").read_text()
    (scenes / "still_water.yaml").write_text(text + "\nwater: {density: 1025.0}\n")
    r = in_site(site, work, "-m", "solver", "run", "still_water", "--out", "own", "--dp",
                "0.05", "--t-end", "0.02", "--no-progress")
    assert r.returncode == 0, r.stderr[-2000:]
    with xr.open_dataset(work / "own" / "run.nc") as ds:
        assert run_parameters(ds)["water.density"] == 1025.0
    # a misspelt name is answered with the nearest scene there is
    r = in_site(site, work, "-m", "solver", "run", "stil_water", "--out", "x")
    assert r.returncode == 2 and "did you mean 'still_water'" in r.stderr
    assert not (work / "x").exists()
