"""What the measuring scripts share: the installed add-on's modules, Blender's shipped worlds and
Sky Textures, and Cycles' furnace albedo of tilted quads. The scripts run inside Blender through
``./dev run`` or ``./dev measure`` / ``./dev fixtures``; ``tools/blender_run.py`` puts this folder
first on ``sys.path``, as Python does for a script, so they ``import common``."""

import importlib
import os

import bpy
import numpy as np

ADDON = "bl_ext.user_default.compensated_pbr"  # the module ./dev installs the extension as


def addon_module(name):
    """The installed add-on's module ``name`` ("scenes.furnace", "luts.shading")."""
    return importlib.import_module(f"{ADDON}.{name}")


# Sky Textures (multiple scattering, sun 20 deg up), named by where the sun is for the grid's
# camera, which looks along +Y: ahead of it (20 deg off its view), to its side, behind it
SKY_SUN_ROTATION = {"sky": 0.0, "sky-side": 90.0, "sky-behind": 180.0}


def sky_world(name, elevation_deg, rotation_deg, strength=1.0):
    """A world named ``name`` of a Sky Texture (multiple scattering where Blender has it, else
    Nishita), its sun at ``elevation_deg`` and ``rotation_deg``, at ``strength``."""
    world = addon_module("nodes.compat").new_world(name)
    tree = world.node_tree
    texture = tree.nodes.new("ShaderNodeTexSky")
    kinds = [i.identifier for i in texture.bl_rna.properties["sky_type"].enum_items]
    texture.sky_type = "MULTIPLE_SCATTERING" if "MULTIPLE_SCATTERING" in kinds else "NISHITA"
    texture.sun_elevation, texture.sun_rotation = np.radians(elevation_deg), np.radians(rotation_deg)
    background = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeBackground")
    background.inputs["Strength"].default_value = strength
    tree.links.new(texture.outputs["Color"], background.inputs["Color"])
    return world


def studio_world(name):
    """A world of one of Blender's studio-light HDRIs ("city", "forest", ...) or, for a name of
    ``SKY_SUN_ROTATION``, a Sky Texture with its sun 20 deg up there."""
    if name in SKY_SUN_ROTATION:
        return sky_world(f"{name} world", 20.0, SKY_SUN_ROTATION[name])
    world = addon_module("nodes.compat").new_world(f"{name} world")
    tree = world.node_tree
    texture = tree.nodes.new("ShaderNodeTexEnvironment")
    folder = bpy.utils.system_resource("DATAFILES", path="studiolights/world")
    texture.image = bpy.data.images.load(os.path.join(folder, f"{name}.exr"), check_existing=True)
    background = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeBackground")
    tree.links.new(texture.outputs["Color"], background.inputs["Color"])
    return world


def tilted_quad(NoV):
    """A quad seen by the grid's camera (looking along +Y) at N.V = ``NoV`` everywhere,
    stretched along its tilt so that it fills the cell's middle whatever the angle."""
    sin_t = np.sqrt(1.0 - NoV * NoV)
    half_width, half_height = 0.6, 0.6 / NoV
    up = np.array([0.0, sin_t, NoV]) * half_height
    across = np.array([half_width, 0.0, 0.0])
    mesh = bpy.data.meshes.new(f"Quad {NoV:.2f}")
    mesh.from_pydata([tuple(-across - up), tuple(across - up), tuple(across + up), tuple(-across + up)],
                     [], [(0, 1, 2, 3)])
    mesh.materials.append(None)
    return mesh


def quad_albedos(name, rows, roughness, spp, cell_px):
    """Cycles' furnace albedo of flat quads: a grid of ``rows`` (label "N.V x.xx ...",
    material_for(roughness)) by ``roughness``, each cell a quad at its row's N.V, read over the
    cell's middle. Returns (rows, roughness, RGB)."""
    furnace = addon_module("scenes.furnace")
    scene, grid = furnace.build_scene(name, rows, list(roughness), cell_px=cell_px)
    for obj in [obj for obj in scene.objects if obj.type == "MESH"]:
        obj.data = tilted_quad(float(obj.name.split(" ")[1]))
    pixels = furnace.render(scene, "CYCLES", spp)
    furnace.remove_scene(scene)
    middle = slice(cell_px // 4, cell_px - cell_px // 4)
    return np.array([[grid.cell(pixels, row, column)[middle, middle, :3].reshape(-1, 3).mean(axis=0)
                      for column in range(len(roughness))] for row in range(len(rows))])
