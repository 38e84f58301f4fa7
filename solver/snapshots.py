"""Particle snapshots as VTK (.vtu) files through meshio, for ParaView: one file per
output instant under DIR/particles/, points with their fields (velocity, density,
pressure, phase, kind, sediment fraction, effective viscosity)."""

from pathlib import Path

import meshio
import numpy as np


class SnapshotWriter:
    def __init__(self, folder):
        self.folder = Path(folder)
        self.count = 0

    def write(self, sim):
        p = sim.p
        self.folder.mkdir(parents=True, exist_ok=True)
        order = np.argsort(p.pid)  # particles in their original order in every file
        points = np.column_stack([p.x[order], np.zeros(p.n), p.z[order]])
        data = {
            "velocity": np.column_stack([p.vx[order], np.zeros(p.n), p.vz[order]]),
            "density": p.rho[order], "pressure": p.press[order],
            "phase": p.phase[order].astype(np.int32),
            "fluid": p.is_fluid[order].astype(np.int32),
            "sediment_fraction": p.cv[order], "viscosity": p.mu[order],
        }
        cells = [("vertex", np.arange(p.n).reshape(-1, 1))]
        path = self.folder / f"particles_{self.count:05d}.vtu"
        meshio.write(path, meshio.Mesh(points, cells, point_data=data))
        self.count += 1
        return path
