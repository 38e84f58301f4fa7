"""The onset of motion held to measurements: the model's critical Shields number, and each
bed-load law's own, against the incipient-motion observations of flume studies at a
similar dimensionless grain size D* (the packaged compilation of Feehan et al. 2023,
dam_scour/data/incipient_motion_flume_compilation.csv).

The observations scatter by a factor of about two at one D*: studies define "motion"
differently (a visual count of moving grains, or a reference transport rate), and bed
structure and sorting shift the threshold (Buffington & Montgomery 1997). That scatter is
the uncertainty of theta_c itself; a threshold is supported where it lies inside the
central 80 % of the observations near its grain (`inside`). Only beds of slope below
`MAX_SLOPE` are compared: steep beds raise theta_c (Lamb, Dietrich & Venditti 2008,
J. Geophys. Res. 113:F02008), and the study's bed is horizontal.
"""

import pandas as pd

from dam_scour import reference_data
from dam_scour.sediment.bedload_laws import LAWS
from dam_scour.sediment.rheology import soulsby_whitehouse_shields

DATA = "incipient_motion_flume_compilation.csv"
MAX_SLOPE = 0.03
# observations with D* within this factor of the grain's count as "near" it: a factor of
# two spans the PVC (D* 61) and the sand (D* 46) of the scenes and holds about 100
# observations, while Soulsby & Whitehouse's curve changes by under 10 % across it
D_STAR_FACTOR = 2.0
BAND = (0.10, 0.90)
# water at 20 C (kinematic viscosity in m2/s, density in kg/m3) and gravity (m/s2): the
# conditions of the compiled flume runs, which report no temperature
NU_WATER, RHO_WATER, G = 1.0e-6, 1000.0, 9.81


def d_star(grain_diameter, grain_density, nu=NU_WATER, rho_w=RHO_WATER, g=G):
    """The dimensionless grain size D* = d ((s - 1) g / nu^2)^(1/3)."""
    return grain_diameter * ((grain_density / rho_w - 1.0) * g / nu**2) ** (1.0 / 3.0)


def observations() -> pd.DataFrame:
    """The compilation with short column names and each row's D*."""
    raw = pd.read_csv(reference_data(DATA), comment="#")
    data = raw.rename(columns={
        "Shields stress": "theta_c", "slope": "slope", "median grain size (m)": "d",
        "flow depth (m)": "depth", "density (kg/m3)": "rho_s",
        "observation method": "method", "citation": "citation"})
    data["d_star"] = d_star(data.d, data.rho_s)
    return data


def observed_band(target_d_star, data=None, factor=D_STAR_FACTOR, max_slope=MAX_SLOPE,
                  band=BAND) -> dict:
    """The observations of theta_c near a D* (within `factor` either way, on beds of
    slope below `max_slope`): their number, median and the `band` quantiles."""
    data = observations() if data is None else data
    near = data[(data.d_star >= target_d_star / factor) & (data.d_star <= target_d_star
                                                           * factor)
                & (data.slope < max_slope)]
    q = near.theta_c.quantile([band[0], 0.5, band[1]]).to_numpy()
    return {"n": int(len(near)), "low": float(q[0]), "median": float(q[1]),
            "high": float(q[2])}


def thresholds(grain_diameter, grain_density):
    """{name: theta_c} of the model's default (Soulsby & Whitehouse 1997 from the grain)
    and of every bed-load law that has a threshold of its own."""
    out = {"soulsby_whitehouse (the default)": soulsby_whitehouse_shields(
        grain_diameter, grain_density / RHO_WATER, NU_WATER, G)}
    out.update({f"{name} (its own)": law.theta_c for name, law in LAWS.items()
                if law.theta_c is not None})
    return out


def onset_table(materials: dict) -> pd.DataFrame:
    """One row per material and threshold: D*, theta_c, the observed band near it and
    whether the threshold lies inside it. materials: {name: {grain_diameter, density}}."""
    data = observations()
    rows = []
    for name, m in materials.items():
        ds = d_star(m["grain_diameter"], m["density"])
        seen = observed_band(ds, data)
        for label, theta in thresholds(m["grain_diameter"], m["density"]).items():
            rows.append({"material": name, "d_star": ds, "threshold": label,
                         "theta_c": theta, "observations": seen["n"],
                         "observed_low": seen["low"], "observed_median": seen["median"],
                         "observed_high": seen["high"],
                         "inside": bool(seen["low"] <= theta <= seen["high"])})
    return pd.DataFrame(rows)


def onset_section(materials: dict) -> list:
    """docs/validation.md's section: the table above as Markdown."""
    table = onset_table(materials)
    pct = f"{BAND[0] * 100:.0f}-{BAND[1] * 100:.0f} %"
    lines = ["## The onset of motion", "",
             "The critical Shields number of the model (Soulsby & Whitehouse 1997 from the "
             "grain, the default) and each bed-load law's own threshold (`sediment."
             "bedload_threshold: law`) against the incipient-motion observations of flume "
             f"studies with D* within a factor {D_STAR_FACTOR:g} of the grain's, on beds "
             f"flatter than {MAX_SLOPE:g} (Feehan et al. 2023 compilation, packaged). "
             f"Supported: inside the observations' central {pct}.", "",
             "| material | D* | threshold | theta_c | observations | observed "
             f"{pct} (median) | supported |", "|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        lines.append(f"| {r.material} | {r.d_star:.0f} | {r.threshold} | {r.theta_c:.4f} "
                     f"| {r.observations} | {r.observed_low:.3f}-{r.observed_high:.3f} "
                     f"({r.observed_median:.3f}) | {'yes' if r.inside else '**no**'} |")
    return lines + [""]


def materials_of_scenes():
    """The packaged materials the scenes use (the study's PVC, the validation sand)."""
    from dam_scour.scene.materials import load_materials

    table = load_materials()
    return {name: {"grain_diameter": float(table[name]["grain_diameter"]),
                   "density": float(table[name]["density"])}
            for name in ("pvc", "sand") if name in table}
