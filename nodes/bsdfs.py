"""The BSDF nodes a twin draws for EEVEE, each as the Principled inputs and lobes it amounts to.

One entry per node type, as glTF-Blender-IO gives each material extension one function: which
of the group's (the Principled's) inputs mirror which of the node's (links, values and curves,
``twins.sync``), the values it holds fixed, the lobes it uses, and whether the group models it.
A node the group does not model (a Beckmann Glossy, an Ashikhmin Sheen) has no twin: EEVEE's
path reads it as it is, and EEVEE draws it as before. The Cycles closures each entry stands for
are those of the nodes' OSL sources (``intern/cycles/kernel/osl/shaders/node_*_bsdf.osl``).
"""

from dataclasses import dataclass, field

from ..luts import conductor
from . import compat, lobes

# Principled inputs the group does not model: a Principled using one (on, or linked) refuses the
# whole material (Thin Wall, in 5.3 but not 5.0, changes EEVEE's glass and subsurface)
UNMODELLED = ("Thin Wall",)
GGX = ("GGX", "MULTI_GGX")
NORMALS = {"Normal": "Normal"}
ANISOTROPY = {"Anisotropic": "Anisotropy", "Anisotropic Rotation": "Rotation", "Tangent": "Tangent"}
FILM = ("Thin Film Thickness", "Thin Film IOR")
BLACK = (0.0, 0.0, 0.0, 1.0)
WHITE = (1.0, 1.0, 1.0, 1.0)


@dataclass(frozen=True)
class Kind:
    """How one node type maps onto the group: ``sources(node)``, {group input: the node's input
    it mirrors}; ``lobes(reader)``, the lobes it uses (``lobes.Reader`` of the node);
    ``fixed(node, reader)``, {group input: value} held whatever the node's inputs (computed from
    its values where a linked or animated one could not be: ``left_to_eevee`` says so);
    ``left_to_eevee(node, reader)``, why the group does not model this node, or None."""
    name: str
    sources: object
    lobes: object
    fixed: object = field(default=lambda node, reader: {})
    left_to_eevee: object = field(default=lambda node, reader: None)

    def compensated(self, node):
        """Whether Cycles compensates the node's lobe (Multiscatter GGX): the twin's Compensation."""
        return getattr(node, "distribution", "MULTI_GGX") == "MULTI_GGX"


def _distribution_not(allowed):
    """``left_to_eevee`` of a node type whose group lobe stands for the distributions ``allowed``."""
    def left(node, reader):
        if node.distribution in allowed:
            return None
        return f"'{node.name}' uses {node.bl_rna.properties['distribution'].enum_items[node.distribution].name}"
    return left


# --- Principled BSDF: every input its own, the lobes ``lobes.principled`` reads off it
def _principled_sources(node):
    return {socket.name: socket.name for socket in node.inputs}


# --- Glossy BSDF: GGX whose Fresnel is its colour (Cycles: ``microfacet_multi_ggx_aniso``,
# weight = colour, Fss = colour), anisotropy by the Glossy's own mapping (``anisotropy.alphas``)
def _glossy_lobes(reader):
    return frozenset({"glossy"} | ({"anisotropic"} if reader.differs("Anisotropy", 0.0) else set()))


# --- Metallic BSDF: F82 is the Principled's edge-tinted metal (``microfacet_f82_tint``, F0 = Base
# Color, F82 = Edge Tint, the Principled's anisotropy and thin film); the Physical Conductor an
# F82 metal made from its n, k (``_metallic_fixed``)
def _metallic_sources(node):
    sources = {"Roughness": "Roughness", **NORMALS, **ANISOTROPY,
               **{name: name for name in FILM if name in node.inputs}}
    if node.fresnel_type == "F82":
        sources.update({"Base Color": "Base Color", "Specular Tint": "Edge Tint"})
    return sources


def _metallic_lobes(reader):
    found = {"metal"}
    if reader.node.fresnel_type == "PHYSICAL_CONDUCTOR" or reader.differs("Edge Tint", 1.0):
        found.add("edge tint")
    if reader.above("Anisotropy", 0.0):
        found.add("anisotropic")
    if compat.CYCLES_FILMS_METALS and reader.above("Thin Film Thickness", 0.0):
        found.add("thin film")
    return frozenset(found)


def _metallic_fixed(node, reader):
    fixed = {"Metallic": 1.0}
    if node.fresnel_type == "PHYSICAL_CONDUCTOR":
        # under a film, the metal whose Gulbrandsen n, k are the conductor's (the film's phases
        # and reflectance follow them); bare, the one whose albedo is fitted to the conductor's
        metal = conductor.gulbrandsen_metal if "thin film" in _metallic_lobes(reader) else conductor.f82_metal
        F0, tint = metal(tuple(node.inputs["IOR"].default_value), tuple(node.inputs["Extinction"].default_value))
        fixed.update({"Base Color": (*F0, 1.0), "Specular Tint": (*tint, 1.0)})
    return fixed


def _metallic_left(node, reader):
    if node.fresnel_type == "PHYSICAL_CONDUCTOR":
        for name in ("IOR", "Extinction"):
            if reader.value(name) is None:
                return f"'{node.name}' has its {name} linked or animated (a conductor is fitted from values)"
    return _distribution_not(GGX)(node, reader)


# --- Glass BSDF: the transmission lobe with its colour on the reflection and at each interface
# (``generalized_schlick_bsdf``, reflection and transmission tint = colour), where the Principled's
# glass leaves the reflection white and tints each interface sqrt(base colour)
def _glass_fixed(node, reader):
    return {"Transmission Weight": 1.0, "Metallic": 0.0, "Specular IOR Level": 0.5, "Specular Tint": WHITE}


# --- Refraction BSDF: the refraction lobe of its distribution, each with A_r of its own
def _refraction_lobes(reader):
    return frozenset({"Beckmann refraction" if reader.node.distribution == "BECKMANN" else "refraction"})


# --- Sheen BSDF: Microfiber is the Principled's sheen alone (``sheen_bsdf``, weight = colour)
def _sheen_fixed(node, reader):
    return {"Sheen Weight": 1.0, "Base Color": BLACK}


KINDS = {
    "ShaderNodeBsdfPrincipled": Kind("Principled BSDF", _principled_sources, lobes.principled),
    # the Glossy BSDF took over the Anisotropic BSDF's type in 4.0: "ShaderNodeBsdfGlossy" makes one
    "ShaderNodeBsdfAnisotropic": Kind(
        "Glossy BSDF", lambda node: {"Base Color": "Color", "Roughness": "Roughness", **NORMALS, **ANISOTROPY},
        _glossy_lobes, left_to_eevee=_distribution_not(GGX)),
    "ShaderNodeBsdfMetallic": Kind("Metallic BSDF", _metallic_sources, _metallic_lobes, _metallic_fixed,
                                   _metallic_left),
    "ShaderNodeBsdfGlass": Kind(
        "Glass BSDF", lambda node: {"Base Color": "Color", "Roughness": "Roughness", "IOR": "IOR", **NORMALS},
        lambda reader: frozenset({"transmission", "tinted glass"}), _glass_fixed, _distribution_not(GGX)),
    # Cycles' refraction-only GGX or Beckmann (``MicrofacetFresnel::NONE``) through a solid, its
    # colour at each interface (``lobes/refraction.py``)
    "ShaderNodeBsdfRefraction": Kind(
        "Refraction BSDF", lambda node: {"Base Color": "Color", "Roughness": "Roughness", "IOR": "IOR", **NORMALS},
        _refraction_lobes),
    "ShaderNodeBsdfSheen": Kind(
        "Sheen BSDF", lambda node: {"Sheen Tint": "Color", "Sheen Roughness": "Roughness", **NORMALS},
        lambda reader: frozenset({"sheen"}), _sheen_fixed, _distribution_not(("MICROFIBER",))),
}
_SHORT = [kind.name.removesuffix(" BSDF") for kind in KINDS.values()]
NAMES = f"{', '.join(_SHORT[:-1])} or {_SHORT[-1]} BSDF"  # "Principled, Glossy, ... or Sheen BSDF"


def kind(node):
    """The Kind of ``node``, or None for a node no twin draws."""
    return KINDS.get(node.bl_idname)


def refusal(node):
    """Why ``node`` keeps its whole material from converting (a Principled using an input the
    group does not model), or None."""
    if node.bl_idname != "ShaderNodeBsdfPrincipled":
        return None
    for name in UNMODELLED:
        socket = node.inputs.get(name)
        if socket is not None and (socket.is_linked or socket.default_value != 0.0):
            return f"'{node.name}' uses {name}"
    return None


def why_not(tree, node):
    """Why ``node`` (a BSDF of a Kind, in ``tree``) gets no twin, in words, or None."""
    return refusal(node) or kind(node).left_to_eevee(node, lobes.Reader(tree, node))


def twinned(tree, node):
    """Whether ``node`` is drawn by a twin on EEVEE's path."""
    return kind(node) is not None and why_not(tree, node) is None


def used(tree, node):
    """The lobes ``node``'s twin holds."""
    return kind(node).lobes(lobes.Reader(tree, node))


def renames(node):
    """{the node's input name: the twin input mirroring it}."""
    return {source: target for target, source in kind(node).sources(node).items()}


def fixed(tree, node):
    """{twin input: value} ``node``'s twin holds whatever its inputs (``Kind.fixed``)."""
    return kind(node).fixed(node, lobes.Reader(tree, node))


def distributions(node):
    """The Distribution choices ``node`` offers (none for a node without one)."""
    prop = node.bl_rna.properties.get("distribution")
    return {item.identifier for item in prop.enum_items} if prop is not None else set()

