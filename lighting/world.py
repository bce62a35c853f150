"""Reading a world's radiance: straight from an Environment Texture's image when the world is
just that (through a Background, nothing on its vector); any other world (a Sky Texture,
gradients, mixes, a mapped image) is first rendered by Cycles to an equirectangular image in a
scene of its own, laid out as an unmapped Environment Texture reads its image."""

import os

import bpy
import numpy as np

from .. import pixels
from ..nodes import compat

BAKE_SIZE = (1024, 512)
BAKE_SAMPLES = 16


class LightingError(Exception):
    """The world cannot be read; nothing was changed."""


def world_radiance(world):
    """(H, W, 3) radiance of ``world`` and how it was read ('image NAME' or 'rendered')."""
    if world is None:
        raise LightingError("the scene has no world")
    tree = world.node_tree if (compat.VERSION >= (5, 0, 0) or world.use_nodes) else None
    if tree is None:
        raise LightingError(f"world '{world.name}' uses no nodes: it is one colour, a uniform "
                            "light with nothing to extract")
    output = cycles_output(tree)
    if output is None or not output.inputs["Surface"].is_linked:
        raise LightingError(f"world '{world.name}' has no World Output with a surface")
    environment = _plain_environment(output)
    if environment is not None and not environment[0].inputs["Vector"].is_linked:
        texture, strength = environment
        return _image_radiance(texture.image, world) * strength, f"image '{texture.image.name}'"
    return _rendered_radiance(world), "rendered by Cycles"  # a mapped image too: laid out as the world shows it


def cycles_output(tree):
    """The World Output Cycles renders, chosen as Blender chooses it: one for Cycles alone over
    one for all engines, the active one among several alike; None where there is none."""
    outputs = [n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputWorld" and n.target != "EEVEE"]
    return max(outputs, key=lambda n: (n.target == "CYCLES", n.is_active_output), default=None)


def plain_environment(world):
    """(Cycles' World Output, Environment Texture node, strength) where ``world`` is an image
    through a Background, else None."""
    output = cycles_output(world.node_tree)
    found = None if output is None or not output.inputs["Surface"].is_linked else _plain_environment(output)
    return None if found is None else (output, *found)


def _plain_environment(output):
    """(Environment Texture node, strength) when the world is an image through a Background."""
    background = output.inputs["Surface"].links[0].from_node
    if background.bl_idname != "ShaderNodeBackground" or background.inputs["Strength"].is_linked:
        return None
    color = background.inputs["Color"]
    texture = color.links[0].from_node if color.is_linked else None
    if texture is None or texture.bl_idname != "ShaderNodeTexEnvironment" or texture.projection != "EQUIRECTANGULAR":
        return None
    return texture, background.inputs["Strength"].default_value


def _image_radiance(image, world):
    if image is None:
        raise LightingError(f"world '{world.name}': its Environment Texture has no image")
    if image.packed_file is None and image.source == "FILE" and not os.path.isfile(bpy.path.abspath(image.filepath)):
        raise LightingError(f"world '{world.name}': image file '{image.filepath}' is missing")
    count = len(image.pixels)  # loads the image
    if count == 0:
        raise LightingError(f"world '{world.name}': image '{image.name}' could not be read")
    width, height = image.size
    values = np.empty(count, dtype=np.float32)
    image.pixels.foreach_get(values)
    return values.reshape(height, width, -1)[::-1, :, :3]


def _rendered_radiance(world):
    """The world as Cycles sees it from the origin, on an equirectangular panorama."""
    scene = bpy.data.scenes.new("Compensated PBR world bake")
    camera = bpy.data.cameras.new(scene.name)
    obj = bpy.data.objects.new(scene.name, camera)
    try:
        scene.world = world
        camera.type = "PANO"
        compat.set_equirectangular(camera)
        scene.collection.objects.link(obj)
        # poles on the world's Z (the image's top and bottom), the middle column along +X and the
        # columns turning towards -Y, as an Environment Texture maps its image
        obj.rotation_euler = (np.pi / 2, 0.0, -np.pi / 2)
        scene.camera = obj
        render = scene.render
        render.engine = "CYCLES"
        render.resolution_x, render.resolution_y = BAKE_SIZE
        render.resolution_percentage = 100
        render.use_compositing = render.use_sequencer = False
        scene.view_settings.view_transform = "Standard"
        scene.cycles.samples = BAKE_SAMPLES
        scene.cycles.use_denoising = scene.cycles.use_adaptive_sampling = False
        scene.cycles.device = "CPU"
        return pixels.render_pixels(scene)[..., :3]
    finally:
        bpy.data.scenes.remove(scene)
        bpy.data.objects.remove(obj)
        bpy.data.cameras.remove(camera)
