"""Transmission (glass) beside the dielectric, as EEVEE's Principled renders it: a Principled
BSDF holding only its glass branch (EEVEE's own reflection and refraction tables), weighted by
(1 - metallic) x transmission x what reaches it; the dielectric and diffuse keep the rest
(``specular.py``). EEVEE cannot take a coloured weight on a closure from nodes, so a tinted
coat's colour reaches the refraction through the glass's tint (sqrt(base colour) in EEVEE:
base colour x tint^2) and its reflection takes the tint's largest channel. On EEVEE 4.2, which
renders a glass Principled beside separate glossy and diffuse closures otherwise, the glass
Principled draws the metal and dielectric beside it too, uncompensated, as the built-in does."""

from . import Layer, ggx, glass_holds_the_base


def layer(b, s, above):
    if "transmission" not in s.lobes:
        return None
    b.frame("Transmission: EEVEE's own glass, its share")
    whole_base = glass_holds_the_base(s.lobes)
    share = 1.0 if whole_base else s.transmission
    if "metal" in s.lobes and not whole_base:
        share = b.math("MULTIPLY", share, s.not_metallic, label="(1 - metallic) t")
    base = s.base_color if whole_base else s.clamped_base_color
    if above.reaching is not None:
        largest = ggx.max_channel(b, above.reaching, "reaching")
        share = b.math("MULTIPLY", share, largest, label="glass share")
        hue = b.vmath("DIVIDE", above.reaching, largest, label="reaching / max")
        base = b.vmath("MULTIPLY", base, b.vmath("MULTIPLY", hue, hue), label="base x hue^2")
    inputs = {"Base Color": base, "Roughness": s.roughness, "IOR": s.ior, "Specular Tint": s.specular_tint,
              "Normal": s.N, "Transmission Weight": 1.0}
    if whole_base:
        inputs.update({"Transmission Weight": s.transmission, "Metallic": s.metallic,
                       "Specular IOR Level": s.specular_level})
    glass = b.node("ShaderNodeBsdfPrincipled", "Glass (EEVEE's Principled)", inputs, distribution="MULTI_GGX")
    weighted_glass = b.node("ShaderNodeMixShader", "Glass share", [share, None, glass.outputs[0]])
    return Layer([weighted_glass.outputs[0]])
