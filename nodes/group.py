"""The "Compensated PBR" shader node group.

Two outputs, one per engine (the converter wires them to Material Outputs targeted at
EEVEE and at Cycles):

* ``BSDF`` (EEVEE): a GGX Glossy and a Diffuse closure whose colours carry the whole
  energy-compensated albedo. EEVEE multiplies a glossy closure by its own split-sum albedo
  E_eevee (separable Smith masking, not the height-correlated one Cycles integrates), so
  the glossy colour is ``target / E_eevee``: what EEVEE applies cancels and the pixel is
  what Cycles' Multiscatter GGX computes. ``target`` is, per lobe,
  single-scattering albedo x (1 + Fms (1/E - 1)) (Kulla & Conty 2017, as Cycles'
  ``microfacet_ggx_preserve_energy``), with Fms = Favg Eavg / (1 - Favg (1 - Eavg)).
* ``Cycles BSDF``: Cycles' own Principled BSDF, Multiscatter GGX, on the same inputs.

``Compensation`` blends from plain single scattering (0) to full compensation (1).

A group carries only the lobes (``lobes.LOBES``) its materials use, each built by its own
module in ``lobes/``, top layer first; every variant has the whole interface.
"""

import functools

from .. import luts
from . import compat, lobes
from .layout import TreeBuilder
from .lobes import coat, emission, specular

GROUP_NAME = "Compensated PBR"
GROUP_VERSION = 3  # 2: an unconnected Coat Normal falls back to the geometry's normal; 3: lobe variants
IOR_MIN = 1e-4
# the lobe builders, top layer first
LAYERS = (coat.layer, emission.layer, specular.layer)

VARIANTS = {
    "KULLA_CONTY": "Kulla-Conty multi-bounce Fresnel (matches Cycles)",
    "ARTICLE": "Fast: 1 + F0 (1/E - 1), over-brightens coloured metals",
}

# (name, socket type, subtype, hide value) in Principled BSDF order; defaults are read
# from a Principled node of the running Blender, so they always match it.
PRINCIPLED_INPUTS = (
    ("Base Color", "NodeSocketColor", None, False),
    ("Metallic", "NodeSocketFloat", "FACTOR", False),
    ("Roughness", "NodeSocketFloat", "FACTOR", False),
    ("IOR", "NodeSocketFloat", None, False),
    ("Alpha", "NodeSocketFloat", "FACTOR", False),
    ("Normal", "NodeSocketVector", None, True),
    ("Specular IOR Level", "NodeSocketFloat", "FACTOR", False),
    ("Specular Tint", "NodeSocketColor", None, False),
    ("Coat Weight", "NodeSocketFloat", "FACTOR", False),
    ("Coat Roughness", "NodeSocketFloat", "FACTOR", False),
    ("Coat IOR", "NodeSocketFloat", None, False),
    ("Coat Tint", "NodeSocketColor", None, False),
    ("Coat Normal", "NodeSocketVector", None, True),
    ("Emission Color", "NodeSocketColor", None, False),
    ("Emission Strength", "NodeSocketFloat", None, False),
)
INPUT_NAMES = tuple(name for name, *_ in PRINCIPLED_INPUTS)


def group_name(variant, carried):
    """ "Compensated PBR (metal, coat)"; the fast variant's "Compensated PBR Fast (metal, coat)"."""
    fast = "" if variant == "KULLA_CONTY" else " Fast"
    return f"{GROUP_NAME}{fast} ({lobes.describe(carried)})"


def build(tree, image, table, variant="KULLA_CONTY", carried=lobes.ALL):
    """Fill ``tree`` (emptied first) with the group's nodes for the lobes ``carried``, sampling
    ``image``. An interface that is already right is kept, so that links into existing group
    nodes stay."""
    tree.nodes.clear()
    if _interface_spec(tree) != _wanted_spec():
        tree.interface.clear()
        _interface(tree)
    b = TreeBuilder(tree)
    inputs_frame = b.frame("Inputs")
    inp = b.node("NodeGroupInput", "Inputs").outputs
    s = Inputs(b, inputs_frame, inp, image, table, variant, carried)
    shaders, reaching = [], None
    for lobe_layer in LAYERS:  # top to bottom
        layer = lobe_layer(b, s, reaching)
        if layer is not None:
            shaders += layer.shaders
            reaching = layer.through if layer.through is not None else reaching
    b.frame("EEVEE: the closures together")
    eevee = shaders[0]
    for shader in shaders[1:]:
        eevee = b.node("ShaderNodeAddShader", "", [eevee, shader]).outputs[0]
    if "alpha" in carried:
        transparent = b.node("ShaderNodeBsdfTransparent", "Transparent")
        eevee = b.node("ShaderNodeMixShader", "Alpha", [s.alpha, transparent.outputs[0], eevee]).outputs[0]
    b.frame("Cycles: its own Principled BSDF, Multiscatter GGX")
    cycles = _cycles_principled(b, inp, s)
    b.frame("Outputs")
    out = b.node("NodeGroupOutput", "Outputs")
    b.links.new(eevee, out.inputs["BSDF"])
    b.links.new(cycles, out.inputs["Cycles BSDF"])
    b.arrange()
    tree["cpbr_version"] = GROUP_VERSION
    tree["cpbr_variant"] = variant
    tree["cpbr_lobes"] = lobes.describe(carried)
    tree["cpbr_table_format"] = luts.FORMAT_VERSION


def _wanted_spec():
    inputs = [(name, socket_type) for name, socket_type, _, _ in PRINCIPLED_INPUTS]
    inputs.append(("Compensation", "NodeSocketFloat"))
    return inputs, [("BSDF", "NodeSocketShader"), ("Cycles BSDF", "NodeSocketShader")]


def _interface_spec(tree):
    """(inputs, outputs) as (name, socket type) lists, each in interface order."""
    sockets = [item for item in tree.interface.items_tree if item.item_type == "SOCKET"]
    return tuple([(item.name, item.socket_type) for item in sockets if item.in_out == side]
                 for side in ("INPUT", "OUTPUT"))


def _interface(tree):
    probe = tree.nodes.new("ShaderNodeBsdfPrincipled")
    for name, socket_type, subtype, hide_value in PRINCIPLED_INPUTS:
        socket = compat.new_socket(tree, name, "INPUT", socket_type, subtype)
        source = probe.inputs[name]
        socket.hide_value = hide_value
        if not hide_value:
            socket.default_value = source.default_value
            rna = source.bl_rna.properties["default_value"]
            if socket_type == "NodeSocketFloat":
                socket.min_value, socket.max_value = rna.soft_min, rna.soft_max
    tree.nodes.remove(probe)
    compensation = compat.new_socket(tree, "Compensation", "INPUT", "NodeSocketFloat", "FACTOR")
    compensation.default_value, compensation.min_value, compensation.max_value = 1.0, 0.0, 1.0
    compensation.description = "0: plain single-scattering GGX, 1: full energy compensation"
    compat.new_socket(tree, "BSDF", "OUTPUT", "NodeSocketShader")
    compat.new_socket(tree, "Cycles BSDF", "OUTPUT", "NodeSocketShader")


def _sanitized(build):
    """An input as the lobes read it, built on first use inside the Inputs frame: a variant
    holds only the inputs its lobes read."""
    def get(self):
        with self.b.in_frame(self.frame):
            return build(self, self.b, self.inputs)
    get.__name__ = build.__name__
    return functools.cached_property(get)


class Inputs:
    """The group's inputs clamped to the ranges where the maths holds, normals resolved, with
    what every lobe builder needs: the LUT ``image``, its ``table``, the compensation
    ``variant`` and the ``lobes`` being built."""

    def __init__(self, b, frame, inputs, image, table, variant, carried):
        self.b, self.frame, self.inputs = b, frame, inputs
        self.image, self.table, self.variant, self.lobes = image, table, variant, carried

    @_sanitized
    def geometry(self, b, inp):
        return b.node("ShaderNodeNewGeometry", "Geometry").outputs

    @_sanitized
    def N(self, b, inp):
        return _normal_or(b, inp["Normal"], self.geometry["Normal"], "Normal")

    @_sanitized
    def coat_N(self, b, inp):
        # an unconnected Coat Normal is the surface's own normal, not the Normal input: Cycles'
        # Principled falls back to sd->N (svm_closure.h), EEVEE's to world_normals_get
        return _normal_or(b, inp["Coat Normal"], self.geometry["Normal"], "Coat Normal")

    @_sanitized
    def NoV(self, b, inp):
        return b.vmath("DOT_PRODUCT", self.N, self.geometry["Incoming"], label="N.V")

    @_sanitized
    def coat_NoV(self, b, inp):
        return b.vmath("DOT_PRODUCT", self.coat_N, self.geometry["Incoming"], label="N.V (coat)")

    @_sanitized
    def roughness(self, b, inp):
        return _clamped(b, inp["Roughness"], "roughness in [0, 1]")

    @_sanitized
    def coat_roughness(self, b, inp):
        return _clamped(b, inp["Coat Roughness"], "coat roughness in [0, 1]")

    @_sanitized
    def metallic(self, b, inp):
        return _clamped(b, inp["Metallic"], "metallic in [0, 1]")

    @_sanitized
    def coat_weight(self, b, inp):
        return _clamped(b, inp["Coat Weight"], "coat in [0, 1]")

    @_sanitized
    def compensation(self, b, inp):
        return _clamped(b, inp["Compensation"], "compensation in [0, 1]")

    @_sanitized
    def alpha(self, b, inp):
        return _clamped(b, inp["Alpha"], "alpha in [0, 1]")

    @_sanitized
    def base_color(self, b, inp):
        return b.vmath("MAXIMUM", inp["Base Color"], (0.0, 0.0, 0.0), label="base colour >= 0")

    @_sanitized
    def specular_tint(self, b, inp):
        return b.vmath("MAXIMUM", inp["Specular Tint"], (0.0, 0.0, 0.0), label="tint >= 0")

    @_sanitized
    def specular_level(self, b, inp):
        return b.math("MAXIMUM", inp["Specular IOR Level"], 0.0, label="level >= 0")

    @_sanitized
    def ior(self, b, inp):
        return b.math("MAXIMUM", inp["IOR"], IOR_MIN, label="IOR > 0")

    @_sanitized
    def coat_ior(self, b, inp):
        return b.math("MAXIMUM", inp["Coat IOR"], 1.0, label="coat IOR >= 1")

    @_sanitized
    def coat_tint(self, b, inp):
        return b.vmath("MAXIMUM", inp["Coat Tint"], (0.0, 0.0, 0.0), label="coat tint >= 0")

    @_sanitized
    def emission(self, b, inp):
        return b.scale(inp["Emission Color"], inp["Emission Strength"], label="emission")


def _clamped(b, socket, label):
    """``socket`` limited to [0, 1] (a Math node's clamp)."""
    return b.math("ADD", socket, 0.0, clamp=True, label=label)


def _normal_or(b, normal, fallback, label):
    """An unconnected vector input reads (0, 0, 0): use ``fallback`` then, as Principled does."""
    length = b.vmath("LENGTH", normal, label=f"{label} connected?")
    unset = b.math("LESS_THAN", length, 0.5, label=f"{label} unset")
    return b.mix("VECTOR", unset, normal, fallback, label=label)


def _cycles_principled(b, inp, s):
    resolved = {"Normal": s.N, "Coat Normal": s.coat_N}

    def principled(distribution, label):
        node = b.node("ShaderNodeBsdfPrincipled", label, distribution=distribution)
        for name in INPUT_NAMES:
            b.links.new(resolved.get(name, inp[name]), node.inputs[name])
        return node.outputs[0]

    single = principled("GGX", "Principled, GGX (no compensation)")
    multi = principled("MULTI_GGX", "Principled, Multiscatter GGX")
    return b.node("ShaderNodeMixShader", "Compensation", [s.compensation, single, multi]).outputs[0]
