"""Subsurface, under the dielectric's specular with the diffuse, as EEVEE's Principled renders
it: of what the specular lets through, the subsurface weight goes to a subsurface closure
(base colour clamped to 1, radius x scale, the Principled's method) and the rest to the
diffuse. EEVEE's screen-space scattering is not Cycles' random walk; the split is the same."""

from . import subsurface_lobe, subsurface_method_of, weighted


def beneath_specular(b, s, kept, reaching):
    """(what of ``kept`` the diffuse receives, the subsurface closures); ``kept`` unchanged and
    no closure without a subsurface lobe."""
    if subsurface_lobe(s.lobes) is None:
        return kept, []
    b.frame("Subsurface: its share of what the specular lets through")
    color = weighted(b, b.scale(s.clamped_base_color, b.math("MULTIPLY", kept, s.subsurface_weight)),
                     reaching, "subsurface colour")
    closure = b.node("ShaderNodeSubsurfaceScattering", "Subsurface",
                     {"Color": color, "Scale": 1.0, "Radius": s.subsurface_radius, "Normal": s.N},
                     falloff=subsurface_method_of(s.lobes))
    rest = b.math("MULTIPLY", kept, b.math("SUBTRACT", 1.0, s.subsurface_weight), label="diffuse share")
    return rest, [closure.outputs[0]]
