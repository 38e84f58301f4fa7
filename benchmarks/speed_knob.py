"""A speed-accuracy knob of the time loop, measured on what the validation and the
study resolve:

- `coefh`, the smoothing length h = coefh sqrt(2) dp: a smaller h has fewer neighbours a
  particle (the support radius 2h holds about pi (2h / dp)^2 of them: 25 at coefh 1, 18
  at 0.85), so fewer pairs to sum, at the cost of a noisier kernel estimate and of
  1/coefh as many acoustic steps;
- `cfl`, the time step's fraction of its stable limit: fewer steps, at the cost of the
  time integration's error. The study's integrator is the leapfrog, so for this knob
  every scene below runs the leapfrog.

For each value of the knob:

- `validation`: the Koshizuka & Oka front (`dam_break_ko`, dp = width / 30, leapfrog):
  the worst deviation for T <= 3.1 (the test's bound 0.20) and the water's largest and
  99.9th-percentile density errors; the water hammer of a slab hitting the floor at
  0.8 m/s against Rankine-Hugoniot (bound 3 %); the settled bed's p' against the
  buoyant overburden of the published PVC (bound 10 %) and the surface's movement
  (bound 0.25 dp);
- `study`: S of the ledger's two cases (L = 0.5 m, H = 25 mm and 0) at dp 8.33 mm,
  K realizations with the same seeds under every value, two single-threaded runs at a
  time, and the paired difference from the most conservative value (the largest h,
  the smallest CFL) with its 95 % t interval;
- `speed`: `python -m dam_scour bench --scene study_case --dp 0.008333`, each value
  in turn, alternated `--rounds` times (the median of each bench's repeats).

    python benchmarks/speed_knob.py validation|study|speed [--knob coefh|cfl] [--values ...]

docs/performance.md has the figures and the verdict.
"""

import argparse
import json
import math
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pandas as pd
from scipy import stats

STUDY_DP = 0.025 / 3
CASES = {"H25": ["apron.length=0.5", "barrier.height=0.025"],
         "H0": ["apron.length=0.5", "barrier.height=0.0"]}


def _one_thread():
    import numba
    numba.set_num_threads(1)


KNOBS = {"coefh": {"default": [0.85, 0.92, 1.0], "reference": max, "extra": []},
         "cfl": {"default": [0.4, 0.5, 0.6, 0.7], "reference": min,
                 "extra": ["physics.integrator=leapfrog"]}}


def settings(knob, value):
    """The overrides of one knob setting."""
    return [f"physics.{knob}={value}"] + KNOBS[knob]["extra"]


def front(knob, value):
    from dam_scour import reference_data
    from dam_scour.run import start

    run = start("dam_break_ko", ["resolution.dp=column.width / 30"]  # the leapfrog's scene
                + settings(knob, value)).advance()
    sim, rec = run.sim, run.recorder
    width = sim.scene.get("column.width")
    ko = pd.read_csv(reference_data("koshizuka_oka_1996_front.csv"), comment="#")
    ko = ko[ko["T"] <= 3.1]
    t = np.asarray(rec.series["time"])
    T = t * math.sqrt(2 * 9.81 / width)
    simulated = np.interp(ko["T"], T, np.asarray(rec.series["front_position"]) / width)
    return {"front_worst": float(np.max(np.abs(simulated - ko["Z"]) / ko["Z"])),
            "density_error_max": float(np.max(rec.series["max_density_error_water"])),
            "density_error_p999": float(np.max(rec.series["density_error_water_p999"])),
            "wall_s": sim.wall_time_s}


def hammer(knob, value, v=0.8, c0=20.0):
    from dam_scour.engine.simulation import Simulation
    from dam_scour.phases import WATER
    from dam_scour.scene import load_scene

    sim = Simulation(load_scene("still_water", [
        "physics.gravity=0", f"physics.sound_speed={c0}", "fluid.water.x=[0.2,0.8]"]
        + settings(knob, value), dp=0.01))
    sim.p.vz[sim.p.is_fluid] = -v
    t_end = 0.15 / c0
    sim.run(t_end, t_end, progress=False)
    p = sim.p
    stopped = p.is_fluid & (p.phase == WATER) & (np.abs(p.x - 0.5) < 0.15) & (p.z < 0.08)
    gamma = 7.0
    lo, hi = 1.0, 1.0 + 2.0 * v / c0  # Rankine-Hugoniot with the Tait EOS, by bisection
    for _ in range(100):
        r = 0.5 * (lo + hi)
        excess = (c0 ** 2 / gamma) * (r ** gamma - 1.0) * (1.0 - 1.0 / r) - v ** 2
        lo, hi = (r, hi) if excess < 0.0 else (lo, r)
    measured = float(np.mean(p.rho[stopped] / 1000.0 - 1.0))
    return {"hammer_ratio": measured / (0.5 * (lo + hi) - 1.0)}


def settled_bed(knob, value):
    from dam_scour.phases import SEDIMENT
    from dam_scour.run import start

    run = start("settled_bed", ["water_layer.depth=0.25", "sediment.unyielded=rigid"]
                + settings(knob, value))
    p = run.sim.p
    dp = run.sim.model.dp

    def top(p):
        s = p.is_fluid & (p.phase == SEDIMENT)
        k = np.floor(p.x[s] / dp).astype(int)
        out = np.zeros(int(round(0.5 / dp)) + 1)
        np.maximum.at(out, k, p.z[s] + 0.5 * dp)
        return out

    top0 = top(p)
    run.advance()
    p = run.sim.p
    s = p.is_fluid & (p.phase == SEDIMENT)
    z_top = run.sim.scene.get("sediment_layer.thickness")
    expected = (1.0 - 0.40) * (1540.0 - 1000.0) * 9.81 * (z_top - p.z[s])
    deep = (z_top - p.z[s]) > 2 * dp
    return {"p_eff_worst": float(np.max(np.abs(p.p_eff[s][deep] / expected[deep] - 1.0))),
            "surface_move_dp": float(np.max(np.abs(top(p) - top0)) / dp)}


def validation(job):
    knob, value = job
    _one_thread()
    return {knob: value, **front(knob, value), **hammer(knob, value),
            **settled_bed(knob, value)}


def study_run(job):
    knob, value, case, seed = job
    _one_thread()
    from dam_scour.run import start

    run = start("study_case", CASES[case] + settings(knob, value)
                + [f"realization.seed={seed}"], dp=STUDY_DP)
    run.advance()
    return {knob: value, "case": case, "seed": seed,
            "S": float(np.max(run.recorder.series["max_scour_depth_history"])),
            "wall_s": run.sim.wall_time_s, "steps": run.sim.steps}


def paired(runs, knob, reference, confidence=0.95):
    rows = []
    ref = runs[np.isclose(runs[knob], reference)].set_index(["case", "seed"]).S
    for (value, case), g in runs.groupby([knob, "case"]):
        d = (g.set_index(["case", "seed"]).S - ref).dropna().to_numpy()
        half = (stats.t.ppf(0.5 + confidence / 2, d.size - 1) * d.std(ddof=1)
                / math.sqrt(d.size)) if d.size > 1 else math.nan
        rows.append({knob: value, "case": case, "K": len(g), "S_mean_mm": 1e3 * g.S.mean(),
                     "S_sd_mm": 1e3 * g.S.std(ddof=1),
                     "paired_difference_mm": 1e3 * d.mean(), "ci_half_mm": 1e3 * half,
                     "wall_s_median": g.wall_s.median()})
    return pd.DataFrame(rows)


def bench(knob, value, steps, repeats):
    out = subprocess.run(
        [sys.executable, "-m", "dam_scour", "bench", "--scene", "study_case", "--dp",
         str(STUDY_DP), "--steps", str(steps), "--threads", "1", "--repeats", str(repeats),
         *[arg for kv in settings(knob, value) for arg in ("--set", kv)], "--json"],
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("part", choices=("validation", "study", "speed"))
    ap.add_argument("--knob", choices=sorted(KNOBS), default="coefh")
    ap.add_argument("--values", type=float, nargs="+",
                    help="the knob's settings within their accepted ranges (default: coefh "
                         "0.85 0.92 1; cfl 0.4 to 0.7)")
    ap.add_argument("--realizations", type=int, default=3)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--csv", help="write the rows here")
    args = ap.parse_args()
    knob = args.knob
    values = args.values or KNOBS[knob]["default"]
    pd.set_option("display.width", 200)
    if args.part == "validation":
        with ProcessPoolExecutor(2) as pool:
            table = pd.DataFrame(pool.map(validation, [(knob, v) for v in values]))
    elif args.part == "study":
        jobs = [(knob, v, case, k) for k in range(args.realizations) for case in CASES
                for v in values]
        with ProcessPoolExecutor(2) as pool:
            runs = pd.DataFrame(pool.map(study_run, jobs))
        if args.csv:
            runs.to_csv(args.csv.replace(".csv", "_runs.csv"), index=False)
        table = paired(runs, knob, reference=KNOBS[knob]["reference"](values))
    else:
        rows = []
        for r in range(args.rounds):
            order = values if r % 2 == 0 else values[::-1]
            rows += [{knob: v, "round": r, **bench(knob, v, args.steps, args.repeats)}
                     for v in order]
        table = pd.DataFrame(rows)
    if args.csv:
        table.to_csv(args.csv, index=False)
    print(table.to_string(index=False))


if __name__ == "__main__":
    main()
