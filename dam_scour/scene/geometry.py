"""Geometry builder: a validated scene -> particles on one Cartesian lattice.

All particles sit on the lattice of spacing dp with centres at ((i + 1/2) dp, (j + 1/2) dp),
so tank walls, solid blocks and fluid blocks fit together without gaps or overlaps.
A lattice site belongs to a block when its centre lies inside the block; faces that are
not on the lattice are therefore rounded to the nearest lattice line (reported as
warnings). Solids (tank walls and solid blocks) keep only the sites within
`n_layers` of open space, so a thick floor costs no more than a thin one.
"""

import dataclasses
import math
import os
from dataclasses import dataclass, field

import numpy as np
from matplotlib.path import Path

from dam_scour.case import MIN_PARTICLES, on_lattice, spans_min_particles
from dam_scour.engine.kernel import smoothing_length
from dam_scour.errors import InputError
from dam_scour.phases import PHASES, SEDIMENT, WATER  # noqa: F401 (importable from here too)

_TOL = 1e-9


@dataclass
class Geometry:
    x: np.ndarray
    z: np.ndarray
    phase: np.ndarray  # int32, fluid phase index (walls: water, whose EOS they use)
    is_fluid: np.ndarray  # bool
    pressure: np.ndarray  # initial hydrostatic pressure, Pa
    n_layers: int
    solids: dict  # name -> (x0, x1, z0, z1) of the solids present
    warnings: list = field(default_factory=list)
    vx: np.ndarray | None = None  # initial horizontal velocity (fluid.*.velocity_x); None: 0


def boundary_layers(values) -> int:
    """Layers of boundary particles: enough to fill the kernel support (>= 2h/dp)."""
    dp = values["resolution"]["dp"]
    given = values["physics"]["boundary_layers"]
    need = math.ceil(2.0 * smoothing_length(dp, values["physics"]["coefh"]) / dp - 1e-9)
    return need if given is None else given


def _check_block(section, name, block, length, height, dp, warnings, may_vanish,
                 max_rounding):
    """Inside the tank, at least two particles across, faces on the lattice."""
    x0, x1 = block["x"]
    z0, z1 = block["z"]
    if may_vanish and (x1 - x0 <= _TOL or z1 - z0 <= _TOL):
        return False  # an optional block of zero size is simply absent
    for axis, (lo, hi), top in (("x", (x0, x1), length), ("z", (z0, z1), height)):
        where = f"{section}.{name}.{axis}"
        if lo < -_TOL or hi > top + _TOL:
            raise InputError(where, f"[{lo:g}, {hi:g}] lies outside the tank [0, {top:g}]")
        if not spans_min_particles(hi - lo, dp):
            raise InputError(where, f"extent {hi - lo:g} m is less than {MIN_PARTICLES} "
                                    f"particles ({MIN_PARTICLES} dp = {MIN_PARTICLES * dp:g} m):"
                                    " dp too coarse")
        for v in (lo, hi):
            if not on_lattice(v, dp):
                warnings.append(f"{where}: face {v:g} is not on the dp lattice; "
                                f"rounded to {round(v / dp) * dp:g}")
        rounded = (round(hi / dp) - round(lo / dp)) * dp
        change = abs(rounded - (hi - lo)) / (hi - lo)
        if change > max_rounding:
            raise InputError(where, f"extent {hi - lo:g} m becomes {rounded:g} m on the "
                                    f"dp = {dp:g} m lattice ({100 * change:.0f} % > "
                                    f"resolution.max_rounding); choose a dp that divides it")
    return True


def _dilate(mask, n, periodic_x):
    """Sites within Chebyshev distance n of a True site."""
    out = mask.copy()
    nx, nz = mask.shape
    for di in range(-n, n + 1):
        for dj in range(-n, n + 1):
            shifted = np.zeros_like(mask)
            if periodic_x:
                rolled = np.roll(mask, di, axis=0)
            else:
                rolled = np.zeros_like(mask)
                src = slice(max(0, -di), nx - max(0, di))
                dst = slice(max(0, di), nx - max(0, -di))
                rolled[dst] = mask[src]
            zs = slice(max(0, -dj), nz - max(0, dj))
            zd = slice(max(0, dj), nz - max(0, -dj))
            shifted[:, zd] = rolled[:, zs]
            out |= shifted
    return out


def _hydrostatic_pressure(fluid, solid, rho0_site, g_abs, dp, n_layers):
    """Pressure of every site from the column of fluid above it.

    Walking down a lattice column, a fluid site adds its own weight rho0 g dp; a solid
    site continues with the weight of water (walls use the water EOS). Wall columns
    with no fluid above take the pressure of the nearest fluid column at the same level.
    """
    nx, nz = fluid.shape
    p = np.zeros((nx, nz))
    has_fluid = fluid.any(axis=1)
    for i in range(nx):
        if not has_fluid[i]:
            continue
        running = 0.0
        wet = False
        for j in range(nz - 1, -1, -1):
            if fluid[i, j]:
                wet = True
                w = rho0_site[i, j] * g_abs * dp
                p[i, j] = running + 0.5 * w
                running += w
            elif wet and solid[i, j]:
                w = rho0_site[i, j] * g_abs * dp
                p[i, j] = running + 0.5 * w
                running += w
    for i in np.nonzero(~has_fluid)[0]:
        for k in range(1, n_layers + 1):
            near = [c for c in (i - k, i + k) if 0 <= c < nx and has_fluid[c]]
            if near:
                src = near[0]
                rows = solid[i]
                p[i, rows] = p[src, rows]
                break
    return p


# Memory of a run, for refusing one that cannot fit before allocating it: bytes per
# lattice site while the geometry is built (coordinates and masks), and per particle
# during the run (state, neighbour list and cells), with a safety factor of about 2.5
# over the peak resident memory measured (docs/performance.md).
SITE_BYTES = 48
PARTICLE_BYTES = 2048


def available_memory() -> int:
    """Bytes the machine can still give (MemAvailable), or its physical memory."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def estimated_particles(fluids, length, height, dp, nl) -> int:
    fluid = sum((b["x"][1] - b["x"][0]) * (b["z"][1] - b["z"][0]) for b in fluids.values())
    walls = 2.0 * (length + height) * nl * dp
    return int((fluid + walls) / dp**2)


def _check_memory(values, fluids, length, height, dp, nl):
    sites = (length / dp + 2 * nl + 1) * (height / dp + nl + 1)
    n = estimated_particles(fluids, length, height, dp, nl)
    need = sites * SITE_BYTES + n * PARTICLE_BYTES
    have = values["resolution"]["memory_fraction"] * available_memory()
    if need > have:
        raise InputError("resolution.dp", f"{dp:g} m needs about {n:.3g} particles and "
                                          f"{need / 2**30:.1f} GiB, more than the "
                                          f"{have / 2**30:.1f} GiB this machine can give")


def build(values) -> Geometry:
    """Particles of a validated scene (raises InputError for impossible geometry)."""
    tank = values["tank"]
    length, height, periodic = tank["length"], tank["height"], tank["periodic_x"]
    dp = values["resolution"]["dp"]
    warnings = []
    nl = boundary_layers(values)
    if periodic and abs(length / dp - round(length / dp)) > 1e-6:
        raise InputError("tank.length", "must be a multiple of dp when tank.periodic_x is true")
    if periodic and length < 3 * 2.0 * smoothing_length(dp, values["physics"]["coefh"]) * 1.01:
        raise InputError("tank.length", "a periodic tank must be at least three kernel "
                                        "supports (6h) long")
    if min(length, height) < 4 * dp:
        raise InputError("resolution.dp", f"{dp:g} m is too coarse for a "
                                          f"{length:g} x {height:g} m tank")

    rounding = values["resolution"]["max_rounding"]
    fluids = {n: b for n, b in values["fluid"].items()
              if _check_block("fluid", n, b, length, height, dp, warnings, False, rounding)}
    solids = {n: b for n, b in values["solids"].items()
              if _check_block("solids", n, b, length, height, dp, warnings, b["optional"],
                              rounding)}

    _check_memory(values, fluids, length, height, dp, nl)
    pad = 0 if periodic else nl
    i = np.arange(-pad, int(round(length / dp)) + pad + 1)
    j = np.arange(-nl, int(math.ceil(height / dp - 1e-9)))
    xc = (i + 0.5) * dp
    zc = (j + 0.5) * dp
    X, Z = np.meshgrid(xc, zc, indexing="ij")
    if periodic:
        keep_x = X < length
        inside = (Z > 0.0) & keep_x
    else:
        keep_x = np.ones_like(X, bool)
        inside = (X > 0.0) & (X < length) & (Z > 0.0)
    in_solid_block = np.zeros_like(X, bool)
    for b in solids.values():
        in_solid_block |= _inside(X, Z, b)
    solid = keep_x & (~inside | in_solid_block)
    open_space = inside & ~in_solid_block
    solid &= _dilate(open_space, nl, periodic)

    # fluid blocks in file order: a later block replaces an earlier one where they overlap
    fluid = np.zeros_like(X, bool)
    phase_site = np.zeros(X.shape, np.int32)
    rho0_site = np.full(X.shape, values["water"]["density"])
    vx_site = np.zeros(X.shape)
    owner = {}  # block name -> its sites, to name the blocks an overlap is between
    solid_sites = {n: _inside(X, Z, b) & keep_x for n, b in solids.items()}
    for name, b in fluids.items():
        block_sites = _inside(X, Z, b) & keep_x
        warnings.extend(_overlaps(f"fluid.{name}", block_sites, solid_sites, "solids",
                                  "the solid keeps them"))
        warnings.extend(_overlaps(f"fluid.{name}", block_sites, owner, "fluid",
                                  f"fluid.{name} replaces it there", inclusions=True))
        owner[name] = block_sites
        sites = block_sites & open_space
        if not sites.any():
            raise InputError(f"fluid.{name}", "no particle left after removing solids")
        fluid |= sites
        phase_site[sites] = PHASES[b["phase"]]
        rho0_site[sites] = rest_density(values, b["phase"])
        vx_site[sites] = b["velocity_x"]
    p = _hydrostatic_pressure(fluid, solid, rho0_site, abs(values["physics"]["gravity"]), dp, nl)

    take = fluid | solid
    present = {n: (*b["x"], *b["z"]) for n, b in solids.items()}
    return Geometry(x=X[take].copy(), z=Z[take].copy(), phase=phase_site[take].copy(),
                    is_fluid=fluid[take].copy(), pressure=p[take].copy(), n_layers=nl,
                    solids=present, warnings=warnings, vx=vx_site[take].copy())


def _overlaps(where, sites, others, section, outcome, inclusions=False):
    """One warning per block in `others` whose lattice sites the block at `where` shares:
    overlapping blocks are legal (file order and solids decide), but rarely meant. With
    `inclusions`, a block wholly inside another (a grain in water) is meant: no warning."""
    for other, other_sites in others.items():
        shared = int(np.count_nonzero(sites & other_sites))
        if shared and not (inclusions and shared == np.count_nonzero(sites)):
            yield (f"{where}: overlaps {section}.{other} at {shared} lattice sites; "
                   f"{outcome}")


def perturbed(geometry, seed, amplitude, dp):
    """The geometry with every fluid particle moved by a seeded uniform offset in
    [-amplitude, amplitude] dp in x and in z: one realization of an ensemble. Walls stay
    on the lattice; seed None leaves the lattice as it is."""
    if seed is None or amplitude == 0.0:
        return geometry
    rng = np.random.default_rng(seed)
    n = int(geometry.is_fluid.sum())
    x, z = geometry.x.copy(), geometry.z.copy()
    x[geometry.is_fluid] += rng.uniform(-amplitude, amplitude, n) * dp
    z[geometry.is_fluid] += rng.uniform(-amplitude, amplitude, n) * dp
    return dataclasses.replace(geometry, x=x, z=z)


def _inside(X, Z, block):
    """Lattice sites whose centre lies in a rectangle or polygon block."""
    if block.get("polygon") is not None:
        path = Path(block["polygon"])
        pts = np.column_stack([X.ravel(), Z.ravel()])
        return path.contains_points(pts).reshape(X.shape)
    x0, x1 = block["x"]
    z0, z1 = block["z"]
    return (X >= x0) & (X < x1) & (Z >= z0) & (Z < z1)


def has_water(values) -> bool:
    return any(b["phase"] == "water" for b in values["fluid"].values())


def rest_density(values, phase) -> float:
    """rho0 of a phase: water, or saturated sediment (S2), or dry sediment without water."""
    rho_w = values["water"]["density"]
    if phase == "water":
        return rho_w
    sed = values["sediment"]
    n = sed["porosity"]
    pore = rho_w if has_water(values) else 0.0
    return (1.0 - n) * sed["density"] + n * pore
