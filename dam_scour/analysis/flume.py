"""The flume check: the model's uniform open-channel flow over a bed of the flume's grain
against the measured runs of Meyer-Peter & Mueller (1948), as recompiled by Recking
(2010) (dam_scour/data/meyer_peter_muller_1948_flume_runs.csv).

Each run is the `uniform_flume` scene at the run's depth, slope and grain, started at
rest and run until the flow is steady. Three things are compared over its steady window:

- the flow's resistance: the depth-mean velocity U against the velocity the flume's bed
  friction gives a flow with no side walls, U_ref = U_meas sqrt(rho g h S / tau_bed).
  The compiled Shields stress is the bed's share, tau_bed = theta (rho_s - rho) g d, of
  the flume's rho g h S, the side walls carrying the rest; a 2-D flow has no walls;
- the bed shear stress each `sediment.bed_shear` estimator reads from the same flow
  against the momentum balance of the steady uniform flow, rho g h S with the model's
  own depth h (the water's volume over the channel's length): what the water loses to
  the bed;
- the sediment flux through the particles (the grains' volume flux, (1 - n) times the
  bulk flux of the sediment particles) as q* = q_s / sqrt((s - 1) g d^3) against the
  measured q*.
A run that does not level off within its time says so (`steady`, `why`).
"""

import math

import numpy as np
import pandas as pd

from dam_scour import reference_data
from dam_scour.phases import SEDIMENT, WATER
from dam_scour.scene.schema import PHYSICS
from dam_scour.sediment.skeleton import bed_shear_stress, log_law_drag_coefficient

MM = 1000.0

DATA = "meyer_peter_muller_1948_flume_runs.csv"
SCENE = "uniform_flume"
# the light-material runs, and the sand runs of the same grain size (5.2 mm) that span
# the light runs' Shields stresses from 0.07 up (the sand's highest is 0.166)
LIGHT_RUNS = tuple(range(1076, 1085))
SAND_RUNS = (1059, 1060, 1074, 1061, 1071, 1063, 1073)
# the steady window: the last third of the run; steady where the depth-mean velocity
# changes by less than STEADY_CHANGE of itself within it (a linear fit's rise) and from
# the middle third (the means' change). A steady model flow still swings by +-5-10 %
# over several seconds (run 1083 levels off at 8 s and then moves between 0.30 and 0.38
# m/s to 29 s), so a smaller change cannot be told from those swings
STEADY_SHARE = 1.0 / 3.0
STEADY_CHANGE = 0.10


def flume_runs() -> pd.DataFrame:
    """The compiled runs with short column names, indexed by run ID."""
    raw = pd.read_csv(reference_data(DATA), comment="#", skipinitialspace=True)
    raw.columns = [c.strip() for c in raw.columns]
    data = raw.rename(columns={
        "ID": "run", "grain size (mm)": "d_mm", "rho_s (kg/m3)": "rho_s",
        "rho (kg/m3)": "rho", "slope": "slope", "flow velocity (m/s)": "velocity",
        "flow depth (m)": "depth", "Shields stress": "shields",
        "dimensionless bedload flux per unit width": "q_star"})
    data["d"] = data.d_mm / 1000.0
    return data.set_index("run")


def reference_velocity(row, depth=None, g=9.81) -> float:
    """The depth-mean velocity of a flow with the flume's bed friction and no side
    walls, at the flume's slope: U sqrt(rho g h S / tau_bed) at the flume's depth h; at
    another depth (the model's, rounded to its lattice) scaled by the resistance law the
    runs follow, U ~ (h S)^(1/2) (h / d)^b (`depth_exponent`)."""
    tau_bed = row.shields * (row.rho_s - row.rho) * g * row.d
    u = row.velocity * math.sqrt(row.rho * g * row.depth * row.slope / tau_bed)
    if depth is None:
        return u
    return u * (depth / row.depth) ** (0.5 + depth_exponent())


def resistance_law(data=None):
    """(b, scatter) of the runs' resistance law U / u* = a (h / d)^b, u* the bed's
    friction velocity sqrt(tau_bed / rho), fitted in log10 over all runs: b = 0.128, and
    the runs scatter about it by 0.024 in log10 U (a standard deviation)."""
    d = flume_runs() if data is None else data
    u_star = np.sqrt(d.shields * (d.rho_s - d.rho) * 9.81 * d.d / d.rho)
    x, y = np.log10(d.depth / d.d), np.log10(d.velocity / u_star)
    b, a = np.polyfit(x, y, 1)
    return float(b), float(np.std(y - (a + b * x), ddof=2))


def depth_exponent(data=None) -> float:
    """b of the runs' resistance law (`resistance_law`)."""
    return resistance_law(data)[0]


def settle_time(row, g=9.81, shortest=16.0, longest=90.0) -> float:
    """The run's length: three times U_ref / (g S), the time the drive alone takes to
    bring the water to U_ref. A flow that approaches its terminal speed under a
    quadratic friction (U = U_inf tanh(g S t / U_inf)) is within 4 % of it after twice
    that, so the last third of the run is its steady window; 16 s at least, 90 s at
    most (the slowest light run, 1082, needs 86 s)."""
    t = 3.0 * reference_velocity(row, g=g) / (g * row.slope)
    return float(min(max(math.ceil(t), shortest), longest))


def run_settings(row, t_end=None) -> list:
    """The scene's --set list for one flume run; t_end: the settle time unless given."""
    t_end = settle_time(row) if t_end is None else t_end
    return [f"flow.depth={row.depth}", f"flow.slope={row.slope}",
            f"sediment.density={row.rho_s}", f"sediment.grain_diameter={row.d}",
            f"time.t_end={t_end}"]


class FlumeProbe:
    """The Simulation output hook of a flume run: at each output, the water's depth-mean
    velocity and depth, the bed stress each estimator reads and the sediment flux."""

    ESTIMATORS = ("log_law", "quadratic_drag")

    def __init__(self, sim):
        self.sim = sim
        self.length = sim.values["tank"]["length"]
        self.rows = []
        rp = sim.model.rheology
        c_d = log_law_drag_coefficient(rp.shear_height, rp.roughness, rp.von_karman)
        # the scene's own C_D where its closure is the quadratic drag, else the derived one
        self.drag_roots = {"log_law": 0.0, "quadratic_drag": (
            rp.drag_root if rp.drag_root > 0.0 else math.sqrt(c_d))}
        n = sim.sediment.n_columns
        self.scratch = [np.zeros(n) for _ in range(4)]

    def _stress(self, drag_root):
        """The columns' mean bed shear stress by one estimator, on the present flow."""
        s, p = self.sim, self.sim.p
        sed, rp, col = s.sediment, s.model.rheology, s.sediment.columns
        u_sum, u_weight, u_volume, tau = self.scratch
        bed_shear_stress(p.x, p.z, p.vx, p.vz, p.mass, p.rho, p.phase, p.is_fluid, WATER,
                         sed.column_x0, sed.dp, col["surface"], col["slope"],
                         sed.smoothing_columns, rp.shear_height, rp.roughness,
                         rp.von_karman, rp.rho_water, rp.shear_cover_start,
                         rp.shear_cover_full, drag_root, u_sum, u_weight, u_volume, tau)
        bed = np.isfinite(col["surface"])
        return float(tau[bed].mean())

    def sample(self, sim):
        p = sim.p
        volume = p.mass / p.rho
        water = p.is_fluid & (p.phase == WATER)
        sediment = p.is_fluid & (p.phase == SEDIMENT)
        row = {"time": sim.t,
               "velocity": float(np.sum(volume[water] * p.vx[water]) / volume[water].sum()),
               "depth": float(volume[water].sum() / self.length),
               "bulk_flux": float(np.sum(volume[sediment] * p.vx[sediment]) / self.length)}
        for name in self.ESTIMATORS:
            row[f"tau_{name}"] = self._stress(self.drag_roots[name])
        # the stress the scene's own closure reads (under the wall function, its stress)
        col = sim.sediment.columns
        row["tau_bed"] = float(col["tau_b"][np.isfinite(col["surface"])].mean())
        self.rows.append(row)

    def series(self) -> pd.DataFrame:
        return pd.DataFrame(self.rows)


def steady_window(series, share=STEADY_SHARE, change=STEADY_CHANGE):
    """(the samples of the steady window, steady, why): the last `share` of the run;
    steady where a linear fit of the depth-mean velocity rises or falls by less than
    `change` of its mean over the window, and that mean differs by less than `change`
    from the mean over the `share` before it (a flow still creeping to its level passes
    the first test over a short window, not the second)."""
    t_end = series.time.iloc[-1]
    window = series[series.time >= t_end * (1.0 - share) - 1e-9]
    before = series[(series.time >= t_end * (1.0 - 2.0 * share) - 1e-9)
                    & (series.time < window.time.iloc[0])]
    slope = np.polyfit(window.time, window.velocity, 1)[0]
    span = window.time.iloc[-1] - window.time.iloc[0]
    level = window.velocity.mean()
    rise = slope * span / level
    shift = level / before.velocity.mean() - 1.0 if len(before) else 0.0
    if abs(rise) >= change:
        return window, False, (f"U still {'rising' if rise > 0 else 'falling'} by "
                               f"{100 * abs(rise):.0f} % over the last {span:g} s")
    if abs(shift) >= change:
        return window, False, (f"U over the last {span:g} s is {100 * abs(shift):.0f} % "
                               f"{'above' if shift > 0 else 'below'} the {span:g} s before")
    return window, True, ""


def score(row, series, rho_w, porosity, g=9.81) -> dict:
    """One run's figures over its steady window against the measured run (rho_w and
    porosity: the model's water density and bed porosity)."""
    window, steady, why = steady_window(series)
    h = window.depth.mean()
    balance = rho_w * g * h * row.slope
    s = row.rho_s / row.rho
    grains = (1.0 - porosity) * window.bulk_flux.mean()
    q_star = grains / math.sqrt((s - 1.0) * g * row.d ** 3)
    u_ref = reference_velocity(row, h, g)
    out = {"run": int(row.name), "rho_s": row.rho_s, "d": row.d, "depth": row.depth,
           "slope": row.slope, "shields": row.shields, "model_depth": h,
           "velocity": window.velocity.mean(), "reference_velocity": u_ref,
           "velocity_ratio": window.velocity.mean() / u_ref,
           "momentum_balance": balance}
    for name in FlumeProbe.ESTIMATORS + ("bed",):
        if f"tau_{name}" not in window:  # a series recorded before the closure's column
            continue
        tau = window[f"tau_{name}"].mean()
        out[f"tau_{name}"] = tau
        out[f"tau_{name}_ratio"] = tau / balance
    out.update({"q_star": q_star, "measured_q_star": row.q_star,
                "q_star_ratio": q_star / row.q_star, "steady": bool(steady), "why": why,
                "window_start": window.time.iloc[0], "t_end": series.time.iloc[-1]})
    return {k: (v if isinstance(v, (bool, int, str)) else float(v)) for k, v in out.items()}


def run_flume(run_id, dp=None, t_end=None, overrides=(), progress=False, profile=None):
    """Run one flume run of the compilation; returns (its score, its series). With a
    VelocityProfile as `profile`, it also samples the water's velocity profile."""
    from dam_scour.run import start

    row = flume_runs().loc[run_id]
    run = start(SCENE, run_settings(row, t_end) + list(overrides), dp=dp)
    probe = FlumeProbe(run.sim)
    values = run.sim.values

    def sample(sim):
        probe.sample(sim)
        if profile is not None:
            profile.sample(sim)

    run.sim.run(values["time"]["t_end"], values["time"]["output_interval"],
                on_output=sample, progress=progress)
    series = probe.series()
    return scored(row, series, run.scene), series


class VelocityProfile:
    """The water's mean horizontal velocity in layers one dp thick, summed over the
    outputs from `start` (s), and the effective viscosity the steady uniform flow then
    implies in each: nu = g S (z_s - z) / (du/dz), the stress rho g S (z_s - z) a layer
    carries over the shear it has (z_s the free surface). A laminar flow of one viscosity
    has the same nu in every layer; a turbulent one little near the bed."""

    def __init__(self, start):
        self.start = start
        self.u = None

    def sample(self, sim):
        if sim.t < self.start - 1e-9:
            return
        p, dp = sim.p, sim.model.dp
        water = p.is_fluid & (p.phase == WATER)
        layer = np.floor(p.z[water] / dp).astype(int)
        n = int(np.ceil(sim.values["tank"]["height"] / dp)) + 1
        if self.u is None:
            self.u, self.count, self.dp = np.zeros(n), np.zeros(n), dp
        self.u += np.bincount(layer, p.vx[water], minlength=n)[:n]
        self.count += np.bincount(layer, minlength=n)[:n]

    def table(self, slope, g=9.81) -> pd.DataFrame:
        """z (the layer's middle), its share of the most-filled layer's water, the mean
        u and the effective viscosity (NaN where u does not grow with height)."""
        dp = self.dp
        u = self.u / np.maximum(self.count, 1)
        z = (np.arange(len(u)) + 0.5) * dp
        filled = self.count / self.count.max()
        surface = z[filled > 0.5].max() + 0.5 * dp
        shear = np.gradient(u, dp)
        nu = np.where(shear > 0, g * slope * (surface - z) / np.where(shear > 0, shear, 1.0),
                      np.nan)
        keep = self.count > 0
        return pd.DataFrame({"z": z[keep], "water_share": filled[keep], "u": u[keep],
                             "effective_viscosity": nu[keep]})


def scored(row, series, scene) -> dict:
    """A run's score with the water density, porosity and dp of its resolved scene."""
    values = scene.values
    return {"dp": float(values["resolution"]["dp"]),
            **score(row, series, values["water"]["density"],
                    values["sediment"]["porosity"])}


def table_of_runs(runs, dp) -> pd.DataFrame:
    """The flume check's table from each run's ID and series, scored here (with the
    constants of the run's scene at dp), so that a change of the analysis (the steady
    window, the scores) needs no new runs."""
    from dam_scour.scene import load_scene

    data = flume_runs()
    rows = []
    for run_id, series in runs:
        row = data.loc[int(run_id)]
        scene = load_scene(SCENE, run_settings(row), dp=dp)
        rows.append(scored(row, series, scene))
    return pd.DataFrame(rows)


def geometric_summary(ratios) -> dict:
    """The geometric mean of ratios and their scatter (the standard deviation of their
    log10), over the runs that have one."""
    logs = np.log10(np.asarray([r for r in ratios if r > 0 and math.isfinite(r)]))
    if logs.size == 0:
        return {"n": 0, "geometric_mean": math.nan, "log10_sd": math.nan}
    return {"n": int(logs.size), "geometric_mean": float(10 ** logs.mean()),
            "log10_sd": float(logs.std(ddof=1)) if logs.size > 1 else math.nan}


def bands() -> dict:
    """The band of each score's ratio, each from the data or from a stated physical
    bound, never from the model's result:
    - velocity: two standard deviations of the runs' own scatter about their
      resistance law (a factor 1.12 either way);
    - bed stress: the log law's own uncertainty from the roughness it assumes: k_s
      between 2 and 3.5 d (van Rijn 1984 and Kamphuis 1974 give 2-3 d for a flat grain
      bed; the model takes 2.5 d), read at the estimator's 2 cm above a bed of the
      5.2 mm grain, tau (2 d) / tau (2.5 d) to tau (3.5 d) / tau (2.5 d) for one
      velocity (0.89-1.20);
    - flux: a factor 2 either way, the runs' scatter about the published fits (a log10
      standard deviation of 0.2-0.35)."""
    f = 10 ** (2.0 * resistance_law()[1])
    z_ref, d = 0.02, 0.0052

    def tau(k_s):  # rho u*^2 of a fixed velocity at z_ref, relative
        return (1.0 / math.log(30.0 * z_ref / k_s)) ** 2
    lo = tau(2.0 * d) / tau(2.5 * d)
    hi = tau(3.5 * d) / tau(2.5 * d)
    return {"velocity": (1.0 / f, f), "stress": (lo, hi), "flux": (0.5, 2.0)}


def _inside(value, band):
    return band[0] <= value <= band[1]


def admission_table(scores, variants) -> pd.DataFrame:
    """The admission rule of docs/closures.md applied to flume runs under each closure
    variant: per variant, the geometric means over its steady runs of the velocity
    ratio, of the stress ratio of its own bed-shear estimator and of the flux ratio,
    each against its band (bands()), and admitted where all three lie inside. A variant
    with no steady run is not admitted, and says so.

    `scores`: one row per (variant, run) with the columns of score(); `variants`:
    name -> its --set list (the estimator is the quadratic drag where it sets it, the
    wall function's own stress where it sets that)."""
    b = bands()
    rows = []
    for name, settings in variants.items():
        part = scores[scores.variant == name]
        steady = part[part.steady.astype(bool)]
        stress = ("tau_quadratic_drag_ratio"
                  if "sediment.bed_shear=quadratic_drag" in settings else
                  "tau_bed_ratio" if "sediment.bed_condition=wall_function" in settings
                  else "tau_log_law_ratio")
        row = {"variant": name, "settings": " ".join(settings), "runs": len(part),
               "steady_runs": len(steady)}
        inside = []
        for check, column, band in (("velocity", "velocity_ratio", b["velocity"]),
                                    ("stress", stress, b["stress"]),
                                    ("flux", "q_star_ratio", b["flux"])):
            mean = geometric_summary(steady[column])["geometric_mean"]
            row[f"{check}_ratio"] = mean
            row[f"{check}_inside"] = bool(_inside(mean, band)) if len(steady) else False
            inside.append(row[f"{check}_inside"])
        row["admitted"] = bool(len(steady) and all(inside))
        row["why"] = ("no steady run" if not len(steady) else
                      ", ".join(c for c, ok in zip(("velocity", "stress", "flux"), inside,
                                                   strict=True) if not ok))
        rows.append(row)
    return pd.DataFrame(rows)


def admission_rows(table) -> list:
    """The admission table (admission_table) as Markdown rows: each variant's steady
    runs, its three geometric-mean ratios (marked where outside their band) and the
    verdict."""
    def cell(r, check):
        v = getattr(r, f"{check}_ratio")
        return "-" if pd.isna(v) else f"{v:.2f}" + ("" if getattr(r, f"{check}_inside")
                                                     else " (outside)")
    lines = ["| variant | steady runs | U / U_ref | stress / rho g h S | q* ratio "
             "| admitted |", "|---|---|---|---|---|---|"]
    for r in table.itertuples():
        admitted = "yes" if r.admitted else f"no: {r.why}"
        lines.append(f"| `{r.variant}` | {r.steady_runs} of {r.runs} | {cell(r, 'velocity')} "
                     f"| {cell(r, 'stress')} | {cell(r, 'flux')} | {admitted} |")
    return lines


def admission_lines(table) -> list:
    """docs/validation.md's section of the admission rule applied (admission_table)."""
    code = ", ".join(sorted(set(table.code))) if "code" in table else "?"
    runs = table.run_ids.iloc[0] if "run_ids" in table else "?"
    return ["### The admission rule applied", "",
            "Each closure variant of the closure study (`closures.variants`) as the flume "
            f"check over runs {runs} (`snakemake --cores 2 flume_admission`), code {code}: "
            "the geometric mean of each ratio over the steady runs against its band "
            "(docs/closures.md, \"Admission by measurement\"); the stress is the "
            "variant's own estimator's.", ""] + admission_rows(table) + [""]


def laminar_viscosity(velocity, depth, slope, g=9.81) -> float:
    """The kinematic viscosity whose laminar film (no slip at the bed, a free surface)
    carries a depth-mean velocity U at depth h and slope S: nu = g S h^2 / (3 U)."""
    return g * slope * depth ** 2 / (3.0 * velocity)


def turbulent_mean_viscosity(depth, slope, kappa, g=9.81) -> float:
    """The depth mean of an open channel's turbulent eddy viscosity, nu_t = kappa u* z
    (1 - z / h) (the parabolic profile that gives the log law), u* = sqrt(g h S):
    kappa u* h / 6."""
    return kappa * math.sqrt(g * depth * slope) * depth / 6.0


def resistance_lines(table) -> list:
    """Where the model's resistance comes from: each material's median laminar
    viscosity of its U against the turbulent depth-mean eddy viscosity of its flow."""
    kappa = PHYSICS["von_karman"].default
    lines = ["Where the resistance comes from: the viscosity of a laminar film with the "
             "model's depth-mean U (g S h^2 / 3U, no slip at the bed) against the depth "
             f"mean of a turbulent channel's eddy viscosity (kappa u* h / 6, kappa = "
             f"{kappa:g}), medians over the runs, 1e-4 m2/s:", "",
             "| grain | n | laminar viscosity of U | turbulent depth mean |", "|---|---|---|---|"]
    for grain, part in (("light", table[table.rho_s < 2000]),
                        ("sand", table[table.rho_s >= 2000])):
        if part.empty:
            continue
        lam = [laminar_viscosity(r.velocity, r.model_depth, r.slope) for r in part.itertuples()]
        turb = [turbulent_mean_viscosity(r.model_depth, r.slope, kappa)
                for r in part.itertuples()]
        lines.append(f"| {grain} | {len(part)} | {1e4 * np.median(lam):.2f} "
                     f"| {1e4 * np.median(turb):.2f} |")
    return lines + [""]


def flume_section(table) -> list:
    """docs/validation.md's section: the per-run table and, per material, the geometric
    mean of each ratio with its scatter against its band."""
    b = bands()
    steady = table[table.steady.astype(bool)]
    code = ", ".join(sorted(set(table.code))) if "code" in table else "?"
    lines = [
        "## The flume", "",
        "Measured bed-load runs of Meyer-Peter & Mueller (1948; Recking 2010's "
        "compilation, packaged) as the `uniform_flume` scene: a periodic channel at the "
        "run's depth and slope over a bed of its grain, started at rest, the default "
        f"closures, dp = {table.dp.iloc[0] * MM:g} mm, code {code} "
        "(`snakemake --cores 2 flume_check`, dam_scour/analysis/flume.py). Over the last "
        "third of each run: the depth-mean velocity U against U_ref, the velocity the "
        "flume's bed friction gives a flow without side walls; each bed-stress "
        "estimator's reading on that flow against the steady flow's momentum balance "
        "rho g h S; the grains' flux through the particles as q* against the measured "
        "q*. Bands: velocity "
        f"{b['velocity'][0]:.2f}-{b['velocity'][1]:.2f} (the runs' own scatter about "
        f"their resistance law), stress {b['stress'][0]:.2f}-{b['stress'][1]:.2f} (the "
        f"log law's roughness), flux {b['flux'][0]:g}-{b['flux'][1]:g} (the runs' scatter "
        "about the published fits).", "",
        "| run | grain | h (m) | S | theta | U / U_ref | log law / rho g h S "
        "| quadratic drag / rho g h S | q* (measured) | q* ratio | steady |",
        "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        grain = "light" if r.rho_s < 2000 else "sand"
        lines.append(
            f"| {r.run} | {grain} | {r.depth:.3f} | {r.slope:.5f} | {r.shields:.3f} "
            f"| {r.velocity:.2f} / {r.reference_velocity:.2f} = {r.velocity_ratio:.2f} "
            f"| {r.tau_log_law:.2f} / {r.momentum_balance:.2f} = {r.tau_log_law_ratio:.2f} "
            f"| {r.tau_quadratic_drag_ratio:.2f} "
            f"| {r.q_star:.3g} ({r.measured_q_star:.3g}) | {r.q_star_ratio:.2g} "
            f"| {'yes' if r.steady else 'no: ' + r.why} |")
    lines += ["", "Geometric mean of each ratio (log10 standard deviation) against its "
              "band, over the steady runs and, for what it is worth, over every run's last "
              "third, steady or not:", "",
              "| runs | grain | n | U / U_ref | log law stress | quadratic drag stress "
              "| q* |", "|---|---|---|---|---|---|---|"]
    groups = []
    for which, rows in (("steady", steady), ("every run", table)):
        groups += [(which, "light", rows[rows.rho_s < 2000]),
                   (which, "sand", rows[rows.rho_s >= 2000]), (which, "all", rows)]
    for which, grain, part in groups:
        if part.empty:
            continue
        cells = []
        for column, band in (("velocity_ratio", b["velocity"]),
                             ("tau_log_law_ratio", b["stress"]),
                             ("tau_quadratic_drag_ratio", b["stress"]),
                             ("q_star_ratio", b["flux"])):
            s = geometric_summary(part[column])
            verdict = "inside" if _inside(s["geometric_mean"], band) else "outside"
            cells.append(f"{s['geometric_mean']:.2f} ({s['log10_sd']:.2f}), {verdict}")
        lines.append(f"| {which} | {grain} | {len(part)} | " + " | ".join(cells) + " |")
    return lines + [""] + resistance_lines(table)
