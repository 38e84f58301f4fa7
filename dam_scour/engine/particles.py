"""Particle state as a structure of arrays, reordered by cell at every cell search."""

import numpy as np
from numba import njit, prange

from dam_scour.engine.eos import density
from dam_scour.engine.forces import DRIFT_FIELDS, SHOWN_FIELDS


@njit(parallel=True, cache=True)
def _take(source, order, target):
    for i in prange(order.shape[0]):
        target[i] = source[order[i]]

# arrays that carry state from step to step (permuted on every reorder)
PERSISTENT_FLOAT = ("x", "z", "vx", "vz", "rho", "press", "mass", "mu",
                    "tau_xx", "tau_xz", "tau_zz", "nu_t", "ghost_vx", "ghost_vz",
                    "vx_half", "vz_half",  # the leapfrog's u(n+1/2)
                    "settling_owed",  # m a suspended grain has settled (sediment/settling.py)
                    "bed_tx", "bed_tz")  # a bed grain's tangent (sediment/wall_function.py)
PERSISTENT_OTHER = ("phase", "is_fluid", "pid", "frozen")
# per-evaluation results and the start-of-step copies of the Symplectic scheme
WORK = ("ghost_vx_out", "ghost_vz_out", "cv", "p_eff", "gamma_dot", "drho", "ax", "az",
        "gxx", "gxz", "gzx", "gzz", "visc_signal",
        "x_n", "z_n", "vx_n", "vz_n", "rho_n", "dvx_mid", "dvz_mid", "drho_half",
        "diffusion", "speed_cap")


class Particles:
    """SoA container; attribute access (p.x, p.rho, ...) returns the live arrays."""

    def __init__(self, geometry, model):
        n = len(geometry.x)
        self.n = n
        self.x = geometry.x.astype(np.float64)
        self.z = geometry.z.astype(np.float64)
        self.vx = np.zeros(n) if geometry.vx is None else geometry.vx.astype(np.float64)
        self.vz = np.zeros(n)
        self.phase = geometry.phase.astype(np.int32)
        self.is_fluid = geometry.is_fluid.astype(np.bool_)
        self.pid = np.arange(n, dtype=np.int64)
        self.frozen = np.zeros(n, dtype=np.bool_)  # rigid unyielded sediment (held still)
        rho0 = model.rho0[self.phase]
        b = model.b[self.phase]
        self.rho = density(geometry.pressure, rho0, b, model.gamma)
        self.rho = np.where(self.is_fluid, self.rho, np.maximum(self.rho, rho0))
        self.press = b * ((self.rho / rho0) ** model.gamma - 1.0)
        self.mass = rho0 * model.dp * model.dp
        self.mu = model.mu[self.phase].astype(np.float64)
        for name in ("tau_xx", "tau_xz", "tau_zz", "nu_t", "ghost_vx", "ghost_vz",
                     "vx_half", "vz_half", "settling_owed", "bed_tx", "bed_tz"):
            setattr(self, name, np.zeros(n))
        for name in WORK:
            setattr(self, name, np.zeros(n))
        # what each particle shows its neighbours in one force evaluation, a row each
        # (forces.gather_fields), in physics.pair_fields precision
        self.shown = np.zeros((n, SHOWN_FIELDS), model.pair_fields)
        # the same for the leapfrog's density pass
        self.drift = np.zeros((n, DRIFT_FIELDS), model.pair_fields)
        self._spare = {}  # the buffers `reorder` permutes into

    def reorder(self, order):
        """Permute the persistent arrays into spare buffers of the same arrays and swap
        (no allocation per step)."""
        spare = self._spare
        for name in PERSISTENT_FLOAT + PERSISTENT_OTHER:
            current = getattr(self, name)
            target = spare.get(name)
            if target is None or target.shape != current.shape:
                target = np.empty_like(current)
            _take(current, order, target)
            spare[name] = current
            setattr(self, name, target)

    def swap_ghost(self):
        """The ghost velocities gathered in this evaluation serve the next one."""
        self.ghost_vx, self.ghost_vx_out = self.ghost_vx_out, self.ghost_vx
        self.ghost_vz, self.ghost_vz_out = self.ghost_vz_out, self.ghost_vz
