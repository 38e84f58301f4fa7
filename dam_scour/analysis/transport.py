"""Who carries the sediment: the flux through a reach of the bed, split by the state the
hold/release pass (sediment/yielding.py) left each grain in. It shows which transport the
bed-load limit caps at the Meyer-Peter & Mueller flux and which it does not
(docs/sediment_model.md, section 4).

    python -m dam_scour.analysis.transport study_case --dp 0.005 --set realization.seed=1 \\
        --reach 1.5 2.3 --t-end 1.3
"""

import argparse
import math
import sys

import numpy as np

from dam_scour.engine.simulation import Simulation
from dam_scour.errors import InputError, StabilityError
from dam_scour.phases import SEDIMENT
from dam_scour.run import start
from dam_scour.sediment.bedload_laws import bedload_flux

# the states, in the order of the hold/release pass's own tests
CLASSES = (
    "held",          # bed held at rest
    "bed_load",      # grains under the bed-load speed limit (driven bed grains; with
                     # sediment.bedload_scope = near_bed also on a face or lifted)
    "face",          # on a face steeper than phi, not limited: it fails under gravity
    "stopping",      # braked by Coulomb friction, no flow drive
    "off_skeleton",  # bed by c_v, but more than a spacing above its column's packed bed
    "suspended",     # c_v below sediment.bed_fraction
    "driven",        # driven bed grains without a limit (sediment.bedload = none)
)


def transport_classes(sim: Simulation) -> np.ndarray:
    """Index into CLASSES of every sediment particle (-1 elsewhere), from the state of the
    last force evaluation (sim.evaluate() or a step)."""
    p, m = sim.p, sim.model
    rp, col, dp = m.rheology, sim.sediment.columns, m.dp
    sed = p.is_fluid & (p.phase == SEDIMENT)
    c = np.clip(((p.x - sim.sediment.column_x0) / dp).astype(int), 0, sim.sediment.n_columns - 1)
    off = p.z - 0.5 * dp > col["top"][c] + dp
    excess = (p.z - 0.5 * dp > col["repose"][c]) & (np.abs(col["slope"][c]) > rp.tan_phi)
    depth = np.maximum(col["surface"][c] - p.z - 0.5 * dp, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = col["tau_b"][c] / (rp.critical_stress + rp.cohesion
                                   + rp.tan_phi * rp.rho_buoyant * rp.g_abs * depth)
    out = np.full(p.x.shape, -1)
    out[sed] = CLASSES.index("driven")
    out[sed & (ratio < rp.hold_ratio)] = CLASSES.index("stopping")
    out[sed & excess] = CLASSES.index("face")
    out[sed & p.frozen] = CLASSES.index("held")
    out[sed & (off | ~np.isfinite(col["surface"][c]))] = CLASSES.index("off_skeleton")
    out[sed & (p.cv < rp.bed_fraction)] = CLASSES.index("suspended")
    # last: with bedload_scope = near_bed the limit also covers grains on a face and
    # grains lifted off the bed
    out[sed & np.isfinite(p.speed_cap)] = CLASSES.index("bed_load")
    return out


def flux_split(sim: Simulation, x0: float, x1: float) -> dict:
    """Per class: the sediment flux through [x0, x1] per unit width (sum of volume x u_x
    over the reach, divided by its length; m2/s) and the volume there (m2). Beside them
    the mean bed shear stress of the reach's bed columns and the mean bulk MPM flux of
    their stress (NaN without the bed-load limit)."""
    p, m = sim.p, sim.model
    rp = m.rheology
    kind = transport_classes(sim)
    inside = (p.x > x0) & (p.x < x1)
    volume = p.mass / p.rho
    out = {}
    for k, name in enumerate(CLASSES):
        mine = inside & (kind == k)
        out[f"{name}_flux"] = float(np.sum(volume[mine] * p.vx[mine]) / (x1 - x0))
        out[f"{name}_volume"] = float(np.sum(volume[mine]))
    x = sim.sediment.column_x0 + (np.arange(sim.sediment.n_columns) + 0.5) * m.dp
    bed = (x > x0) & (x < x1) & np.isfinite(sim.sediment.columns["surface"])
    tau_b = sim.sediment.columns["tau_b"][bed]
    mpm = np.array([bedload_flux(t, rp.critical_stress, rp.shields_unit, rp.bedload_form,
                                 rp.bedload_coefficient, rp.bedload_exponent)
                    for t in tau_b]) * rp.bedload_scale
    out["tau_b_mean"] = float(tau_b.mean()) if tau_b.size else math.nan
    out["mpm_flux"] = float(mpm.mean()) if tau_b.size and rp.bedload_coefficient > 0 \
        else math.nan
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m dam_scour.analysis.transport",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("scene")
    ap.add_argument("--dp", type=float, help="particle spacing in m")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--t-end", type=float, default=1.5, help="physical end time, s")
    ap.add_argument("--reach", type=float, nargs=2, default=(1.5, 2.3), metavar=("X0", "X1"),
                    help="the stretch of bed, m (default: the first 0.8 m downstream of "
                         "study_case's apron)")
    ap.add_argument("--every", type=float, default=0.05, help="sampling interval, s")
    args = ap.parse_args(argv)
    try:
        return _print_split(args)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except StabilityError as exc:
        print(f"unstable: {exc}", file=sys.stderr)
        return 3


def _print_split(args) -> int:
    """The flux split of every sample of a run, as a tab-separated table on stdout."""
    if not args.reach[0] < args.reach[1]:
        raise InputError("--reach", f"X0 must be below X1, got {args.reach[0]:g} "
                         f"{args.reach[1]:g}")
    if not args.every > 0:
        raise InputError("--every", f"must be a time > 0 s, got {args.every:g}")
    run = start(args.scene, args.set, dp=args.dp, t_end=args.t_end)
    if run.sim.sediment is None:
        raise InputError("scene", f"{args.scene} has no sediment")
    names = [f"{c}_flux" for c in CLASSES] + ["mpm_flux", "tau_b_mean"]
    print("t_s\t" + "\t".join(n.replace("_flux", "_cm2_s") if n != "tau_b_mean"
                               else "tau_b_Pa" for n in names))

    def sample(s):
        row = flux_split(s, *args.reach)
        values = [row[n] * (1e4 if n != "tau_b_mean" else 1.0) for n in names]
        print(f"{s.t:.3f}\t" + "\t".join(f"{v:.3f}" for v in values), flush=True)
    run.advance(every=args.every, on_output=sample)
    return 0


if __name__ == "__main__":
    sys.exit(main())
