import atexit
import os
import shutil
import tempfile
from pathlib import Path

# One compiled-kernel cache for the whole session, before Numba is imported: the
# in-process runs, the command-line subprocesses and the workflow's jobs (which take
# NUMBA_CACHE_DIR from the environment) then compile once, not once per cache (a cold
# compile is ~40 s). Tests of the cache itself set their own.
if "NUMBA_CACHE_DIR" not in os.environ:
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="dam_scour_test_numba_")
    atexit.register(shutil.rmtree, os.environ["NUMBA_CACHE_DIR"], ignore_errors=True)

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def pytest_configure(config):
    """Under pytest-xdist each worker stands for one of the machine's cores: one Numba
    thread each, so two workers do not contend for both cores (runs are the same on any
    number of threads: tests/test_stability.py)."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        import numba

        numba.set_num_threads(1)


@pytest.fixture(scope="session")
def ko_data():
    """Koshizuka & Oka (1996) front positions: T = t sqrt(2g/L), Z = x/L (shipped with
    the package, dam_scour/data/)."""
    from dam_scour import reference_data

    return pd.read_csv(reference_data("koshizuka_oka_1996_front.csv"), comment="#")


def run_scene(name, overrides=(), dp=None, t_end=None, every=None):
    """Run a scene through the Python API; returns (sim, recorder, snapshots).

    `every` (s) collects particle snapshots (copies by particle id) for checks that
    need more than run.nc holds."""
    from dam_scour.run import start

    snaps = []

    def hook(s):
        if every is not None:
            order = np.argsort(s.p.pid)  # by particle id: comparable between instants
            snaps.append({"t": s.t, **{k: getattr(s.p, k)[order].copy()
                                       for k in ("x", "z", "vx", "vz", "rho", "is_fluid")}})

    run = start(name, overrides, dp=dp, t_end=t_end).advance(every=every, on_output=hook)
    return run.sim, run.recorder, snaps


def series(rec, name):
    return np.asarray(rec.series[name])
