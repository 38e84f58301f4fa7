"""The flume check (dam_scour/analysis/flume.py): the model's steady uniform flow over a
bed of the flume's grain against the measured runs of Meyer-Peter & Mueller (1948).

The bands are the data's own scatter or a stated physical bound (analysis.flume.bands),
never the result. Today the default closures fall outside all three (docs/validation.md,
"The flume": the particle bed resists the flow about twice as much as the flume's bed,
the wall law reads half of the stress the water loses, and the flux is a tenth of the
measured). Those three checks are strict expected failures until the closures are fixed:
they fail the suite the moment the model enters a band, so that the marker is removed
and the band, never widened, becomes an assertion.
"""

import math

import numpy as np
import pytest
import yaml
from conftest import ROOT

from dam_scour.analysis.flume import (
    STEADY_SHARE,
    VelocityProfile,
    admission_table,
    bands,
    flume_runs,
    geometric_summary,
    laminar_viscosity,
    reference_velocity,
    run_flume,
    settle_time,
    steady_window,
    turbulent_mean_viscosity,
)

KNOWN_GAP = pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "the default closures fail the flume check (issue 49 item 2: one rough-wall "
    "function for the water's friction and the bed's stress)"))


def test_the_packaged_runs_are_the_compilation():
    """The copy holds the compiled rows (105, of which 104 lie above theta = 0.047), nine
    of them light (rho_s = 1250 kg/m3, d = 5.2 mm), and reproduces the compilation's own
    summary: the measured q* is on average 0.31 of 8 (theta - 0.047)^1.5 over the runs
    above that threshold and 0.36 over the light ones (geometric means, as stated with
    the data, to the two digits given there)."""
    data = flume_runs()
    assert len(data) == 105 and data.index.is_unique
    light = data[data.rho_s == 1250.0]
    assert list(light.index) == list(range(1076, 1085))
    assert set(light.d_mm) == {5.2}
    moving = data[data.shields > 0.047]
    mpm = 8.0 * (moving.shields - 0.047) ** 1.5
    ratio = geometric_summary(moving.q_star / mpm)["geometric_mean"]
    assert abs(ratio - 0.31) < 0.015
    light = moving[moving.rho_s == 1250.0]
    ratio = geometric_summary(light.q_star / (8.0 * (light.shields - 0.047) ** 1.5))
    assert abs(ratio["geometric_mean"] - 0.36) < 0.015


def test_the_reference_velocity_removes_the_side_walls_share():
    """U_ref = U sqrt(rho g h S / tau_bed): the compiled bed stress is 0.70-0.99 of the
    depth-slope product (the side walls carry the rest), so a flow without walls and the
    same bed friction is 1.00-1.20 times as fast as the flume's."""
    data = flume_runs()
    ratio = np.array([reference_velocity(r) / r.velocity for _, r in data.iterrows()])
    assert np.all((ratio >= 1.0) & (ratio <= 1.2)), ratio


def test_steady_window_tells_a_rising_flow_from_a_level_one():
    """The steady test on synthetic series: U = tanh(t / 5) over 30 s is level in its last
    third (a rise of 1 %, 2 % above the third before), over 10 s it is not (24 % above
    the third before), and says so; U = 1 - exp(-t / 9) over 30 s rises by only 8 % within its last
    third but is 17 % above the third before: still creeping to its level."""
    import pandas as pd
    t = np.arange(0.0, 30.01, 0.5)
    _, steady, why = steady_window(pd.DataFrame({"time": t, "velocity": np.tanh(t / 5)}))
    assert steady and why == ""
    creeping = pd.DataFrame({"time": t, "velocity": 1.0 - np.exp(-t / 9)})
    _, steady, why = steady_window(creeping)
    assert not steady and "above" in why
    t = t[t <= 10.0]
    _, steady, why = steady_window(pd.DataFrame({"time": t, "velocity": np.tanh(t / 5)}))
    assert not steady and "24 % above" in why


def test_the_resistance_viscosities_are_those_of_their_profiles():
    """The two viscosities of the resistance table against their profiles integrated
    numerically (an independent reading of the same definitions): the laminar film
    u(z) = g S (h z - z^2 / 2) / nu, whose depth mean gives nu back, and the parabolic
    eddy viscosity kappa u* z (1 - z / h), whose depth mean is kappa u* h / 6. Both to
    the quadrature's error (1e-6 with 20 001 points)."""
    from scipy.integrate import trapezoid
    g, S, h, nu, kappa = 9.81, 0.00638, 0.05, 1.8e-4, 0.41
    z = np.linspace(0.0, h, 20001)
    u = g * S * (h * z - 0.5 * z * z) / nu
    assert laminar_viscosity(trapezoid(u, z) / h, h, S) == pytest.approx(nu, rel=1e-6)
    u_star = np.sqrt(g * h * S)
    nu_t = kappa * u_star * z * (1.0 - z / h)
    assert turbulent_mean_viscosity(h, S, kappa) == pytest.approx(trapezoid(nu_t, z) / h,
                                                                  rel=1e-6)


def test_the_admission_rule_admits_only_a_variant_inside_every_band():
    """admission_table on made-up scores at the middle and the edges of the bands: a
    variant whose three geometric means lie inside is admitted; one whose flow is 0.6
    of the flume's is not, for the velocity alone; the quadratic drag's stress is read
    from its own estimator (here outside while the log law's is inside); a variant with
    no steady run is not admitted whatever its ratios; unsteady runs do not count."""
    import pandas as pd
    b = bands()
    mid = {k: math.sqrt(lo * hi) for k, (lo, hi) in b.items()}

    def run(variant, velocity=mid["velocity"], log_law=mid["stress"], drag=mid["stress"],
            flux=mid["flux"], steady=True):
        return {"variant": variant, "velocity_ratio": velocity, "tau_log_law_ratio": log_law,
                "tau_quadratic_drag_ratio": drag, "q_star_ratio": flux, "steady": steady}
    scores = pd.DataFrame([
        run("good"), run("good", flux=0.9 * b["flux"][1]),
        run("good", velocity=0.01, steady=False),  # left out: not steady
        run("slow_flow", velocity=0.6), run("slow_flow", velocity=0.6),
        run("drag", drag=0.5 * b["stress"][0]),
        run("never_steady", steady=False)])
    variants = {"good": [], "slow_flow": ["sediment.bedload=nielsen"],
                "drag": ["sediment.bed_shear=quadratic_drag"], "never_steady": []}
    table = admission_table(scores, variants).set_index("variant")
    assert table.loc["good", "admitted"] and table.loc["good", "steady_runs"] == 2
    assert table.loc["good", "runs"] == 3
    assert not table.loc["slow_flow", "admitted"] and table.loc["slow_flow", "why"] == "velocity"
    assert table.loc["slow_flow", "velocity_ratio"] == pytest.approx(0.6)
    assert not table.loc["drag", "admitted"] and table.loc["drag", "why"] == "stress"
    assert not table.loc["never_steady", "admitted"]
    assert table.loc["never_steady", "why"] == "no steady run"


@pytest.fixture(scope="module")
def light_run():
    """Run 1083 (light grain, h = 0.051 m, S = 0.00638, theta = 0.228), the default
    closures at dp 5 mm, to its settle time (29 s): level from about 8 s in the model.
    One thread, as the workflow's flume runs: the same realization as the record (the
    model's U swings by +-5-10 % about its level, so another realization may end a
    swing in the window). Returns (score, series, the velocity profile of the window)."""
    import numba
    row = flume_runs().loc[1083]
    profile = VelocityProfile(start=settle_time(row) * (1.0 - STEADY_SHARE))
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        score, series = run_flume(1083, dp=0.005, profile=profile)
    finally:
        numba.set_num_threads(threads)
    return score, series, profile.table(row.slope)


def test_the_light_run_keeps_its_water(light_run):
    """The water neither leaks nor piles up: its depth is the depth it started at. The
    default closures' flow over the moving bed wanders by 10-15 % between windows
    (docs/sediment_model.md, 3b), so whether it is steady at the check's 29 s depends on
    the realization, and is reported in its score, not asserted; the wall function's
    run over a fixed bed below must be steady."""
    _, series, _ = light_run
    assert np.ptp(series.depth) < 1e-3 * series.depth.iloc[0]


def test_the_light_run_shears_at_every_depth(light_run):
    """In a steady channel flow the shear stress rho g S (z_s - z) is positive at every
    depth below the surface, so u grows with height from the bed to the surface: in
    every layer filled with water (90 % of the fullest), between the bed and the
    surface layer. The layers' mean u, weighted by particle count, is also the
    series' volume-weighted U to within 5 % (the water's density varies by under 1 %;
    the difference is the partly filled layers at the bed and the surface)."""
    score, _, profile = light_run
    full = profile[profile.water_share > 0.9]
    assert len(full) >= 6  # the 51 mm of water: ten layers of 5 mm
    assert np.all(np.diff(full.u) > 0.0), full.u.round(3).tolist()
    mean = np.sum(profile.u * profile.water_share) / profile.water_share.sum()
    assert mean == pytest.approx(score["velocity"], rel=0.05)


@KNOWN_GAP
def test_the_light_run_has_a_log_layer_at_the_bed(light_run):
    """A turbulent channel's eddy viscosity kappa u* z (1 - z / h) grows from the bed,
    where the log law gives most of the velocity: over the lowest tenth of the depth
    (the lowest layer of water, 5 mm of 51) its mean is 0.047 kappa u* h, 0.19 of its
    value at mid-depth (0.25 kappa u* h); under half, allowing for the layers' width.
    The model's effective viscosity is instead about one value from the bed up
    (docs/closures.md, "Admission by measurement")."""
    _, _, profile = light_run
    water = profile[profile.water_share > 0.5].reset_index(drop=True)
    near_bed = water.effective_viscosity.iloc[0]
    mid_depth = water.effective_viscosity.iloc[len(water) // 2]
    assert near_bed < 0.5 * mid_depth


@KNOWN_GAP
def test_the_light_run_has_the_flume_s_resistance(light_run):
    lo, hi = bands()["velocity"]
    assert lo <= light_run[0]["velocity_ratio"] <= hi


@KNOWN_GAP
def test_the_light_run_s_wall_law_reads_the_momentum_balance(light_run):
    lo, hi = bands()["stress"]
    assert lo <= light_run[0]["tau_log_law_ratio"] <= hi


@KNOWN_GAP
def test_the_light_run_carries_the_measured_flux(light_run):
    lo, hi = bands()["flux"]
    assert lo <= light_run[0]["q_star_ratio"] <= hi


@pytest.fixture(scope="module")
def fixed_bed_run():
    """Run 1083 under the wall function (sediment.bed_condition = wall_function) over a
    bed the flow never releases (critical Shields number 1: a fixed bed of the grain's
    roughness), to the check's settle time, one thread. Returns its score."""
    import numba
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        score, _ = run_flume(1083, dp=0.005, overrides=[
            "sediment.bed_condition=wall_function", "sediment.critical_shields=1.0"])
    finally:
        numba.set_num_threads(threads)
    return score


def test_over_a_fixed_bed_the_wall_function_has_the_flume_s_resistance(fixed_bed_run):
    """The depth-mean velocity is emergent: the log law sets only the stress between
    the bed and the water's first layer, the SPH momentum transport the profile above.
    The flume's bed moved (theta = 0.23); held here, it asks whether a rough wall of
    the grain's k_s (2.5 d) gives the flume's resistance: the velocity band, the runs'
    own scatter about their resistance law."""
    assert fixed_bed_run["steady"], fixed_bed_run["why"]
    lo, hi = bands()["velocity"]
    assert lo <= fixed_bed_run["velocity_ratio"] <= hi


def test_over_a_fixed_bed_the_wall_function_s_stress_is_the_momentum_balance(
        fixed_bed_run):
    """In steady uniform flow the bed carries rho g h S. The wall function's stress is
    what the water's first layer loses to the bed, so it is the momentum balance only if
    nothing else (the pair forces with the grains) takes the water's momentum: the
    stress band. The log law read 1-8 cm above the same flow is not the water's loss
    (1.44 of the balance on this run, outside the band)."""
    lo, hi = bands()["stress"]
    assert lo <= fixed_bed_run["tau_bed_ratio"] <= hi


@pytest.mark.slow
@KNOWN_GAP
def test_every_flume_run_of_the_study_config_is_inside_its_bands():
    """The full set of params/study.yaml's flume.runs (snakemake --cores 2 flume_check
    makes the same runs for docs/validation.md): every run steady, and the geometric
    mean of each ratio inside its band."""
    config = yaml.safe_load((ROOT / "params" / "study.yaml").read_text())["flume"]
    scores = [run_flume(r, dp=config["dp"])[0] for r in config["runs"]]
    assert all(s["steady"] for s in scores), [s["why"] for s in scores]
    b = bands()
    for column, band in (("velocity_ratio", b["velocity"]),
                         ("tau_log_law_ratio", b["stress"]),
                         ("q_star_ratio", b["flux"])):
        mean = geometric_summary([s[column] for s in scores])["geometric_mean"]
        assert band[0] <= mean <= band[1], (column, mean)


# the study's PVC (Fraccarollo & Capart 2002) and its critical stress written out from
# Soulsby & Whitehouse (1997): theta_c = 0.0428, (rho_s - rho) g d theta_c = 0.79 Pa
PVC_DENSITY, PVC_DIAMETER = 1540.0, 0.0035
PVC_CRITICAL_STRESS = 0.0428 * (PVC_DENSITY - 1000.0) * 9.81 * PVC_DIAMETER


@pytest.mark.slow
@pytest.mark.parametrize("share, moves", [
    pytest.param(0.7, False, marks=KNOWN_GAP), (1.5, True)])
def test_the_bed_moves_from_the_shields_stress_of_the_flow_s_momentum_balance(share,
                                                                             moves):
    """Onset of motion read from the flow's momentum balance, not from the model's wall
    law: the PVC under a flow 5 cm deep, started at rest, whose drive rho g h S is
    `share` of tau_c, run to the drive's settle time (3 U / g S of the log law's
    velocity at that stress, 16 s at least). A flow started from rest under a constant
    drive approaches its terminal speed from below, so the stress on the bed never
    exceeds rho g h S: at 0.7 tau_c no grain may be released at any time. At 1.5 tau_c
    the bed must move: grains released and a mean flux downstream over the last third.
    Measured at 0.7 tau_c (dp 5 mm): the wall law reads 1.0-1.5 Pa from 36 s on, twice
    the drive's 0.56 Pa, while the water still accelerates, and the whole top layer is
    released at 32 s: the model's bed moves below the threshold, a strict expected
    failure until the bed feels the stress the water loses."""
    from dam_scour.analysis.flume import SCENE, FlumeProbe
    from dam_scour.run import start
    from dam_scour.sediment.yielding import RELEASES

    depth = 0.05
    slope = share * PVC_CRITICAL_STRESS / (1000.0 * 9.81 * depth)
    u_star = np.sqrt(9.81 * depth * slope)
    u_log = u_star / 0.41 * (np.log(30.0 * depth / (2.5 * PVC_DIAMETER)) - 1.0)
    t_end = max(16.0, np.ceil(3.0 * u_log / (9.81 * slope)))
    run = start(SCENE, [f"flow.depth={depth}", f"flow.slope={slope}",
                        f"sediment.density={PVC_DENSITY}",
                        f"sediment.grain_diameter={PVC_DIAMETER}", f"time.t_end={t_end}"],
                dp=0.005)
    probe = FlumeProbe(run.sim)
    releases = []

    def sample(sim):
        probe.sample(sim)
        releases.append(int(sim.sediment.hold_tally[RELEASES]))

    run.sim.run(t_end, run.sim.values["time"]["output_interval"], on_output=sample)
    series = probe.series()
    window = series.time >= t_end * (1.0 - STEADY_SHARE) - 1e-9
    flux = series.bulk_flux[window].mean()
    if moves:
        assert releases[-1] > 0 and flux > 0.0, (releases[-1], flux)
    else:
        first = next((t for t, r in zip(series.time, releases, strict=True) if r), None)
        assert max(releases) == 0, f"first release at {first} s"
