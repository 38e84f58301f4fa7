"""The sediment closures as the time loop sees them: one object that owns the bed columns
and applies, at fixed points of a step, what the sediment model adds to the SPH water:

- `prime`: the bed starts at rest (held) where sediment.unyielded = rigid;
- `evaluate`, after the pair sums: the column surfaces, p' and the bed shear stress
  (skeleton.py, or the wall function's, wall_function.py), holds and releases
  (yielding.py), the viscosity (rheology.py), and under the wall function its stress
  on the water and the bed;
- `cap_bedload`, on a step's new velocity: the bed-load speed limit (yielding.py);
- `settle`, at the end of a step's motion: suspended grains settle (settling.py).

A scene without sediment has no such object (engine/simulation.py tests for None).
"""

import time as wallclock

import numpy as np

from dam_scour.phases import SEDIMENT, WATER
from dam_scour.sediment.rheology import sediment_viscosity
from dam_scour.sediment.settling import Settling
from dam_scour.sediment.skeleton import (
    bed_shear_stress,
    effective_pressure,
    repose_surface,
    smoothed_surface,
    volume_tops,
)
from dam_scour.sediment.wall_function import COLUMN_SUMS, apply_wall_stress, wall_stress
from dam_scour.sediment.yielding import RELEASES, TALLY_SIZE, apply_speed_cap, update_holds

COLUMN_FIELDS = ("top", "surface", "slope", "repose", "tau_b", "u_sum", "u_weight",
                 "u_volume")


class SedimentClosures:
    def __init__(self, p, model, tank_length):
        self.rheology = rp = model.rheology
        self.dp = model.dp
        self.g_abs = abs(model.gravity_z)
        self.column_x0 = 0.0  # dp-wide columns of the skeleton (sediment/skeleton.py)
        self.tank_length = tank_length
        self.n_columns = int(round(tank_length / self.dp)) + 1
        self.column_floor = self._column_floors(p)
        self.columns = {name: np.zeros(self.n_columns) for name in COLUMN_FIELDS}
        # the wall function's signed stress and layer sums (sediment.bed_condition)
        self.wall_tau = np.zeros(self.n_columns)
        self.wall_sums = np.zeros((COLUMN_SUMS, self.n_columns))
        self.smoothing_columns = max(1, int(round(rp.surface_smoothing / self.dp)))
        # hold/release events and the momentum and energy removed by holds (yielding.py)
        self.hold_tally = np.zeros(TALLY_SIZE)
        self.held_before = np.zeros(p.n, np.bool_)  # p.frozen before a hold/release pass
        # suspended grains settle by exchange with the water below (settling.py)
        self.settling = (Settling(p.n, rp.settling_velocity, rp.grain_fraction,
                                  rp.hindered_exponent)
                         if rp.settling_velocity > 0.0 else None)

    def _column_floors(self, p):
        """The solid level under every column: the bottom of its lowest fluid particle at
        t = 0 (floor, apron or barrier top). A column with no fluid at t = 0 whose solid
        top (its highest boundary particle inside the tank) is the tank's floor, the
        lowest level any fluid starts on (a dry floor beyond a dry bed), gets that top,
        so that sediment running out onto it is still bed; other columns stay walls
        (+inf): the side walls, and solids that rise above the floor (an apron the bed
        abuts, a barrier)."""
        dp = self.dp

        def columns_of(mask):
            return np.clip(((p.x[mask] - self.column_x0) / dp).astype(np.int64), 0,
                           self.n_columns - 1)

        floor = np.full(self.n_columns, np.inf)
        np.minimum.at(floor, columns_of(p.is_fluid), p.z[p.is_fluid] - 0.5 * dp)
        inside = ~p.is_fluid & (p.x > self.column_x0) & \
            (p.x < self.column_x0 + self.tank_length)
        solid_top = np.full(self.n_columns, -np.inf)  # -inf: no solid in the column
        np.maximum.at(solid_top, columns_of(inside), p.z[inside] + 0.5 * dp)
        dry_floor = np.isinf(floor) & (np.abs(solid_top - floor.min()) < 0.5 * dp)
        floor[dry_floor] = solid_top[dry_floor]
        return floor

    def prime(self, p):
        """Before the first evaluation: a rigid bed starts at rest, held."""
        if self.rheology.rigid_unyielded:
            p.frozen[:] = p.is_fluid & (p.phase == SEDIMENT)
            p.vx[p.frozen] = 0.0

    def evaluate(self, p, lap, wake=None):
        """After the pair sums: the bed columns, then holds and releases, then the
        viscosity of every sediment particle. lap(part, since) books the wall time;
        wake(indices), where given, is told the particles released (before the viscosity,
        which reads their velocity gradient)."""
        rp, col = self.rheology, self.columns
        t = wallclock.perf_counter()
        self._skeleton(p)
        t = lap("skeleton", t)
        if rp.rigid_unyielded:
            releases = self.hold_tally[RELEASES]
            np.copyto(self.held_before, p.frozen)
            update_holds(p.x, p.z, p.vx, p.vz, p.ax, p.az, p.mass, p.phase, p.is_fluid,
                         p.cv, p.gxx, p.gxz, p.gzx, p.gzz, p.p_eff, SEDIMENT,
                         self.column_x0, self.dp, col["top"], col["surface"], col["slope"],
                         col["repose"], col["tau_b"], rp, p.frozen, p.speed_cap,
                         self.hold_tally)
            if wake is not None and self.hold_tally[RELEASES] > releases:
                t = lap("rheology", t)
                wake(np.flatnonzero(self.held_before & ~p.frozen))
                t = wallclock.perf_counter()
        sediment_viscosity(p.gxx, p.gxz, p.gzx, p.gzz, p.cv, p.p_eff, p.phase,
                           p.is_fluid, SEDIMENT, rp, p.mu, p.gamma_dot)
        if rp.wall_function:  # after any wake, whose pair sums replace accelerations
            apply_wall_stress(p.x, p.z, p.mass, p.phase, p.is_fluid, p.cv, WATER, SEDIMENT,
                              self.column_x0, self.dp, rp.bed_fraction, col["surface"],
                              col["slope"], self.wall_sums, self.wall_tau, p.ax, p.az,
                              p.bed_tx, p.bed_tz)
        lap("rheology", t)

    def _skeleton(self, p):
        """Column surfaces, p', the repose surface and the bed shear stress."""
        rp, col = self.rheology, self.columns
        x0, dp, n = self.column_x0, self.dp, self.smoothing_columns
        volume_tops(p.x, p.phase, p.is_fluid, p.cv, p.mass, p.rho, SEDIMENT, x0, dp,
                    rp.bed_fraction, self.column_floor, col["top"])
        smoothed_surface(col["top"], self.column_floor, dp, n, col["surface"], col["slope"])
        effective_pressure(p.x, p.z, p.phase, p.is_fluid, p.cv, SEDIMENT, x0, dp,
                           rp.bed_fraction, col["surface"], rp.rho_buoyant, rp.g_abs, p.p_eff)
        if rp.wall_function:
            wall_stress(p.x, p.z, p.vx, p.vz, p.mass, p.phase, p.is_fluid, p.cv, WATER,
                        SEDIMENT, x0, dp, rp.bed_fraction, col["surface"], col["slope"], n,
                        rp.roughness, rp.von_karman, rp.rho_water, self.wall_sums,
                        self.wall_tau, col["tau_b"])
        if rp.rigid_unyielded:
            repose_surface(col["top"], dp, rp.tan_phi, col["repose"])
        if rp.rigid_unyielded and not rp.wall_function:
            bed_shear_stress(p.x, p.z, p.vx, p.vz, p.mass, p.rho, p.phase, p.is_fluid,
                             WATER, x0, dp, col["surface"], col["slope"], n, rp.shear_height,
                             rp.roughness, rp.von_karman, rp.rho_water, rp.shear_cover_start,
                             rp.shear_cover_full, rp.drag_root, col["u_sum"], col["u_weight"],
                             col["u_volume"], col["tau_b"])

    def cap_bedload(self, p):
        """The bed-load speed limit of the last evaluation on the step's new velocity."""
        rp = self.rheology
        if rp.rigid_unyielded and rp.bedload_coefficient > 0.0:
            apply_speed_cap(p.vx, p.vz, p.mass, p.speed_cap, self.hold_tally)

    def settle(self, p, neighbours, dt):
        """Suspended grains settle past the water below them (settling.py), at the end of
        a step's motion and before the next evaluation: the positions, and with them the
        neighbour list, are unchanged."""
        if self.settling is not None:
            self.settling.step(p, neighbours.table, neighbours.count, SEDIMENT, WATER,
                               self.rheology.bed_fraction, self.columns["top"],
                               self.column_x0, dt, self.dp, self.g_abs)
