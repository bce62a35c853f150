"""The furnace grid: spheres lit by a uniform world (or one lamp), each seeing nothing else,
under an orthographic camera; rows are materials, columns roughness.

Everything is built in a new scene: the user's scenes, worlds and materials are never
touched. Render settings switch on only what the measurement needs.
"""

import bmesh
import bpy
import numpy as np

from .. import pixels
from ..nodes import compat, convert, identity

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
LABEL_WIDTH = 3.0 * CELL  # left margin for row labels, scene units (when labelled)
HEADER = 0.5 * CELL       # top margin for column labels


class Grid:
    """Where each sphere is: ``rows`` labels top to bottom, ``roughness`` left to right,
    the first cell's top-left corner at pixel (left, top)."""

    def __init__(self, rows, roughness, cell_px, labelled):
        self.rows, self.roughness, self.cell_px = list(rows), list(roughness), cell_px
        self.radius_px = cell_px * RADIUS / CELL
        self.left = round(LABEL_WIDTH / CELL * cell_px) if labelled else 0
        self.top = round(HEADER / CELL * cell_px) if labelled else 0
        self.width = self.left + len(self.roughness) * cell_px
        self.height = self.top + len(self.rows) * cell_px

    def cell(self, pixels, row, column):
        y, x = self.top + row * self.cell_px, self.left + column * self.cell_px
        return pixels[y:y + self.cell_px, x:x + self.cell_px]


def principled_material(name, inputs, roughness, mode, variant="KULLA_CONTY"):
    material = compat.new_material(name)
    material[identity.FURNACE] = True
    principled = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    for key, value in inputs.items():
        principled.inputs[key].default_value = value
    principled.inputs["Roughness"].default_value = roughness
    principled.distribution = "MULTI_GGX" if mode == "NODE" else mode
    if mode == "NODE":
        convert.convert([material], variant)
    return material


def build_scene(name, rows, roughness, cell_px=64, world=1.0, lamp=False, labelled=False):
    """A new scene with one sphere per (row, roughness). ``rows`` is a list of
    (label, material_for(roughness)); with ``labelled``, text beside the rows and above
    the columns names them in the render. ``world`` is a uniform world's value, or a user's
    World used as it is (never changed). Returns (scene, Grid)."""
    scene = bpy.data.scenes.new(name)
    scene[identity.FURNACE] = True
    if isinstance(world, bpy.types.World):
        scene.world = world
    else:
        scene.world = _uniform_world(f"{name} world", 0.0 if lamp else world)
    grid = Grid([label for label, _ in rows], roughness, cell_px, labelled)
    scene.render.resolution_x, scene.render.resolution_y = grid.width, grid.height
    scene.render.resolution_percentage = 100
    left, top = _camera(scene, grid)
    mesh = _sphere_mesh(f"{name} sphere")
    first_row = top - grid.top / cell_px * CELL
    for r, (label, material_for) in enumerate(rows):
        z = first_row - (r + 0.5) * CELL
        if labelled:
            _label(scene, label, (left + 0.1 * CELL, z), 0.22)
        for c, rough in enumerate(roughness):
            obj = bpy.data.objects.new(sphere_name(label, rough), mesh)
            scene.collection.objects.link(obj)
            obj.location = (left + grid.left / cell_px * CELL + (c + 0.5) * CELL, 0.0, z)
            obj.material_slots[0].link = "OBJECT"
            obj.material_slots[0].material = material_for(rough)
            # each sphere sees only the world (or the lamp), never its neighbours
            obj.visible_diffuse = obj.visible_glossy = obj.visible_transmission = False
            obj.visible_volume_scatter = obj.visible_shadow = False
    if labelled:
        for c, rough in enumerate(roughness):
            x = left + grid.left / cell_px * CELL + (c + 0.25) * CELL
            _label(scene, f"r = {rough:.2f}", (x, top - 0.25 * CELL), 0.3)
    if lamp:
        _lamp(scene)
    return scene, grid


def sphere_name(label, roughness):
    """The object name of the sphere in row ``label``, column ``roughness``."""
    return f"{label} r{roughness:.2f}"


def _uniform_world(name, value):
    world = compat.new_world(name)
    world[identity.FURNACE] = True
    background = next(n for n in world.node_tree.nodes if n.bl_idname == "ShaderNodeBackground")
    background.inputs["Color"].default_value = (value, value, value, 1.0)
    background.inputs["Strength"].default_value = 1.0
    return world


def _camera(scene, grid):
    """An orthographic camera framing the grid; returns the frame's left and top edges."""
    width, height = grid.width / grid.cell_px * CELL, grid.height / grid.cell_px * CELL
    camera = bpy.data.cameras.new(f"{scene.name} camera")
    camera.type = "ORTHO"
    camera.sensor_fit = "HORIZONTAL"
    camera.ortho_scale = width
    camera.dof.use_dof = False
    obj = bpy.data.objects.new(camera.name, camera)
    scene.collection.objects.link(obj)
    obj.location = (0.0, -20.0, 0.0)
    obj.rotation_euler = (np.pi / 2, 0.0, 0.0)
    scene.camera = obj
    return -width / 2, height / 2


def _label(scene, text, position, size):
    """Black text facing the camera, seen only by it."""
    curve = bpy.data.curves.new(f"{scene.name} label", "FONT")
    curve.body = text
    curve.size = size
    curve.align_y = "CENTER"
    obj = bpy.data.objects.new(curve.name, curve)
    scene.collection.objects.link(obj)
    obj.location = (position[0], -RADIUS - 0.1, position[1])
    obj.rotation_euler = (np.pi / 2, 0.0, 0.0)
    obj.visible_diffuse = obj.visible_glossy = obj.visible_shadow = False
    material = bpy.data.materials.get("Compensated PBR label") or \
        shader_material("Compensated PBR label", "ShaderNodeEmission", (0.0, 0.0, 0.0))
    curve.materials.append(material)


def _lamp(scene):
    """One large square area lamp behind the camera, facing the spheres, shadows off:
    broad highlights that both engines resolve."""
    light = bpy.data.lights.new(f"{scene.name} lamp", "AREA")
    light.shape = "SQUARE"
    light.size = 20.0
    light.energy = 10000.0
    light.use_shadow = False
    obj = bpy.data.objects.new(light.name, light)
    scene.collection.objects.link(obj)
    obj.location = (0.0, -30.0, 0.0)
    obj.rotation_euler = (np.pi / 2, 0.0, 0.0)  # local -Z turned to +Y: towards the spheres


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
    the world; transparent bounces cost nothing where nothing is transparent), no denoising,
    no adaptive sampling, no glossy filter; a view transform that leaves values."""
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
        cycles.transparent_max_bounces = 8  # an Alpha below 1 lets the world through, as in EEVEE
        cycles.caustics_reflective = cycles.caustics_refractive = False
        cycles.blur_glossy = 0.0  # Filter Glossy, a bias against noise: it takes 6-9% from a rough solid glass
        cycles.seed = 0


def render(scene, engine, samples):
    """Render ``scene`` in ``engine`` ('EEVEE' or 'CYCLES'): (H, W, 4) float32, top row first."""
    configure(scene, engine, samples)
    return pixels.render_pixels(scene)


def principled_input_names():
    """The inputs this Blender's Principled BSDF has (Diffuse Roughness is from 4.3 on)."""
    probe = bpy.data.node_groups.new("Principled probe", "ShaderNodeTree")
    names = {s.name for s in probe.nodes.new("ShaderNodeBsdfPrincipled").inputs}
    bpy.data.node_groups.remove(probe)
    return names


def shader_material(name, shader, color):
    """A furnace material of one shader node of ``color``: a white Diffuse BSDF reads what
    the world lighting delivers; a black Emission draws the labels."""
    material = compat.new_material(name)
    material[identity.FURNACE] = True
    tree = material.node_tree
    tree.nodes.clear()
    node = tree.nodes.new(shader)
    node.inputs["Color"].default_value = (*color, 1.0)
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    output.location = (300, 0)
    tree.links.new(node.outputs[0], output.inputs["Surface"])
    return material


def white_lambert(_column=None):
    """A white Diffuse BSDF sphere's material: it reads what EEVEE's world lighting delivers
    (the floor the comparisons divide out). Takes the grid's column value, as ``build_scene``'s
    material builders do."""
    return shader_material("White Lambert", "ShaderNodeBsdfDiffuse", (1.0, 1.0, 1.0))


LAMBERT_ROW = ("Lambert", white_lambert)  # a grid row of white Lambertian spheres


_DATA_COLLECTIONS = {"MESH": "meshes", "CAMERA": "cameras", "LIGHT": "lights", "FONT": "curves"}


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
    if world is not None and world.users == 0 and world.get(identity.FURNACE):
        bpy.data.worlds.remove(world)
    for material in materials:
        if material.users == 0 and material.get(identity.FURNACE):
            bpy.data.materials.remove(material)
