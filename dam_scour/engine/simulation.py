"""One simulation: particles + model + the time loop."""

import math
import time as wallclock
import warnings

import numpy as np
from tqdm import tqdm

from dam_scour.engine.cells import counting_sort, make_grid
from dam_scour.engine.forces import (
    continuity_change,
    gather_fields,
    half_step_density_rate,
    interact,
    sps_stress,
)
from dam_scour.engine.integrator import (
    check_state,
    corrector,
    drift_midpoints,
    leapfrog_drift,
    leapfrog_kick,
    max_speed,
    midstep_velocity_change,
    predictor,
    time_step_limits,
)
from dam_scour.engine.neighbours import NeighbourList, search_radius
from dam_scour.engine.particles import Particles
from dam_scour.errors import StabilityError
from dam_scour.phases import WATER
from dam_scour.scene.geometry import build, perturbed
from dam_scour.scene.model import build_model
from dam_scour.sediment.closures import SedimentClosures

CRITERIA = ("force", "acoustic", "viscous")
# the parts of a step timed separately: the neighbour list, the pair sums, the SPS
# stress, the bed columns, the hold/release and the viscosity, the Symplectic update
# with its time step and guard, and the diagnostics at the outputs
PARTS = ("neighbours", "forces", "sps", "skeleton", "rheology", "integrator", "output")


class Simulation:
    def __init__(self, scene):
        self.scene = scene
        self.values = scene.values
        self.model = build_model(self.values)
        realization = self.values["realization"]
        self.geometry = perturbed(build(self.values), realization["seed"],
                                  realization["amplitude"], self.model.dp)
        self.p = Particles(self.geometry, self.model)
        tank = self.values["tank"]
        self.periodic = tank["periodic_x"]
        self.period = tank["length"] if self.periodic else 0.0
        # what the sediment model adds to the loop (sediment/closures.py); None when dry
        self.sediment = (SedimentClosures(self.p, self.model, tank["length"])
                         if self.model.rheology is not None else None)
        self.t = 0.0
        self.steps = 0
        self.force_evaluations = 0
        self.dt_initial = None
        self.evaluated_state = False  # leapfrog: the last evaluation saw the state as it is
        self.primed = False  # the evaluation at t = 0 done (prime), once per run
        self.dt_min = math.inf
        self.dt_max = 0.0
        self.criterion_counts = dict.fromkeys(CRITERIA, 0)
        self.max_mach = 0.0
        self.speed = 0.0  # max|u| at the end of the last step (sets the list's skin)
        self.neighbours = NeighbourList(self.p.n, self.model.neighbour_skin,
                                        active_set=self.model.active_set)
        self.all_rows = np.arange(self.p.n)  # the particles a force evaluation sums for
        self.mach_warned = False
        self.wall_time_s = 0.0
        # wall time spent in each part of a step (run.nc attributes time_<part>_s)
        self.part_time_s = dict.fromkeys(PARTS, 0.0)

    # -- one step -------------------------------------------------------------
    def _lap(self, part, since):
        now = wallclock.perf_counter()
        self.part_time_s[part] += now - since
        return now

    def sort(self):
        """List every particle's neighbours for the passes that follow (both Symplectic
        evaluations, or the leapfrog's evaluation and its next density pass): selected from
        the kept list while it holds every pair of the step, else through a rebuilt cell
        list, with the particles reordered by cell (engine/neighbours.py)."""
        t0 = wallclock.perf_counter()
        self._sort()
        self._lap("neighbours", t0)

    def _sort(self):
        p, m, nl = self.p, self.model, self.neighbours
        # the skin covers the half-step motion at max|u|/c0 up to the warning level and
        # beyond it (the list must hold every pair the predicted positions bring within 2h)
        radius = search_radius(m.h, m.cfl, max(self.speed / m.c0, m.mach_warning))
        if nl.holds(p.x, p.z, radius):
            nl.select(p.x, p.z, radius)
            return
        self.grid = make_grid(p.x, p.z, radius + nl.skin, self.periodic, 0.0, self.period)
        order, cell_start = counting_sort(p.x, p.z, self.grid)
        p.reorder(order)
        nl.build(p.x, p.z, p.is_fluid, cell_start, self.grid, radius,
                 moving=p.is_fluid & ~p.frozen)

    def evaluate(self):
        p, m = self.p, self.model
        t = wallclock.perf_counter()
        gather_fields(p.x, p.z, p.rho, p.press, p.mass, p.vx, p.vz, p.ghost_vx, p.ghost_vz,
                      p.mu, p.tau_xx, p.tau_xz, p.tau_zz, p.bed_tx, p.bed_tz, p.phase,
                      p.is_fluid, p.frozen, p.shown)
        self._interact(self.all_rows)
        p.swap_ghost()
        t = self._lap("forces", t)
        if m.sps:
            sps_stress(p.gxx, p.gxz, p.gzx, p.gzz, p.rho, p.is_fluid, p.phase, WATER,
                       m.sps_cs_delta2, m.sps_ci_delta2, p.tau_xx, p.tau_xz, p.tau_zz, p.nu_t)
            t = self._lap("sps", t)
        if self.sediment is not None:  # scenes without sediment evaluate no rheology
            self.sediment.evaluate(p, self._lap, self.wake)
        self.force_evaluations += 1

    def _interact(self, rows):
        p, m, nl = self.p, self.model, self.neighbours
        interact(p.x, p.z, p.vx, p.vz, p.rho, p.press, p.mu, p.shown, m.rho0, nl.table,
                 nl.count, rows, self.grid, m.forces, p.drho, p.diffusion, p.ax, p.az, p.gxx,
                 p.gxz, p.gzx, p.gzz, p.visc_signal, p.ghost_vx_out, p.ghost_vz_out, p.cv)

    def wake(self, released):
        """Held particles (indices) released in this evaluation, after its pair sums: with
        the active set, those whose rows were empty and their kept neighbours join the
        step's list, and the released ones get their sums now, from the state the
        evaluation saw (a release out of reach of the flow: a face failing inside)."""
        nl = self.neighbours
        if not nl.uses_active_set or released.size == 0:
            return
        t = wallclock.perf_counter()
        asleep = released[~nl.active[released]]
        nl.wake(self.p.x, self.p.z, released)  # a released particle may reach its kept row
        if asleep.size:
            self._interact(asleep)
        self._lap("forces", t)

    def _cap_bedload(self):
        if self.sediment is not None:
            self.sediment.cap_bedload(self.p)

    def prime(self):
        """One evaluation at t = 0 so that c_v, p' and the rheology exist before the
        first output (not counted: a Symplectic step still makes its own two; the
        leapfrog's first step starts from it)."""
        if self.primed:
            return
        if self.sediment is not None:  # before the search: a held bed starts inactive
            self.sediment.prime(self.p)
        self.sort()
        self.evaluate()
        self.force_evaluations -= 1
        self.evaluated_state = True
        self.primed = True

    def stable_dt(self):
        p, m = self.p, self.model
        limits = time_step_limits(p.ax, p.az, p.visc_signal, p.mu, p.nu_t, p.rho,
                                  p.is_fluid, p.frozen, m.h, m.c0)
        k = int(np.argmin(limits))
        return m.cfl * limits[k], CRITERIA[k]

    def step(self, dt_cap=math.inf):
        """Advance one step (Symplectic or leapfrog, physics.integrator); the step may be
        shortened to dt_cap."""
        if self.model.leapfrog:
            return self._leapfrog_step(dt_cap)
        p, m = self.p, self.model
        self.sort()
        self.evaluate()
        t = wallclock.perf_counter()
        dt = self._next_dt(dt_cap)
        args = (p.x, p.z, p.vx, p.vz, p.rho, p.press, p.is_fluid, p.frozen, p.phase, p.drho,
                p.ax, p.az, p.x_n, p.z_n, p.vx_n, p.vz_n, p.rho_n, m.rho0, m.b, m.gamma, dt,
                self.periodic, 0.0, self.period)
        predictor(*args)
        t = self._lap("integrator", t)
        self.evaluate()
        t = wallclock.perf_counter()
        if m.trapezoid_density:
            midstep_velocity_change(p.vx_n, p.vz_n, p.ax, p.az, p.shown, p.is_fluid,
                                    p.frozen, dt, p.dvx_mid, p.dvz_mid)
            self._continuity_change(t)
            t = wallclock.perf_counter()
        corrector(*args)
        self._cap_bedload()
        self._finish_step(dt, t)
        return dt

    def _leapfrog_step(self, dt_cap):
        """One kick-drift-kick step (engine/integrator.py). Its evaluation comes at the
        end, at the new positions, so that the state between steps has its velocity and
        acceleration at the same instant; the first step evaluates its start too."""
        p, m = self.p, self.model
        if not self.evaluated_state:
            self.sort()
            self.evaluate()
        t = wallclock.perf_counter()
        dt = self._next_dt(dt_cap)
        leapfrog_kick(p.vx, p.vz, p.ax, p.az, p.is_fluid, p.frozen, 0.5 * dt,
                      p.vx_half, p.vz_half)
        t = self._lap("integrator", t)
        drift_midpoints(p.x, p.z, p.vx_half, p.vz_half, p.rho, p.drho, p.mass, dt, p.drift)
        half_step_density_rate(p.drift, p.diffusion, self.neighbours.table,
                               self.neighbours.count, self.grid, m.forces, p.drho_half)
        t = self._lap("forces", t)
        leapfrog_drift(p.x, p.z, p.vx, p.vz, p.rho, p.press, p.is_fluid, p.frozen, p.phase,
                       p.drho_half, p.ax, p.az, p.vx_half, p.vz_half, m.rho0, m.b, m.gamma,
                       dt, self.periodic, 0.0, self.period)
        self.t += dt
        self.steps += 1
        self._guard()  # before the cell search: it must not see a non-finite position
        self._settle(dt)
        self._lap("integrator", t)
        self.sort()
        self.evaluate()
        t = wallclock.perf_counter()
        leapfrog_kick(p.vx_half, p.vz_half, p.ax, p.az, p.is_fluid, p.frozen, 0.5 * dt,
                      p.vx, p.vz)
        self._cap_bedload()
        self.evaluated_state = True
        self._lap("integrator", t)
        return dt

    def _continuity_change(self, t):
        """drho += the continuity term of the velocity change in dvx_mid / dvz_mid."""
        p = self.p
        continuity_change(p.shown, p.dvx_mid, p.dvz_mid, self.neighbours.table,
                          self.neighbours.count, self.grid, self.model.forces, p.drho)
        self._lap("forces", t)

    def _finish_step(self, dt, t):
        self.t += dt
        self.steps += 1
        self._guard()
        self._settle(dt)
        self._lap("integrator", t)

    def _settle(self, dt):
        if self.sediment is not None:
            self.sediment.settle(self.p, self.neighbours, dt)

    def _next_dt(self, dt_cap):
        """The stable step (counted by its limiting criterion), capped at dt_cap."""
        m = self.model
        dt, criterion = self.stable_dt()
        if self.dt_initial is None:
            self.dt_initial = dt
        if not dt >= m.min_dt_ratio * self.dt_initial:
            raise StabilityError(
                f"t = {self.t:.5f} s, step {self.steps}: time step {dt:.3e} s fell below "
                f"{m.min_dt_ratio:g} x its initial value {self.dt_initial:.3e} s "
                f"({criterion} limit)")
        self.criterion_counts[criterion] += 1
        self.dt_min = min(self.dt_min, dt)
        self.dt_max = max(self.dt_max, dt)
        return min(dt, dt_cap)

    def _guard(self):
        p, m = self.p, self.model
        lo, hi = m.density_limits
        a, why = check_state(p.x, p.z, p.rho, p.phase, p.is_fluid, m.rho0, lo, hi,
                             m.density_error_limit)
        if why:
            phase = m.phase_names[p.phase[a]]
            kind = "fluid" if p.is_fluid[a] else "boundary"
            if why == 1:
                msg = f"non-finite position of {kind} particle {p.pid[a]}"
            elif why == 3:
                msg = (f"density error of {phase} particle {p.pid[a]} is "
                       f"{abs(p.rho[a] / m.rho0[p.phase[a]] - 1):.3f}, above "
                       f"physics.density_error_limit = {m.density_error_limit:g}: "
                       f"lower physics.cfl or raise physics.coefsound")
            else:
                msg = (f"density of {kind} particle {p.pid[a]} ({phase}) is "
                       f"{p.rho[a] / m.rho0[p.phase[a]]:.3f} x rho0, outside [{lo:g}, {hi:g}]")
            raise StabilityError(f"t = {self.t:.5f} s, step {self.steps}: {msg}")
        self.speed = max_speed(p.vx, p.vz)
        mach = self.speed / m.c0
        self.max_mach = max(self.max_mach, mach)
        if mach > m.mach_warning and not self.mach_warned:
            self.mach_warned = True
            warnings.warn(f"max|u|/c0 = {mach:.3f} exceeds {m.mach_warning:g} at t = "
                          f"{self.t:.4f} s: raise physics.coefsound", RuntimeWarning, stacklevel=2)

    # -- the run --------------------------------------------------------------
    def run(self, t_end, output_interval, on_output=None, progress=True, stop=None,
            frame_interval=None, on_frame=None):
        """Run to t_end, calling on_output(self) at t = 0 and every output_interval;
        stop(): checked at every step, True ends the run with KeyboardInterrupt.
        on_frame(self), where given, is called at t = 0 and at the end of the first step
        that reaches each multiple of frame_interval: frames do not shorten a step, so a
        run with frames is the same run as one without."""
        n_out = int(round(t_end / output_interval))
        # rounded so that output times are the decimal instants users select by (1.2, ...)
        instants = [round(k * output_interval, 10) for k in range(n_out + 1)]
        if instants[-1] < t_end - 1e-12:
            instants.append(t_end)
        start = wallclock.perf_counter()
        if self.steps == 0:
            self.part_time_s = dict.fromkeys(PARTS, 0.0)  # as wall_time_s: from here
            self.prime()
        if on_output:
            t = wallclock.perf_counter()
            on_output(self)
            self._lap("output", t)
        next_frame = math.inf
        if on_frame is not None:
            on_frame(self)
            frames = 1
            next_frame = frame_interval
        fmt = "{l_bar}{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}{postfix}]"
        # disable=None: tqdm's own switch, a bar only when stderr is a terminal
        bar = tqdm(total=t_end, unit="s", disable=None if progress else True, leave=False,
                   bar_format=fmt)
        try:
            for target in instants[1:]:
                while self.t < target - 1e-12:
                    if stop is not None and stop():
                        raise KeyboardInterrupt("stop requested")
                    dt = self.step(dt_cap=target - self.t)
                    if self.t >= next_frame - 1e-12:
                        t = wallclock.perf_counter()
                        on_frame(self)
                        self._lap("output", t)
                        frames += 1
                        next_frame = round(frames * frame_interval, 10)
                    bar.update(dt)
                    if self.steps % 50 == 0:
                        bar.set_postfix_str(f"steps {self.steps}, dt {dt:.2e} s")
                self.t = target  # remove round-off of the summed steps
                if on_output:
                    t = wallclock.perf_counter()
                    on_output(self)
                    self._lap("output", t)
        finally:
            bar.close()
            self.wall_time_s += wallclock.perf_counter() - start
