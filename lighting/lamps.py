"""A world lit by several separate bright regions, for EEVEE: each region a sun lamp that EEVEE
alone sees, and EEVEE's world the same image with those regions' excess taken out.

EEVEE extracts one sun from a world (``world.sun_threshold``) and lights diffuse surfaces with
the rest through two spherical-harmonic bands, which blur a studio's four softboxes into one
soft gradient. Cycles integrates each. So, where ``analysis.analyse`` finds several separate
regions above a threshold ``t`` (``WorldLight.lamps``):

- each region becomes a Sun lamp of its excess irradiance, direction and angle; its node tree
  emits nothing, so Cycles (which reads a lamp's nodes, where EEVEE does not) renders as before;
- the world gets a World Output for EEVEE alone, the same Environment Texture through a
  Background whose colour is scaled, inside the lamps' regions, by ``min(1, t / (S Y))`` (``S``
  the Background's strength, ``Y`` the luminance), as EEVEE's own Sun Threshold keeps the world
  up to ``t``; outside them (smaller bright regions too) the world stays whole. The regions are
  a mask image, *Compensated PBR World Light regions*, packed into the file and read through an
  Environment Texture along the world's own directions (where the world's image is mapped,
  ``world_radiance`` reads the world as it shows it); Cycles' output is retargeted to Cycles
  alone and renders as before.

Match Cycles Lighting adds them, Restore Lighting removes them (``remove``), found again by
their marks and names.
"""

import bpy
import numpy as np
from mathutils import Vector

from ..nodes import compat, identity, marks
from ..nodes.layout import TreeBuilder
from . import world as world_reading

NAME = "Compensated PBR World Light"
REGIONS = f"{NAME} regions"
OUTPUT_LABEL = "EEVEE: the world less its lamps (Compensated PBR)"
CYCLES_SILENT = "Cycles: no light (EEVEE alone draws this lamp, Compensated PBR)"


def sun_lamp(scene, name, sun):
    """A Sun lamp object in ``scene`` for ``sun`` (irradiance RGB in W/m^2, unit direction
    towards it, angle in radians)."""
    data = bpy.data.lights.new(name, "SUN")
    strength = float(max(sun.irradiance))  # a lamp's colour stays within 0-1
    data.energy, data.color, data.angle = strength, tuple(float(c) for c in sun.irradiance / strength), sun.angle
    lamp = bpy.data.objects.new(name, data)
    lamp.rotation_euler = Vector(tuple(sun.direction)).to_track_quat("Z", "Y").to_euler()  # its -Z from the sun
    scene.collection.objects.link(lamp)
    return lamp


def remove_lamp(lamp):
    data = lamp.data
    bpy.data.objects.remove(lamp)
    if data.users == 0:
        bpy.data.lights.remove(data)


def can_stand_in(world):
    """Why the world's regions cannot stand in as lamps, or None where they can."""
    if world_reading.plain_environment(world) is None:
        return "the world is not an image through a Background, so EEVEE's share of it cannot be cut"
    if any(n.bl_idname == "ShaderNodeOutputWorld" and n.target == "EEVEE" for n in world.node_tree.nodes):
        return "the world has a World Output of its own for EEVEE"
    return None


def add(scene, world, suns, lamp_regions, shadows, jittered):
    """Stand ``suns`` (analysis.Sun, one threshold) in for their regions of ``world`` (which
    ``can_stand_in``), ``lamp_regions`` their pixels (an (H, W) mask, top row first, of the
    world's image); lamps cast shadows where ``shadows``, jittered where ``jittered(light)`` too.
    Returns the record: {"lamps": [object names], "nodes": [marks of the added nodes], "image":
    the regions' image, "output": Cycles' output's mark, "target": its target before}."""
    output, texture, strength = world_reading.plain_environment(world)
    image = _regions_image(lamp_regions)
    record = {"lamps": [], "nodes": [], "image": image.name, "output": marks.mark(output), "target": output.target}
    for index, sun in enumerate(suns, 1):
        lamp = sun_lamp(scene, f"{NAME} {index}", sun)
        emission = next(n for n in compat.enable_node_tree(lamp.data).nodes if n.bl_idname == "ShaderNodeEmission")
        emission.inputs["Strength"].default_value = 0.0
        emission.label = CYCLES_SILENT
        lamp.data.use_shadow = shadows
        lamp.data.use_shadow_jitter = shadows and jittered(lamp.data)
        record["lamps"].append(lamp.name)
    tree = world.node_tree
    build = TreeBuilder(tree)
    # the regions as the world shows them (``world_radiance`` lays a mapped image out so): no vector
    regions = build.node("ShaderNodeTexEnvironment", "Lamps' regions", image=image, interpolation="Closest")
    luminance = build.node("ShaderNodeRGBToBW", "Luminance", [texture.outputs["Color"]]).outputs[0]
    keep = build.math("DIVIDE", suns[0].threshold / strength, build.math("MAXIMUM", luminance, 1e-6),
                      label="Threshold / luminance")
    kept = build.mix("FLOAT", regions.outputs["Color"], 1.0,
                     build.math("MINIMUM", keep, 1.0, label="Kept (at most all)"),
                     label="Kept in the lamps' regions, all elsewhere")
    scaled = build.mix("RGBA", kept, (0.0, 0.0, 0.0, 1.0), texture.outputs["Color"],
                       label="World less the lamps' light", blend="MIX")
    background = build.node("ShaderNodeBackground", "Background (EEVEE)", {"Color": scaled, "Strength": strength})
    build.node("ShaderNodeOutputWorld", OUTPUT_LABEL, {"Surface": background.outputs[0]}, target="EEVEE")
    build.arrange()
    _place_below(tree, build.made)
    output.target = "CYCLES"
    record["nodes"] = [marks.mark(node) for node in build.made]
    return record


def _regions_image(lamp_regions):
    """The lamps' regions as a packed black-and-white image (white inside), bottom row first
    as Blender stores an image."""
    height, width = lamp_regions.shape
    image = bpy.data.images.new(REGIONS, width, height, alpha=False)
    image.colorspace_settings.name = "Non-Color"
    values = np.repeat(lamp_regions[::-1].astype(np.float32)[..., None], 4, axis=-1)
    values[..., 3] = 1.0
    image.pixels.foreach_set(values.ravel())
    image.pack()
    return image


def _place_below(tree, added):
    """Move the ``added`` nodes, as arranged, below the world's own nodes."""
    names = {node.name for node in added}
    own = [n for n in tree.nodes if n.name not in names]
    left = min((n.location[0] for n in own), default=0.0)
    bottom = min((n.location[1] for n in own), default=0.0) - 300.0
    for node in added:
        node.location = (node.location[0] + left, node.location[1] + bottom)


def remove(record, world):
    """Take away what ``add`` recorded (the lamps, the world's added nodes where ``world`` is
    still there, the regions' image where nothing else uses it) and give Cycles' output its
    target back."""
    for name in record["lamps"]:
        lamp = bpy.data.objects.get(name)
        if lamp is not None and lamp.type == "LIGHT":
            remove_lamp(lamp)
    if world is not None:
        tree = world.node_tree
        index = marks.Index(tree)
        for reference in record["nodes"]:
            node = index.find(reference)
            if node is not None:
                tree.nodes.remove(node)
        output = index.find(record["output"])
        if output is not None:
            output.target = record["target"]
            del output[identity.MARK]
    image = bpy.data.images.get(record["image"])
    if image is not None and image.users == 0:
        bpy.data.images.remove(image)
