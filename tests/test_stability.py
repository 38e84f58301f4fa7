"""Stability at the extremes: the study cases, the knobs at their limits, a long run,
bitwise reproducibility. Each run either completes within the guards or stops with the
documented StabilityError; accepted ranges are enforced at input."""

import functools
import math

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT, run_scene, series
from helpers import by_pid, water_hammer_bound

from dam_scour.engine.simulation import Simulation
from dam_scour.errors import InputError, StabilityError
from dam_scour.scene import load_scene

GRID = pd.read_csv(ROOT / "params" / "study_grid.tsv", sep="\t")
CASES = [(r.apron_length_mm / 1000, r.barrier_height_mm / 1000) for r in GRID.itertuples()]


def assert_sound(sim, rec, water_density_error=0.03, bulk_only=False):
    """The guards a completed run must satisfy. The water density error is below
    water_density_error for every particle, or with bulk_only for the bulk (99.9 % of
    the water particles), every particle then within the water-hammer bound: a jet's
    impact compresses the particles that hit by v_n / c0, which at the study's c0 =
    20 sqrt(g H0) and speeds up to 1.25 x Ritter's reaches 4-6 %."""
    assert series(rec, "n_outside").max() == 0
    for key in ("water_mass", "sediment_mass"):
        if key in rec.series:
            m = series(rec, key)
            assert np.all(m == m[0]), key
    centroid = ("carried_sediment_x", "carried_sediment_z")
    for key, values in rec.series.items():
        if key not in centroid:
            assert np.all(np.isfinite(np.asarray(values, dtype=float))), key
    if "carried_sediment_area" in rec.series:
        # the centroid of the carried sediment exists exactly where some is carried
        carried = series(rec, "carried_sediment_area") > 0
        for key in centroid:
            assert np.array_equal(np.isfinite(series(rec, key)), carried), key
    assert np.all(np.isfinite(sim.p.x)) and np.all(np.isfinite(sim.p.z))
    peak = series(rec, "max_density_error_water").max()
    if bulk_only:
        assert series(rec, "density_error_water_p999").max() < water_density_error
        assert peak <= water_hammer_bound(sim)
    else:
        assert peak < water_density_error


@pytest.mark.parametrize("L, H", CASES)
def test_study_cases_start_soundly(L, H):
    """All 15 study cases at the coarsest dp the 25 mm barrier allows (0.0125 m), 0.15 s
    (the full 2 s of each is the slow test below and the default snakemake run)."""
    sim, rec, _ = run_scene("study_case", [f"apron.length={L}", f"barrier.height={H}"],
                            dp=0.0125, t_end=0.15)
    assert_sound(sim, rec)


@pytest.mark.slow
@pytest.mark.parametrize("L, H", CASES)
def test_study_cases_full_run(L, H):
    sim, rec, _ = run_scene("study_case", [f"apron.length={L}", f"barrier.height={H}"],
                            dp=0.0125)
    assert_sound(sim, rec, bulk_only=True)


@pytest.mark.slow
def test_tallest_barrier_at_fine_resolution():
    sim, rec, _ = run_scene("study_case", ["barrier.height=0.1"], dp=0.00625)
    assert_sound(sim, rec, bulk_only=True)


@pytest.mark.parametrize("overrides, dp", [
    (["physics.cfl=0.7", "barrier.height=0.1"], 0.02),  # the largest CFL accepted
    (["physics.coefsound=10", "barrier.height=0.1"], 0.02),  # the softest sound speed
    (["physics.coefh=0.75", "barrier.height=0.1"], 0.02),  # the narrowest kernel
    (["barrier.height=0.025"], 0.0125),  # the barrier only two particles tall
])
def test_knobs_at_their_limits(overrides, dp):
    """A knob at the end of its accepted range must run: a StabilityError here means the
    accepted range is too wide, and fails the test. The run must also be sound, with
    the water's density error within the run's own guard."""
    sim, rec, _ = run_scene("study_case", overrides, dp=dp, t_end=0.8)
    assert sim.t == pytest.approx(0.8)
    assert_sound(sim, rec, water_density_error=sim.model.density_error_limit)


@pytest.mark.parametrize("override, parameter", [
    ("physics.cfl=0.75", "physics.cfl"),
    ("physics.cfl=0", "physics.cfl"),
    ("physics.coefsound=0", "physics.coefsound"),
    ("physics.coefsound=500", "physics.coefsound"),
    ("physics.coefh=3", "physics.coefh"),
    ("physics.delta=2", "physics.delta"),
])
def test_out_of_range_knobs_are_rejected(override, parameter):
    with pytest.raises(InputError) as err:
        load_scene("study_case", [override])
    assert err.value.parameter == parameter


def test_barrier_under_two_particles_is_rejected():
    with pytest.raises(InputError) as err:
        Simulation(load_scene("study_case", ["barrier.height=0.025"], dp=0.02))
    assert err.value.parameter == "solids.barrier.z"


def test_guard_stops_a_blown_up_run_with_a_clear_error():
    """A run pushed past its validity must stop with StabilityError naming the cure,
    not write garbage: a tight density-error limit trips on the first impact."""
    with pytest.raises(StabilityError, match="physics.density_error_limit"):
        run_scene("dam_break_ko", ["physics.density_error_limit=0.004"], dp=0.0146)


def test_stability_error_exits_3_and_writes_nothing(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "unstable"
    r = subprocess.run([sys.executable, "-m", "dam_scour", "run", "dam_break_ko", "--out",
                        str(out), "--dp", "0.0146", "--no-progress",
                        "--set", "physics.density_error_limit=0.004"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 3 and "unstable" in r.stderr
    assert not (out / "run.nc").exists()


def _long_run(t_end, dp, extra=()):
    sim, rec, _ = run_scene("study_case", ["barrier.height=0", *extra], dp=dp, t_end=t_end)
    energy = series(rec, "kinetic_energy") + series(rec, "potential_energy")
    assert energy.max() <= 1.01 * energy[0]
    assert_sound(sim, rec, water_density_error=0.05)
    return sim, rec


def test_long_run_short_variant():
    """3 s at dp = 0.025: energy never above 1.01 x its initial value."""
    _long_run(3.0, 0.025)


@functools.lru_cache(maxsize=2)
def _ten_seconds(unyielded="viscous"):
    return _long_run(10.0, 0.02, [f"sediment.unyielded={unyielded}"])


@pytest.mark.slow
def test_long_run_ten_seconds():
    """10 s at dp = 0.02: energy bounded, the water comes to rest (kinetic energy below
    2 % of its peak)."""
    sim, rec = _ten_seconds()
    ke = series(rec, "kinetic_energy")
    assert ke[-1] < 0.02 * ke.max()


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the unyielded bed creeps as a mu0 = 1000 mu_B fluid "
                   "squeezed by the surge (lower half of the bed: median 25 mm in 1 s, "
                   "0.16 m in 10 s at dp = 0.02) and piles up at the end wall")
def test_long_run_bed_far_downstream_stays():
    """No drift of the bed beyond the scour zone (the viscous unyielded option)."""
    _assert_far_bed_stays(*_ten_seconds())


@pytest.mark.slow
def test_long_run_bed_far_downstream_stays_with_rigid_unyielded_sediment():
    """The same 10 s run with sediment.unyielded = rigid: energy bounded, water at rest,
    and the bed beyond the scour zone stays."""
    sim, rec = _ten_seconds("rigid")
    ke = series(rec, "kinetic_energy")
    assert ke[-1] < 0.02 * ke.max()
    _assert_far_bed_stays(sim, rec)


def _assert_far_bed_stays(sim, rec, dp=0.02):
    """The bed beyond the scour zone does not drift: the sediment that starts in the last
    0.3 m of the bed moves less than one dp (median over its particles), and the lower
    half of the whole bed less than one dp. Its surface level is no measure of drift:
    `bed_elevation` counts bed-fraction sediment carried in the water above the bed as bed
    (README, known limitations), and a 9 cm clump of it sloshes over the last 0.3 m."""
    start = Simulation(sim.scene).p  # t = 0: particles in pid order
    sed = start.is_fluid & (start.phase == 1)
    far = sed & (start.x > rec.x.max() - 0.3)
    moved = np.hypot(by_pid(sim.p, "x")[far] - start.x[far], by_pid(sim.p, "z")[far] - start.z[far])
    assert far.sum() > 20 and np.median(moved) < dp
    assert series(rec, "deep_bed_displacement").max() < dp


def test_bitwise_reproducible():
    """Same scene, same threads, same machine: identical data."""
    runs = [run_scene("study_case", ["barrier.height=0.05"], dp=0.025, t_end=0.2)[1]
            for _ in range(2)]
    for key in runs[0].series:
        assert np.array_equal(np.asarray(runs[0].series[key]),
                              np.asarray(runs[1].series[key]), equal_nan=True), key
    for key in runs[0].profiles:
        assert np.array_equal(np.asarray(runs[0].profiles[key]),
                              np.asarray(runs[1].profiles[key]), equal_nan=True), key
    assert math.isfinite(runs[0].series["max_scour_depth_history"][-1])


def test_one_and_two_threads_give_identical_runs(tmp_path):
    """Every kernel gathers into the particle it updates (no racing sums), so the thread
    count does not change a bit of the result (sediment included)."""
    import subprocess
    import sys

    import xarray as xr

    runs = []
    for k in (1, 2):
        out = tmp_path / f"t{k}"
        r = subprocess.run([sys.executable, "-m", "dam_scour", "run", "settled_bed", "--dp", "0.02",
                            "--t-end", "0.1", "--threads", str(k), "--out", str(out)],
                           capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, r.stderr
        runs.append(xr.open_dataset(out / "run.nc").load())
    assert runs[0].attrs["n_steps"] > 10
    for name in runs[0].data_vars:
        np.testing.assert_array_equal(runs[0][name].values, runs[1][name].values, err_msg=name)
