"""The "Compensated PBR" shader node group: what EEVEE draws for a Principled BSDF.

Its ``BSDF`` is a GGX Glossy and a Diffuse closure whose colours carry the whole
energy-compensated albedo. EEVEE multiplies a glossy closure by its own split-sum albedo
E_eevee (separable Smith masking, not the height-correlated one Cycles integrates), so the
glossy colour is ``target / E_eevee``: what EEVEE applies cancels and the pixel is what Cycles'
Multiscatter GGX computes. ``target`` is, per lobe, single-scattering albedo x
(1 + Fms (1/E - 1)) (Kulla & Conty 2017, as Cycles' ``microfacet_ggx_preserve_energy``), with
Fms = Favg Eavg / (1 - Favg (1 - Eavg)). ``Compensation`` blends from plain single scattering
(0) to full compensation (1).

A converted material keeps its Principled BSDF, which Cycles and every exporter read; the group
sits beside it on EEVEE's own path (``engine_paths``), its inputs mirroring the Principled's
(``twins``). A group carries only the lobes (``lobes.LOBES``) its materials use, each built by its
own module in ``lobes/``, top layer first; every variant has the whole interface: the running
Blender's Principled inputs in its panels, with its ranges and tooltips (``principled``).
"""

import functools
import hashlib

from .. import luts
from ..luts.subsurface import ANISOTROPY_MAX as SUBSURFACE_ANISOTROPY_MAX
from . import compat, identity, lobes, principled
from .layout import TreeBuilder
from .lobes import (anisotropy, coat, diffuse, emission, ggx, refraction, sheen, specular, subsurface, thin_film,
                    transmission)

GROUP_NAME = "Compensated PBR"
# 2: an unconnected Coat Normal falls back to the geometry's normal; 3: lobe variants;
# 4: every Principled input; sheen, anisotropic, subsurface and transmission lobes; 5: thin film;
# 6: the glass compensated (table format 4); 7: E and E_eevee from the corner blocks, Eavg a
# polynomial (table format 5: fewer texel fetches); 8: the anisotropic lobe at Cycles' r', following the
# view's azimuth against the tangent; the rough diffuse lobe; 9: the random walks' albedo on the object;
# 10: past the cubic's end, the walk's absorbed tail; the light through the object drawn facing away;
# 11: a tinted glass's rough interior (what a solid keeps of a tinted light); 12: its first meeting inside
# following the view's N.V; 13: EEVEE's alone (beside the Principled, not in its place), the Principled's panels,
# ranges and tooltips; 14: the thin film over the metal too (Cycles 5.0 on); 15: the Refraction BSDF's lobe
# (table format 6); 16: the glass keeps the IOR as it is (Specular IOR Level moves the dielectric alone);
# 17: the Beckmann Refraction BSDF's lobe (table format 7).
# Groups of version 12 and before carry a Cycles output (legacy.py).
GROUP_VERSION = 17
LEGACY_VERSION = 12
IOR_MIN = 1e-4
# the lobe builders, top layer first
LAYERS = (sheen.layer, coat.layer, emission.layer, transmission.layer, refraction.layer, specular.layer)

VARIANTS = {
    "KULLA_CONTY": "Kulla-Conty multi-bounce Fresnel (matches Cycles)",
    "ARTICLE": "Fast: 1 + F0 (1/E - 1), over-brightens coloured metals",
}
VARIANT_LABELS = {"KULLA_CONTY": "Kulla-Conty", "ARTICLE": "Fast"}  # as the interface names them

COMPENSATION_TOOLTIP = ("How much of the energy single scattering loses EEVEE draws back: 0, plain "
                        "single-scattering GGX; 1, all of it, as Cycles' Multiscatter GGX")


def exposed_inputs(node):
    """The names of ``node``'s (a Principled BSDF's) inputs a group node has."""
    return [socket.name for socket in node.inputs if socket.name not in principled.UNEXPOSED]


def group_name(variant, carried):
    """ "Compensated PBR (metal, coat)"; the fast variant's "Compensated PBR Fast (metal, coat)".
    A list too long for a data-block name ends in "...)" (the panel lists every lobe)."""
    fast = "" if variant == "KULLA_CONTY" else " Fast"
    name = f"{GROUP_NAME}{fast} ({lobes.describe(carried)})"
    if len(name) <= compat.MAX_ID_NAME:
        return name
    return name[:compat.MAX_ID_NAME - 5].rsplit(", ", 1)[0] + ", ...)"


def build(tree, image, table, variant="KULLA_CONTY", carried=lobes.ALL):
    """Fill ``tree`` (emptied first) with the group's nodes for the lobes ``carried``, sampling
    ``image``. An interface that is already right is kept, so that links into existing group
    nodes stay."""
    tree.nodes.clear()
    _interface(tree)
    b = TreeBuilder(tree)
    inputs_frame = b.frame("Inputs")
    inp = b.node("NodeGroupInput", "Inputs").outputs
    s = Inputs(b, inputs_frame, inp, image, table, variant, carried)
    shaders, above = [], lobes.Above()
    for lobe_layer in LAYERS:  # top to bottom
        layer = lobe_layer(b, s, above)
        if layer is not None:
            shaders += layer.shaders
            above = above.beneath(layer)
    b.frame("EEVEE: the closures together")
    eevee = shaders[0]
    for shader in shaders[1:]:
        eevee = b.node("ShaderNodeAddShader", "", [eevee, shader]).outputs[0]
    if "alpha" in carried:
        transparent = b.node("ShaderNodeBsdfTransparent", "Transparent")
        eevee = b.node("ShaderNodeMixShader", "Alpha", [s.alpha, transparent.outputs[0], eevee]).outputs[0]
    b.frame("Outputs")
    out = b.node("NodeGroupOutput", "Outputs")
    b.links.new(eevee, out.inputs["BSDF"])
    b.arrange()
    tree[identity.VERSION] = GROUP_VERSION
    tree[identity.VARIANT] = variant
    tree[identity.LOBES] = lobes.describe(carried)
    tree[identity.TABLE_FORMAT] = luts.FORMAT_VERSION


def _interface(tree):
    """Give ``tree`` the group's interface: Compensation, then every input of the running
    Blender's Principled BSDF (but ``principled.UNEXPOSED``) in its order and panels, closed, with
    its subtype, range and tooltip, and the BSDF output. An interface built so already is kept,
    so that links into existing group nodes stay."""
    probe = tree.nodes.new("ShaderNodeBsdfPrincipled")
    wanted = principled.inputs(probe)
    tree.nodes.remove(probe)
    digest = hashlib.sha256(repr(wanted).encode()).hexdigest()
    if tree.get(identity.INTERFACE) == digest:
        return
    tree.interface.clear()
    socket = compat.new_socket(tree, "Compensation", "INPUT", "NodeSocketFloat", "FACTOR")
    socket.default_value, socket.min_value, socket.max_value = 1.0, 0.0, 1.0
    socket.description = COMPENSATION_TOOLTIP
    panels = {}
    for item in wanted:  # the top level's inputs come first in the declaration, then each panel's
        if item.panel and item.panel not in panels:
            panels[item.panel] = tree.interface.new_panel(item.panel, default_closed=True)
        socket = compat.new_socket(tree, item.name, "INPUT", item.socket_type,
                                   None if item.subtype == "NONE" else item.subtype, panels.get(item.panel))
        socket.hide_value = item.hide_value
        socket.description = item.tooltip
        if item.default is not None:
            socket.default_value = item.default
        if item.range is not None:
            socket.min_value, socket.max_value = item.range
    compat.new_socket(tree, "BSDF", "OUTPUT", "NodeSocketShader")
    tree[identity.INTERFACE] = digest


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

    @functools.cached_property
    def lobe(self):
        """The base GGX lobe's table values at (N.V, roughness), shared by the layers that
        read them (metal, dielectric, glass); a metal's moments A, B with them."""
        with self.b.new_frame("Base layer: table lookups"):
            return ggx.lookup(self.b, self.image, self.table, self.NoV, self.base_roughness,
                              moments="metal" in self.lobes)

    @functools.cached_property
    def base_roughness(self):
        """The roughness the base GGX lobe is compensated and drawn at: Roughness, or for an
        anisotropic lobe the isotropic roughness Cycles compensates it as (``anisotropy.roughness``)."""
        return anisotropy.roughness(self.b, self) if "anisotropic" in self.lobes else self.roughness

    @functools.cached_property
    def dielectric_lobe(self):
        """``lobe`` with the dielectric Fresnel of the IOR moved by Specular IOR Level (the
        dielectric layer and the subsurface beneath it)."""
        lobe = self.lobe  # its nodes go in the frame of the table lookups
        with self.b.new_frame("Base layer: dielectric Fresnel lookups"):
            return ggx.dielectric_fresnel(self.b, self.image, self.table, lobe, self.ior, self.specular_level)

    @functools.cached_property
    def glass_lobe(self):
        """``lobe`` with the dielectric Fresnel of the IOR as it is: Cycles' Principled sets its
        glass up before Specular IOR Level moves the IOR, which moves the dielectric layer alone
        (``svm_closure.h``, ``node_principled_bsdf.osl``). Two more texel fetches where the
        group holds the dielectric layer too."""
        lobe = self.lobe
        with self.b.new_frame("Transmission: the glass's Fresnel lookups (Specular IOR Level aside)"):
            return ggx.dielectric_fresnel(self.b, self.image, self.table, lobe, self.ior, 0.5)

    # what one lobe changes in another's albedo or closures, built where the base layer first asks
    @functools.cached_property
    def anisotropic_alphas(self):
        """Cycles' (alpha_x, alpha_y) of the stretched lobe (``anisotropy.alphas``)."""
        return anisotropy.alphas(self.b, self)

    @functools.cached_property
    def stretch(self):
        """The anisotropic lobe's albedo over the isotropic one's (``anisotropy.factor``), or None."""
        return anisotropy.factor(self.b, self) if "anisotropic" in self.lobes else None

    @functools.cached_property
    def rough_diffuse(self):
        """Cycles' rough diffuse albedo over rho (``diffuse.factor``), or None (also where this
        Blender's Cycles renders another rough diffuse: a group of every lobe holds it)."""
        if "rough diffuse" not in self.lobes or not compat.CYCLES_DIFFUSE_IS_EON:
            return None
        return diffuse.factor(self.b, self)

    @functools.cached_property
    def film(self):
        """The air | film interface and the film's sensitivities (``thin_film.Film``)."""
        return thin_film.Film(self.b, self)

    @functools.cached_property
    def film_ratio(self):
        """What the thin film makes of the dielectric's albedo (``thin_film.ratio``), or None."""
        return thin_film.ratio(self.b, self) if "thin film" in self.lobes else None

    def metal_film_difference(self, tint):
        """What the thin film changes in the F82 metal's Fresnel (``thin_film.metal_difference``),
        or None where there is none or this Blender's Cycles leaves metals bare."""
        if "thin film" not in self.lobes or not compat.CYCLES_FILMS_METALS:
            return None
        return thin_film.metal_difference(self.b, self, tint)

    def diffuse_and_subsurface(self, albedo):
        """The diffuse and subsurface closures of colour ``albedo`` beneath the dielectric, or
        None when the group carries no subsurface lobe."""
        if lobes.subsurface_lobe(self.lobes) is None:
            return None
        return subsurface.diffuse_and_subsurface(self.b, self, albedo)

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
    def diffuse_roughness(self, b, inp):
        return _clamped(b, inp["Diffuse Roughness"], "diffuse roughness in [0, 1]")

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
    def clamped_base_color(self, b, inp):
        return b.vmath("MINIMUM", self.base_color, (1.0, 1.0, 1.0), label="base colour <= 1")

    @_sanitized
    def tangent(self, b, inp):
        # Cycles' default tangent (radial around Z) is what the Geometry node gives
        return _normal_or(b, inp["Tangent"], self.geometry["Tangent"], "Tangent")

    @_sanitized
    def anisotropy(self, b, inp):
        return _clamped(b, inp["Anisotropic"], "anisotropy in [0, 1]")

    @_sanitized
    def glossy_anisotropy(self, b, inp):  # the Glossy BSDF's, signed (``anisotropy._glossy_alphas``)
        limited = b.math("MINIMUM", inp["Anisotropic"], anisotropy.GLOSSY_ANISOTROPY_MAX)
        return b.math("MAXIMUM", limited, -anisotropy.GLOSSY_ANISOTROPY_MAX, label="anisotropy in [-0.99, 0.99]")

    @_sanitized
    def sheen_weight(self, b, inp):
        return b.math("MAXIMUM", inp["Sheen Weight"], 0.0, label="sheen >= 0")

    @_sanitized
    def sheen_roughness(self, b, inp):
        return _clamped(b, inp["Sheen Roughness"], "sheen roughness in [0, 1]")

    @_sanitized
    def sheen_tint(self, b, inp):
        return b.vmath("MAXIMUM", inp["Sheen Tint"], (0.0, 0.0, 0.0), label="sheen tint >= 0")

    @_sanitized
    def subsurface_weight(self, b, inp):
        return _clamped(b, inp["Subsurface Weight"], "subsurface in [0, 1]")

    @_sanitized
    def subsurface_radius(self, b, inp):
        radius = b.scale(inp["Subsurface Radius"], inp["Subsurface Scale"], label="radius x scale")
        return b.vmath("MAXIMUM", radius, (0.0, 0.0, 0.0), label="radius >= 0")

    @_sanitized
    def subsurface_anisotropy(self, b, inp):
        limited = b.math("MINIMUM", inp["Subsurface Anisotropy"], SUBSURFACE_ANISOTROPY_MAX)
        return b.math("MAXIMUM", limited, 0.0, label="subsurface anisotropy in [0, 0.9]")

    @_sanitized
    def transmission(self, b, inp):
        return _clamped(b, inp["Transmission Weight"], "transmission in [0, 1]")

    @_sanitized
    def film_thickness(self, b, inp):
        return b.math("MAXIMUM", inp["Thin Film Thickness"], 0.0, label="film thickness >= 0")

    @_sanitized
    def film_ior(self, b, inp):
        return b.math("MAXIMUM", inp["Thin Film IOR"], 1.0, label="film IOR >= 1")

    @_sanitized
    def not_metallic(self, b, inp):
        return b.math("SUBTRACT", 1.0, self.metallic, label="1 - metallic")

    @_sanitized
    def not_transmitted(self, b, inp):
        return b.math("SUBTRACT", 1.0, self.transmission, label="1 - t")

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
