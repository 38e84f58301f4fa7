"""Numerical model derived from a scene: sound speed, smoothing length, EOS constants."""

import math
from dataclasses import dataclass

import numpy as np

from .eos import tait_b
from .errors import InputError
from .forces import ForceParams
from .kernel import alpha_d, smoothing_length


@dataclass(frozen=True)
class Model:
    dp: float
    h: float
    c0: float
    gamma: float
    gravity_z: float
    rho0: np.ndarray  # per phase
    b: np.ndarray  # Tait B per phase
    mu: np.ndarray  # dynamic viscosity per phase, Pa s
    phase_names: tuple
    forces: ForceParams
    cfl: float
    sps: bool
    sps_cs_delta2: float
    sps_ci_delta2: float
    density_limits: tuple
    min_dt_ratio: float
    mach_warning: float
    reference_depth: float


def reference_depth(values) -> float:
    """H0 of c0 = coefsound sqrt(g H0): given, or the tallest water block."""
    given = values["physics"]["reference_depth"]
    if given is not None:
        return given
    return max(b["z"][1] - b["z"][0] for b in values["fluid"].values() if b["phase"] == "water")


def build_model(values) -> Model:
    ph = values["physics"]
    dp = values["resolution"]["dp"]
    h = smoothing_length(dp, ph["coefh"])
    g = ph["gravity"]
    depth = reference_depth(values)
    if ph["sound_speed"] is not None:
        c0 = ph["sound_speed"]
    elif g == 0.0:
        raise InputError("physics.sound_speed", "required when physics.gravity is 0")
    else:
        c0 = ph["coefsound"] * math.sqrt(abs(g) * depth)
    gamma = ph["gamma"]
    rho_w = values["water"]["density"]
    rho0 = np.array([rho_w])
    b = np.array([tait_b(c0, r, gamma) for r in rho0])
    mu = np.array([values["water"]["viscosity"]])
    diffusion = ph["density_diffusion"]
    delta_coef = 0.0 if diffusion == "none" else 2.0 * ph["delta"] * h * c0
    fp = ForceParams(
        h=h, alpha=alpha_d(h), support2=(2.0 * h) ** 2, eta2=ph["eta2_factor"] * h * h,
        viscous_eta2=ph["viscous_eta2_factor"] * h * h,
        c0=c0, gravity_z=g, body_x=ph["body_force_x"], delta_coef=delta_coef,
        hydrostatic_correction=diffusion == "fourtakas", gamma=gamma,
        laminar=ph["viscosity"] == "laminar", alpha_visc=ph["alpha"],
        wall_viscosity=ph["wall_viscosity"])
    lo, hi = ph["density_limits"]
    if not (0.0 < lo < 1.0 < hi):
        raise InputError("physics.density_limits", "must bracket 1, e.g. [0.5, 2.0]")
    return Model(dp=dp, h=h, c0=c0, gamma=gamma, gravity_z=g, rho0=rho0, b=b, mu=mu,
                 phase_names=("water",), forces=fp, cfl=ph["cfl"], sps=ph["sps"],
                 sps_cs_delta2=(ph["sps_cs"] * dp) ** 2, sps_ci_delta2=ph["sps_ci"] * dp * dp,
                 density_limits=(lo, hi), min_dt_ratio=ph["min_dt_ratio"],
                 mach_warning=ph["mach_warning"], reference_depth=depth)
