"""Subsurface, under the dielectric's specular with the diffuse, as EEVEE's Principled renders
it: of what the specular lets through, the subsurface weight goes to EEVEE's subsurface closure
(base colour clamped to 1, radius x scale, the Principled's method) and the rest to the diffuse.
Both come from one Principled BSDF holding only them (Specular IOR Level 0, so no reflection),
its base colour carrying what reaches it: EEVEE 4.2 renders a subsurface closure beside a
separate diffuse closure 1% off its Principled's (measured), later versions the same. EEVEE's
screen-space scattering is not Cycles' random walk; the split is the same."""

from . import subsurface_lobe, subsurface_method_of, weighted


def diffuse_and_subsurface(b, s, kept, reaching):
    """The diffuse and subsurface closures beneath the dielectric, ``kept`` (a share) times
    ``reaching`` (a colour) of the base colour reaching them; None without a subsurface lobe."""
    if subsurface_lobe(s.lobes) is None:
        return None
    b.frame("Diffuse and subsurface: EEVEE's Principled, its share")
    base = weighted(b, b.scale(s.base_color, kept, "diffuse albedo"), reaching, "base colour reaching")
    inputs = {"Base Color": base, "Subsurface Weight": s.subsurface_weight, "Subsurface Radius": s.subsurface_radius,
              "Subsurface Scale": 1.0, "Specular IOR Level": 0.0, "Normal": s.N}
    principled = b.node("ShaderNodeBsdfPrincipled", "Diffuse and subsurface (EEVEE's Principled)", inputs,
                        subsurface_method=subsurface_method_of(s.lobes))
    return principled.outputs[0]
