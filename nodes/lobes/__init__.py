"""The lobes a Compensated PBR group can carry, which of them a node uses, and how a lobe's
builder hands its closures to the group.

As EEVEE's own Principled (``node_shader_bsdf_principled.cc``, ``node_shader_gpu_bsdf_principled``:
``use_coat = in[SOCK_COAT_WEIGHT_ID].socket_not_zero()``) compiles a closure only when its
weight is linked or non-zero, a material gets a group variant holding only the lobes it uses.
Every variant keeps the whole interface, so a node switches variant by ``node.node_tree``.
"""

from dataclasses import dataclass

from .. import animation

# in the order variant names list them
LOBES = ("metal", "edge tint", "dielectric", "coat", "emission", "alpha")
ALL = frozenset(LOBES)


def used(tree, node):
    """The lobes ``node`` (a Principled BSDF or a Compensated PBR node in ``tree``) uses: an
    input linked or animated counts as used, and so does NaN."""
    animated = animation.animated_inputs(tree, node)

    def value(name):
        socket = node.inputs[name]
        return None if socket.is_linked or name in animated else socket.default_value

    def above(name, limit):  # linked, animated, NaN or > limit
        v = value(name)
        return v is None or not v <= limit

    def below(name, limit):
        v = value(name)
        return v is None or not v >= limit

    def differs(name, from_value):  # linked, animated, NaN or some channel not ``from_value``
        v = value(name)
        if v is None:
            return True
        return any(not c == from_value for c in ((v,) if isinstance(v, float) else tuple(v)[:3]))

    metal = above("Metallic", 0.0)
    found = {
        "metal": metal,
        "edge tint": metal and differs("Specular Tint", 1.0),
        "dielectric": below("Metallic", 1.0),
        "coat": above("Coat Weight", 0.0),
        "emission": differs("Emission Color", 0.0) and differs("Emission Strength", 0.0),
        "alpha": below("Alpha", 1.0),
    }
    return frozenset(lobe for lobe, is_used in found.items() if is_used)


def describe(lobes):
    """``lobes`` in the order of LOBES, comma-separated: "metal, coat"."""
    return ", ".join(lobe for lobe in LOBES if lobe in lobes)


def parse(text):
    return frozenset(part.strip() for part in text.split(",") if part.strip())


@dataclass
class Layer:
    """What one lobe's builder hands the group: its closures, already weighted by what
    reaches the lobe, and what it lets through to the lobes beneath (None: all of it)."""
    shaders: list
    through: object = None


def weighted(b, color, reaching, label):
    """``color`` times what reaches the layer (None: nothing above takes any)."""
    return color if reaching is None else b.vmath("MULTIPLY", color, reaching, label=label)

