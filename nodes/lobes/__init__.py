"""The lobes a Compensated PBR group can carry, which of them a node uses, and how a lobe's
builder hands its closures to the group.

As EEVEE's own Principled (``node_shader_bsdf_principled.cc``, ``node_shader_gpu_bsdf_principled``:
``use_coat = in[SOCK_COAT_WEIGHT_ID].socket_not_zero()``) compiles a closure only when its
weight is linked or non-zero, a material gets a group variant holding only the lobes it uses.
Every variant keeps the whole interface, so a node switches variant by ``node.node_tree``.
"""

import functools
from dataclasses import dataclass

from .. import animation, compat

# the subsurface lobe of each Principled subsurface method (EEVEE's subsurface closure uses the
# method, so it is part of the variant)
SUBSURFACE = {"RANDOM_WALK": "subsurface", "RANDOM_WALK_SKIN": "skin subsurface",
              "BURLEY": "Burley subsurface", "RANDOM_WALK_LEGACY": "legacy subsurface"}
DEFAULT_METHOD = "RANDOM_WALK"
# in the order variant names list them
LOBES = ("sheen", "metal", "glossy", "edge tint", "anisotropic", "transmission", "tinted glass", "refraction",
         "Beckmann refraction", "dielectric", "rough diffuse", "thin film", *SUBSURFACE.values(), "coat", "emission", "alpha")
# a group holding every lobe (as groups before version 3 did) renders random-walk subsurface; the
# lobes standing for other BSDF nodes (the Glossy's colour Fresnel, the Glass BSDF's tint, the
# Refraction BSDF) are no Principled's
OTHER_NODES = frozenset({"glossy", "tinted glass", "refraction", "Beckmann refraction"})
ALL = frozenset(LOBES) - (frozenset(SUBSURFACE.values()) - {SUBSURFACE[DEFAULT_METHOD]}) - OTHER_NODES


class Reader:
    """What ``node``'s inputs (in ``tree``) hold, as the lobe tests read them: an input linked or
    animated holds None (anything), one this Blender's node lacks 0 (its feature off)."""

    def __init__(self, tree, node):
        self.tree, self.node = tree, node

    @functools.cached_property
    def animated(self):  # read once, where a value is asked for
        return animation.animated_inputs(self.tree, self.node)

    def value(self, name):
        socket = self.node.inputs.get(name)
        if socket is None:
            return 0.0
        return None if socket.is_linked or name in self.animated else socket.default_value

    def above(self, name, limit):
        """Linked, animated, NaN or > limit."""
        v = self.value(name)
        return v is None or not v <= limit

    def below(self, name, limit):
        v = self.value(name)
        return v is None or not v >= limit

    def differs(self, name, from_value):
        """Linked, animated, NaN or some channel not ``from_value``."""
        v = self.value(name)
        if v is None:
            return True
        return any(not c == from_value for c in ((v,) if isinstance(v, float) else tuple(v)[:3]))


def principled(reader):
    """The lobes of the Principled BSDF ``reader`` reads: an input linked or animated counts as
    used, and so does NaN."""
    above, below, differs = reader.above, reader.below, reader.differs
    metal = above("Metallic", 0.0)
    not_metal = below("Metallic", 1.0)
    dielectric = not_metal and below("Transmission Weight", 1.0)
    found = {
        "sheen": above("Sheen Weight", 0.0) and differs("Sheen Tint", 0.0),
        "metal": metal,
        "edge tint": metal and differs("Specular Tint", 1.0),
        "anisotropic": (metal or dielectric) and above("Anisotropic", 0.0),
        "transmission": not_metal and above("Transmission Weight", 0.0),
        "dielectric": dielectric,
        "rough diffuse": (dielectric and above("Diffuse Roughness", 0.0) and not above("Subsurface Weight", 0.0)
                          and compat.CYCLES_DIFFUSE_IS_EON),
        "thin film": (dielectric or (metal and compat.CYCLES_FILMS_METALS)) and above("Thin Film Thickness", 0.0),
        SUBSURFACE[reader.node.subsurface_method]: dielectric and above("Subsurface Weight", 0.0),
        "coat": above("Coat Weight", 0.0),
        "emission": differs("Emission Color", 0.0) and differs("Emission Strength", 0.0),
        "alpha": below("Alpha", 1.0),
    }
    return frozenset(lobe for lobe, is_used in found.items() if is_used)


def subsurface_method_of(lobes):
    """The method of the subsurface lobe in ``lobes`` (the default where there is none)."""
    return next((method for method, lobe in SUBSURFACE.items() if lobe in lobes), DEFAULT_METHOD)


def subsurface_lobe(lobes):
    """The subsurface lobe in ``lobes``, or None."""
    return next((lobe for lobe in SUBSURFACE.values() if lobe in lobes), None)


def describe(lobes):
    """``lobes`` in the order of LOBES, comma-separated: "metal, coat"."""
    return ", ".join(lobe for lobe in LOBES if lobe in lobes)


def parse(text):
    return frozenset(part.strip() for part in text.split(",") if part.strip())


@dataclass(frozen=True)
class Layer:
    """What one lobe's builder hands the group: its closures, already weighted by what
    reaches the lobe, what it lets through to the lobes beneath (None: all of it), a colour
    it adds to the diffuse closure beneath (EEVEE's sheen), an albedo it adds to the base
    layer's glossy closure and the albedo of a refraction the base layer draws beside its
    diffuse (the glass's, which shares the base lobe), or None."""
    shaders: list
    through: object = None
    diffuse: object = None
    glossy: object = None
    refraction: object = None


@dataclass(frozen=True)
class Above:
    """What the layers above leave a lobe: the colour weight reaching it (None: all of it),
    the colour they add to the diffuse closure and the albedos they add to the base glossy
    closure and refraction (None: none)."""
    reaching: object = None
    diffuse: object = None
    glossy: object = None
    refraction: object = None

    def beneath(self, layer):
        def kept(name):
            return getattr(self, name) if getattr(layer, name) is None else getattr(layer, name)
        return Above(self.reaching if layer.through is None else layer.through,
                     kept("diffuse"), kept("glossy"), kept("refraction"))


def weighted(b, color, reaching, label):
    """``color`` times what reaches the layer (None: nothing above takes any)."""
    return color if reaching is None else b.vmath("MULTIPLY", color, reaching, label=label)

