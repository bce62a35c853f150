"""Bounce light between objects for EEVEE: a Light Probe Volume fitted around the objects that
other objects light (``bounds``), capturing the world through it, and baked. EEVEE lights a
surface from other surfaces off screen only through such a volume; Cycles traces that light.
Match Cycles Lighting adds it, Restore Lighting removes it."""

import time

import bpy
from mathutils import Vector

from . import bounds

NAME = "Compensated PBR Bounce Light"
# A sphere resting on a lit floor (5.3.0): its diffuse light against Cycles' -38% without a
# volume; with one of 8 x 8 x 8 probes baked at 64 samples -11%, 128 -7.3%, 256 -7.0% (34 s and
# 64 s here for 128 and 256; EEVEE's default 2048 took 13 minutes for 4 x 4 x 4 on this CPU).
BAKE_SAMPLES = 128
# The world's light is captured through the volume, occluded by the objects in it: without it
# EEVEE adds the world probe's unoccluded light and the sphere on the floor read -43%.
CAPTURE_WORLD = True


# EEVEE's bake leaves out the sun it extracts from the world (world.sun_threshold): surfaces
# the sun lights bounce none of its light into the volume. A room lit through a window by a Sky
# Texture's sun (5.3.0): baked as EEVEE bakes, the ceiling read 0.065 and the plaster 0.025 (the
# same bake with the sun disc off: the same to 5 digits); with the sun as a lamp during the
# bake, 0.135 and 0.055 (Cycles about 0.2 and 0.11). So the bake is lit by a Sun lamp of the
# extracted sun's strength, direction and angle, removed after it; lamps are never stored in
# the volume (the sunlit floor: 0.780 -> 0.791), so the render's sun is not counted twice.
BAKE_SUN = "Compensated PBR Bake Sun"


class Sun:
    """The world's extracted sun as a lamp sees it: irradiance RGB (W/m^2), unit direction
    towards it, angle (radians)."""

    def __init__(self, irradiance, direction, angle):
        self.irradiance, self.direction, self.angle = irradiance, direction, angle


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


def add(scene, fit, sun=None):
    """A new volume probe object in ``scene`` fitted to ``fit``, baked (``bake``); returns
    (object, seconds)."""
    data = bpy.data.lightprobes.new(NAME, "VOLUME")
    data.bake_samples, data.capture_world = BAKE_SAMPLES, CAPTURE_WORLD
    probe = bpy.data.objects.new(NAME, data)
    scene.collection.objects.link(probe)
    return probe, refit(scene, probe, fit, sun)


def refit(scene, probe, fit, sun=None):
    """Fit ``probe`` to ``fit`` and bake it (``bake``); returns the seconds."""
    probe.location, probe.scale = fit.centre, fit.half
    probe.data.resolution_x, probe.data.resolution_y, probe.data.resolution_z = fit.resolution
    return bake(scene, probe, sun)


def bake(scene, probe, sun=None):
    """Bake ``probe`` alone (the user's own volumes keep their bakes), lit by ``sun`` (a Sun,
    the world's extracted sun) as a lamp where given; returns the seconds."""
    view_layer = scene.view_layers[0]
    active = view_layer.objects.active
    lamp = None if sun is None else _bake_sun(scene, sun)
    start = time.perf_counter()
    try:
        view_layer.objects.active = probe
        with bpy.context.temp_override(scene=scene, view_layer=view_layer, active_object=probe, object=probe):
            bpy.ops.object.lightprobe_cache_bake(subset="ACTIVE")
    finally:
        view_layer.objects.active = active
        if lamp is not None:
            data = lamp.data
            bpy.data.objects.remove(lamp)
            bpy.data.lights.remove(data)
    return time.perf_counter() - start


def _bake_sun(scene, sun):
    data = bpy.data.lights.new(BAKE_SUN, "SUN")
    strength = float(max(sun.irradiance))  # a lamp's colour stays within 0-1
    data.energy, data.color, data.angle = strength, tuple(float(c) for c in sun.irradiance / strength), sun.angle
    lamp = bpy.data.objects.new(BAKE_SUN, data)
    lamp.rotation_euler = Vector(tuple(sun.direction)).to_track_quat("Z", "Y").to_euler()  # its -Z from the sun
    scene.collection.objects.link(lamp)
    return lamp


def remove(name):
    probe = find(name)
    if probe is not None:
        data = probe.data
        bpy.data.objects.remove(probe)
        if data.users == 0:
            bpy.data.lightprobes.remove(data)
