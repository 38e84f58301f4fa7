from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session")
def ko_data():
    """Koshizuka & Oka (1996) front positions: T = t sqrt(2g/L), Z = x/L (shipped with
    the package, solver/data/)."""
    from solver import reference_data

    return pd.read_csv(reference_data("koshizuka_oka_1996_front.csv"), comment="#")


def run_scene(name, overrides=(), dp=None, t_end=None, every=None):
    """Run a scene through the Python API; returns (sim, recorder, snapshots).

    `every` (s) collects particle snapshots (copies by particle id) for checks that
    need more than run.nc holds."""
    from solver.diagnostics import Recorder
    from solver.scene import load_scene
    from solver.simulation import Simulation

    scene = load_scene(name, overrides, dp=dp, t_end=t_end)
    sim = Simulation(scene)
    rec = Recorder(sim)
    snaps = []

    def hook(s):
        rec.sample(s)
        if every is not None:
            snaps.append({"t": s.t, **{k: s.p.by_pid(k) for k in ("x", "z", "vx", "vz", "rho")},
                          "is_fluid": s.p.by_pid("is_fluid")})

    out = scene.values["time"]["output_interval"] if every is None else every
    sim.run(scene.values["time"]["t_end"], out, on_output=hook, progress=False)
    return sim, rec, snaps


def series(rec, name):
    return np.asarray(rec.series[name])
