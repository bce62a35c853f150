"""The Principled BSDF as an artist meets it: its inputs in their panels, each with its range and
tooltip, as Blender declares them (``source/blender/nodes/shader/nodes/node_shader_bsdf_principled.cc``).
Python reads a socket's type, subtype and default but not its declared range, panel or tooltip,
so those are written here (the ranges checked on each supported release by
``tests/blender/test_group.py``, which reads the running Blender's declaration); the group's
interface is built from ``inputs()``, so the Compensated PBR node edits as the Principled does."""

from dataclasses import dataclass

from . import compat

# every input any supported release declares, in its panel, in the declaration's order
PANELS = (
    ("", ("Base Color", "Metallic", "Roughness", "IOR", "Alpha", "Thin Wall", "Normal", "Weight")),
    ("Diffuse", ("Diffuse Roughness",)),
    ("Subsurface", ("Subsurface Weight", "Subsurface Radius", "Subsurface Scale", "Subsurface IOR",
                    "Subsurface Anisotropy")),
    ("Specular", ("Specular IOR Level", "Specular Tint", "Anisotropic", "Anisotropic Rotation", "Tangent")),
    ("Transmission", ("Transmission Weight", "Transmission Dispersion Scale",
                      "Transmission Dispersion Abbe Number")),
    ("Coat", ("Coat Weight", "Coat Roughness", "Coat IOR", "Coat Tint", "Coat Normal")),
    ("Sheen", ("Sheen Weight", "Sheen Roughness", "Sheen Tint")),
    ("Emission", ("Emission Color", "Emission Strength")),
    ("Thin Film", ("Thin Film Thickness", "Thin Film IOR")),
)
PANEL_OF = {name: panel for panel, names in PANELS for name in names}

# declared ranges other than a factor's [0, 1]
RANGES = {
    "IOR": (1.0, 1000.0),
    "Subsurface Radius": (0.0, 100.0),
    "Subsurface Scale": (0.0, 10.0),
    "Subsurface IOR": (1.01, 3.8),
    "Subsurface Anisotropy": compat.SUBSURFACE_ANISOTROPY_RANGE,
    "Transmission Dispersion Abbe Number": (9.0, 91.0),
    "Coat IOR": (1.0, 4.0),
    "Emission Strength": (0.0, 1e6),
    "Thin Film Thickness": (0.0, 1e5),
    "Thin Film IOR": (1.0, 1000.0),
}

# the declaration's descriptions (Blender 4.3 to 5.3); inputs it leaves without one have none here
TOOLTIPS = {
    "Base Color": "Color of the material used for diffuse, subsurface, metallic and transmission",
    "Metallic": "Blends between a dielectric and metallic material model. At 0.0 the material consists "
                "of a diffuse or transmissive base layer, with a specular reflection layer on top. A value "
                "of 1.0 gives a fully specular reflection tinted with the base color, without diffuse "
                "reflection or transmission",
    "Roughness": "Specifies microfacet roughness of the surface for specular reflection and transmission "
                 "(0.0 is a perfect mirror reflection, 1.0 is completely rough)",
    "IOR": "Index of Refraction (IOR) for specular reflection and transmission. For most materials, the "
           "IOR is between 1.0 (vacuum and air) and 4.0 (germanium). The default value of 1.5 is a good "
           "approximation for glass",
    "Alpha": "Controls the transparency of the surface, with 1.0 fully opaque",
    "Diffuse Roughness": "Specifies microfacet roughness of the diffuse base (0.0 is perfect lambertian "
                         "reflection, 1.0 is completely rough)",
    "Subsurface Weight": "Blend between diffuse surface and subsurface scattering. Typically should be "
                         "zero or one (either fully diffuse or subsurface)",
    "Subsurface Radius": "Scattering radius to use for subsurface component (multiplied with Scale)",
    "Subsurface Scale": "Scale of the subsurface scattering (multiplied with Radius)",
    "Subsurface IOR": "Index of Refraction (IOR) used for rays that enter the subsurface component",
    "Subsurface Anisotropy": "Directionality of volume scattering within the subsurface medium. Zero "
                             "scatters uniformly in all directions, with higher values scattering more "
                             "strongly forward. For example, skin has been measured to have an "
                             "anisotropy of 0.8",
    "Specular IOR Level": "Adjustment to the Index of Refraction (IOR) to increase or decrease specular "
                          "intensity (0.5 means no adjustment, 0 removes all reflections, 1 doubles them "
                          "at normal incidence)",
    "Specular Tint": "Tint dielectric reflection at normal incidence for artistic control, and metallic "
                     "reflection at near-grazing incidence to simulate complex index of refraction",
    "Anisotropic": "Amount of anisotropy for specular reflection. Higher values give elongated "
                   "highlights along the tangent direction",
    "Anisotropic Rotation": "Rotates the direction of anisotropy, with 1.0 going full circle",
    "Tangent": "Controls the tangent direction for anisotropy",
    "Transmission Weight": "Blend between transmission and other base layer components",
    "Coat Weight": "Controls the intensity of the coat layer, both the reflection and the tinting. "
                   "Typically should be zero or one for physically-based materials",
    "Coat Roughness": "The roughness of the coat layer",
    "Coat IOR": "The Index of Refraction (IOR) of the coat layer (affects its reflectivity as well as "
                "the falloff of coat tinting)",
    "Coat Tint": "Adds a colored tint to the coat layer by modeling absorption in the layer. Saturation "
                 "increases at shallower angles, as the light travels farther through the medium "
                 "(depending on the Coat IOR)",
    "Emission Color": "Color of light emission from the surface",
    "Emission Strength": "Strength of the emitted light. A value of 1.0 ensures that the object in the "
                         "image has the exact same color as the Emission Color",
}

# interface socket type of each socket type (``socket.type``) a Principled input has
SOCKET_TYPES = {"VALUE": "NodeSocketFloat", "RGBA": "NodeSocketColor", "VECTOR": "NodeSocketVector",
                "BOOLEAN": "NodeSocketBool"}
# the input a group node leaves out: it has no closure weight to pass on
UNEXPOSED = ("Weight",)


@dataclass(frozen=True)
class Input:
    """One input as the group's interface declares it."""
    name: str
    panel: str
    socket_type: str
    subtype: str  # "NONE", "FACTOR", "DISTANCE", "WAVELENGTH"
    default: object
    hide_value: bool
    range: tuple  # (min, max) of a float or vector, None for the others
    tooltip: str


def inputs(principled):
    """The inputs of ``principled`` (a Principled BSDF of the running Blender) a group node has,
    in its order."""
    found = []
    for socket in principled.inputs:
        if socket.name in UNEXPOSED:
            continue
        socket_type = SOCKET_TYPES[socket.type]
        subtype = socket.bl_idname[len(socket_type):].upper() or "NONE"  # NodeSocketFloatFactor: FACTOR
        default = None if socket.hide_value else _plain(socket.default_value)
        span = RANGES.get(socket.name) or ((0.0, 1.0) if socket_type == "NodeSocketFloat" else None)
        if socket.name not in PANEL_OF:
            raise KeyError(f"the Principled BSDF's input '{socket.name}' has no panel here (principled.PANELS)")
        found.append(Input(socket.name, PANEL_OF[socket.name], socket_type, subtype, default,
                           socket.hide_value, span, TOOLTIPS.get(socket.name, "")))
    return found


def _plain(value):
    return tuple(value) if hasattr(value, "__len__") else value
