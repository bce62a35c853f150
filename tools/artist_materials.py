"""Materials as artists make them, each with what an exporter or another tool reads of it: plain
values, a coated metal, sheen, glass, emission, an image into Base Color, a packed map through
Separate Color into Roughness and Metallic (glTF's channels), a normal map, a Principled beside a
Diffuse in a Mix Shader, one inside a node group, a keyframed one. The export tests and the file
converted by a release (``converted_fixture.py``) are built from them."""

import bpy
import numpy as np

GOLD = (1.0, 0.766, 0.336, 1.0)


def _material(name):
    material = bpy.data.materials.new(name)
    if material.node_tree is None:
        material.use_nodes = True
    return material, material.node_tree, material.node_tree.nodes["Principled BSDF"]


def _image(name, colour, non_color=False):
    """An 8 x 8 image of ``colour`` with a darker half, packed into the file (so an exporter
    writes it and the file carries it)."""
    image = bpy.data.images.new(name, 8, 8, alpha=False)
    pixels = np.tile(np.array([*colour, 1.0], dtype=np.float32), (8, 8, 1))
    pixels[:4] *= np.array([0.5, 0.5, 0.5, 1.0], dtype=np.float32)
    image.pixels.foreach_set(pixels.ravel())
    if non_color:
        image.colorspace_settings.name = "Non-Color"
    image.pack()
    return image


def _set(principled, values):
    for name, value in values.items():
        principled.inputs[name].default_value = value


def plain():
    material, _, principled = _material("Plain")
    _set(principled, {"Base Color": (0.8, 0.2, 0.1, 1.0), "Roughness": 0.35})
    return material


def coated_gold():
    material, _, principled = _material("Coated gold")
    _set(principled, {"Base Color": GOLD, "Metallic": 1.0, "Roughness": 0.35, "Coat Weight": 0.5})
    return material


def sheen():
    material, _, principled = _material("Velvet")
    _set(principled, {"Base Color": (0.1, 0.02, 0.05, 1.0), "Roughness": 0.6, "Sheen Weight": 1.0,
                      "Sheen Tint": (0.9, 0.5, 0.7, 1.0), "Sheen Roughness": 0.4})
    return material


def glass():
    material, _, principled = _material("Glass")
    _set(principled, {"Base Color": (0.9, 0.95, 1.0, 1.0), "Roughness": 0.1, "IOR": 1.45,
                      "Transmission Weight": 1.0})
    return material


def emissive():
    material, _, principled = _material("Emissive")
    _set(principled, {"Base Color": (0.2, 0.2, 0.2, 1.0), "Emission Color": (1.0, 0.5, 0.2, 1.0),
                      "Emission Strength": 3.0})
    return material


def textured():
    material, tree, principled = _material("Textured")
    texture = tree.nodes.new("ShaderNodeTexImage")
    texture.image = _image("Paint", (0.7, 0.3, 0.1))
    texture.location = (-400, 200)
    tree.links.new(texture.outputs["Color"], principled.inputs["Base Color"])
    _set(principled, {"Roughness": 0.5})
    return material


def packed_map():
    material, tree, principled = _material("Packed map")
    texture = tree.nodes.new("ShaderNodeTexImage")
    texture.image = _image("Occlusion roughness metallic", (1.0, 0.6, 0.8), non_color=True)
    texture.location = (-600, 0)
    separate = tree.nodes.new("ShaderNodeSeparateColor")
    separate.location = (-300, 0)
    tree.links.new(texture.outputs["Color"], separate.inputs["Color"])
    tree.links.new(separate.outputs["Green"], principled.inputs["Roughness"])
    tree.links.new(separate.outputs["Blue"], principled.inputs["Metallic"])
    _set(principled, {"Base Color": (0.9, 0.6, 0.3, 1.0)})
    return material


def normal_mapped():
    material, tree, principled = _material("Normal mapped")
    texture = tree.nodes.new("ShaderNodeTexImage")
    texture.image = _image("Normals", (0.5, 0.6, 1.0), non_color=True)
    texture.location = (-600, -300)
    normal_map = tree.nodes.new("ShaderNodeNormalMap")
    normal_map.location = (-300, -300)
    tree.links.new(texture.outputs["Color"], normal_map.inputs["Color"])
    tree.links.new(normal_map.outputs["Normal"], principled.inputs["Normal"])
    _set(principled, {"Base Color": (0.3, 0.4, 0.8, 1.0), "Roughness": 0.4})
    return material


def mixed():
    """A Principled beside a Diffuse BSDF in a Mix Shader, the Principled first in the tree's
    node order (USD's writer exports the first BSDF it finds there)."""
    material, tree, principled = _material("Mixed")
    _set(principled, {"Base Color": (0.2, 0.6, 0.3, 1.0), "Roughness": 0.3})
    diffuse = tree.nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (0.8, 0.8, 0.2, 1.0)
    diffuse.location = (0, -700)
    mix = tree.nodes.new("ShaderNodeMixShader")
    mix.inputs["Fac"].default_value = 0.3
    mix.location = (300, 0)
    output = tree.nodes["Material Output"]
    output.location = (550, 0)
    tree.links.new(principled.outputs[0], mix.inputs[1])
    tree.links.new(diffuse.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], output.inputs["Surface"])
    return material


def grouped():
    """A Principled inside a node group ("Painted steel": Roughness in, shader out)."""
    group = bpy.data.node_groups.new("Painted steel", "ShaderNodeTree")
    group.interface.new_socket("Roughness", in_out="INPUT", socket_type="NodeSocketFloat")
    group.interface.new_socket("Shader", in_out="OUTPUT", socket_type="NodeSocketShader")
    inputs, outputs = group.nodes.new("NodeGroupInput"), group.nodes.new("NodeGroupOutput")
    inside = group.nodes.new("ShaderNodeBsdfPrincipled")
    _set(inside, {"Base Color": (0.6, 0.62, 0.65, 1.0), "Metallic": 1.0})
    group.links.new(inputs.outputs["Roughness"], inside.inputs["Roughness"])
    group.links.new(inside.outputs[0], outputs.inputs["Shader"])
    inputs.location, outputs.location = (-400, 0), (400, 0)
    material, tree, principled = _material("Grouped")
    tree.nodes.remove(principled)
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group
    node.inputs["Roughness"].default_value = 0.45
    tree.links.new(node.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    return material


def keyframed():
    material, _, principled = _material("Keyframed")
    _set(principled, {"Base Color": (0.8, 0.8, 0.8, 1.0), "Metallic": 1.0})
    roughness = principled.inputs["Roughness"]
    for frame, value in ((1, 0.2), (10, 0.8)):
        roughness.default_value = value
        roughness.keyframe_insert("default_value", frame=frame)
    return material


def other_bsdfs():
    """No Principled: a Glossy BSDF (an image into its Color) mixed with a Glass BSDF, a Metallic
    BSDF added (4.3 on) and a node group holding a Sheen and a GGX Refraction BSDF added to them."""
    material, tree, principled = _material("Other BSDFs")
    tree.nodes.remove(principled)
    glossy = tree.nodes.new("ShaderNodeBsdfGlossy")
    texture = tree.nodes.new("ShaderNodeTexImage")
    texture.image = _image("Brushed", (0.7, 0.5, 0.3))
    tree.links.new(texture.outputs["Color"], glossy.inputs["Color"])
    glass = tree.nodes.new("ShaderNodeBsdfGlass")
    mix = tree.nodes.new("ShaderNodeMixShader")
    mix.inputs["Fac"].default_value = 0.4
    tree.links.new(glossy.outputs[0], mix.inputs[1])
    tree.links.new(glass.outputs[0], mix.inputs[2])
    shader = mix.outputs[0]
    if hasattr(bpy.types, "ShaderNodeBsdfMetallic"):
        metallic, add = tree.nodes.new("ShaderNodeBsdfMetallic"), tree.nodes.new("ShaderNodeAddShader")
        tree.links.new(shader, add.inputs[0])
        tree.links.new(metallic.outputs[0], add.inputs[1])
        shader = add.outputs[0]
    group = bpy.data.node_groups.new("Velvet", "ShaderNodeTree")
    group.interface.new_socket("Shader", in_out="OUTPUT", socket_type="NodeSocketShader")
    sheen, outputs = group.nodes.new("ShaderNodeBsdfSheen"), group.nodes.new("NodeGroupOutput")
    refraction, inside = group.nodes.new("ShaderNodeBsdfRefraction"), group.nodes.new("ShaderNodeAddShader")
    refraction.distribution = "GGX"  # Beckmann, its default, is left to EEVEE
    # a name of its own: 5.0's MaterialX writer numbers same-named nodes across the tree and its
    # groups in the order it meets them, which converting changes ("Add_Shader_BSDF_001")
    inside.name = "Sheen and refraction"
    group.links.new(sheen.outputs[0], inside.inputs[0])
    group.links.new(refraction.outputs[0], inside.inputs[1])
    group.links.new(inside.outputs[0], outputs.inputs["Shader"])
    node, add = tree.nodes.new("ShaderNodeGroup"), tree.nodes.new("ShaderNodeAddShader")
    node.node_tree = group
    tree.links.new(shader, add.inputs[0])
    tree.links.new(node.outputs[0], add.inputs[1])
    tree.links.new(add.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    return material


BUILDERS = (plain, coated_gold, sheen, glass, emissive, textured, packed_map, normal_mapped, mixed,
            grouped, keyframed, other_bsdfs)


def build_all():
    """Every material above, in this order, each on an object of its own in the current scene
    (exporters write only materials that objects use)."""
    materials = []
    for index, build in enumerate(BUILDERS):
        material = build()
        mesh = bpy.data.meshes.new(material.name)
        mesh.from_pydata([(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)], [], [(0, 1, 2, 3)])
        mesh.uv_layers.new()
        mesh.materials.append(material)
        obj = bpy.data.objects.new(material.name, mesh)
        obj.location = (3.0 * index, 0.0, 0.0)
        bpy.context.scene.collection.objects.link(obj)
        materials.append(material)
    return materials
