"""Diagnostics sampled at every output instant (docs/model.md section 8)."""

import math

import numpy as np

from dam_scour.engine.kernel import kernel_array
from dam_scour.phases import SEDIMENT, WATER
from dam_scour.sediment.bed import BedSurface
from dam_scour.sediment.yielding import (
    BEDLOAD_ABS,
    BEDLOAD_KE,
    BEDLOAD_PX,
    HOLDS,
    RELEASES,
    REMOVED_ABS,
    REMOVED_KE,
    REMOVED_PX,
)

BULK_QUANTILE = 0.999  # density_error_water_p999: all but the most compressed 0.1 %


def free_surface(x, z, grid_x, dp):
    """eta(x): top of the water in each dp-wide bin (highest centre + dp/2), NaN if dry."""
    k = np.floor((x - (grid_x[0] - 0.5 * dp)) / dp).astype(np.int64)
    ok = (k >= 0) & (k < len(grid_x))
    eta = np.full(len(grid_x), -np.inf)
    np.maximum.at(eta, k[ok], z[ok] + 0.5 * dp)
    eta[~np.isfinite(eta)] = np.nan
    return eta


def front_position(x, bin_width):
    """Largest x of the water connected to the main body (a particle centre).

    Water is binned in x with bins one kernel support (2h) wide; the main body is the
    fullest bin, and the front is the last bin reached walking downstream through
    occupied bins, so drops flung ahead of the surge do not count.
    """
    if len(x) == 0:
        return np.nan
    x0 = x.min()
    k = ((x - x0) / bin_width).astype(np.int64)
    counts = np.bincount(k)
    last = int(np.argmax(counts))
    while last + 1 < len(counts) and counts[last + 1] > 0:
        last += 1
    return float(x[k == last].max())


def probe_pressure(p, xq, zq, h):
    """Shepard-interpolated pressure at (xq, zq) from fluid and wall particles."""
    r = np.hypot(p.x - xq, p.z - zq)
    near = r < 2.0 * h
    w = kernel_array(r[near], h) * p.mass[near] / p.rho[near]
    return float(np.sum(w * p.press[near]) / np.sum(w)) if w.sum() > 0 else np.nan


def count_outside(p, length, periodic, solids):
    """Fluid particles outside the tank (through a wall or the floor) or inside a solid."""
    x, z = p.x[p.is_fluid], p.z[p.is_fluid]
    bad = z < 0.0
    if not periodic:
        bad |= (x < 0.0) | (x > length)
    for x0, x1, z0, z1 in solids.values():
        bad |= (x > x0) & (x < x1) & (z > z0) & (z < z1)
    return int(bad.sum())


def bed_reach(values):
    """x-interval of the bed grid: bed.grid if given, else the sediment blocks' extent."""
    if values["bed"]["grid"] is not None:
        return values["bed"]["grid"]
    blocks = [b for b in values["fluid"].values() if b["phase"] == "sediment"]
    if not blocks:
        return None
    return [min(b["x"][0] for b in blocks), max(b["x"][1] for b in blocks)]


def steepest_face(zb, x, mask, cells):
    """The steepest bed face (degrees from the horizontal) between two grid points
    `cells` apart, both in `mask` with a bed, and the x of its midpoint; (NaN, NaN)
    where no pair has a bed. A cohesionless bed under water cannot hold a face much
    steeper than its friction angle for long."""
    z = np.where(mask, zb, np.nan)
    if z.size <= cells:
        return math.nan, math.nan
    rise = np.abs(z[cells:] - z[:-cells])
    if not np.isfinite(rise).any():
        return math.nan, math.nan
    k = int(np.nanargmax(rise))
    width = x[k + cells] - x[k]
    return (float(math.degrees(math.atan2(rise[k], width))),
            float(0.5 * (x[k] + x[k + cells])))


class Recorder:
    """Collects the diagnostics of one run; `sample` is the Simulation output hook."""

    def __init__(self, sim):
        self.sim = sim
        values = sim.values
        self.dp = sim.model.dp
        self.length = values["tank"]["length"]
        self.x = (np.arange(int(round(self.length / self.dp))) + 0.5) * self.dp
        self.probe = values.get("probe")
        self.g = abs(sim.model.gravity_z)
        self.periodic = values["tank"]["periodic_x"]
        self.solids = sim.geometry.solids
        self.series = {}
        self.profiles = {}
        reach = bed_reach(values)
        self.with_sediment = sim.model.rheology is not None
        if self.with_sediment and reach is not None:
            self.on_bed = (self.x >= reach[0]) & (self.x <= reach[1])
            self.reach = reach
            scour_reach = values["bed"]["scour_reach"]
            self.in_scour_reach = self.on_bed & (
                True if scour_reach is None else self.x <= reach[0] + scour_reach)
            self.face_cells = max(1, int(round(values["bed"]["face_width"] / self.dp)))
            sed_blocks = [b for b in values["fluid"].values() if b["phase"] == "sediment"]
            self.bed_floor = min(b["z"][0] for b in sed_blocks)
            self.bed = BedSurface(self.x[self.on_bed], self.bed_floor,
                                  values["bed"]["smoothing_length"], self.solids.values(),
                                  self.length, values["tank"]["height"], self.periodic)
            self.bed_fraction = sim.model.rheology.bed_fraction
            self.susp_fraction = sim.model.rheology.suspension_fraction
            self.bed_initial = None
            self.deep_initial = None  # pid -> start position of the lower half of the bed
        else:
            self.on_bed = None

    def _add(self, store, name, value):
        store.setdefault(name, []).append(value)

    def sample(self, sim):
        p, m = sim.p, sim.model
        water = p.is_fluid & (p.phase == WATER)
        fluid = p.is_fluid
        s = self.series
        self._add(s, "time", sim.t)
        xw, zw = p.x[water], p.z[water]
        self._add(s, "front_position", front_position(xw, 2.0 * m.h))
        self._add(s, "water_mass", float(np.sort(p.mass[water]).sum()))
        speed2 = p.vx[fluid] ** 2 + p.vz[fluid] ** 2
        self._add(s, "kinetic_energy", float(0.5 * np.sum(p.mass[fluid] * speed2)))
        self._add(s, "potential_energy", float(self.g * np.sum(p.mass[fluid] * p.z[fluid])))
        self._add(s, "max_speed", float(np.sqrt(speed2.max())) if speed2.size else 0.0)
        rel = np.abs(p.rho[fluid] / m.rho0[p.phase[fluid]] - 1.0)
        self._add(s, "max_density_error", float(rel.max()) if rel.size else 0.0)
        self._add(s, "mean_density_error", float(rel.mean()) if rel.size else 0.0)
        rel_w = rel[p.phase[fluid] == WATER]
        self._add(s, "max_density_error_water", float(rel_w.max()) if rel_w.size else 0.0)
        # the bulk of the water: the max is one particle, and at a jet's impact on a wall
        # or the bed a particle is compressed by up to v_n / c0 (the water hammer of the
        # artificial sound speed), whatever the resolution
        self._add(s, "density_error_water_p999",
                  float(np.quantile(rel_w, BULK_QUANTILE)) if rel_w.size else 0.0)
        self._add(s, "step_count", sim.steps)
        self._add(s, "n_outside", count_outside(p, self.length, self.periodic, self.solids))
        if self.probe is not None:
            self._add(s, "floor_pressure",
                      probe_pressure(p, self.probe["x"], self.probe["z"], m.h))
        self._add(self.profiles, "free_surface_elevation", free_surface(xw, zw, self.x, self.dp))
        if self.with_sediment:
            self._sample_sediment(p)

    def _sample_sediment(self, p):
        s = self.series
        sed = p.is_fluid & (p.phase == SEDIMENT)
        self._add(s, "sediment_mass", float(np.sort(p.mass[sed]).sum()))
        self._add(s, "n_suspended", int(np.sum(p.cv[sed] < self.susp_fraction)))
        self._add(s, "n_held", int(np.sum(p.frozen[sed])))
        m = p.mass[sed]
        self._add(s, "sediment_momentum_x", float(np.sum(m * p.vx[sed])))
        self._add(s, "sediment_momentum_abs",
                  float(np.sum(m * np.hypot(p.vx[sed], p.vz[sed]))))
        tally = self.sim.sediment.hold_tally
        for name, k in (("n_releases", RELEASES), ("n_holds", HOLDS)):
            self._add(s, name, int(tally[k]))
        self._add(s, "hold_removed_momentum_x", float(tally[REMOVED_PX]))
        self._add(s, "hold_removed_momentum_abs", float(tally[REMOVED_ABS]))
        self._add(s, "hold_removed_energy", float(tally[REMOVED_KE]))
        self._add(s, "bedload_removed_momentum_abs", float(tally[BEDLOAD_ABS]))
        self._add(s, "bedload_removed_energy", float(tally[BEDLOAD_KE]))
        self._add(s, "bedload_removed_momentum_x", float(tally[BEDLOAD_PX]))
        settling = self.sim.sediment.settling
        self._add(s, "n_settling_exchanges", settling.exchanges if settling else 0)
        self._add(s, "settling_released_energy",
                  settling.energy_released if settling else 0.0)
        if self.on_bed is None:
            return
        xs, zs, vol = p.x[sed], p.z[sed], p.mass[sed] / p.rho[sed]
        zb = np.full(len(self.x), np.nan)
        zb[self.on_bed] = self.bed.surface(xs, zs, vol)
        if self.bed_initial is None:
            self.bed_initial = zb
            self._mark_deep_bed(p, sed)
        self._add(s, "deep_bed_displacement", self._deep_bed_displacement(p))
        scour = self.bed_initial - zb
        self._add(self.profiles, "bed_elevation", zb)
        self._add(self.profiles, "scour_depth", scour)
        in_reach = np.where(self.in_scour_reach, scour, np.nan)
        k = int(np.nanargmax(np.where(np.isfinite(in_reach), in_reach, -np.inf)))
        self._add(s, "max_scour_depth_history", float(scour[k]))
        self._add(s, "max_scour_x_history", float(self.x[k]))
        angle, where = steepest_face(zb, self.x, self.in_scour_reach, self.face_cells)
        self._add(s, "steepest_face_angle", angle)
        self._add(s, "steepest_face_x", where)
        self._add(s, "eroded_area", float(np.nansum(np.clip(in_reach, 0.0, None)) * self.dp))
        self._add(s, "deposited_area", float(np.nansum(np.clip(-in_reach, 0.0, None)) * self.dp))
        carried = self.bed.carried(xs, zs, zb[self.on_bed], self.reach)
        total = float(vol[carried].sum())
        self._add(s, "carried_sediment_area", total)
        for name, coord in (("carried_sediment_x", xs), ("carried_sediment_z", zs)):
            self._add(s, name, float(np.sum(vol[carried] * coord[carried]) / total)
                      if total > 0 else np.nan)

    def _mark_deep_bed(self, p, sed):
        """Remember the sediment particles of the lower half of the initial bed: they lie
        far below any surface erosion, so their motion measures creep of the unyielded
        bed (the regularised rheology lets it flow at a rate ~ stress / mu0)."""
        top = p.z[sed].max() if sed.any() else self.bed_floor
        deep = sed & (p.z < self.bed_floor + 0.5 * (top - self.bed_floor))
        self.deep_initial = (p.pid[deep].copy(), p.x[deep].copy(), p.z[deep].copy())

    def _deep_bed_displacement(self, p):
        """Median distance the lower half of the initial bed has moved (m)."""
        pid, x0, z0 = self.deep_initial
        if pid.size == 0:
            return 0.0
        where = np.empty(p.n, dtype=np.int64)
        where[p.pid] = np.arange(p.n)
        k = where[pid]
        return float(np.median(np.hypot(p.x[k] - x0, p.z[k] - z0)))
