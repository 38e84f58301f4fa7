"""Diagnostics sampled at every output instant (PHYSICS.md section 8)."""

import numpy as np

from .geometry import WATER
from .kernel import kernel_array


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


class Recorder:
    """Collects the diagnostics of one run; `sample` is the Simulation output hook."""

    def __init__(self, sim):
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
        self._add(s, "step_count", sim.steps)
        self._add(s, "n_outside", count_outside(p, self.length, self.periodic, self.solids))
        if self.probe is not None:
            self._add(s, "floor_pressure",
                      probe_pressure(p, self.probe["x"], self.probe["z"], m.h))
        self._add(self.profiles, "free_surface_elevation", free_surface(xw, zw, self.x, self.dp))
