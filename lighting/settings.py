"""Set EEVEE's lighting up from the scene's own world and objects, so that it represents what
Cycles integrates; every choice comes with its reason. Only what EEVEE reads is written
(the world's EEVEE light settings, ``scene.eevee``, the lamps' jittered shadows, a baked Light
Probe Volume for the light between objects), never what Cycles reads, and what was changed or
added is recorded on the scene so that ``restore`` puts it back or removes it. The world is
read by ``world.world_radiance``; ``analysis.analyse`` decides the sun extraction.
"""

import json

import bpy
import numpy as np

from .. import jobs
from ..nodes import identity
from . import analysis, lamps as world_lamps, volume
from .world import LightingError, world_radiance

PROBE_RESOLUTION = "2048"
# A Sky Texture's sun disc is a fraction of a degree: the world probe at EEVEE's default 1024
# samples it too coarsely and the extracted sun reads 17% dim (white dielectrics under the sky,
# sun behind the camera: -17% at 1024, -1% at 2048; tools/lighting_parity.py --worlds sky-behind,
# 5.3.0). Seen against the light, EEVEE draws a sun's highlights on rough glossy surfaces far too
# brightly (a lone sun lamp ahead of the camera: a roughness-0.4 metal 23 times Cycles), so there
# the sun's full energy makes matters worse (--worlds sky, the sun 20 deg off the view: 21.50% ->
# 25.54%), where from 48 deg off it gains (20.3% -> 19.2%, 64-pixel spheres; sky-side 21.57% ->
# 9.75%, sky-behind 24.07% -> 10.01%).
SKY_SUN_THRESHOLD = 10.0  # EEVEE's lowest: the disc and its glow go to the sun
FACING_SUN_DEG = 30.0
SKY_AHEAD = ("the active camera looks towards the Sky Texture's sun, where EEVEE draws sun "
             "highlights on rough glossy surfaces too brightly and the settings that give the sun "
             "its full energy would brighten them further, so the world's settings and the clamp "
             "are left as they are")


# Without jitter, EEVEE draws the shadow of a lamp with a size too light: the product shot lit by
# its two area lamps alone (2 m and 1 m, direct light only in both engines) reads 22.8% per 8 x 8
# block from Cycles, 10.3% jittered; as point lamps of radius 0.1 m 27.2% -> 8.1% (./dev measure
# shadows, 5.3.0; more shadow rays and steps, no filtering or finer shadow maps move it under a
# point). Jitter renders the shadow maps again every sample (there 7-25% more render time). A
# sun's penumbra counts from about 2 deg (sun lamps on the same shot: 0.5 deg 2.1% -> 2.0%, 1 deg
# 2.6% -> 2.1%, 2 deg 7.6% -> 2.2%, 5 deg 5.8% -> 2.2%); a Sky Texture's 0.55 deg sun jittered
# left the exterior of ./dev measure scenes as it was and took its render from 28 s to 40 s.
SOFT_SUN_DEG = 2.0
UNJITTERED = "unjittered, EEVEE draws its shadow too light"


class Choice:
    def __init__(self, owner, name, value, reason):
        self.owner, self.name, self.value, self.reason = owner, name, value, reason

    @property
    def label(self):
        return f"{_where(self.owner)}.{self.name}"

    def changes(self):
        current = getattr(self.owner, self.name)
        if isinstance(self.value, float):
            return abs(current - self.value) > 1e-6 * max(1.0, abs(self.value))
        return current != self.value


def _where(owner):
    """How a record names ``owner``: "world", "eevee" or a lamp's light as lights["Key"]."""
    if isinstance(owner, bpy.types.World):
        return "world"
    if isinstance(owner, bpy.types.Light):
        return f"lights[{json.dumps(owner.name)}]"
    return "eevee"


def _owner(scene, world, where):
    """The owner a record's ``where`` names; None for a light no longer in the file."""
    if where == "world":
        return world
    if where == "eevee":
        return scene.eevee
    return bpy.data.lights.get(json.loads(where[len("lights["):-1]))


def _renderable(scene):
    return [o for o in scene.objects if o.type in {"MESH", "CURVE", "SURFACE", "META", "FONT", "CURVES",
                                                    "POINTCLOUD", "VOLUME"} and not o.hide_render]


def _sky_sun_size(world):
    """The Sun Size (radians) of the world's Sky Texture when it draws a sun disc, else None."""
    for node in world.node_tree.nodes:
        if node.bl_idname == "ShaderNodeTexSky" and node.sky_type not in {"PREETHAM", "HOSEK_WILKIE"} and node.sun_disc:
            return node.sun_size
    return None


def _penumbra(light):
    """What gives the lamp ``light`` a penumbra worth jittering its shadow for, or None."""
    if light.type == "SUN":
        degrees = float(np.degrees(light.angle))
        return f"a sun lamp {degrees:.1f} deg wide" if degrees >= SOFT_SUN_DEG else None
    if light.type == "AREA":
        return f"an area lamp {light.size:g} m wide" if light.size > 0.0 else None
    return f"a {light.type.lower()} lamp of radius {light.shadow_soft_size:g} m" if light.shadow_soft_size > 0.0 else None


def _soft_shadows(lamps, occluders):
    """A Choice of jittered shadows for each editable lamp whose size casts a penumbra."""
    if not occluders:
        return []
    found = {}
    for lamp in lamps:
        penumbra = None if lamp.data.library else _penumbra(lamp.data)
        if penumbra is not None:
            found[lamp.data.name] = Choice(lamp.data, "use_shadow_jitter", True,
                                           f"{penumbra}: {UNJITTERED}")
    return list(found.values())


def _stand_ins(light, world):
    """(the world's bright regions, analysis.Sun, that stand in as lamps, or []; why they cannot,
    where the world has such regions, else None)."""
    if light.sun is not None or not light.lamps:
        return [], None
    why_not = world_lamps.can_stand_in(world)
    return ([], why_not) if why_not else (light.lamps, None)


def _no_sun(light, world):
    """Why no sun is extracted, in words: several regions go to lamps (or why they cannot)."""
    suns, why_not = _stand_ins(light, world)
    if suns:
        return f"{light.reason}, each a sun lamp that EEVEE alone sees, EEVEE's world less their light"
    return f"{light.reason}, which cannot stand in as lamps: {why_not}" if why_not else light.reason


def _degrees_from_view(scene, direction):
    """The angle between the active camera's view and ``direction``; None without a camera."""
    if scene.camera is None:
        return None
    scene.view_layers[0].update()  # a scene not in the window has no up-to-date matrix_world
    view = -np.array(scene.camera.matrix_world.to_3x3().col[2])
    return float(np.degrees(np.arccos(np.clip(view @ direction / np.linalg.norm(view), -1.0, 1.0))))


def analysed(world, read):
    """``analysis.analyse`` of ``read`` (``world_radiance(world)``), its errors as LightingError."""
    radiance, source = read
    try:
        return analysis.analyse(radiance)
    except ValueError as error:
        raise LightingError(f"world '{world.name}' ({source}): {error}") from None


def choices(scene, read=None, light=None):
    """What EEVEE should use for ``scene``, each Choice with its reason. Raises LightingError
    (before anything is changed) when the world cannot be read. ``read``: the world's
    ``world_radiance``, ``light`` its ``analysed``, where already done."""
    world = scene.world
    read = read or world_radiance(world)
    source = read[1]
    light = light or analysed(world, read)
    objects = _renderable(scene)
    occluders = [o for o in objects if o.visible_shadow]
    seen_by_glossy = [o for o in objects if o.visible_glossy]
    lamps = [o for o in scene.objects if o.type == "LIGHT" and not o.hide_render and o.data.use_shadow]
    found = []
    sky_sun_size = _sky_sun_size(world) if light.sun is not None else None
    facing = _degrees_from_view(scene, light.sun.direction) if sky_sun_size is not None else None
    ahead = facing is not None and facing < FACING_SUN_DEG
    if ahead:
        found.append(Choice(world, "sun_threshold", world.sun_threshold,
                            f"{SKY_AHEAD} (the sun {facing:.0f} deg off the camera's view; {light.reason}, {source})"))
    elif light.sun is None:
        found.append(Choice(world, "sun_threshold", 0.0, f"sun not extracted: {_no_sun(light, world)} ({source})"))
    else:
        if sky_sun_size is not None:
            threshold, angle = SKY_SUN_THRESHOLD, sky_sun_size
            why = (f"sun extracted: the Sky Texture's sun disc above {threshold:g}, its glow with it "
                   f"(the world's bright region: {light.reason}, {source})", "the Sky Texture's Sun Size")
        else:
            threshold, angle = light.sun.threshold, light.sun.angle
            why = (f"sun extracted: {light.reason} ({source})", "the size of the region above the threshold")
        found.append(Choice(world, "sun_threshold", threshold, why[0]))
        found.append(Choice(world, "sun_angle", float(angle), why[1]))
        found.append(Choice(world, "use_sun_shadow", bool(occluders),
                            f"{len(occluders)} object(s) cast shadows" if occluders else
                            "no object casts shadows"))
        if occluders and np.degrees(angle) >= SOFT_SUN_DEG:
            found.append(Choice(world, "use_sun_shadow_jitter", True,
                                f"the extracted sun is {np.degrees(angle):.1f} deg wide: {UNJITTERED}"))
    if not ahead and not light.uniform:
        found.append(Choice(world, "probe_resolution", PROBE_RESOLUTION,
                            "the world probe at its finest, as Cycles samples the world itself"))
        found.append(Choice(scene.eevee, "clamp_surface_indirect", float(scene.cycles.sample_clamp_direct),
                            "as Cycles clamps the world's light on surfaces (Cycles' direct clamp)"))
    sun = world.sun_threshold > 0.0 if ahead else light.sun is not None
    stand_ins = len(_stand_ins(light, world)[0])
    found.append(Choice(scene.eevee, "use_shadows", bool(occluders) and (bool(lamps) or sun or stand_ins > 0),
                        f"{len(occluders)} shadow caster(s), {len(lamps)} lamp(s) with shadows"
                        + (", an extracted sun" if sun else "")
                        + (f", {stand_ins} lamp(s) for the world's bright regions" if stand_ins else "")))
    found.append(Choice(scene.eevee, "use_raytracing", len(seen_by_glossy) > 0 and len(objects) > 1,
                        f"{len(seen_by_glossy)} object(s) seen in reflections" if seen_by_glossy else
                        "no object is seen in reflections"))
    found += _soft_shadows(lamps, occluders)
    return [c for c in found if hasattr(c.owner, c.name)]


BOUNCE = "bounce volume"


def match(scene, bounce=True):
    """Apply ``choices(scene)``, stand lamps in for a world's several bright regions
    (``lamps``) and, where ``bounce`` and objects light one another, add and bake a Light Probe
    Volume for that light (``volume``); returns [(label, old, new, reason)] for every choice,
    old == new where it was already so. What it changes or adds is recorded on the scene, each
    setting's value from before the first match kept, for ``restore``."""
    return jobs.run(matching(scene, bounce))


def matching(scene, bounce=True):
    """``match`` as a job (``jobs``): reading the world, setting EEVEE up, baking the volume.
    Closed before EEVEE is set up, nothing has changed; closed before the bake on a scene not
    matched before, it restores what it set (a scene matched before is matched again to the end)."""
    matched_before = is_matched(scene)
    steps = jobs.Counter(2 + (bounce and not matched_before))
    yield steps.next("reading the world")
    read = world_radiance(scene.world)  # Cycles' output: the same with or without the stand-ins
    light = analysed(scene.world, read)
    record = _record(scene)
    if record["world"] not in (None, scene.world.name):
        raise LightingError(f"the scene's lighting was matched with world '{record['world']}': "
                            "restore it first (Restore Lighting), then match again")
    yield steps.next("setting EEVEE up")
    if record["lamps"]:  # the world as it was, for the stand-ins to be made again
        world_lamps.remove(record["lamps"], scene.world)
        record["lamps"] = None
    found, rows = choices(scene, read, light), []
    for choice in found:
        old = getattr(choice.owner, choice.name)
        if choice.changes():
            record["settings"].setdefault(choice.label, old)
            setattr(choice.owner, choice.name, choice.value)
        rows.append((choice.label, old, getattr(choice.owner, choice.name), choice.reason))
    rows.append(_match_lamps(scene, record, light))
    _write_record(scene, record)
    if bounce:
        if not matched_before:
            try:
                yield steps.next("baking the bounce volume")
            except GeneratorExit:
                if is_matched(scene):
                    restore(scene)
                raise
        rows.append(_match_volume(scene, record, _bake_sun(scene.world, read[0])))
        _write_record(scene, record)
    return rows


def _write_record(scene, record):
    if record["settings"] or record["volume"] or record["lamps"]:
        scene[identity.MATCHED_LIGHTING] = json.dumps(dict(record, world=scene.world.name))


STAND_INS = "world lamps"


def _match_lamps(scene, record, light):
    """The stand-in lamps' row; added where the world ``light`` has regions to stand in for, recorded."""
    old = "none"
    suns, why_not = _stand_ins(light, scene.world)
    if not suns:
        return (STAND_INS, old, old, f"{light.reason}, but {why_not}" if why_not else
                "the world is not lit by several separate bright regions")
    occluders = any(o.visible_shadow for o in _renderable(scene))
    record["lamps"] = world_lamps.add(scene, scene.world, suns, light.lamp_regions, occluders,
                                      lambda light: _penumbra(light) is not None)
    widths = ", ".join(f"{np.degrees(sun.angle):.1f}" for sun in suns)
    return (STAND_INS, old, f"{len(suns)} sun lamps ({widths} deg)",
            f"the world's {len(suns)} bright regions above {suns[0].threshold:g}, each as a sun lamp "
            f"that EEVEE alone sees (its nodes emit nothing for Cycles), and a World Output for EEVEE "
            f"alone keeping those regions up to {suns[0].threshold:g}"
            + ("; their shadows on" if occluders else ""))


def _bake_sun(world, radiance):
    """The sun ``world``'s Sun Threshold extracts (an analysis.Sun) for the bake; None where none."""
    return analysis.extracted_sun(radiance, world.sun_threshold, world.sun_angle) if world.sun_threshold > 0.0 else None


def _match_volume(scene, record, sun):
    """The bounce volume's row; the volume added, refitted or left as it is, after the world's
    settings (the bake sees the world as EEVEE will light with it, its extracted ``sun`` as a
    lamp)."""
    objects = _renderable(scene)
    fit, why = volume.plan(scene, objects)
    probe = volume.find(record["volume"])
    old = volume.described(probe)
    if fit is None or (probe is not None and volume.fit_of(probe) == fit):
        return (BOUNCE, old, old, why)
    if probe is None:
        probe, seconds = volume.add(scene, fit, objects, sun)
        record["volume"] = probe.name
    else:
        seconds = volume.refit(scene, probe, fit, objects, sun)
    lit = "" if sun is None else ", the extracted sun lighting the bake as a lamp (EEVEE's bake leaves it out)"
    return (BOUNCE, old, volume.describe(fit), f"{why}; baked at {volume.BAKE_SAMPLES} samples, surfel resolution "
                                               f"{probe.data.surfel_density}, in {seconds:.0f} s{lit}")


def is_matched(scene):
    return identity.MATCHED_LIGHTING in scene


def restore(scene):
    """Put back every setting ``match`` changed on ``scene`` (and its world and lamps then) to
    its value from before the first match; returns [(label, matched value, restored value)]; a
    lamp deleted since has nothing to put back. Raises LightingError, changing nothing, where
    nothing was matched or the world is gone."""
    if not is_matched(scene):
        raise LightingError(f"scene '{scene.name}' has no matched lighting to restore")
    record = _record(scene)
    world = bpy.data.worlds.get(record["world"])
    if world is None and any(label.startswith("world.") for label in record["settings"]):
        raise LightingError(f"world '{record['world']}', whose settings were matched, is no longer in the file")
    rows = []
    if record["lamps"]:
        rows.append((STAND_INS, f"{len(record['lamps']['lamps'])} sun lamps", "none"))
        world_lamps.remove(record["lamps"], world)
    if record["volume"]:
        rows.append((BOUNCE, volume.described(volume.find(record["volume"])), "none"))
        volume.remove(record["volume"])
    for label, value in record["settings"].items():
        where, name = label.rsplit(".", 1)
        owner = _owner(scene, world, where)
        if owner is None:
            continue
        rows.append((label, getattr(owner, name), value))
        setattr(owner, name, value)
    del scene[identity.MATCHED_LIGHTING]
    return rows


def _record(scene):
    """{"world": the matched world's name or None, "settings": {label: value before matching},
    "volume": the name of the bounce volume match added, or None, "lamps": what standing lamps
    in for the world's regions added (``lamps.add``), or None}."""
    if not is_matched(scene):
        return {"world": None, "settings": {}, "volume": None, "lamps": None}
    record = json.loads(scene[identity.MATCHED_LIGHTING])
    record.setdefault("volume", None)  # a record from before the volume
    record.setdefault("lamps", None)
    return record
