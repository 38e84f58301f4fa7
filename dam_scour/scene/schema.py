"""The scene schema: every key a scene may hold, its kind, default and accepted range,
and the check of one value against its entry. Sections of SCHEMA are mappings of
`Param`; fluid and solid blocks are named mappings of BLOCKS."""

from dataclasses import dataclass

from dam_scour.errors import InputError
from dam_scour.scene.expressions import bounded_number

MATERIAL_KEYS = ("density", "grain_diameter", "porosity", "friction_angle_deg", "cohesion",
                 "bingham_viscosity")


@dataclass(frozen=True)
class Param:
    """One scene entry: kind, default (None = required), accepted range."""

    kind: str  # "float", "int", "bool", "str", "interval", "choice", "polygon"
    default: object = None
    lo: float | None = None  # exclusive lower bound unless lo_closed
    hi: float | None = None  # inclusive upper bound
    lo_closed: bool = False
    choices: tuple = ()
    optional: bool = False  # may stay None


def _pos(default=None, hi=None):
    return Param("float", default, lo=0.0, hi=hi)


def _nonneg(default=None, hi=None):
    return Param("float", default, lo=0.0, hi=hi, lo_closed=True)


PHYSICS = {
    "gravity": Param("float", -9.81, lo=-100.0, hi=0.0, lo_closed=True),
    "body_force_x": Param("float", 0.0),
    "coefsound": _pos(20.0, hi=200.0),
    "sound_speed": Param("float", None, lo=0.0, optional=True),
    "reference_depth": Param("float", None, lo=0.0, optional=True),
    "coefh": Param("float", 1.0, lo=0.75, hi=2.0, lo_closed=True),
    "cfl": _pos(0.2, hi=0.7),
    # the corrector's density rate: with the step's mean velocity (trapezoid, as the
    # positions) or the half-step one (midpoint, DualSPHysics); engine/integrator.py
    "density_update": Param("choice", "trapezoid", choices=("trapezoid", "midpoint")),
    # symplectic: two force evaluations a step (DualSPHysics' predictor-corrector);
    # leapfrog: one (kick-drift-kick), engine/integrator.py
    "integrator": Param("choice", "symplectic", choices=("symplectic", "leapfrog")),
    "gamma": Param("float", 7.0, lo=1.0, hi=10.0, lo_closed=True),
    "density_diffusion": Param("choice", "fourtakas", choices=("fourtakas", "molteni", "none")),
    "delta": _nonneg(0.1, hi=1.0),
    "eta2_factor": _pos(0.01, hi=0.1),
    "viscous_eta2_factor": _nonneg(0.0, hi=0.1),
    "viscosity": Param("choice", "laminar", choices=("laminar", "artificial")),
    "viscosity_mean": Param("choice", "harmonic", choices=("harmonic", "arithmetic")),
    "alpha": _nonneg(0.01, hi=1.0),
    "wall_viscosity": _nonneg(1.0, hi=10.0),
    "sps": Param("bool", True),
    "sps_cs": _nonneg(0.12, hi=1.0),
    "sps_ci": _nonneg(0.0066, hi=1.0),
    "boundary_layers": Param("int", None, lo=1.0, hi=10.0, lo_closed=True, optional=True),
    "mach_warning": _pos(0.1, hi=1.0),
    "density_limits": Param("interval", [0.5, 2.0]),
    "von_karman": Param("float", 0.41, lo=0.3, hi=0.5),  # of the bed's wall law
    # fluid |rho/rho0 - 1| beyond which the run stops (weak compressibility lost). Above
    # the water hammer of an impact, |rho/rho0 - 1| ~ v/c0 (tests/test_validation_water.py):
    # the study's jets reach max|u|/c0 = 0.16 at dp = 0.005, and a 0.1 limit stopped a
    # paper case on one grain hit at 4.4 m/s. DualSPHysics' RhopOut is +-30 %.
    "density_error_limit": _pos(0.2, hi=1.0),
    "min_dt_ratio": _pos(1e-4, hi=1.0),
    # extra radius of the kept neighbour list, in h: the cells are searched again only when
    # a particle has moved half of it (engine/neighbours.py); 0 searches them every step
    "neighbour_skin": _nonneg(0.3, hi=2.0),
    # particles at rest that no moving particle can reach before the next cell search
    # skip the pair sums (engine/neighbours.py); needs a skin
    "active_set": Param("bool", True),
    # the precision of the fields a particle shows its neighbours in the pair sums
    # (engine/forces.py); the sums are computed and accumulated in float64 either way
    "pair_fields": Param("choice", "float64", choices=("float64", "float32")),
}

SCHEMA = {
    "tank": {
        "length": _pos(),
        "height": _pos(),
        "periodic_x": Param("bool", False),
    },
    "resolution": {
        "dp": _pos(),
        # faces off the dp lattice are rounded to it (noted in run.nc); a block whose
        # extent that changes by more than this fraction is refused (a 75 mm barrier
        # at dp = 0.03 would become 90 mm)
        "max_rounding": _nonneg(0.05, hi=1.0),
        # refuse a run whose estimated memory exceeds this fraction of the machine's
        "memory_fraction": _pos(0.8, hi=1.0),
    },
    # a dam break is over in seconds; a day of physical time is a mistaken input
    "time": {"t_end": _pos(hi=86400.0), "output_interval": _pos(0.05)},
    "physics": PHYSICS,
    # the pair viscosity is a harmonic mean, so a zero viscosity would give 0/0
    "water": {"density": _pos(1000.0), "viscosity": _pos(1.0e-3)},
    "probe": {"x": Param("float"), "z": Param("float")},
    "sediment": {
        "material": Param("str", "pvc"),
        "density": Param("float", None, lo=0.0, hi=20000.0, optional=True),
        "grain_diameter": Param("float", None, lo=0.0, hi=1.0, optional=True),
        "porosity": Param("float", None, lo=0.0, hi=0.95, lo_closed=True, optional=True),
        "friction_angle_deg": Param("float", None, lo=0.0, hi=60.0, lo_closed=True,
                                    optional=True),
        "cohesion": Param("float", None, lo=0.0, lo_closed=True, optional=True),
        "bingham_viscosity": Param("float", None, lo=0.0, optional=True),
        "mu0_factor": Param("float", 1000.0, lo=1.0, hi=1e6, lo_closed=True),
        # with unyielded = rigid the Cross plateau only acts on released material until
        # it is held again: a lower plateau lets a failed face run out (docs)
        "released_mu0_factor": Param("float", 50.0, lo=1.0, hi=1e6, lo_closed=True),
        "suspension_fraction": Param("float", 0.3, lo=0.0, hi=1.0),
        "bed_fraction": Param("float", 0.5, lo=0.0, hi=1.0),
        # unyielded material: the Cross plateau mu0 (viscous, docs/model.md S8) or held
        # rigid until it yields (rigid: see sediment/rheology.py)
        "unyielded": Param("choice", "viscous", choices=("viscous", "rigid")),
        # tau_y = tan(phi) p' + c on the shear plane, or the plane-strain Drucker-Prager
        # cone 3 alpha_phi p' + kappa_c of the first specification (docs/sediment_model.md)
        "yield_criterion": Param("choice", "mohr_coulomb",
                                 choices=("mohr_coulomb", "drucker_prager")),
        # the skeleton (sediment/skeleton.py, docs/sediment_model.md): half-width of the
        # bed-surface smoothing; the height above the bed at which the wall law gives
        # the bed shear stress; the bed roughness k_s in grain diameters; the critical
        # Shields number (None: Soulsby & Whitehouse 1997 from the grain size)
        "surface_smoothing": _pos(0.02, hi=0.5),
        # which faces steeper than phi fail (sediment/yielding.py): `smoothed`, where the
        # smoothed bed is steeper than phi; `particle_scale` also narrow faces, with no
        # bed-load limit on a face and no zero limit on a grain the law carries nothing for
        "face_rules": Param("choice", "smoothed", choices=("smoothed", "particle_scale")),
        "shear_height": _pos(0.02, hi=0.5),
        # the water's cover of the wall law's height range (0.5-4 shear_height above the
        # bed) over which its stress is ramped in: spray over a dry bed shears nothing
        "shear_cover": Param("interval", [0.25, 0.75]),
        "roughness_factor": _pos(2.5, hi=100.0),
        # the bed shear stress: the wall law above (log_law), or a quadratic drag
        # tau_b = rho_w C_D U^2 on the mean velocity U of the water over the same height
        # range, no velocity profile assumed (quadratic_drag, C_D = drag_coefficient;
        # None: the log law's C_D for that U, from roughness and shear_height)
        "bed_shear": Param("choice", "log_law", choices=("log_law", "quadratic_drag")),
        # the water's tangential coupling to the bed: the pair forces of the two phases
        # alone (mixture), or a rough-wall log law that sets both the water's resistance
        # over the bed and the stress the bed feels, the pair forces then normal to the
        # bed only (wall_function, sediment/wall_function.py; bed_shear is then unused)
        "bed_condition": Param("choice", "mixture", choices=("mixture", "wall_function")),
        "drag_coefficient": Param("float", None, lo=0.0, hi=0.1, optional=True),
        "critical_shields": Param("float", None, lo=0.0, hi=1.0, optional=True),
        # hysteresis of the hold (rigid): a released particle is held again only below
        # this speed (m/s) and with the flow's drive below hold_ratio of its strength
        "rest_speed": _pos(0.005, hi=1.0),
        "hold_ratio": _pos(0.25, hi=1.0),
        # a released bed particle that only its speed keeps from being held is slowed by
        # the Coulomb friction of its buoyant weight (coulomb) or left to the viscosity
        "stopping": Param("choice", "coulomb", choices=("coulomb", "none")),
        # the law of released sediment (docs/sediment_model.md): the Bingham-Cross
        # viscosity, stopped by the hold's rest_speed and the brake (bingham_cross), or a
        # dense granular-flow friction tau = mu p' whose grains are held again where the
        # law is quasi-static: mu(I) (mu_i, Jop et al. 2006), mu(J) (mu_j, Boyer et al.
        # 2011), or the one the scene's Stokes number selects (granular)
        "flow_law": Param("choice", "bingham_cross",
                          choices=("bingham_cross", "granular", "mu_i", "mu_j")),
        # mu_2 - mu_s and I_0 of mu(I) (Jop et al. 2006, glass beads); mu_2 - mu_1 and
        # J_0 of mu(J) (Boyer et al. 2011); mu_s = tan(phi) of the material in both
        "friction_rise": _pos(0.26, hi=2.0),
        "inertial_number_0": _pos(0.279, hi=10.0),
        "viscous_friction_rise": _pos(0.38, hi=2.0),
        "viscous_number_0": _pos(0.005, hi=1.0),
        # the regularisation plateau of the friction law's viscosity, in units of the
        # viscosity whose time step equals the acoustic one (0.125 h c0 rho)
        "plateau_factor": _pos(4.0, hi=100.0),
        # a bed-load limit (docs/sediment_model.md): released bed grains the flow drives
        # move no faster than the sheared layer (at least one particle thick) carrying
        # the flux of a published law (sediment/bedload_laws.py), e.g. Meyer-Peter &
        # Mueller's q_s = A (theta - theta_c)^B sqrt((s - 1) g d^3); A and B: the law's
        # unless given; theta_c, of the bed load and of the release alike: the model's
        # critical Shields number (shields) or the one the law was fitted with (law)
        "bedload": Param("choice", "meyer_peter_muller",
                         choices=("meyer_peter_muller", "wong_parker", "nielsen",
                                  "camenen_larson", "none")),
        "bedload_coefficient": Param("float", None, lo=0.0, hi=100.0, optional=True),
        "bedload_exponent": Param("float", None, lo=0.0, hi=5.0, optional=True),
        "bedload_threshold": Param("choice", "shields", choices=("shields", "law")),
        # which grains the limit covers: bed grains on their skeleton that the flow
        # drives (bed), or also those it drives off a face steeper than phi and grains
        # lifted less than bedload_layer (m) off the packed bed while the bed shear
        # stress is below Bagnold's suspension threshold rho_w w_s^2 (near_bed)
        "bedload_scope": Param("choice", "near_bed", choices=("bed", "near_bed")),
        "bedload_layer": _pos(0.01, hi=0.2),
        # settling of suspended grains, which the SPH forces cannot make sink through the
        # water's particles (docs/sediment_model.md): a suspended particle exchanges
        # places with the water below it once it has settled that far at the terminal
        # velocity of Ferguson & Church (2004), w_s = R g d^2 / (C1 nu + sqrt(0.75 C2 R g
        # d^3)) (None: from the grain), hindered by (1 - c)^n (Richardson & Zaki 1954)
        "settling": Param("choice", "exchange", choices=("exchange", "none")),
        "settling_velocity": Param("float", None, lo=0.0, hi=10.0, optional=True),
        "settling_drag_c1": _pos(18.0, hi=1000.0),
        "settling_drag_c2": _pos(1.0, hi=10.0),
        "hindered_settling_exponent": _nonneg(2.4, hi=10.0),
    },
    "bed": {
        "grid": Param("interval", None, optional=True),
        # the bed measure (sediment/bed.py): kernel smoothing length of the sediment volume
        # fraction, a fixed physical width (about six grain diameters of the PVC)
        "smoothing_length": _pos(0.02, hi=0.2),
        # m downstream of the start of the bed grid over which S(t) and the eroded and
        # deposited areas are taken (short of an end-wall run-up); None: the whole grid
        "scour_reach": Param("float", None, lo=0.0, optional=True),
        # m: the horizontal width over which the steepest bed face of the scour reach is
        # measured (diagnostics.steepest_face): a few particles at the study's dp, wider
        # than a grain, so that one particle's step is not a face
        "face_width": _pos(0.025, hi=0.5),
    },
    # a seeded, physically negligible perturbation of the initial fluid positions: one
    # realization of an ensemble (uniform in [-amplitude, amplitude] dp in x and z)
    "realization": {
        "seed": Param("int", None, lo=0.0, lo_closed=True, optional=True),
        "amplitude": _nonneg(1e-3, hi=0.05),
    },
}
BLOCKS = {
    "fluid": {"phase": Param("choice", "water", choices=("water", "sediment")),
              "x": Param("interval", None, optional=True),
              "z": Param("interval", None, optional=True),
              "polygon": Param("polygon", None, optional=True),
              # m/s: the block's initial horizontal velocity (a current already
              # flowing at t = 0); held sediment starts at rest whatever it says
              "velocity_x": Param("float", 0.0, lo=-100.0, hi=100.0)},
    "solids": {"x": Param("interval"), "z": Param("interval"),
               "optional": Param("bool", False)},
}
OPTIONAL_SECTIONS = {"probe", "sediment"}
TOP_LEVEL = {"name", "description", "parameters", "constraints"} | set(SCHEMA) | set(BLOCKS)

def check_value(param: Param, value, where):
    """Type and range check of one resolved value; returns the normalised value."""
    if value is None:
        if param.optional:
            return None
        raise InputError(where, "is required")
    if param.kind == "bool":
        if not isinstance(value, bool):
            raise InputError(where, f"must be true or false, got {value!r}")
        return value
    if param.kind == "str":
        return str(value)
    if param.kind == "choice":
        if value not in param.choices:
            raise InputError(where, f"must be one of {', '.join(param.choices)}, got {value!r}")
        return value
    if param.kind == "polygon":
        ok = isinstance(value, list) and len(value) >= 3 and all(
            isinstance(v, list) and len(v) == 2
            and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in v)
            for v in value)
        if not ok:
            raise InputError(where, "must be a list of at least three [x, z] vertices")
        return [[bounded_number(a, where), bounded_number(b, where)] for a, b in value]
    if param.kind == "interval":
        if not (isinstance(value, list) and len(value) == 2
                and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
            raise InputError(where, f"must be a pair [start, end] of numbers, got {value!r}")
        lo, hi = bounded_number(value[0], where), bounded_number(value[1], where)
        if hi < lo:
            raise InputError(where, f"end must not be below start, got [{lo:g}, {hi:g}]")
        return [lo, hi]
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise InputError(where, f"must be a number, got {str(value)[:40]!r}")
    value = bounded_number(value, where)  # a 400-digit integer is out of range, not a crash
    if param.kind == "int":
        if int(value) != value:
            raise InputError(where, f"must be an integer, got {value!r}")
        value = int(value)
    if param.lo is not None:
        bad = value < param.lo if param.lo_closed else value <= param.lo
        if bad:
            rel = ">=" if param.lo_closed else ">"
            raise InputError(where, f"must be {rel} {param.lo:g}, got {value:g}")
    if param.hi is not None and value > param.hi:
        raise InputError(where, f"must be <= {param.hi:g}, got {value:g}")
    return value


