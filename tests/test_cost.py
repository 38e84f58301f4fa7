"""The cost of a run before it computes (dam_scour/cost.py): the estimate against the
steps the solver then takes, and the refusal of a run far past the study case's cost."""

import subprocess
import sys

import pytest

from dam_scour.cost import (
    LONG_RUN_FACTOR,
    REFERENCE_PARTICLE_STEPS,
    Estimate,
    check,
    estimate,
    study_core_hours,
)
from dam_scour.errors import InputError
from dam_scour.run import start


@pytest.mark.parametrize("scene, overrides, dp, t_end", [
    ("study_case", ["barrier.height=0.05"], 0.025, 0.3),
    ("bingham_plug", [], None, 0.002),  # a viscous-limited run
])
def test_the_estimate_is_within_half_again_of_the_steps_taken(scene, overrides, dp, t_end):
    """The steps estimated from the stable step at t = 0 (times the growth measured on
    the study case) against the steps the adaptive solver then takes: within a factor
    1.5 either way (the growth is 1.07-1.10 on dam breaks, 0.83 on the viscous plug; a
    factor 1.5 still tells a one-minute run from an hour)."""
    run = start(scene, overrides, dp=dp, t_end=t_end)
    run.sim.prime()
    cost = estimate(run.sim, run.t_end)
    run.advance()
    assert 1 / 1.5 < run.sim.steps / cost.steps < 1.5, (run.sim.steps, cost.steps)
    assert cost.particles == run.sim.p.n


def test_the_study_case_costs_one_study_case_run():
    """The unit is consistent: the estimate of the study case itself at its dp (25/3 mm,
    2 s, L = 0.5 m, H = 25 mm) is one study-case run within 10 % (the 45 runs of a
    default study take 11 430-11 580 steps, 0.8 % either side of the median the unit
    is made of, and the case's particle count varies by a few percent with L and H)."""
    run = start("study_case", ["apron.length=0.5", "barrier.height=0.025"],
                dp=0.025 / 3, t_end=2.0)
    run.sim.prime()
    cost = estimate(run.sim, run.t_end)
    assert cost.study_runs == pytest.approx(1.0, rel=0.10)
    assert cost.rate_ratio == pytest.approx(cost.study_runs)
    check(cost)  # not refused


def test_a_unit_slip_in_the_viscosity_is_refused_in_one_line():
    """The careless run of the issue, water.viscosity = 1e6 Pa s for 1e-3: 0.05 s of
    simulated time at the viscous step costs about 8 study-case runs, each simulated
    second some 300 times a study-case run's. The command says so in one line naming
    --allow-long and the viscous limit, exits 2 and leaves no folder, before any step
    (the 120 s timeout fails the test if it runs on instead)."""
    import tempfile
    from pathlib import Path

    out = Path(tempfile.mkdtemp()) / "slip"
    r = subprocess.run([sys.executable, "-m", "dam_scour", "run", "study_case", "--out",
                        str(out), "--dp", "0.025", "--t-end", "0.05", "--set",
                        "water.viscosity=1e6", "--set", "barrier.height=0.05",
                        "--no-progress"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    errors = [line for line in r.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and "--allow-long" in errors[0] and "viscous" in errors[0]
    assert not out.exists()


def test_allow_long_lets_a_long_run_through():
    """Implementation check of the rule: over the factor in total or per simulated
    second is refused naming --allow-long; allow_long lets either through."""
    long_total = Estimate(steps=LONG_RUN_FACTOR * 2 * REFERENCE_PARTICLE_STEPS / 1000,
                          particles=1000, dt=1e-4, criterion="acoustic", t_end=2.0)
    fine_steps = Estimate(steps=REFERENCE_PARTICLE_STEPS / 1000, particles=1000, dt=1e-8,
                          criterion="viscous", t_end=2.0 / (2 * LONG_RUN_FACTOR))
    for cost in (long_total, fine_steps):
        with pytest.raises(InputError) as err:
            check(cost)
        assert err.value.parameter == "--allow-long"
        check(cost, allow_long=True)


def test_a_study_s_core_hours_scale_from_the_reference_run():
    """Checks the implementation only: the study's estimate is the reference run's
    particle-steps at the reference rate, a run's particle-steps going as dp^-3 (dp^-2
    particles, dp^-1 acoustic steps) and as t_end."""
    from dam_scour.cost import PARTICLE_STEPS_PER_S, REFERENCE_DP
    one = REFERENCE_PARTICLE_STEPS / PARTICLE_STEPS_PER_S / 3600.0
    assert study_core_hours(1, REFERENCE_DP, 2.0) == pytest.approx(one)
    assert study_core_hours(45, REFERENCE_DP / 2, 1.0) == pytest.approx(45 * 8 * one / 2)
