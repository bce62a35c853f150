"""Bounce light between objects for EEVEE: a Light Probe Volume fitted around the objects that
other objects light (``bounds``), capturing the world through it, and baked. EEVEE lights a
surface from other surfaces off screen only through such a volume; Cycles traces that light.
Match Cycles Lighting adds it, Restore Lighting removes it."""

import math
import time

import bpy
import numpy as np

from . import bounds, lamps

NAME = "Compensated PBR Bounce Light"
# A sphere resting on a lit floor (5.3.0): its diffuse light against Cycles' -38% without a
# volume; with one of 8 x 8 x 8 probes baked at 64 samples -11%, 128 -7.3%, 256 -7.0% (34 s and
# 64 s here for 128 and 256; EEVEE's default 2048 took 13 minutes for 4 x 4 x 4 on this CPU).
BAKE_SAMPLES = 128
# The world's light is captured through the volume, occluded by the objects in it: without it
# EEVEE adds the world probe's unoccluded light and the sphere on the floor read -43%.
CAPTURE_WORLD = True
# The bake sees the scene as surfels, surfel_density of them per unit of the volume's own space
# (EEVEE divides it by the volume's largest scale), and casts its rays along lists of surfels
# 1 / (0.707 density) wide, which inflates every occluder by that width (EEVEE's own comment
# in its bake). At EEVEE's default of 20, a volume 4.7 m across a room has 8.5 surfels per metre,
# under two per probe spacing, and the room's window shrinks by a list's width on every side.
# `./dev measure room` (a white room lit through a window by a white world, 5.3.0; its walls
# against Cycles): 1.7 surfels per spacing -42% (bake 56 s), 4.7 -20% (67 s). The interior of
# `./dev measure scenes`: 51.6% -> 39.5% per block (bake 25 -> 40 s).
SURFELS_PER_SPACING = 6
DEFAULT_SURFEL_DENSITY = 20
# Surfels cost bake time and memory by their count, about density^2 per m^2 of surface in the
# bake's reach, and a ground or a backdrop holds most of them: 6 per spacing took the product
# shot's bake from 21 to 87 s and the exterior's from 32 to 93 s (a first try over the 128 MB
# EEVEE could allocate here) for 0.2 and 0 points. So the surfels stay within this budget:
# the interior (217 m^2) keeps its 6 per spacing (96 000 surfels), the product shot (271 m^2)
# gets 21, about EEVEE's default, and the exterior (6420 m^2, its ground) EEVEE's default.
SURFEL_BUDGET = 100_000
SURFACE_TYPES = {"MESH", "CURVE", "SURFACE", "META", "FONT"}  # what Object.to_mesh turns into faces


# EEVEE's bake leaves out the sun it extracts from the world (world.sun_threshold): surfaces
# the sun lights bounce none of its light into the volume. A room lit through a window by a Sky
# Texture's sun (5.3.0): baked as EEVEE bakes, the ceiling read 0.065 and the plaster 0.025 (the
# same bake with the sun disc off: the same to 5 digits); with the sun as a lamp during the
# bake, 0.135 and 0.055 (Cycles about 0.2 and 0.11). So the bake is lit by a Sun lamp of the
# extracted sun's strength, direction and angle, removed after it; lamps are never stored in
# the volume (the sunlit floor: 0.780 -> 0.791), so the render's sun is not counted twice.
BAKE_SUN = "Compensated PBR Bake Sun"


def boxes(objects):
    return [bounds.Box(o.name, [list(row) for row in o.matrix_world], o.bound_box[0], o.bound_box[6])
            for o in objects]


def plan(scene, objects):
    """(bounds.Fit or None, reason) for the objects ``objects`` of ``scene`` (those that
    render), from those seen by diffuse rays."""
    scene.view_layers[0].update()  # a scene not in the window has no up-to-date matrix_world
    seen = [o for o in objects if o.visible_diffuse]
    lit = bounds.lit_by_others(boxes(seen))
    if not lit:
        return None, (f"no object is lit by other objects (none fills {bounds.LIT_BY_OTHERS:.0%} "
                      "of another's view)")
    fit = bounds.volume_fit([box for box, _ in lit])
    names = ", ".join(f"{box.name} {share:.0%}" for box, share in sorted(lit, key=lambda item: -item[1])[:4])
    more = f" and {len(lit) - 4} more" if len(lit) > 4 else ""
    if fit is None:
        return None, f"only grounds are lit by other objects ({names}{more})"
    return fit, (f"{len(lit)} object(s) lit by other objects (share of their view: {names}{more}), "
                 "whose light from them EEVEE has only through a baked probe volume")


def describe(fit):
    size = " x ".join(f"{2 * h:.3g}" for h in fit.half)
    return f"{' x '.join(str(r) for r in fit.resolution)} probes over {size}"


def find(name):
    """The volume probe object named ``name`` (the one a match added), or None."""
    probe = bpy.data.objects.get(name) if name else None
    return probe if probe is not None and probe.type == "LIGHT_PROBE" else None


def described(probe):
    return "none" if probe is None else describe(fit_of(probe))


def fit_of(probe):
    return bounds.Fit(tuple(probe.location), tuple(probe.scale), (probe.data.resolution_x, probe.data.resolution_y,
                                                                 probe.data.resolution_z))


def add(scene, fit, objects, sun=None):
    """A new volume probe object in ``scene`` fitted to ``fit``, baked (``refit``); returns
    (object, seconds)."""
    data = bpy.data.lightprobes.new(NAME, "VOLUME")
    data.bake_samples, data.capture_world = BAKE_SAMPLES, CAPTURE_WORLD
    probe = bpy.data.objects.new(NAME, data)
    scene.collection.objects.link(probe)
    return probe, refit(scene, probe, fit, objects, sun)


def refit(scene, probe, fit, objects, sun=None):
    """Fit ``probe`` to ``fit``, its surfels as dense as ``surfel_density`` allows over the
    surfaces of ``objects`` in its reach, and bake it (``bake``); returns the seconds."""
    probe.location, probe.scale = fit.centre, fit.half
    probe.data.resolution_x, probe.data.resolution_y, probe.data.resolution_z = fit.resolution
    density = surfel_density(fit, surface_area(objects, fit, probe.data.capture_distance))
    while True:
        probe.data.surfel_density = density
        try:
            return bake(scene, probe, sun)
        except RuntimeError as error:  # the surfels over what the GPU can allocate: fewer of them
            if "Cannot allocate" not in str(error) or density <= DEFAULT_SURFEL_DENSITY:
                raise
            density = max(DEFAULT_SURFEL_DENSITY, density // 2)


def surfel_density(fit, area):
    """The volume's surfel_density: SURFELS_PER_SPACING surfels per probe spacing, or as many as
    SURFEL_BUDGET spreads over ``area`` (m^2) where that is fewer, never under EEVEE's default."""
    per_metre = SURFELS_PER_SPACING / fit.spacing
    if area > 0.0:
        per_metre = min(per_metre, math.sqrt(SURFEL_BUDGET / area))
    return max(DEFAULT_SURFEL_DENSITY, math.ceil(per_metre * max(fit.half)))


def surface_area(objects, fit, reach):
    """The area (m^2) of the meshes of ``objects`` whose bounds come within ``reach`` of
    ``fit``'s box: the surfaces the bake turns into surfels."""
    lo, hi = np.subtract(fit.centre, fit.half), np.add(fit.centre, fit.half)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    area = 0.0
    surfaces = [o for o in objects if o.type in SURFACE_TYPES]
    for box, obj in zip(boxes(surfaces), surfaces):
        gap = np.maximum(0.0, np.maximum(box.world_lo - hi, lo - box.world_hi))
        if np.linalg.norm(gap) > reach:
            continue
        evaluated = obj.evaluated_get(depsgraph)
        scale = abs(np.linalg.det(np.array(obj.matrix_world.to_3x3()))) ** (2.0 / 3.0)  # exact for uniform scale
        area += scale * sum(polygon.area for polygon in evaluated.to_mesh().polygons)
        evaluated.to_mesh_clear()
    return area


def bake(scene, probe, sun=None):
    """Bake ``probe`` alone (the user's own volumes keep their bakes), lit by ``sun`` (an
    analysis.Sun, the world's extracted sun) as a lamp where given; returns the seconds."""
    view_layer = scene.view_layers[0]
    active = view_layer.objects.active
    lamp = None if sun is None else lamps.sun_lamp(scene, BAKE_SUN, sun)
    start = time.perf_counter()
    try:
        view_layer.objects.active = probe
        with bpy.context.temp_override(scene=scene, view_layer=view_layer, active_object=probe, object=probe):
            bpy.ops.object.lightprobe_cache_bake(subset="ACTIVE")
    finally:
        view_layer.objects.active = active
        if lamp is not None:
            lamps.remove_lamp(lamp)
    return time.perf_counter() - start


def remove(name):
    probe = find(name)
    if probe is not None:
        data = probe.data
        bpy.data.objects.remove(probe)
        if data.users == 0:
            bpy.data.lightprobes.remove(data)
