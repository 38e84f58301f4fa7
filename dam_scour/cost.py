"""The cost of a run before it computes: its steps from the stable time step at the start
(the acoustic, viscous and force limits of docs/model.md section 7), its particle-steps,
and an estimate of its wall time. A run far past the study case's cost is refused unless
asked for (`--allow-long`): a viscosity typed in the wrong unit (1e6 for 1e-6) would
otherwise run on silently for hours at the viscous time step.
"""

import math
from dataclasses import dataclass

# the default study's run, study_case at dp = 25/3 mm to t_end = 2 s at CFL 0.6: 8 910
# particles and 11 520 steps (median of a default study's 45 runs), the unit a run's
# cost is stated in
REFERENCE_PARTICLE_STEPS = 8.91e3 * 1.152e4
REFERENCE_T_END = 2.0  # s
# a run costlier than this many study-case runs, or one whose second of simulated time
# costs this many times a study-case run's second, is refused unless allowed: the paper
# profile's run (dp 5 mm) is about 4 of either, a dp 2.5 mm run of the study case about 32
LONG_RUN_FACTOR = 20.0
# a run takes more steps than t_end over the stable step at its start: the flow speeds
# up and its viscous signal shortens the step. Measured on the study case at dp 25/3 mm:
# 11 520 steps against 10 480 from the start's step (1.07 at dp 25 mm over 0.3 s)
STEP_GROWTH = 11.52e3 / 10.48e3
# the particle spacing of that run (m): a run's particle-steps go as dp^-3 (dp^-2
# particles, dp^-1 steps at the acoustic limit)
REFERENCE_DP = 0.025 / 3
# particle-steps per second on one thread of the 2-core CI-class machine (`python -m
# dam_scour bench --scene study_case --dp 0.008333 --threads 1`: 2.5-3.8 M, busy to idle):
# the slow end, so that the estimate errs long
PARTICLE_STEPS_PER_S = 2.5e6
# where each limiting criterion comes from, for the message of a refused run
CRITERION_CAUSE = {
    "viscous": "the viscous limit 0.125 h^2 / nu: is a viscosity (water.viscosity, "
               "sediment.bingham_viscosity) in the wrong unit?",
    "acoustic": "the acoustic limit h / c0: dp and physics.coefsound set it",
    "force": "the force limit sqrt(h / |a|): dp and the accelerations set it",
}


@dataclass(frozen=True)
class Estimate:
    steps: float
    particles: int
    dt: float
    criterion: str

    @property
    def particle_steps(self) -> float:
        return self.steps * self.particles

    t_end: float = math.nan

    @property
    def study_runs(self) -> float:
        """The cost in units of the default study's run."""
        return self.particle_steps / REFERENCE_PARTICLE_STEPS

    @property
    def rate_ratio(self) -> float:
        """The cost of a second of simulated time against a study-case run's: a short run
        can still step far too finely (the unit slip above)."""
        return self.study_runs * REFERENCE_T_END / self.t_end

    def wall_s(self, threads=1) -> float:
        """Wall time at the reference machine's rate, the threads taken as scaling fully
        (an optimistic bound for more than one)."""
        return self.particle_steps / (PARTICLE_STEPS_PER_S * max(int(threads), 1))

    def text(self, threads=1) -> str:
        return (f"estimated {self.steps:.3g} steps of {self.dt:.3g} s ({self.criterion} "
                f"limit) x {self.particles} particles = {self.study_runs:.2g} study-case "
                f"runs, about {_duration(self.wall_s(threads))} on {max(int(threads), 1)} "
                f"thread(s) at {PARTICLE_STEPS_PER_S / 1e6:g} M particle-steps/s each")


def _duration(seconds) -> str:
    if not math.isfinite(seconds):
        return "forever"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def estimate(sim, t_end) -> Estimate:
    """The run's cost from its primed state (Simulation.prime): t_end over the stable
    time step at t = 0, times STEP_GROWTH (the step shortens as the flow speeds up)."""
    dt, criterion = sim.stable_dt()
    steps = STEP_GROWTH * t_end / dt if dt > 0 else math.inf
    return Estimate(steps=steps, particles=int(sim.p.n), dt=dt, criterion=criterion,
                    t_end=float(t_end))


def check(cost: Estimate, allow_long=False, factor=LONG_RUN_FACTOR, threads=1):
    """Refuse (InputError naming --allow-long) a run costlier than `factor` study-case
    runs, or whose simulated second costs `factor` times a study-case run's, saying which
    time-step limit makes it so."""
    from dam_scour.errors import InputError  # here: the workflow reads this module alone

    if allow_long:
        return
    if cost.study_runs > factor:
        why = f"over {factor:g} study-case runs"
    elif cost.rate_ratio > factor:
        why = (f"a simulated second costs {cost.rate_ratio:.3g} times a study-case run's "
               f"(at most {factor:g})")
    else:
        return
    raise InputError("--allow-long", f"{cost.text(threads)}: {why}; "
                                     f"{CRITERION_CAUSE[cost.criterion]} Pass --allow-long "
                                     "to run it anyway")


def study_core_hours(runs, dp, t_end) -> float:
    """The core-hours of `runs` study-case runs at dp to t_end, scaled from the reference
    run (dp^-3, t_end) at the slow end of the reference machine's rate: what the
    workflow's dry run states before a study starts. Standard library only: the workflow
    reads this module while it parses."""
    particle_steps = (REFERENCE_PARTICLE_STEPS * (REFERENCE_DP / dp) ** 3
                      * t_end / REFERENCE_T_END)
    return runs * particle_steps / PARTICLE_STEPS_PER_S / 3600.0


def study_cost_text(runs, dp, t_end, cores=None) -> str:
    """The dry run's line; the wall time where the local cores are known (a cluster
    run's are not)."""
    hours = study_core_hours(runs, dp, t_end)
    wall = (f", {_duration(3600.0 * hours / cores)} on {cores} core(s)"
            if isinstance(cores, int) and cores > 0 else "")
    return (f"estimated cost: {runs} runs at dp = {dp * 1000:.3g} mm to {t_end:g} s, about "
            f"{hours:.2g} core-hours{wall} at {PARTICLE_STEPS_PER_S / 1e6:g} M "
            "particle-steps/s a core")
