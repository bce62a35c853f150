"""The furnace grid: spheres lit by a uniform world (or one lamp), each seeing nothing else,
under an orthographic camera; rows are materials, columns roughness.

Everything is built in a new scene: the user's scenes, worlds and materials are never
touched. Render settings switch on only what the measurement needs.
"""

import bmesh
import bpy
import numpy as np

from ..nodes import compat, convert
from . import pixels

PRESETS = {
    "White metal": {"Base Color": (1.0, 1.0, 1.0, 1.0), "Metallic": 1.0},
    "Gold": {"Base Color": (1.0, 0.766, 0.336, 1.0), "Metallic": 1.0},
    "Copper": {"Base Color": (0.955, 0.638, 0.538, 1.0), "Metallic": 1.0},
    "White dielectric": {"Base Color": (1.0, 1.0, 1.0, 1.0), "Metallic": 0.0},
    "Grey dielectric": {"Base Color": (0.5, 0.5, 0.5, 1.0), "Metallic": 0.0},
    "Red dielectric": {"Base Color": (0.8, 0.05, 0.05, 1.0), "Metallic": 0.0},
    "Coated red": {"Base Color": (0.8, 0.05, 0.05, 1.0), "Metallic": 0.0,
                   "Coat Weight": 1.0, "Coat Roughness": 0.1},
}
MODES = {
    "GGX": "plain GGX",
    "MULTI_GGX": "built-in Multiscatter GGX",
    "NODE": "Compensated PBR",
}
CELL = 2.0     # grid spacing, scene units
RADIUS = 0.9   # sphere radius, scene units


class Grid:
    """Where each sphere is: ``rows`` labels top to bottom, ``roughness`` left to right."""

    def __init__(self, rows, roughness, cell_px):
        self.rows, self.roughness, self.cell_px = list(rows), list(roughness), cell_px
        self.radius_px = cell_px * RADIUS / CELL


def principled_material(name, inputs, roughness, mode):
    material = compat.new_material(name)
    material["cpbr_furnace"] = True
    principled = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    for key, value in inputs.items():
        principled.inputs[key].default_value = value
    principled.inputs["Roughness"].default_value = roughness
    principled.distribution = "MULTI_GGX" if mode == "NODE" else mode
    if mode == "NODE":
        convert.convert([material])
    return material


def build_scene(name, rows, roughness, cell_px=64, world=1.0, sun=False):
    """A new scene with one sphere per (row, roughness). ``rows`` is a list of
    (label, material_for(roughness)); returns (scene, Grid)."""
    scene = bpy.data.scenes.new(name)
    scene["cpbr_furnace"] = True
    scene.world = compat.new_world(f"{name} world")
    background = next(n for n in scene.world.node_tree.nodes if n.bl_idname == "ShaderNodeBackground")
    value = 0.0 if sun else world
    background.inputs["Color"].default_value = (value, value, value, 1.0)
    background.inputs["Strength"].default_value = 1.0
    grid = Grid([label for label, _ in rows], roughness, cell_px)
    width, height = len(roughness), len(rows)
    scene.render.resolution_x, scene.render.resolution_y = width * cell_px, height * cell_px
    scene.render.resolution_percentage = 100
    _camera(scene, width, height)
    mesh = _sphere_mesh(f"{name} sphere")
    for r, (label, material_for) in enumerate(rows):
        for c, rough in enumerate(roughness):
            obj = bpy.data.objects.new(f"{label} r{rough:.2f}", mesh)
            scene.collection.objects.link(obj)
            obj.location = ((c - (width - 1) / 2) * CELL, 0.0, ((height - 1) / 2 - r) * CELL)
            obj.material_slots[0].link = "OBJECT"
            obj.material_slots[0].material = material_for(rough)
            # each sphere sees only the world (or the lamp), never its neighbours
            obj.visible_diffuse = obj.visible_glossy = obj.visible_transmission = False
            obj.visible_volume_scatter = obj.visible_shadow = False
    if sun:
        _sun(scene)
    return scene, grid


def _camera(scene, width, height):
    camera = bpy.data.cameras.new(f"{scene.name} camera")
    camera.type = "ORTHO"
    camera.sensor_fit = "HORIZONTAL"
    camera.ortho_scale = width * CELL
    camera.dof.use_dof = False
    obj = bpy.data.objects.new(camera.name, camera)
    scene.collection.objects.link(obj)
    obj.location = (0.0, -20.0, 0.0)
    obj.rotation_euler = (np.pi / 2, 0.0, 0.0)
    scene.camera = obj


def _sun(scene):
    light = bpy.data.lights.new(f"{scene.name} sun", "SUN")
    light.energy = 3.0
    light.use_shadow = False
    obj = bpy.data.objects.new(light.name, light)
    scene.collection.objects.link(obj)
    obj.rotation_euler = (np.pi / 2, 0.0, 0.0)  # shining along the view direction


def _sphere_mesh(name):
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=128, v_segments=64, radius=RADIUS)
    bm.to_mesh(mesh)
    bm.free()
    for polygon in mesh.polygons:
        polygon.use_smooth = True
    mesh.materials.append(None)
    return mesh


def configure(scene, engine, samples):
    """Only what a furnace measurement needs: no shadows, ray tracing, AO/GI, motion blur,
    depth of field or compositing; Cycles on the CPU with one bounce (each sphere sees only
    the world), no denoising, no adaptive sampling; a view transform that leaves values."""
    render = scene.render
    render.engine = compat.EEVEE_ENGINE if engine == "EEVEE" else "CYCLES"
    render.use_motion_blur = False
    render.use_compositing = False
    render.use_sequencer = False
    render.film_transparent = False
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    if engine == "EEVEE":
        scene.eevee.taa_render_samples = samples
        compat.disable_eevee_effects(scene.eevee)
    else:
        cycles = scene.cycles
        cycles.device = "CPU"
        cycles.samples = samples
        cycles.use_denoising = False
        cycles.use_adaptive_sampling = False
        cycles.max_bounces = 1
        cycles.diffuse_bounces = cycles.glossy_bounces = 1
        cycles.transmission_bounces = cycles.volume_bounces = 0
        cycles.transparent_max_bounces = 0
        cycles.caustics_reflective = cycles.caustics_refractive = False
        cycles.seed = 0


def render(scene, engine, samples):
    """Render ``scene`` in ``engine`` ('EEVEE' or 'CYCLES'): (H, W, 4) float32, top row first."""
    configure(scene, engine, samples)
    return pixels.render_pixels(scene)


def lambert_material(name, roughness):
    """A white Diffuse BSDF: under the furnace it reads what the world lighting delivers."""
    material = compat.new_material(name)
    material["cpbr_furnace"] = True
    tree = material.node_tree
    tree.nodes.clear()
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    output.location = (300, 0)
    tree.links.new(diffuse.outputs[0], output.inputs["Surface"])
    return material


_DATA_COLLECTIONS = {"MESH": "meshes", "CAMERA": "cameras", "LIGHT": "lights"}


def remove_scene(scene):
    """Delete a scene built here with everything it made (objects, meshes, materials,
    world, camera, lamp)."""
    objects = list(scene.collection.objects)
    materials = {slot.material for obj in objects for slot in obj.material_slots if slot.material}
    world = scene.world
    bpy.data.scenes.remove(scene)
    for obj in objects:
        data, collection = obj.data, _DATA_COLLECTIONS[obj.type]
        bpy.data.objects.remove(obj)
        if data is not None and data.users == 0:
            getattr(bpy.data, collection).remove(data)
    if world is not None and world.users == 0:
        bpy.data.worlds.remove(world)
    for material in materials:
        if material.users == 0 and material.get("cpbr_furnace"):
            bpy.data.materials.remove(material)
