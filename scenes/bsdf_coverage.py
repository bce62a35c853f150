"""The BSDF coverage scene: one row of spheres per BSDF node look (Glossy, Metallic F82 and
Physical Conductor, Glass, Sheen, Refraction), each a material of that one node, for converting and comparing
EEVEE with Cycles as the Principled's coverage scene does (``coverage``)."""

from ..nodes import bsdfs, compat, identity
from . import furnace

ROUGHNESS = [0.2, 0.5, 0.8, 1.0]
GOLD, COPPER, GREY = (1.0, 0.766, 0.336, 1.0), (0.955, 0.638, 0.538, 1.0), (0.5, 0.5, 0.5, 1.0)
# n, k (550 / 650, 550, 450 nm) from published optical constants (refractiveindex.info)
CONDUCTORS = {"gold": ((0.18299, 0.42108, 1.3734), (3.4242, 2.3459, 1.7704)),
              "copper": ((0.27105, 0.67693, 1.3164), (3.6092, 2.6248, 2.2921)),
              "aluminium": ((1.3456, 0.96521, 0.61722), (7.4746, 6.3995, 5.3031))}
# label: (node type, inputs, settings), the Roughness set per column
ROWS = {
    "Glossy grey": ("ShaderNodeBsdfGlossy", {"Color": GREY}, {}),
    "Glossy gold": ("ShaderNodeBsdfGlossy", {"Color": GOLD}, {}),
    "Glossy copper": ("ShaderNodeBsdfGlossy", {"Color": COPPER}, {}),
    "Glossy anisotropic": ("ShaderNodeBsdfGlossy", {"Color": (0.9, 0.9, 0.9, 1.0), "Anisotropy": 0.8}, {}),
    "Metallic F82 gold": ("ShaderNodeBsdfMetallic", {"Base Color": GOLD, "Edge Tint": (0.9, 0.5, 0.2, 1.0)},
                          {"fresnel_type": "F82"}),
    "Metallic F82 copper": ("ShaderNodeBsdfMetallic", {"Base Color": COPPER}, {"fresnel_type": "F82"}),
    **{f"Conductor {name}": ("ShaderNodeBsdfMetallic", {"IOR": (*n, ), "Extinction": (*k, )},
                             {"fresnel_type": "PHYSICAL_CONDUCTOR"}) for name, (n, k) in CONDUCTORS.items()},
    "Glass tinted": ("ShaderNodeBsdfGlass", {"Color": (0.8, 0.3, 0.1, 1.0), "IOR": 1.5}, {}),
    "Glass white": ("ShaderNodeBsdfGlass", {"Color": (1.0, 1.0, 1.0, 1.0), "IOR": 1.5}, {}),
    "Glass white, IOR 2.42": ("ShaderNodeBsdfGlass", {"Color": (1.0, 1.0, 1.0, 1.0), "IOR": 2.42}, {}),  # diamond
    "Sheen": ("ShaderNodeBsdfSheen", {"Color": (0.9, 0.8, 0.7, 1.0)}, {}),
    # Cycles' refraction-only GGX and Beckmann, the node's default (it has no Multiscatter GGX)
    "Refraction white": ("ShaderNodeBsdfRefraction", {"Color": (1.0, 1.0, 1.0, 1.0), "IOR": 1.5},
                         {"distribution": "GGX"}),
    "Refraction tinted": ("ShaderNodeBsdfRefraction", {"Color": (0.8, 0.3, 0.1, 1.0), "IOR": 1.5},
                          {"distribution": "GGX"}),
    "Refraction white, IOR 2.42": ("ShaderNodeBsdfRefraction", {"Color": (1.0, 1.0, 1.0, 1.0), "IOR": 2.42},
                                   {"distribution": "GGX"}),
    "Refraction Beckmann": ("ShaderNodeBsdfRefraction", {"Color": (1.0, 1.0, 1.0, 1.0), "IOR": 1.5},
                            {"distribution": "BECKMANN"}),
    # metals under a 500 nm film (film IOR 1.33), which Cycles renders from 5.0
    "Metallic F82 filmed": ("ShaderNodeBsdfMetallic", {"Base Color": COPPER, "Thin Film Thickness": 500.0},
                            {"fresnel_type": "F82"}),
    "Conductor gold filmed": ("ShaderNodeBsdfMetallic", {"IOR": CONDUCTORS["gold"][0], "Extinction": CONDUCTORS["gold"][1],
                                                        "Thin Film Thickness": 500.0},
                              {"fresnel_type": "PHYSICAL_CONDUCTOR"}),
}
FILMED = {"Metallic F82 filmed", "Conductor gold filmed"}
TRANSMISSIVE = {"ShaderNodeBsdfGlass", "ShaderNodeBsdfRefraction"}


def available():
    """The ROWS this Blender has the nodes of (the Metallic BSDF is from 4.3 on) and renders as
    their own (a film over a metal from 5.0 on)."""
    return {label: spec for label, spec in ROWS.items()
            if (spec[0] != "ShaderNodeBsdfMetallic" or compat.HAS_METALLIC_BSDF)
            and (label not in FILMED or compat.CYCLES_FILMS_METALS)}


def material(name, bl_idname, inputs, settings, roughness):
    """A furnace material: one node of ``bl_idname`` (Multiscatter GGX where it has it) with
    ``inputs``, ``settings`` and ``roughness``, into the Material Output."""
    material = compat.new_material(name)
    material[identity.FURNACE] = True
    tree = material.node_tree
    tree.nodes.clear()
    node = tree.nodes.new(bl_idname)
    if "MULTI_GGX" in bsdfs.distributions(node):
        node.distribution = "MULTI_GGX"
    for key, value in settings.items():
        setattr(node, key, value)
    for key, value in inputs.items():
        node.inputs[key].default_value = value
    node.inputs["Roughness"].default_value = roughness
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    output.location = (300, 0)
    tree.links.new(node.outputs[0], output.inputs["Surface"])
    return material


def build_scene(rows, roughness=ROUGHNESS, cell_px=64):
    """A furnace scene of ``rows`` (label: (node type, inputs, settings)) x ``roughness`` and a
    last row of white Lambertian spheres (EEVEE's world-lighting floor): (scene, Grid)."""
    grid_rows = [(label, (lambda l, t, i, s: lambda r: material(f"{l} {r:.1f}", t, i, s, r))(label, *spec))
                 for label, spec in rows.items()]
    grid_rows.append(furnace.LAMBERT_ROW)
    return furnace.build_scene("BSDF coverage", grid_rows, roughness, cell_px=cell_px)


def transmissive_rows(rows):
    """The indices of ``rows`` whose spheres Cycles must render as solids (``measure.solid_cycles``)."""
    return [index for index, spec in enumerate(rows.values()) if spec[0] in TRANSMISSIVE]
