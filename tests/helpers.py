"""Reference implementations and views that only the tests use."""

import json

import netCDF4
import numpy as np
import xarray as xr
from numba import njit

from dam_scour.engine.cells import counting_sort, make_grid
from dam_scour.engine.forces import bits_float, float_bits
from dam_scour.engine.neighbours import NeighbourList
from dam_scour.phases import SEDIMENT

COLUMN_LENGTH = 0.1  # m, the granular_column scene's column.length


def mpm_bulk_flux_pvc(tau_b, tau_c):
    """Meyer-Peter & Mueller (1948) written out for the PVC (d = 3.5 mm, s = 1.54,
    n = 0.40): q_s = 8 (theta - theta_c)^1.5 sqrt((s - 1) g d^3), returned as the bulk
    (grains and pores) volume flux q_s / (1 - n), m2/s; tau_b may be an array."""
    d, s, n = 0.0035, 1.54, 0.40
    unit = (s - 1.0) * 1000.0 * 9.81 * d
    excess = np.clip((np.asarray(tau_b) - tau_c) / unit, 0.0, None)
    return 8.0 * excess ** 1.5 * np.sqrt((s - 1.0) * 9.81 * d ** 3) / (1.0 - n)


def water_hammer_bound(sim):
    """The most a water particle can be compressed in a weakly compressible run: the
    hydrostatic compression of the deepest water, g H0 / c0^2, plus the water hammer of
    an impact on a wall or the bed at the run's largest speed, p = rho0 c0 v, i.e.
    rho / rho0 - 1 <= v / c0 (the Tait EOS gives slightly less)."""
    m = sim.model
    return abs(m.gravity_z) * m.reference_depth / m.c0**2 + sim.max_mach


def by_pid(p, name):
    """A particle array in the original particle order."""
    out = np.empty_like(getattr(p, name))
    out[p.pid] = getattr(p, name)
    return out


def list_pairs(nl):
    """The (a, b) pairs a NeighbourList holds."""
    return {(a, int(b)) for a in range(len(nl.count)) for b in nl.table[a, :nl.count[a]]}


def neighbour_pairs_bruteforce(x, z, radius, period=0.0):
    """All pairs (a, b), a != b, closer than radius: the reference."""
    dx = x[:, None] - x[None, :]
    if period > 0.0:
        dx = dx - period * np.round(dx / period)
    dz = z[:, None] - z[None, :]
    close = dx * dx + dz * dz < radius * radius
    np.fill_diagonal(close, False)
    return {(int(a), int(b)) for a, b in zip(*np.nonzero(close), strict=True)}


def neighbour_pairs_cells(x, z, radius, periodic=False, x_lo=0.0, period=0.0, is_fluid=None):
    """Pairs found through the cell list and the neighbour list, in the caller's original
    indices (all particles are fluid unless is_fluid says otherwise)."""
    fluid = np.ones(len(x), np.bool_) if is_fluid is None else np.asarray(is_fluid, np.bool_)
    grid = make_grid(x, z, radius, periodic, x_lo, period)
    order, cell_start = counting_sort(x, z, grid)
    nl = NeighbourList(len(x), width=4)
    nl.build(x[order], z[order], fluid[order], cell_start, grid, radius)
    return {(int(order[a]), int(order[b])) for a, b in list_pairs(nl)}


@njit
def max_nonnegative(values):
    """max of non-negative floats through their bits (tests float_bits against max)."""
    bits = 0
    for v in values:
        bits = max(bits, float_bits(v))
    return bits_float(bits)


# the documented exception: elapsed seconds, not "seconds since <epoch>"
TIME_REFERENCE = ("time must be in a valid units format", "time does not have correct time units")


def cf_errors(path):
    """The messages of compliance-checker's CF-1.8 check, high and medium priority: the
    medium ones include units, cell_methods and coordinate types a reader relies on."""
    from compliance_checker.runner import CheckSuite, ComplianceChecker

    CheckSuite().load_all_available_checkers()
    report_file = path.with_suffix(".cf.json")
    ComplianceChecker.run_checker(str(path), ["cf:1.8"], 0, "normal",
                                  output_filename=str(report_file), output_format="json")
    report = json.loads(report_file.read_text())["cf:1.8"]
    report_file.unlink()
    return [msg for level in ("high_priorities", "medium_priorities")
            for item in report[level] for msg in item["msgs"]]


def check_cf(path):
    errors = cf_errors(path)
    unexpected = [e for e in errors if not e.startswith(TIME_REFERENCE)]
    assert not unexpected, unexpected
    assert errors, "the checker reports the documented time exception (it ran)"
    with xr.open_dataset(path) as ds:
        import cf_xarray  # noqa: F401  (registers the .cf accessor)

        assert ds.cf["X"].name == "x" and ds.cf["T"].name == "time"
        assert not [k for k in ds.attrs if "." in k]
    with netCDF4.Dataset(path) as nc:
        for name in ("time", "x"):
            assert "_FillValue" not in nc[name].ncattrs(), name
        for name, var in nc.variables.items():
            assert var.dtype.kind != "i" or var.dtype.itemsize == 4, name
            if var.ndim >= 1 and name not in nc.dimensions:
                assert var.filters()["zlib"], name


def lube_runout(a):
    """(low, high) of Lube et al.'s run-out dL / L at aspect ratio a: one value in either
    regime, and the span of the two laws in the transition 1.8 < a < 2.8, where they
    report no single fit."""
    if a < 1.8:
        return 1.2 * a, 1.2 * a
    if a > 2.8:
        return 1.9 * a ** (2.0 / 3.0), 1.9 * a ** (2.0 / 3.0)
    laws = (1.2 * a, 1.9 * a ** (2.0 / 3.0))
    return min(laws), max(laws)


def collapse(aspect_ratio, *overrides, t_end=1.5):
    """(run-out dL / L, final height / L, time to rest in s) of one collapse; the front
    is the third-farthest grain (one grain thrown ahead is not the deposit), the rest the
    last instant with a kinetic energy above 1 % of its peak."""
    from dam_scour.run import start

    run = start("granular_column", [f"column.aspect_ratio={aspect_ratio}", *overrides],
                t_end=t_end)
    sim, rows = run.sim, []

    def sample(s):
        p = s.p
        sed = p.is_fluid & (p.phase == SEDIMENT)
        x = np.sort(p.x[sed])
        ke = 0.5 * np.sum(p.mass[sed] * (p.vx[sed] ** 2 + p.vz[sed] ** 2))
        rows.append((s.t, x[-3], p.z[sed].max(), ke))

    sim.run(t_end, 0.02, on_output=sample, progress=False)
    t, front, top, ke = np.array(rows).T
    half = 0.5 * sim.model.dp
    moving = np.flatnonzero(ke > 0.01 * ke.max())
    length = COLUMN_LENGTH
    return (front[-1] + half - length) / length, (top[-1] + half) / length, t[moving[-1]]
