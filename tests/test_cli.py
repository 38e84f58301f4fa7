"""Command line: run writes a CF dataset; bad input exits 2 naming the parameter and
writes nothing; bench prints the JSON object of docs/interfaces.md."""

import json
import os
import stat
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr
import yaml

from dam_scour.engine.simulation import PARTS
from dam_scour.output import run_parameters


def solver(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "dam_scour", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=600)


def test_run_writes_cf_dataset(tmp_path):
    out = tmp_path / "run"
    # dp 0.025 (0.2-0.3 s of time loop): at 0.05 the loop took 0.1 s, and one 12 ms
    # pause of a busy machine was enough to fail the time accounting below
    r = solver("run", "still_water", "--out", str(out), "--dp", "0.025", "--t-end", "0.1",
               "--set", "time.output_interval=0.05", "--threads", "1")
    assert r.returncode == 0, r.stderr
    ds = xr.open_dataset(out / "run.nc")
    assert list(ds.time.values) == pytest.approx([0.0, 0.05, 0.1])
    for name in ("front_position", "free_surface_elevation", "water_mass", "kinetic_energy",
                 "potential_energy", "max_speed", "max_density_error", "floor_pressure"):
        assert name in ds
    for name, var in {**ds.data_vars, **ds.coords}.items():
        assert "units" in var.attrs and "long_name" in var.attrs, name
    assert ds.attrs["Conventions"] == "CF-1.8"
    params = run_parameters(ds)
    assert params["tank.length"] == 1.0
    assert params["resolution.dp"] == 0.025
    assert not [k for k in ds.attrs if "." in k]  # CF attribute names hold no dots
    for key in ("dp", "n_particles", "n_steps", "wall_time_s", "solver_version",
                "config_sha256", "history"):
        assert key in ds.attrs
    assert ds.free_surface_elevation.dims == ("time", "x")
    # the timed parts of the steps account for the run's wall time: all but the Python
    # loop between them (1-2 % in a run this small; 10 % leaves room for a pause of the
    # machine of some 20 ms)
    parts = sum(ds.attrs[f"time_{p}_s"] for p in PARTS)
    assert 0.9 * ds.attrs["wall_time_s"] <= parts <= ds.attrs["wall_time_s"]
    assert (out / "scene.resolved.yaml").exists()


def test_set_overrides_derived_geometry(tmp_path):
    """--set column.width changes the tank too (tank.length = 4 * column.width)."""
    out = tmp_path / "ko"
    r = solver("run", "dam_break_ko", "--out", str(out), "--set", "column.width=0.2",
               "--dp", "0.02", "--t-end", "0.02", "--no-progress")
    assert r.returncode == 0, r.stderr
    ds = xr.open_dataset(out / "run.nc")
    params = run_parameters(ds)
    assert params["column.width"] == 0.2
    assert params["tank.length"] == pytest.approx(0.8)


BAD = [
    (["--set", "physics.cfl=0.9"], "physics.cfl"),
    (["--set", "physics.nonsense=1"], "physics.nonsense"),
    (["--set", "tank.length=-1"], "tank.length"),
    (["--set", "tank.height=0"], "tank.height"),
    (["--set", "fluid.water.z=[0, 0.7]"], "fluid.water.z"),
    (["--set", "fluid.water.x=[-0.1, 0.5]"], "fluid.water.x"),
    (["--set", "fluid.water.z=[0, 0.015]"], "fluid.water.z"),  # thinner than 2 dp
    (["--dp", "0.2"], "resolution.dp"),
    (["--dp", "-0.01"], "--dp"),
    (["--dp", "abc"], "--dp"),
    (["--dp", "nan"], "--dp"),
    (["--dp", "5"], "resolution.dp"),
    (["--set", "probe.x=abc"], "probe.x"),
    (["--set", "nothing.here=3"], "nothing.here"),
]


@pytest.mark.parametrize("extra, parameter", BAD)
def test_bad_input_exits_2_naming_the_parameter(tmp_path, extra, parameter):
    out = tmp_path / "bad"
    r = solver("run", "still_water", "--out", str(out), "--no-progress", *extra)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and parameter in lines[0], r.stderr
    assert not out.exists()


def test_missing_scene_file(tmp_path):
    r = solver("run", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "SCENE" in r.stderr
    assert not (tmp_path / "o").exists()


def test_unknown_key_in_scene_file(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text("tank: {length: 1, height: 1, colour: red}\n"
                     "fluid: {w: {x: [0, 0.5], z: [0, 0.5]}}\nresolution: {dp: 0.05}\n"
                     "time: {t_end: 0.1}\n")
    r = solver("run", str(scene), "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "tank.colour" in r.stderr
    assert not (tmp_path / "o").exists()


def test_bench_prints_interface_json():
    r = solver("bench", "--scene", "still_water", "--dp", "0.05", "--steps", "5",
               "--threads", "1", "--repeats", "1", "--json")
    assert r.returncode == 0, r.stderr
    result = json.loads(r.stdout)
    for key in ("scene", "dp", "particles", "steps", "force_evaluations", "threads", "wall_s",
                "particle_steps_per_s", "particle_evals_per_s", "jit_s", "peak_rss_mb"):
        assert key in result
    assert result["integrator"] == "symplectic"  # still_water keeps the global default
    assert result["force_evaluations"] == 2 * result["steps"]
    assert result["particle_evals_per_s"] == pytest.approx(
        result["particles"] * result["force_evaluations"] / result["wall_s"])


@pytest.mark.parametrize("tf", ["0", "-1", "nan"])
def test_bench_refuses_a_bad_end_time(tf):
    r = solver("bench", "--compare-pysph", "--tf", tf)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "--tf" in lines[0], r.stderr


def test_snapshots_are_vtk_particles(tmp_path):
    import meshio

    out = tmp_path / "snap"
    r = solver("run", "still_water", "--out", str(out), "--dp", "0.05", "--t-end", "0.1",
               "--set", "time.output_interval=0.05", "--snapshots", "--no-progress")
    assert r.returncode == 0, r.stderr
    files = sorted((out / "particles").glob("*.vtu"))
    assert len(files) == 3
    mesh = meshio.read(files[-1])
    ds = xr.open_dataset(out / "run.nc")
    assert len(mesh.points) == ds.attrs["n_particles"]
    assert {"id", "velocity", "density", "pressure", "phase", "held"} <= set(mesh.point_data)
    assert sorted(mesh.point_data["id"]) == list(range(len(mesh.points)))
    # the ParaView collection names every snapshot with its physical time
    import xml.etree.ElementTree as ET

    sets = ET.parse(out / "particles.pvd").getroot().find("Collection").findall("DataSet")
    assert [float(d.get("timestep")) for d in sets] == pytest.approx([0.0, 0.05, 0.1])
    assert [(out / d.get("file")).resolve() for d in sets] == [f.resolve() for f in files]
    assert not list(out.glob(".particles.*"))  # no staging folder left


@pytest.mark.parametrize("args, parameter", [
    (["study_case", "--reach", "2.0", "1.0"], "--reach"),
    (["study_case", "--every", "0"], "--every"),
    (["still_water"], "scene"),
    (["study_case", "--set", "apron.lenght=1"], "apron.lenght"),
])
def test_transport_split_refuses_bad_input_in_one_line(capsys, args, parameter):
    """python -m dam_scour.analysis.transport: exit 2 and one `error:` line naming the
    parameter, before any step is run (nothing is printed on stdout)."""
    from dam_scour.analysis.transport import main

    assert main(args + ["--t-end", "0.01"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.startswith(f"error: {parameter}") and err.count("\n") == 1


@pytest.mark.parametrize("umask", [0o022, 0o002])
def test_results_take_the_users_umask(tmp_path, umask):
    """run.nc and particles/ come from temporary names (mkstemp and mkdtemp make them
    0600 and 0700); a colleague in the same group must read them as any other file the
    user writes, under either umask."""
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "dam_scour", "run", "still_water", "--out",
                        str(out), "--dp", "0.05", "--t-end", "0.05", "--snapshots",
                        "--no-progress"], capture_output=True, text=True, timeout=600,
                       preexec_fn=lambda: os.umask(umask))
    assert r.returncode == 0, r.stderr
    for name, full in (("run.nc", 0o666), ("scene.resolved.yaml", 0o666),
                       ("particles.pvd", 0o666), ("particles", 0o777)):
        mode = stat.S_IMODE((out / name).stat().st_mode)
        assert mode == full & ~umask, (name, oct(mode))


def test_the_resolved_scene_reproduces_its_run(tmp_path):
    """scene.resolved.yaml is a scene: run again, it is the same configuration (the same
    config_sha256) and gives the same run, bit for bit. In one process, so that both runs
    use the same compiled kernels."""
    from dam_scour.run import execute

    first, again = tmp_path / "first", tmp_path / "again"
    overrides = ["resolution.dp=0.025", "time.t_end=0.1", "time.output_interval=0.05",
                 "barrier.height=0.05", "realization.seed=11"]
    execute("study_case", first, overrides)
    resolved = yaml.safe_load((first / "scene.resolved.yaml").read_text())
    barrier = resolved["solids"]["barrier"]  # numbers, where the scene has expressions
    assert all(isinstance(v, float) for v in barrier["x"] + barrier["z"]), barrier
    execute(str(first / "scene.resolved.yaml"), again)
    a, b = xr.open_dataset(first / "run.nc"), xr.open_dataset(again / "run.nc")
    assert a.attrs["config_sha256"] == b.attrs["config_sha256"]
    assert a.attrs["n_steps"] == b.attrs["n_steps"] > 0
    for name in a.data_vars:
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    # a run that moved: the water front advanced (0.1 s is before the surge reaches the
    # bed at this dp, so the bed itself is still at rest)
    assert float(a.front_position[-1]) > float(a.front_position[0])


def test_a_warning_is_one_line(tmp_path):
    """A run's warnings read as one line each, without the Python source line under them
    (the Mach warning, made to fire by a low physics.mach_warning)."""
    r = solver("run", "dam_break_ko", "--out", str(tmp_path / "o"), "--dp", "0.02",
               "--t-end", "0.05", "--set", "physics.mach_warning=0.001", "--no-progress")
    assert r.returncode == 0, r.stderr
    lines = [line for line in r.stderr.splitlines() if "max|u|/c0" in line]
    assert len(lines) == 1 and lines[0].startswith("RuntimeWarning: max|u|/c0"), r.stderr
    assert "self._guard()" not in r.stderr and "warnings.warn" not in r.stderr


def test_frames_do_not_change_the_run_and_animate_writes_them(tmp_path):
    """--snapshots --frame-interval writes a frame at t = 0 and at the first step past
    each multiple of the interval, and the run is the same, bit for bit, as one without
    frames (in one process: the same compiled kernels). animate turns the frames into a
    GIF with one image per frame; bad input is one line, exit 2, and no file."""
    from PIL import Image

    from dam_scour.run import execute

    overrides = ["resolution.dp=0.025", "time.t_end=0.2", "time.output_interval=0.1",
                 "barrier.height=0.05", "realization.seed=3"]
    plain, framed = tmp_path / "plain", tmp_path / "framed"
    execute("study_case", plain, overrides)
    execute("study_case", framed, overrides, snapshots=True, frame_interval=0.04)
    a, b = xr.open_dataset(plain / "run.nc"), xr.open_dataset(framed / "run.nc")
    assert a.attrs["n_steps"] == b.attrs["n_steps"]
    for name in a.data_vars:
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    frames = sorted((framed / "particles").glob("*.vtu"))
    assert len(frames) == 6  # t = 0, and past 0.04, 0.08, 0.12, 0.16, 0.2
    r = solver("animate", str(framed), "--out", str(tmp_path / "run.gif"))
    assert r.returncode == 0, r.stderr
    with Image.open(tmp_path / "run.gif") as gif:
        assert gif.n_frames == 6
    for args, parameter in (([str(plain)], "RUN_DIR"),
                            ([str(framed), "--out", str(tmp_path / "x.avi")], "--out")):
        r = solver("animate", *args)
        assert r.returncode == 2 and r.stderr.startswith(f"error: {parameter}:"), r.stderr
        assert len(r.stderr.strip().splitlines()) == 1
    assert not (plain / "animation.gif").exists() and not (tmp_path / "x.avi").exists()
