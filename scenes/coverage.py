"""The feature coverage scene: one row of spheres per Principled feature (sheen fabric,
subsurface skin, glass, anisotropic metal, thin-film dielectric, rough diffuse, edge-tinted
gold, emissive), each a plain Principled BSDF, for converting and comparing EEVEE with Cycles."""

from . import furnace

ROUGHNESS = [0.2, 0.5, 0.9]
# name: (Principled inputs, Principled settings)
FEATURES = {
    "Sheen fabric": ({"Base Color": (0.2, 0.05, 0.1, 1.0), "Sheen Weight": 1.0,
                      "Sheen Tint": (1.0, 0.9, 0.8, 1.0), "Sheen Roughness": 0.3}, {}),
    "Subsurface skin": ({"Base Color": (0.8, 0.5, 0.4, 1.0), "Subsurface Weight": 1.0,
                         "Subsurface Scale": 0.05}, {"subsurface_method": "RANDOM_WALK_SKIN"}),
    "Glass": ({"Base Color": (1.0, 1.0, 1.0, 1.0), "Transmission Weight": 1.0}, {}),
    "Anisotropic metal": ({"Base Color": (0.9, 0.9, 0.9, 1.0), "Metallic": 1.0, "Anisotropic": 0.8,
                           "Anisotropic Rotation": 0.25}, {}),
    "Thin-film dielectric": ({"Base Color": (0.1, 0.1, 0.1, 1.0), "Thin Film Thickness": 500.0}, {}),
    "Rough diffuse": ({"Base Color": (0.8, 0.8, 0.8, 1.0), "Diffuse Roughness": 1.0}, {}),
    "Edge-tinted gold": ({"Base Color": (1.0, 0.766, 0.336, 1.0), "Metallic": 1.0,
                          "Specular Tint": (0.9, 0.5, 0.2, 1.0)}, {}),
    "Emissive": ({"Base Color": (0.5, 0.5, 0.5, 1.0), "Emission Color": (1.0, 0.5, 0.1, 1.0),
                  "Emission Strength": 0.5}, {}),
}


def available():
    """The features this Blender's Principled has (Diffuse Roughness is from 4.3 on)."""
    names = furnace.principled_input_names()
    return {name: spec for name, spec in FEATURES.items() if set(spec[0]) <= names}


def material(name, inputs, settings, roughness):
    """A furnace material: one Principled BSDF (Multiscatter GGX) with ``inputs`` and ``settings``."""
    material = furnace.principled_material(name, inputs, roughness, "MULTI_GGX")
    principled = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    for key, value in settings.items():
        setattr(principled, key, value)
    return material


def build_scene(features, cell_px=64, lambert=False):
    """A furnace scene of ``features`` (name: (inputs, settings)) x ROUGHNESS, with ``lambert``
    a last row of white Lambertian spheres, what EEVEE's world lighting itself delivers:
    (scene, Grid)."""
    rows = [(name, (lambda n, i, s: lambda r: material(f"{n} {r:.1f}", i, s, r))(name, *spec))
            for name, spec in features.items()]
    if lambert:
        rows.append(furnace.LAMBERT_ROW)
    return furnace.build_scene("Feature coverage", rows, ROUGHNESS, cell_px=cell_px)
