"""Subsurface, under the dielectric's specular with the diffuse, as EEVEE's Principled renders
it: of what the specular lets through, the subsurface weight goes to EEVEE's subsurface closure
(base colour clamped to 1, radius x scale, the Principled's method) and the rest to the diffuse.
Both come from one Principled BSDF holding only them (Specular IOR Level 0, so no reflection),
its base colour carrying what reaches it: EEVEE 4.2 renders a subsurface closure beside a
separate diffuse closure 1% off its Principled's (measured), later versions the same. EEVEE's
screen-space scattering is not Cycles' random walk; the split is the same."""

from . import subsurface_method_of


def diffuse_and_subsurface(b, s, albedo):
    """The diffuse and subsurface closures beneath the dielectric, of colour ``albedo`` (what
    of the base colour reaches them)."""
    b.frame("Diffuse and subsurface: EEVEE's Principled, its share")
    inputs = {"Base Color": albedo, "Subsurface Weight": s.subsurface_weight, "Subsurface Radius": s.subsurface_radius,
              "Subsurface Scale": 1.0, "Specular IOR Level": 0.0, "Normal": s.N}
    principled = b.node("ShaderNodeBsdfPrincipled", "Diffuse and subsurface (EEVEE's Principled)", inputs,
                        subsurface_method=subsurface_method_of(s.lobes))
    return principled.outputs[0]
