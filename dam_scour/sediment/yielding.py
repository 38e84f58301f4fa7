"""Hold and release of unyielded bed (sediment.unyielded = rigid), with hysteresis
(docs/sediment_model.md).

A held bed particle is at rest in the lab frame (engine/integrator.py). It is released
when the stress driving it exceeds its strength:
  * shear of the flow above: the bed shear stress tau_b of its column (sediment/skeleton.py)
    against the Shields critical stress of a surface grain plus the Mohr-Coulomb strength
    of the overburden above the particle's top, tau_c + c + tan(phi) rho' g d_top;
  * gravity on a face: the particle lies wholly above the repose surface at the
    friction angle, where the bed smoothed over sediment.surface_smoothing is steeper
    than phi too (a face in excess, FACE), or, with sediment.face_rules =
    particle_scale, where its column's packed volume rises more than one particle above
    that surface (a face narrower than the smoothing, NARROW_FACE); face_in_excess.
A released particle moves with the Bingham-Cross viscosity and is held again only when
it is slow (|u| < sediment.rest_speed), on no face of either kind and the flow's drive
has fallen below sediment.hold_ratio of its strength (with particle_scale also where
the bed-load law carries nothing at its stress): release and hold thresholds differ, so
a particle at the threshold does not flicker. Holding a particle removes its momentum
m u (at most m rest_speed); the removed momentum and energy are tallied.

With a bed-load law (sediment.bedload, Meyer-Peter & Mueller 1948 by default), a
released bed particle the flow drives (neither stopping nor on a face in excess) is
slowed after each step to the mean speed at which the layer the flow shears (at least
one particle thick) carries the law's bed-load flux for its column's stress: a whole
released particle would otherwise carry a flux that grows with dp.
sediment.bedload_scope = near_bed extends the limit to the grains the flow drives off a
face in excess (smoothed) and to grains lifted less than
sediment.bedload_layer off the packed bed where the bed shear stress is too weak to
suspend them (lifted_bed_load). With particle_scale a face in excess is never limited:
it fails by gravity, at the rate of the flow law, and what the flow carries off it is
limited once it lies on the bed again; and a grain under a stress at which the law
carries nothing is stopping, where a limit of 0 would pin it.

A released bed particle that meets the hold's conditions but its speed is stopping: no
flow drives it and it slides on grains or a floor the friction angle holds. It is
decelerated by the Coulomb friction of its buoyant weight, tan(phi) cos(theta) g rho'/rho
on a bed sloping at theta, against its velocity (sediment.stopping = coulomb), until it
is slow enough to be held; a face in excess is not braked, it fails. A narrow face is
braked as a sliding grain is (the Coulomb friction lets it fall where it is steeper than
phi), but not held by speed: a grain in a flowing layer one or two particles thick stacks
on its neighbour for a moment and reads as one, and unbraked it would slide without
friction. Under a granular law, whose rest is its own, a narrow face does not veto it.
The regularised viscosity alone cannot stop such a particle: below tau_y / mu0 its
stress is mu0 gdot, less than the yield stress, and it creeps.

Only bed is held: a particle below bed_fraction, or one with no skeleton under it
(skeleton.unsupported: a clump carried in mid-water), is released and never held.
"""

import math

from numba import njit

from dam_scour.sediment.bedload_laws import bedload_flux
from dam_scour.sediment.rheology import BINGHAM_CROSS, quasi_static, shear_rate
from dam_scour.sediment.skeleton import column_of, unsupported

# face_in_excess: a face steeper than phi over the smoothing width, or only at the
# particle's scale
FACE, NARROW_FACE = 1, 2
# entries of the tally array update_holds accumulates into
RELEASES, HOLDS, REMOVED_PX, REMOVED_PZ, REMOVED_ABS, REMOVED_KE = range(6)
# what the bed-load limit takes off driven bed grains (momentum magnitude, energy,
# x-momentum)
BEDLOAD_ABS, BEDLOAD_KE, BEDLOAD_PX = 6, 7, 8
TALLY_SIZE = 9


@njit(cache=True)
def drive_ratio(tau_b, depth_top, yp):
    """Bed shear stress over the strength of a bed particle whose top lies depth_top
    below the smoothed surface."""
    strength = yp.critical_stress + yp.cohesion + \
        yp.tan_phi * yp.rho_buoyant * yp.g_abs * depth_top
    if strength <= 0.0:
        return math.inf if tau_b > 0.0 else 0.0
    return tau_b / strength


@njit(cache=True)
def bedload_speed(tau_b, dp, yp):
    """Mean speed at which the bed layer the flow shears carries the bed-load flux of
    the scene's law (sediment.bedload; sediment/bedload_laws.py) for the bed shear stress
    tau_b: q_s / ((1 - n) delta), delta the sheared depth of the release rule but at
    least one particle (dp); 0 where the law carries nothing."""
    flux = bedload_flux(tau_b, yp.critical_stress, yp.shields_unit, yp.bedload_form,
                        yp.bedload_coefficient, yp.bedload_exponent)
    if flux <= 0.0:
        return 0.0
    sheared = (tau_b - yp.critical_stress - yp.cohesion) / (
        yp.tan_phi * yp.rho_buoyant * yp.g_abs)
    return flux * yp.bedload_scale / max(dp, sheared)


@njit(cache=True)
def lifted_bed_load(z, z_s, top, tau_b, dp, yp):
    """sediment.bedload_scope = near_bed: a grain that is not bed (c_v below bed_fraction
    or off its skeleton) but lies within bedload_layer above its column's packed bed,
    where the flow is too weak to suspend grains (tau_b below rho_w w_s^2, Bagnold's
    criterion u* = w_s), moves as bed load, not with the water."""
    return (yp.bedload_near_bed and yp.bedload_coefficient > 0.0 and math.isfinite(z_s)
            and tau_b < yp.suspension_stress and z - 0.5 * dp < top + yp.bedload_layer)


@njit(cache=True)
def face_in_excess(z, top, repose, slope, tan_phi, dp, narrow=True):
    """Whether a bed particle is on a face steeper than the friction angle: 0 (no), FACE
    or NARROW_FACE. It must lie wholly above its column's repose surface
    (skeleton.repose_surface); FACE where the bed smoothed over the smoothing width
    slopes steeper than phi too, else NARROW_FACE where the column's packed volume (top)
    rises more than one particle above the repose surface. Each test misses what the
    other sees: the smoothing flattens a pillar a few particles wide (its least-squares
    slope is 0 at its crest), and a face whose particles straddle two columns splits its
    volume between them. Neither counts a loosely stacked particle over a gentle bed (the
    lattice's repose surface lies below it, the volume and the smoothed slope do not), nor
    a step of one particle."""
    if z - 0.5 * dp <= repose:
        return 0
    if abs(slope) > tan_phi:
        return FACE
    return NARROW_FACE if narrow and top - repose > dp else 0


@njit(cache=True)
def update_holds(x, z, vx, vz, ax, az, mass, phase, is_fluid, cv, gxx, gxz, gzx, gzz,
                 p_eff, sed_phase, x_lo, dp, top, surface, slope, repose, tau_b, yp,
                 frozen, speed_cap, tally):
    """One pass of the hold/release state machine of the module docstring; adds the
    Coulomb deceleration of stopping particles to (ax, az) and sets the bed-load speed
    limit of driven ones (inf: none), which apply_speed_cap applies once the step's
    velocity is known. With a granular flow law a stopping particle is at rest where the
    law is quasi-static (rheology.quasi_static), not below rest_speed."""
    ncol = surface.shape[0]
    rest2 = yp.rest_speed * yp.rest_speed
    by_speed = yp.flow_law == BINGHAM_CROSS
    fine = yp.particle_scale_faces
    limited = yp.bedload_coefficient > 0.0
    for a in range(x.shape[0]):
        speed_cap[a] = math.inf
        if not (is_fluid[a] and phase[a] == sed_phase):
            continue
        c = column_of(x[a], x_lo, dp, ncol)
        z_s = surface[c]
        if cv[a] < yp.bed_fraction or not math.isfinite(z_s) or unsupported(z[a], top[c], dp):
            if frozen[a]:  # no longer bed: a grain in transport is never held
                frozen[a] = False
                tally[RELEASES] += 1.0
            if lifted_bed_load(z[a], z_s, top[c], tau_b[c], dp, yp):
                # the rest speed, not 0: a grain that is not bed is never held, and a
                # zero limit would pin it in the water
                speed_cap[a] = max(bedload_speed(tau_b[c], dp, yp), yp.rest_speed)
            continue
        depth_top = max(z_s - z[a] - 0.5 * dp, 0.0)
        ratio = drive_ratio(tau_b[c], depth_top, yp)
        on_face = face_in_excess(z[a], top[c], repose[c], slope[c], yp.tan_phi, dp, fine)
        excess = on_face == FACE
        if frozen[a]:
            if ratio > 1.0 or on_face:
                frozen[a] = False
                tally[RELEASES] += 1.0
        else:
            speed2 = vx[a] * vx[a] + vz[a] * vz[a]
            # the flow no longer drives it: its stress below hold_ratio of the strength,
            # or a bed-load law that carries nothing at this stress (a limit of 0 would
            # pin the grain where it is, not stop it)
            law_speed = bedload_speed(tau_b[c], dp, yp) if limited and fine else math.inf
            carried = law_speed > 0.0
            stopping = (ratio < yp.hold_ratio or not carried) and not excess
            if by_speed:
                resting = speed2 < rest2
            else:
                # in the law's plateau and not driven faster: a grain the forces still
                # accelerate is not at rest, however slowly it shears
                resting = quasi_static(shear_rate(gxx[a], gxz[a], gzx[a], gzz[a]),
                                       p_eff[a], yp) and ax[a] * vx[a] + az[a] * vz[a] <= 0.0
            if stopping and not resting:
                # no brake (stopping = none, or a granular law): the law decelerates it
                if yp.stopping_deceleration > 0.0:
                    # the normal load on a bed sloping at slope[c] is cos(theta) of the
                    # weight; speed2 >= rest_speed^2 > 0 here
                    brake = yp.stopping_deceleration / math.sqrt(
                        speed2 * (1.0 + slope[c] * slope[c]))
                    ax[a] -= brake * vx[a]
                    az[a] -= brake * vz[a]
            elif limited and not stopping and (
                    not excess or (not fine and yp.bedload_near_bed
                                   and ratio >= yp.hold_ratio)):
                # the sheared layer carries the bed-load flux of its stress, whatever
                # the number of particles it spans (one, partly sheared, below dp). With
                # particle_scale not on a face in excess: a limit there pins a face under
                # a current below the Shields stress (the law's flux, and its speed, is 0)
                speed_cap[a] = law_speed if fine else bedload_speed(tau_b[c], dp, yp)
            elif stopping and not (on_face and by_speed):
                # a narrow face vetoes a hold by speed; under a granular law the law's own
                # rest decides (a flowing front that reads as a narrow face for a step
                # would otherwise never be held: a = 3 ran out 1.5 x as far)
                frozen[a] = True
                tally[HOLDS] += 1.0
                tally[REMOVED_PX] += mass[a] * vx[a]
                tally[REMOVED_PZ] += mass[a] * vz[a]
                tally[REMOVED_ABS] += mass[a] * math.sqrt(speed2)
                tally[REMOVED_KE] += 0.5 * mass[a] * speed2
                vx[a] = 0.0
                vz[a] = 0.0


@njit(cache=True)
def apply_speed_cap(vx, vz, mass, speed_cap, tally):
    """Scale each velocity down to its particle's bed-load speed limit; the momentum and
    energy that takes off are tallied (the bed's friction on the grain layer)."""
    for a in range(vx.shape[0]):
        cap = speed_cap[a]
        if not math.isfinite(cap):
            continue
        speed2 = vx[a] * vx[a] + vz[a] * vz[a]
        if speed2 > cap * cap:
            speed = math.sqrt(speed2)
            tally[BEDLOAD_ABS] += mass[a] * (speed - cap)
            tally[BEDLOAD_KE] += 0.5 * mass[a] * (speed2 - cap * cap)
            tally[BEDLOAD_PX] += mass[a] * vx[a] * (1.0 - cap / speed)
            vx[a] *= cap / speed
            vz[a] *= cap / speed
