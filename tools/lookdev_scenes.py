"""Three lookdev scenes of the kinds artists build, made the way they are made and not around
the comparison, each converted and compared on the ladder of EEVEE set-ups:

    ./dev measure scenes [--scene product|interior|exterior|all] [--out DIR] [--cycles-samples N]

- product: a product shot. A thermos, imported through Blender's glTF importer (so its
  materials are the importer's graphs: base colour and ORM textures, a normal map), a glazed
  mug whose unglazed foot is a second shader mixed in, on a wooden coaster, on a paper
  backdrop that curves up behind them; a key and a rim area lamp with shadows, studio.exr as
  the fill.
- interior: a room lit through an open window by a Sky Texture and its sun: oak planks,
  plaster walls (bump), a fabric sofa (sheen), a varnished walnut table (coat), a brass floor
  lamp, a striped rug, a painted window frame.
- exterior: a Sky Texture's sun beside the camera, a paved ground, sandstone blocks with moss
  mixed in by a noise mask, a bench of wooden slats on black painted legs, a bronze bust with
  patina mixed in, a red coated bollard, all casting shadows.

On Blender 4.2 the process ends in a segmentation fault once the product shot is built (its
glTF exporter crashes at exit: 4.2.23, a cube exported alone does the same; 4.5 on exit
cleanly), after everything it writes is written.

Textures are drawn here with numpy (value noise, planks, pavers, weave) and packed into the
file, as an artist's baked textures would be.
"""

import argparse
import json
import os
import tempfile

import bpy
import numpy as np
from mathutils import Vector

import common

TEXTURE_SIZE = 256
SCENES = ("product", "interior", "exterior")


# --- textures ----------------------------------------------------------------------------

def value_noise(rng, size, cells):
    """Tiling value noise in [0, 1]: a cells x cells random grid, smoothstep-interpolated."""
    grid = rng.random((cells, cells))
    t = np.arange(size) * cells / size
    i0 = np.floor(t).astype(int)
    f = t - i0
    f = f * f * (3.0 - 2.0 * f)
    i1 = (i0 + 1) % cells
    rows = grid[i0] * (1.0 - f)[:, None] + grid[i1] * f[:, None]
    return rows[:, i0] * (1.0 - f)[None, :] + rows[:, i1] * f[None, :]


def fbm(rng, size, cells=4, octaves=4):
    total = sum(value_noise(rng, size, cells * 2 ** k) / 2 ** k for k in range(octaves))
    return total / sum(1.0 / 2 ** k for k in range(octaves))


def planks(rng, size, count, base, spread):
    """Wooden planks along the texture's x: per plank a tint around ``base``, grain lines in it.
    Returns (colour H x W x 3, grain H x W in [0, 1])."""
    y = np.arange(size)[:, None] * count / size
    plank = np.floor(y).astype(int) % count
    tint = 1.0 + spread * (rng.random(count) - 0.5)
    stretched = value_noise(rng, size, 32)[:, ::8].repeat(8, axis=1)  # noise long along x
    grain = 0.5 + 0.5 * np.sin(40.0 * y + 6.0 * stretched)
    seam = np.minimum(y - np.floor(y), np.ceil(y) - y) < 0.02
    colour = np.asarray(base)[None, None, :] * (tint[plank] * (0.85 + 0.15 * grain))[..., None]
    colour[np.broadcast_to(seam, colour.shape[:2])] *= 0.5
    return colour, np.broadcast_to(grain, (size, size))


def image(name, pixels, colour=True):
    """A packed 8-bit image from an H x W x 3 (or H x W) array in [0, 1]."""
    pixels = np.asarray(pixels, dtype=np.float32)
    if pixels.ndim == 2:
        pixels = np.repeat(pixels[..., None], 3, axis=-1)
    height, width = pixels.shape[:2]
    rgba = np.concatenate([np.clip(pixels, 0.0, 1.0), np.ones((height, width, 1), np.float32)], axis=-1)
    picture = bpy.data.images.new(name, width, height)
    picture.pixels.foreach_set(rgba.ravel())
    picture.pack()
    if not colour:
        picture.colorspace_settings.name = "Non-Color"
    return picture


def normal_map(height, strength):
    """A tangent-space normal map (in [0, 1]) from a height field."""
    dy, dx = np.gradient(height)
    normal = np.stack([-strength * dx, -strength * dy, np.ones_like(height)], axis=-1)
    return 0.5 + 0.5 * normal / np.linalg.norm(normal, axis=-1, keepdims=True)


# --- materials ---------------------------------------------------------------------------

def set_inputs(shader, inputs):
    """Input values by name ("Base Color": (r, g, b), "Roughness": 0.5)."""
    for name, value in inputs.items():
        socket = shader.inputs[name]
        socket.default_value = (*value, 1.0) if socket.type == "RGBA" else value


def principled(name, **inputs):
    """A material with the default Principled BSDF, ``inputs`` set on it."""
    material = common.addon_module("nodes.compat").new_material(name)
    shader = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    set_inputs(shader, inputs)
    return material, shader


def texture(material, picture):
    node = material.node_tree.nodes.new("ShaderNodeTexImage")
    node.image = picture
    return node


def textured(material, shader, socket, picture):
    """``picture`` (an image) into ``socket`` of ``shader``, by the mesh's UVs."""
    node = texture(material, picture)
    material.node_tree.links.new(node.outputs["Color"], shader.inputs[socket])
    return node


def bumped(material, shader, height_output, strength, distance=0.02):
    tree = material.node_tree
    bump = tree.nodes.new("ShaderNodeBump")
    bump.inputs["Strength"].default_value = strength
    bump.inputs["Distance"].default_value = distance
    tree.links.new(height_output, bump.inputs["Height"])
    tree.links.new(bump.outputs["Normal"], shader.inputs["Normal"])


def noise_texture(material, scale, detail=6.0):
    node = material.node_tree.nodes.new("ShaderNodeTexNoise")
    node.inputs["Scale"].default_value = scale
    node.inputs["Detail"].default_value = detail
    return node


def layered(material, top_shader, second_name, mask_output, **inputs):
    """A second Principled BSDF mixed over ``top_shader`` by ``mask_output`` (1: the second),
    into the material output: a material of two layers, as artists build wear and patina."""
    tree = material.node_tree
    second = tree.nodes.new("ShaderNodeBsdfPrincipled")
    second.label = second_name
    set_inputs(second, inputs)
    mix = tree.nodes.new("ShaderNodeMixShader")
    output = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    tree.links.new(mask_output, mix.inputs["Fac"])
    tree.links.new(top_shader.outputs["BSDF"], mix.inputs[1])
    tree.links.new(second.outputs["BSDF"], mix.inputs[2])
    tree.links.new(mix.outputs["Shader"], output.inputs["Surface"])
    return second


def mask_from_noise(material, scale, low, high):
    """A mask 0 -> 1 as a noise texture's Fac rises from ``low`` to ``high``."""
    tree = material.node_tree
    noise = noise_texture(material, scale)
    ramp = tree.nodes.new("ShaderNodeMapRange")
    ramp.inputs["From Min"].default_value, ramp.inputs["From Max"].default_value = low, high
    tree.links.new(noise.outputs["Fac"], ramp.inputs["Value"])
    return ramp.outputs["Result"]


def arrange(tree):
    """Nodes in columns by their distance from the output, right to left, as one lays them out by
    hand (nodes built here all start at the origin)."""
    depth = {node.name: 0 for node in tree.nodes}
    for _ in tree.nodes:  # longest path to the output: relax the links as often as there are nodes
        for link in tree.links:
            depth[link.from_node.name] = max(depth[link.from_node.name], depth[link.to_node.name] + 1)
    filled = {}
    for node in tree.nodes:
        column = depth[node.name]
        node.location = (-320.0 * column, -260.0 * filled.get(column, 0))
        filled[column] = filled.get(column, 0) + 1


# --- objects -----------------------------------------------------------------------------

def mesh_object(name, material, add, smooth=True, bevel=0.0, subdivide=0, **kwargs):
    add(**kwargs)
    obj = bpy.context.active_object
    obj.name = name
    if bevel:
        modifier = obj.modifiers.new("Bevel", "BEVEL")
        modifier.width, modifier.segments = bevel, 3
        modifier.limit_method = "ANGLE"
    if subdivide:
        obj.modifiers.new("Subdivision", "SUBSURF").levels = subdivide
        obj.modifiers["Subdivision"].render_levels = subdivide
    if smooth:
        bpy.ops.object.shade_smooth()
    obj.data.materials.append(material)
    return obj


def box(name, material, size, location, bevel=0.0):
    obj = mesh_object(name, material, bpy.ops.mesh.primitive_cube_add, smooth=bevel > 0.0, bevel=bevel,
                      size=1.0, location=location)
    obj.scale = size
    bpy.ops.object.transform_apply(scale=True)
    return obj


def area_lamp(name, location, target, energy, size):
    bpy.ops.object.light_add(type="AREA", location=location)
    lamp = bpy.context.active_object
    lamp.name = name
    lamp.data.energy, lamp.data.size = energy, size
    aim(lamp, target)
    return lamp


def aim(obj, target):
    obj.rotation_euler = (Vector(target) - obj.location).to_track_quat("-Z", "Y").to_euler()


def camera(scene, location, target, lens):
    bpy.ops.object.camera_add(location=location)
    scene.camera = bpy.context.active_object
    scene.camera.data.lens = lens
    aim(scene.camera, target)


def new_scene(name):
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.name = name
    scene.render.resolution_x, scene.render.resolution_y = 480, 270
    return scene


# --- the product shot --------------------------------------------------------------------

def thermos_asset(rng, path):
    """A thermos (body and cap) with glTF-style textured materials, exported to ``path`` (.glb)
    and removed from the scene: what an asset from a library or another package arrives as."""
    speckle = fbm(rng, TEXTURE_SIZE, cells=64, octaves=2)
    body, body_shader = principled("Powder-coated teal", **{"Metallic": 0.0})
    textured(body, body_shader, "Base Color",
             image("thermos_colour", np.array([0.04, 0.3, 0.33]) * (0.9 + 0.2 * speckle[..., None])))
    roughness = image("thermos_roughness", 0.45 + 0.15 * speckle, colour=False)
    textured(body, body_shader, "Roughness", roughness)
    normal = body.node_tree.nodes.new("ShaderNodeNormalMap")
    textured(body, normal, "Color", image("thermos_normal", normal_map(speckle, 1.0), colour=False))
    body.node_tree.links.new(normal.outputs["Normal"], body_shader.inputs["Normal"])
    brushed = np.broadcast_to(value_noise(rng, TEXTURE_SIZE, 64)[:, :1], (TEXTURE_SIZE, TEXTURE_SIZE))
    cap, cap_shader = principled("Brushed steel", **{"Base Color": (0.62, 0.62, 0.64), "Metallic": 1.0})
    textured(cap, cap_shader, "Roughness", image("cap_roughness", 0.25 + 0.15 * brushed, colour=False))
    parts = [mesh_object("Thermos", body, bpy.ops.mesh.primitive_cylinder_add, bevel=0.03, vertices=64,
                         radius=0.35, depth=1.5, location=(0.0, 0.0, 0.75)),
             mesh_object("Thermos cap", cap, bpy.ops.mesh.primitive_cylinder_add, bevel=0.03, vertices=64,
                         radius=0.33, depth=0.3, location=(0.0, 0.0, 1.65))]
    bpy.ops.object.select_all(action="DESELECT")
    for part in parts:
        part.select_set(True)
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", use_selection=True)
    for part in parts:
        bpy.data.objects.remove(part)
    for material in (body, cap):
        bpy.data.materials.remove(material)


def product(rng, folder):
    scene = new_scene("Product shot")
    path = os.path.join(folder, "thermos.glb")
    thermos_asset(rng, path)
    bpy.ops.import_scene.gltf(filepath=path)
    for obj in bpy.context.selected_objects:
        obj.location.x -= 0.5
    glaze, glaze_shader = principled("Glazed mug", **{"Base Color": (0.85, 0.82, 0.74), "Roughness": 0.35,
                                                      "Coat Weight": 1.0, "Coat Roughness": 0.05})
    tree = glaze.node_tree
    coordinates = tree.nodes.new("ShaderNodeTexCoord")
    height = tree.nodes.new("ShaderNodeSeparateXYZ")
    foot = tree.nodes.new("ShaderNodeMapRange")
    foot.inputs["From Min"].default_value, foot.inputs["From Max"].default_value = -0.18, -0.2  # the lowest quarter
    tree.links.new(coordinates.outputs["Object"], height.inputs["Vector"])
    tree.links.new(height.outputs["Z"], foot.inputs["Value"])
    layered(glaze, glaze_shader, "Unglazed clay", foot.outputs["Result"],
            **{"Base Color": (0.45, 0.28, 0.18), "Roughness": 0.9})
    mesh_object("Mug", glaze, bpy.ops.mesh.primitive_cylinder_add, bevel=0.02, vertices=64,
                radius=0.3, depth=0.7, location=(0.55, -0.25, 0.37))
    colour, grain = planks(rng, TEXTURE_SIZE, 1, (0.45, 0.27, 0.14), 0.0)
    wood, wood_shader = principled("Oiled oak")
    textured(wood, wood_shader, "Base Color", image("oak_colour", colour))
    textured(wood, wood_shader, "Roughness", image("oak_roughness", 0.5 + 0.2 * grain, colour=False))
    mesh_object("Coaster", wood, bpy.ops.mesh.primitive_cylinder_add, bevel=0.005, vertices=64,
                radius=0.42, depth=0.02, location=(0.55, -0.25, 0.01))
    paper, paper_shader = principled("Backdrop paper", **{"Base Color": (0.72, 0.72, 0.7), "Roughness": 0.85})
    backdrop(paper)
    area_lamp("Key", (-3.0, -3.5, 3.5), (0.0, 0.0, 0.7), 250.0, 2.0)
    area_lamp("Rim", (2.5, 3.0, 2.5), (0.0, 0.0, 0.9), 150.0, 1.0)
    world = common.studio_world("studio")
    next(n for n in world.node_tree.nodes if n.bl_idname == "ShaderNodeBackground").inputs["Strength"].default_value = 0.3
    scene.world = world
    camera(scene, (0.4, -6.5, 2.3), (0.0, 0.0, 0.8), 50.0)
    return scene


def backdrop(material):
    """A sweep: a floor that curves up into a wall behind, 20 m wide."""
    profile = [(y, 0.0) for y in np.linspace(-6.0, 1.0, 8)]
    radius = 2.0
    profile += [(1.0 + radius * np.sin(a), radius - radius * np.cos(a)) for a in np.linspace(0.1, np.pi / 2, 10)]
    profile += [(1.0 + radius, z) for z in np.linspace(2.5, 5.0, 3)]
    vertices = [(x, y, z) for x in (-10.0, 10.0) for y, z in profile]
    n = len(profile)
    faces = [(i, i + 1, n + i + 1, n + i) for i in range(n - 1)]
    mesh = bpy.data.meshes.new("Backdrop")
    mesh.from_pydata(vertices, [], faces)
    mesh.shade_smooth()
    mesh.materials.append(material)
    obj = bpy.data.objects.new("Backdrop", mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


# --- the interior -------------------------------------------------------------------------

ROOM = (5.0, 4.0, 2.8)  # inner width (x), depth (y), height (z)
WALL = 0.15
WINDOW = (1.6, 1.4, 0.8)  # in the wall at +x: width (along y), height, sill height
SUN_THROUGH_WINDOW_DEG = 60.0  # the Sky Texture's sun rotation putting it outside the window, 30 deg up


def joined(name, parts):
    """``parts`` (objects) joined into one object called ``name``."""
    bpy.ops.object.select_all(action="DESELECT")
    for part in parts:
        part.select_set(True)
    bpy.context.view_layer.objects.active = parts[0]
    bpy.ops.object.join()
    parts[0].name = name
    return parts[0]


def room(plaster, ceiling_paint, frame_paint=None, size=ROOM, window=WINDOW):
    """Walls ``size`` inside (width, depth, height) with a window (width, height, sill) in the one
    at +x, a ceiling, a window frame where ``frame_paint`` is given; the floor apart."""
    width, depth, height = size
    window_width, window_height, sill = window
    x, y = width / 2 + WALL / 2, depth / 2 + WALL / 2
    pieces = [box("Wall", plaster, (width + 2 * WALL, WALL, height), (0.0, y, height / 2)),
              box("Wall", plaster, (width + 2 * WALL, WALL, height), (0.0, -y, height / 2)),
              box("Wall", plaster, (WALL, depth, height), (-x, 0.0, height / 2))]
    side = (depth - window_width) / 2
    top = height - sill - window_height
    pieces += [box("Wall", plaster, (WALL, side, height), (x, sign * (window_width + side) / 2, height / 2))
               for sign in (-1, 1)]
    pieces += [box("Wall", plaster, (WALL, window_width, sill), (x, 0.0, sill / 2)),
               box("Wall", plaster, (WALL, window_width, top), (x, 0.0, height - top / 2))]
    walls = joined("Walls", pieces)
    box("Ceiling", ceiling_paint, (width, depth, WALL), (0.0, 0.0, height + WALL / 2))
    if frame_paint is None:
        return walls
    bar = 0.06
    frame = [box("Frame", frame_paint, (WALL + 0.02, bar, window_height), (x, sign * (window_width - bar) / 2,
                                                                          sill + window_height / 2))
             for sign in (-1, 1)]
    frame += [box("Frame", frame_paint, (WALL + 0.02, window_width, bar), (x, 0.0, z))
              for z in (sill + bar / 2, sill + window_height - bar / 2, sill + window_height / 2)]
    joined("Window frame", frame)
    return walls


def interior(rng, folder):
    scene = new_scene("Interior")
    plaster, plaster_shader = principled("Plaster", **{"Base Color": (0.78, 0.75, 0.7), "Roughness": 0.9})
    bumped(plaster, plaster_shader, noise_texture(plaster, 30.0).outputs["Fac"], 0.15)
    ceiling, _ = principled("Ceiling paint", **{"Base Color": (0.85, 0.85, 0.84), "Roughness": 0.9})
    frame, _ = principled("Window paint", **{"Base Color": (0.9, 0.9, 0.88), "Roughness": 0.4})
    room(plaster, ceiling, frame)
    oak_colour, oak_grain = planks(rng, TEXTURE_SIZE, 8, (0.5, 0.33, 0.18), 0.3)
    oak, oak_shader = principled("Oak planks")
    textured(oak, oak_shader, "Base Color", image("oak_planks", oak_colour))
    textured(oak, oak_shader, "Roughness", image("oak_planks_roughness", 0.35 + 0.25 * oak_grain, colour=False))
    floor = box("Floor", oak, (ROOM[0], ROOM[1], 0.05), (0.0, 0.0, -0.025))
    floor.data.uv_layers.active.data.foreach_set(
        "uv", np.array([c for l in floor.data.loops for c in floor.data.vertices[l.vertex_index].co.xy]) / 2.5)
    weave = 0.5 + 0.5 * np.sin(np.arange(TEXTURE_SIZE) * np.pi / 2)[:, None] * np.sin(
        np.arange(TEXTURE_SIZE) * np.pi / 2)[None, :]
    fabric, fabric_shader = principled("Sofa fabric", **{"Roughness": 0.85, "Sheen Weight": 0.8,
                                                         "Sheen Tint": (0.75, 0.8, 0.95), "Sheen Roughness": 0.4})
    textured(fabric, fabric_shader, "Base Color",
             image("weave", np.array([0.16, 0.2, 0.33]) * (0.85 + 0.3 * weave[..., None])))
    joined("Sofa", [box("Sofa", fabric, (0.9, 2.0, 0.45), (-2.0, 0.3, 0.225), bevel=0.04),
                    box("Sofa", fabric, (0.22, 2.0, 0.5), (-2.38, 0.3, 0.7), bevel=0.04)]
           + [box("Sofa", fabric, (0.9, 0.2, 0.25), (-2.0, 0.3 + sign * 1.1, 0.57), bevel=0.04) for sign in (-1, 1)])
    walnut_colour, _ = planks(rng, TEXTURE_SIZE, 4, (0.25, 0.13, 0.07), 0.2)
    walnut, walnut_shader = principled("Varnished walnut", **{"Roughness": 0.5, "Coat Weight": 0.7,
                                                              "Coat Roughness": 0.1})
    textured(walnut, walnut_shader, "Base Color", image("walnut", walnut_colour))
    joined("Table", [box("Table", walnut, (1.2, 0.7, 0.05), (0.3, 0.2, 0.72), bevel=0.01)]
           + [box("Table", walnut, (0.05, 0.05, 0.7), (0.3 + sx * 0.52, 0.2 + sy * 0.28, 0.35))
              for sx in (-1, 1) for sy in (-1, 1)])
    brass, _ = principled("Brass", **{"Base Color": (0.95, 0.76, 0.45), "Metallic": 1.0, "Roughness": 0.25})
    joined("Floor lamp", [
        mesh_object("Floor lamp", brass, bpy.ops.mesh.primitive_cylinder_add, vertices=48, radius=0.18,
                    depth=0.03, location=(-1.6, 1.55, 0.015)),
        mesh_object("Floor lamp", brass, bpy.ops.mesh.primitive_cylinder_add, vertices=16, radius=0.015,
                    depth=1.5, location=(-1.6, 1.55, 0.78)),
        mesh_object("Floor lamp", brass, bpy.ops.mesh.primitive_cone_add, vertices=48, radius1=0.25,
                    radius2=0.12, depth=0.3, location=(-1.6, 1.55, 1.6))])
    stripes = np.where((np.arange(TEXTURE_SIZE) // 32) % 2 == 0, 1.0, 0.0)[None, :, None]
    rug, rug_shader = principled("Striped rug", **{"Roughness": 1.0})
    textured(rug, rug_shader, "Base Color", image(
        "rug", np.broadcast_to(stripes * np.array([0.6, 0.5, 0.35]) + (1 - stripes) * np.array([0.15, 0.2, 0.18]),
                               (TEXTURE_SIZE, TEXTURE_SIZE, 3))))
    box("Rug", rug, (2.0, 1.4, 0.01), (0.2, 0.2, 0.005))
    scene.world = common.sky_world("Afternoon sky", 30.0, SUN_THROUGH_WINDOW_DEG, strength=0.3)
    camera(scene, (-2.2, -1.8, 1.5), (0.8, 1.2, 0.8), 20.0)
    return scene


# --- the exterior -------------------------------------------------------------------------

SUN_BESIDE_CAMERA_DEG = 150.0  # the sun behind the camera's right shoulder, 125 deg off its view


def pavers(rng, size, count):
    """Square pavers with grout: (colour H x W x 3, grout H x W: 1 in the joints)."""
    cell = size // count
    index = np.arange(size) // cell
    tint = 0.85 + 0.3 * rng.random((count, count))[index][:, index]
    along = np.arange(size) % cell
    joint = (along < 3) | (along >= cell - 3)
    grout = (joint[:, None] | joint[None, :]).astype(float)
    speckle = fbm(rng, size, cells=32, octaves=3)
    stone = np.array([0.36, 0.34, 0.31]) * (tint * (0.85 + 0.3 * speckle))[..., None]
    colour = stone * (1 - grout[..., None]) + np.array([0.12, 0.12, 0.11]) * grout[..., None]
    return colour, grout


def exterior(rng, folder):
    scene = new_scene("Exterior")
    paving_colour, grout = pavers(rng, TEXTURE_SIZE, 4)
    paving, paving_shader = principled("Pavers")
    tree = paving.node_tree
    tiling = tree.nodes.new("ShaderNodeMapping")
    tiling.inputs["Scale"].default_value = (20.0, 20.0, 1.0)
    tree.links.new(tree.nodes.new("ShaderNodeTexCoord").outputs["UV"], tiling.inputs["Vector"])
    for socket, picture in (("Base Color", image("pavers", paving_colour)),
                            ("Roughness", image("pavers_roughness", 0.75 + 0.2 * grout, colour=False))):
        tree.links.new(tiling.outputs["Vector"], textured(paving, paving_shader, socket, picture).inputs["Vector"])
    height = texture(paving, image("pavers_height", 1 - grout, colour=False))
    tree.links.new(tiling.outputs["Vector"], height.inputs["Vector"])
    bumped(paving, paving_shader, height.outputs["Color"], 0.5)
    mesh_object("Ground", paving, bpy.ops.mesh.primitive_plane_add, smooth=False, size=80.0)
    sandstone, stone_shader = principled("Mossy sandstone", **{"Roughness": 0.85})
    tree = sandstone.node_tree
    grain = noise_texture(sandstone, 8.0)
    tone = tree.nodes.new("ShaderNodeValToRGB")
    tone.color_ramp.elements[0].color = (0.55, 0.42, 0.3, 1.0)
    tone.color_ramp.elements[1].color = (0.75, 0.64, 0.48, 1.0)
    tree.links.new(grain.outputs["Fac"], tone.inputs["Fac"])
    tree.links.new(tone.outputs["Color"], stone_shader.inputs["Base Color"])
    bumped(sandstone, stone_shader, grain.outputs["Fac"], 0.3)
    layered(sandstone, stone_shader, "Moss", mask_from_noise(sandstone, 3.0, 0.55, 0.65),
            **{"Base Color": (0.12, 0.2, 0.05), "Roughness": 1.0, "Sheen Weight": 0.5})
    for size, location, turn in (((1.4, 0.7, 0.55), (-2.2, 0.6, 0.275), 0.3), ((0.9, 0.9, 1.0), (-1.0, 1.6, 0.5), -0.2),
                                 ((0.6, 0.6, 0.9), (1.9, 1.0, 0.45), 0.0)):
        block = box("Sandstone block", sandstone, size, location, bevel=0.03)
        block.rotation_euler.z = turn
    bronze, bronze_shader = principled("Bronze", **{"Base Color": (0.8, 0.5, 0.3), "Metallic": 1.0,
                                                    "Roughness": 0.3})
    layered(bronze, bronze_shader, "Patina", mask_from_noise(bronze, 4.0, 0.5, 0.6),
            **{"Base Color": (0.2, 0.45, 0.35), "Roughness": 0.7})
    bust = mesh_object("Bronze bust", bronze, bpy.ops.mesh.primitive_monkey_add, subdivide=2, size=1.2,
                       location=(1.9, 1.0, 1.4))
    bust.rotation_euler = (-0.3, 0.0, 0.4)
    oak_colour, oak_grain = planks(rng, TEXTURE_SIZE, 1, (0.42, 0.3, 0.2), 0.0)
    slats, slat_shader = principled("Bench slats")
    textured(slats, slat_shader, "Base Color", image("slat", oak_colour))
    textured(slats, slat_shader, "Roughness", image("slat_roughness", 0.55 + 0.2 * oak_grain, colour=False))
    iron, _ = principled("Black painted iron", **{"Base Color": (0.02, 0.02, 0.02), "Roughness": 0.35})
    bench = [box("Bench", slats, (1.8, 0.08, 0.04), (0.0, -0.5 + 0.1 * i, 0.45), bevel=0.01) for i in range(5)]
    bench += [box("Bench", iron, (0.05, 0.5, 0.45), (sign * 0.75, -0.3, 0.225)) for sign in (-1, 1)]
    joined("Bench", bench)
    paint, _ = principled("Red bollard paint", **{"Base Color": (0.6, 0.04, 0.03), "Roughness": 0.4,
                                                  "Coat Weight": 1.0, "Coat Roughness": 0.05})
    for x in (-3.2, 3.4):
        mesh_object("Bollard", paint, bpy.ops.mesh.primitive_cylinder_add, bevel=0.03, vertices=48,
                    radius=0.12, depth=0.9, location=(x, -1.2, 0.45))
    scene.world = common.sky_world("Clear day", 35.0, SUN_BESIDE_CAMERA_DEG, strength=0.05)
    camera(scene, (0.5, -8.0, 1.7), (0.0, 0.5, 0.6), 35.0)
    return scene


def build(name, folder):
    """The scene ``name`` of SCENES in a new file, its material graphs laid out; ``folder`` takes
    the files an import reads."""
    scene = {"product": product, "interior": interior, "exterior": exterior}[name](np.random.default_rng(7), folder)
    for material in bpy.data.materials:
        arrange(material.node_tree)
    return scene


def main():
    parser = argparse.ArgumentParser(prog="tools/lookdev_scenes.py")
    parser.add_argument("--scene", choices=SCENES + ("all",), default="all")
    parser.add_argument("--out", default="out/lookdev_scenes")
    parser.add_argument("--cycles-samples", type=int, default=128)
    parser.add_argument("--eevee-samples", type=int, default=16)
    parser.add_argument("--build-only", action="store_true", help="save each scene's .blend, compare nothing")
    args = parser.parse_args()
    for name in SCENES if args.scene == "all" else (args.scene,):
        out = os.path.join(args.out, name)
        os.makedirs(out, exist_ok=True)
        with tempfile.TemporaryDirectory() as folder:
            build(name, folder)
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(os.path.join(out, f"{name}.blend")))
        if args.build_only:
            continue
        bpy.ops.compensated_pbr.convert_materials(scope="ALL")
        bpy.ops.compensated_pbr.lookdev_compare(eevee_samples=args.eevee_samples, cycles_samples=args.cycles_samples,
                                                with_uncompensated=True, match_lighting=True, ladder=True,
                                                directory=out)
        report(name, out)


def report(name, out):
    """The scene's ladder and, per material, the matched render (with its bounce volume)
    against Cycles beside EEVEE's defaults ("as set") and the node without compensation."""
    with open(os.path.join(out, "lookdev.json")) as f:
        stats = json.load(f)["renders"]
    ladder, matched = stats["ladder"], stats["eevee"]
    print(f"{name}: Blender {bpy.app.version_string}, Cycles {ladder['cycles_samples']} samples "
          f"{ladder['cycles_seconds']:.1f} s, noise floor per block {100 * matched['overall']['block_noise']:.2f}%")
    for row in ladder["rungs"]:
        bake = "" if row["bake_seconds"] is None else f" (match and bake {row['bake_seconds']:.1f} s)"
        print(f"  {row['setup']:42s}{row['seconds']:7.1f} s{bake:28s}{100 * row['block_mean']:6.1f}% "
              f"({100 * row['block_signed']:+.1f}%)")
    print(f"  bounce volume: {ladder['bounce_volume'] or ladder['note']}")
    as_set = ladder["rungs"][0]["materials"]
    plain = stats["eevee_uncompensated"]["materials"]
    print(f"  {'material':22s}{'matched':>9s}{'signed':>8s}{'noise':>7s}{'as set':>8s}{'uncomp.':>9s}  light paths")
    rows = [("whole image", matched["overall"], ladder["rungs"][0]["block_mean"],
             stats["eevee_uncompensated"]["overall"]["block_mean"])]
    rows += [(material, value, as_set[material], plain[material]["block_mean"])
             for material, value in sorted(matched["materials"].items())]
    for label, value, default, uncompensated in rows:
        print(f"  {label:22s}{100 * value['block_mean']:8.1f}%{100 * value['block_signed']:+7.1f}%"
              f"{100 * value['block_noise']:6.2f}%{100 * default:7.1f}%{100 * uncompensated:8.1f}%  "
              f"{value.get('paths_words', '')}")


if __name__ == "__main__":
    main()
