"""Refinement of the study grid (`snakemake --cores 2 refine`), in one of two modes.

- surface: the cases where the response surface (analysis/surface.py) knows least
  whether they belong to the design region, picked one by one (surface.place_cases)
  from the designs in the grid's box that the particle lattice holds in whole
  millimetres (lattice_candidates).
- midpoints: cases between the grid points near the least scour: apron lengths half way
  between the apron lengths of the two best cases, barrier heights half way between the
  grid heights up to `max_height_mm`.
Either way a case is kept only where the particle lattice can hold it (a multiple of
dp, at least two particles for a barrier) so that nothing is rounded.
"""

import math

from dam_scour.case import (
    MM_PER_M,
    Case,
    case_lengths_mm,
    case_name,
    on_lattice,
    spans_min_particles,
)

__all__ = ["case_lengths_mm", "case_name", "lattice_candidates", "refinement_cases"]


def lattice_step_mm(dp, most=1000) -> int:
    """The least whole number of millimetres that is a whole number of particles."""
    for k in range(1, most + 1):
        if on_lattice(k / MM_PER_M, dp):
            return k
    raise ValueError(f"no length up to {most} mm is a multiple of dp = {dp} m")


def lattice_candidates(grid, dp):
    """The (L_mm, H_mm) in the grid's box, on the lattice in whole millimetres (a barrier
    at least MIN_PARTICLES tall), that the grid does not have."""
    step = lattice_step_mm(dp)
    Ls = [L for L, _ in grid]
    Hs = [H for _, H in grid]
    out = []
    for L in range(int(math.ceil(min(Ls) / step)) * step, int(max(Ls)) + 1, step):
        for H in range(int(math.ceil(min(Hs) / step)) * step, int(max(Hs)) + 1, step):
            if H > 0 and not spans_min_particles(H / MM_PER_M, dp):
                continue
            if not any(math.isclose(L, a) and math.isclose(H, b) for a, b in grid):
                out.append((L, H))
    return out


def refinement_cases(table, grid, dp, max_height_mm=50.0):
    """table: rows with apron_length, barrier_height (m) and mean (the figure of merit's
    ensemble mean) of the base study; grid: its (L_mm, H_mm) cases. Returns the sorted
    (L_mm, H_mm) of the added cases (none that the grid has)."""
    ranked = table.dropna(subset=["mean"]).sort_values("mean")
    lengths = []
    for L in ranked.apron_length:
        L_mm = Case(L, 0.0).lengths_mm[0]
        if L_mm not in lengths:
            lengths.append(L_mm)
        if len(lengths) == 2:
            break
    heights = sorted({h for _, h in grid})
    low = [h for h in heights if h <= max_height_mm + 1e-9]
    mid_H = [0.5 * (a + b) for a, b in zip(low, low[1:], strict=False)]
    new_H = [h for h in mid_H if on_lattice(h / MM_PER_M, dp)
             and spans_min_particles(h / MM_PER_M, dp)]
    new_L = []
    if len(lengths) == 2:
        mid = 0.5 * (lengths[0] + lengths[1])
        if on_lattice(mid / MM_PER_M, dp):
            new_L = [mid]
    out = set()
    for L in lengths + new_L:
        for H in low + new_H:
            if (L, H) not in grid and not any(math.isclose(L, a) and math.isclose(H, b)
                                              for a, b in grid):
                out.add((L, H))
    return sorted(out)
