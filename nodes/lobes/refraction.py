"""The Refraction BSDF: Cycles' refraction-only GGX or Beckmann (``MicrofacetFresnel::NONE``), which
transmits all its lobe refracts and ends a path at total internal reflection, so a solid of it
returns A_r of a white light (``luts.refraction.solid_sphere``: in, then out or never), times its
colour at each interface, c^2. EEVEE's refraction closure stands for the whole solid and squares
its colour (as the Principled's glass, ``specular._refraction``), with no loss: the closure is
drawn at c sqrt(A_r). Below IOR 1 (a bubble, not modelled) it is drawn as EEVEE draws the node."""

from . import Layer, ggx


# the lobe of each distribution: its A_r has blocks of its own, its closure the node's distribution
DISTRIBUTIONS = {"refraction": "GGX", "Beckmann refraction": "BECKMANN"}


def layer(b, s, above):
    lobe = next((lobe for lobe in DISTRIBUTIONS if lobe in s.lobes), None)
    if lobe is None:
        return None
    distribution = DISTRIBUTIONS[lobe]
    b.frame(f"{lobe.capitalize()}: what Cycles' refraction-only solid returns (colour = c sqrt(A_r))")
    A_r = ggx.refraction_albedo(b, s.image, s.table, s.NoV, s.roughness, s.ior, distribution)
    A_r = b.mix("FLOAT", b.math("LESS_THAN", s.ior, 1.0, label="IOR < 1"), A_r, 1.0, label="A_r (1 below IOR 1)")
    color = b.scale(s.base_color, b.math("SQRT", A_r, label="sqrt A_r"), label="c sqrt(A_r)")
    refraction = b.node("ShaderNodeBsdfRefraction", "Refraction",
                        {"Color": color, "Roughness": s.roughness, "IOR": s.ior, "Normal": s.N},
                        distribution=distribution)
    return Layer([refraction.outputs[0]])
