"""Numerical model derived from a scene: sound speed, smoothing length, EOS constants,
per-phase properties and the sediment rheology."""

import math
from dataclasses import dataclass

import numpy as np

from dam_scour.engine.eos import tait_b
from dam_scour.engine.forces import ForceParams
from dam_scour.engine.kernel import alpha_d, smoothing_length
from dam_scour.errors import InputError
from dam_scour.phases import SEDIMENT
from dam_scour.scene.geometry import has_water, rest_density
from dam_scour.sediment.bedload_laws import LAWS, POWER
from dam_scour.sediment.rheology import (
    BINGHAM_CROSS,
    MU_I,
    MU_J,
    RheologyParams,
    drucker_prager,
    ferguson_church,
    soulsby_whitehouse_shields,
    stokes_number,
)
from dam_scour.sediment.skeleton import log_law_drag_coefficient


@dataclass(frozen=True)
class Model:
    dp: float
    h: float
    c0: float
    gamma: float
    gravity_z: float
    rho0: np.ndarray  # per phase (0 water, 1 sediment)
    b: np.ndarray  # Tait B per phase
    mu: np.ndarray  # initial dynamic viscosity per phase, Pa s
    phase_names: tuple
    forces: ForceParams
    rheology: RheologyParams | None  # None: no sediment in the scene
    cfl: float
    trapezoid_density: bool  # the corrector's density rate with (u + u(n+1))/2
    leapfrog: bool  # one force evaluation a step (physics.integrator = leapfrog)
    sps: bool
    sps_cs_delta2: float
    sps_ci_delta2: float
    density_limits: tuple
    density_error_limit: float
    min_dt_ratio: float
    mach_warning: float
    neighbour_skin: float  # kept neighbour list's extra radius (a length)
    active_set: bool  # particles at rest out of reach skip the pair sums
    pair_fields: str  # dtype of the records the pair sums read (physics.pair_fields)
    reference_depth: float


def reference_depth(values) -> float:
    """H0 of c0 = coefsound sqrt(g H0): given, or the tallest fluid block."""
    given = values["physics"]["reference_depth"]
    if given is not None:
        return given
    water = [b for b in values["fluid"].values() if b["phase"] == "water"]
    blocks = water or list(values["fluid"].values())
    return max(b["z"][1] - b["z"][0] for b in blocks)


def critical_shields(sed, rho_w, mu_w, g_abs) -> float:
    """theta_c of the whole model (release and bed load): given, the bed-load law's own
    (sediment.bedload_threshold = law), or Soulsby & Whitehouse (1997) from the grain."""
    law = LAWS.get(sed["bedload"])
    own = sed["bedload_threshold"] == "law" and law is not None and law.theta_c is not None
    if own and sed["critical_shields"] is not None:
        raise InputError("sediment.bedload_threshold",
                         "law takes the critical Shields number of the bed-load law; "
                         "give sediment.critical_shields or this, not both")
    if own:
        return law.theta_c
    if sed["critical_shields"] is not None:
        return sed["critical_shields"]
    return soulsby_whitehouse_shields(sed["grain_diameter"], sed["density"] / rho_w,
                                      mu_w / rho_w, g_abs)


def drag_coefficient(sed, kappa) -> float:
    """C_D of the quadratic-drag bed shear stress: given, or (None) the log law's for the
    velocity it multiplies, from the bed roughness and shear_height
    (skeleton.log_law_drag_coefficient)."""
    if sed["drag_coefficient"] is not None:
        return sed["drag_coefficient"]
    return log_law_drag_coefficient(sed["shear_height"],
                                    sed["roughness_factor"] * sed["grain_diameter"], kappa)


def critical_stress(sed, rho_w, mu_w, g_abs) -> float:
    """tau_c = theta_c (rho_s - rho_w) g d of a surface grain under water (Pa)."""
    theta = critical_shields(sed, rho_w, mu_w, g_abs)
    return theta * (sed["density"] - rho_w) * g_abs * sed["grain_diameter"]


def terminal_velocity(sed, rho_w, mu_w, g_abs) -> float:
    """w_s of one grain: given, or Ferguson & Church (2004) from the grain."""
    w_s = sed["settling_velocity"]
    if w_s is None:
        w_s = ferguson_church(sed["grain_diameter"], sed["density"] / rho_w - 1.0,
                              mu_w / rho_w, g_abs, sed["settling_drag_c1"],
                              sed["settling_drag_c2"])
    return w_s


def bedload(sed, rho_w, mu_w, g_abs, saturated) -> dict:
    """The bed-load limit's constants (sediment/yielding.py, sediment/bedload_laws.py);
    none for a dry bed."""
    d, n = sed["grain_diameter"], sed["porosity"]
    unit = (sed["density"] - rho_w) * g_abs * d
    on = saturated and sed["bedload"] != "none"
    law = LAWS.get(sed["bedload"], LAWS["meyer_peter_muller"])
    if sed["bedload_exponent"] is not None and law.form != POWER:
        raise InputError("sediment.bedload_exponent",
                         f"the {sed['bedload']} law has no free exponent; give it with "
                         "meyer_peter_muller or wong_parker")
    coefficient = law.coefficient if sed["bedload_coefficient"] is None \
        else sed["bedload_coefficient"]
    exponent = law.exponent if sed["bedload_exponent"] is None else sed["bedload_exponent"]
    w_s = terminal_velocity(sed, rho_w, mu_w, g_abs)
    return {"bedload_coefficient": coefficient if on else 0.0,
            "bedload_exponent": exponent, "bedload_form": law.form,
            "shields_unit": unit,
            "bedload_scale": d * math.sqrt(unit / rho_w) / (1.0 - n),
            "bedload_near_bed": sed["bedload_scope"] == "near_bed",
            "bedload_layer": sed["bedload_layer"], "suspension_stress": rho_w * w_s * w_s}


def settling(sed, rho_w, mu_w, g_abs, saturated) -> dict:
    """The settling constants of suspended grains (sediment/settling.py); none when dry."""
    w_s = terminal_velocity(sed, rho_w, mu_w, g_abs)
    on = saturated and sed["settling"] == "exchange"
    return {"settling_velocity": w_s if on else 0.0,
            "grain_fraction": 1.0 - sed["porosity"],
            "hindered_exponent": sed["hindered_settling_exponent"]}


def shear_cover(sed) -> dict:
    """Start and end of the water cover over which the wall-law stress is ramped in."""
    lo, hi = sed["shear_cover"]
    if not 0.0 <= lo < hi <= 1.0:
        raise InputError("sediment.shear_cover",
                         f"must satisfy 0 <= start < end <= 1, got [{lo:g}, {hi:g}]")
    return {"shear_cover_start": lo, "shear_cover_full": hi}


def flow_law(sed, rho_w, mu_w, g_abs, saturated, rho_sat, h, c0, dp) -> dict:
    """The law of released sediment (sediment.flow_law) and its constants: `granular`
    takes mu(J) where the grain's Stokes number in the pore water is below 1 (a viscous
    fall), mu(I) otherwise and always in air (Courrech du Pont et al. 2003). Its plateau
    is the viscosity whose viscous time step equals the acoustic one, 0.125 h c0 rho,
    times sediment.plateau_factor: it costs no step."""
    name = sed["flow_law"]
    if name == "granular":
        st = stokes_number(sed["density"], rho_w, mu_w, sed["grain_diameter"], g_abs,
                           sed["friction_angle_deg"]) if saturated else math.inf
        name = "mu_i" if st >= 1.0 else "mu_j"
    code = {"bingham_cross": BINGHAM_CROSS, "mu_i": MU_I, "mu_j": MU_J}[name]
    if code == MU_J and not saturated:
        raise InputError("sediment.flow_law", "mu_j needs a pore fluid (water in the scene)")
    viscous = code == MU_J
    return {"flow_law": code,
            "friction_static": math.tan(math.radians(sed["friction_angle_deg"])),
            "friction_rise": sed["viscous_friction_rise" if viscous else "friction_rise"],
            "number_0": sed["viscous_number_0" if viscous else "inertial_number_0"],
            "solid_fraction": 1.0 - sed["porosity"],
            "grain_diameter": sed["grain_diameter"], "grain_density": sed["density"],
            "plateau_viscosity": sed["plateau_factor"] * 0.125 * h * c0 * rho_sat,
            "contact_pressure": 0.5 * dp * g_abs * (rho_sat - rho_w if saturated
                                                    else rho_sat)}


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
    mu_w = values["water"]["viscosity"]
    sed = values.get("sediment")
    with_sediment = any(b["phase"] == "sediment" for b in values["fluid"].values())
    rho_s = rest_density(values, "sediment") if sed else rho_w
    rho0 = np.array([rho_w, rho_s])
    b = np.array([tait_b(c0, r, gamma) for r in rho0])
    mu_b = sed["bingham_viscosity"] if sed else mu_w
    rigid = bool(sed) and sed["unyielded"] == "rigid"
    mu0 = sed["released_mu0_factor" if rigid else "mu0_factor"] * mu_b if sed else mu_w
    law = flow_law(sed, rho_w, mu_w, abs(g), has_water(values), rho_s, h, c0, dp) if sed \
        else {"flow_law": BINGHAM_CROSS}
    if law["flow_law"] != BINGHAM_CROSS:
        mu0 = law["plateau_viscosity"]
    mu = np.array([mu_w, mu0])
    rheology = None
    if with_sediment:
        tan_phi = math.tan(math.radians(sed["friction_angle_deg"]))
        if sed["bed_condition"] == "wall_function" and sed["bed_shear"] != "log_law":
            raise InputError("sediment.bed_shear", "the wall function sets the bed's stress "
                             "(sediment.bed_condition = wall_function): leave log_law")
        if sed["yield_criterion"] == "drucker_prager":
            yield_slope, yield_intercept = drucker_prager(sed["friction_angle_deg"],
                                                          sed["cohesion"])
            yield_slope *= 3.0
        else:
            yield_slope, yield_intercept = tan_phi, sed["cohesion"]
        saturated = has_water(values)
        rho_buoyant = rho_s - rho_w if saturated else rho_s
        rheology = RheologyParams(
            yield_slope=yield_slope, yield_intercept=yield_intercept, mu_bingham=mu_b,
            mu0=mu0, mu_water=mu_w,
            suspension_fraction=sed["suspension_fraction"], bed_fraction=sed["bed_fraction"],
            rho_water=rho_w, rho_sediment=rho_s, g_abs=abs(g), saturated=saturated,
            rigid_unyielded=rigid,
            tan_phi=tan_phi,
            cohesion=sed["cohesion"],
            rho_buoyant=rho_buoyant,
            critical_stress=critical_stress(sed, rho_w, mu_w, abs(g)) if saturated else 0.0,
            rest_speed=sed["rest_speed"],
            # a granular flow law holds a grain where it is quasi-static and the flow's
            # drive is below its strength, and brakes nothing: the law decelerates it
            hold_ratio=sed["hold_ratio"] if law["flow_law"] == BINGHAM_CROSS else 1.0,
            **bedload(sed, rho_w, mu_w, abs(g), saturated),
            stopping_deceleration=(tan_phi * abs(g) * rho_buoyant / rho_s
                                   if sed["stopping"] == "coulomb"
                                   and law["flow_law"] == BINGHAM_CROSS else 0.0),
            surface_smoothing=sed["surface_smoothing"], shear_height=sed["shear_height"],
            particle_scale_faces=sed["face_rules"] == "particle_scale",
            wall_function=sed["bed_condition"] == "wall_function",
            **shear_cover(sed),
            roughness=sed["roughness_factor"] * sed["grain_diameter"],
            drag_root=(math.sqrt(drag_coefficient(sed, ph["von_karman"]))
                       if sed["bed_shear"] == "quadratic_drag" else 0.0),
            von_karman=ph["von_karman"],
            **settling(sed, rho_w, mu_w, abs(g), saturated),
            **law)
    diffusion = ph["density_diffusion"]
    delta_coef = 0.0 if diffusion == "none" else 2.0 * ph["delta"] * h * c0
    fp = ForceParams(
        h=h, alpha=alpha_d(h), support2=(2.0 * h) ** 2, eta2=ph["eta2_factor"] * h * h,
        viscous_eta2=ph["viscous_eta2_factor"] * h * h,
        c0=c0, gravity_z=g, body_x=ph["body_force_x"], delta_coef=delta_coef,
        hydrostatic_correction=diffusion == "fourtakas", gamma=gamma,
        laminar=ph["viscosity"] == "laminar", alpha_visc=ph["alpha"],
        wall_viscosity=ph["wall_viscosity"], sediment_phase=SEDIMENT,
        harmonic_mean=ph["viscosity_mean"] == "harmonic",
        track_fraction=with_sediment,
        wall_function=with_sediment and sed["bed_condition"] == "wall_function")
    lo, hi = ph["density_limits"]
    if not (0.0 < lo < 1.0 < hi):
        raise InputError("physics.density_limits", "must bracket 1, e.g. [0.5, 2.0]")
    return Model(dp=dp, h=h, c0=c0, gamma=gamma, gravity_z=g, rho0=rho0, b=b, mu=mu,
                 phase_names=("water", "sediment"), forces=fp, rheology=rheology,
                 cfl=ph["cfl"], trapezoid_density=ph["density_update"] == "trapezoid",
                 leapfrog=ph["integrator"] == "leapfrog",
                 sps=ph["sps"],
                 sps_cs_delta2=(ph["sps_cs"] * dp) ** 2, sps_ci_delta2=ph["sps_ci"] * dp * dp,
                 density_limits=(lo, hi), density_error_limit=ph["density_error_limit"],
                 min_dt_ratio=ph["min_dt_ratio"],
                 mach_warning=ph["mach_warning"], neighbour_skin=ph["neighbour_skin"] * h,
                 active_set=ph["active_set"],
                 pair_fields=ph["pair_fields"],
                 reference_depth=depth)
