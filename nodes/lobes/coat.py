"""The coat: a white dielectric GGX lobe on top of everything, its own normal and roughness;
the layers beneath receive what it does not reflect, tinted by its absorption."""

from . import Layer, ggx, weighted


def layer(b, s, above):
    if "coat" not in s.lobes:
        return None
    b.frame("Coat: table lookups")
    lobe = ggx.dielectric_fresnel(b, s.image, s.table, ggx.lookup(b, s.image, s.table, s.coat_NoV, s.coat_roughness),
                                  s.coat_ior, 0.5)
    b.frame("Coat: albedo and what it lets through")
    albedo = ggx.dielectric_albedo(b, (1.0, 1.0, 1.0), lobe, s.compensation, s.variant)
    through = _transmittance(b, s, albedo)
    b.frame("Coat: EEVEE closure")
    color = b.scale(b.vmath("DIVIDE", albedo, lobe.E_eevee_floored, label="/ E_eevee"),
                    s.coat_weight, "coat colour")
    coat = b.node("ShaderNodeBsdfGlossy", "Coat",
                  {"Color": weighted(b, color, above.reaching, "coat colour, weighted"),
                   "Roughness": s.coat_roughness, "Normal": s.coat_N}, distribution="GGX")
    return Layer([coat.outputs[0]], weighted(b, through, above.reaching, "under the coat, weighted"))


def _transmittance(b, s, albedo):
    """What reaches the layers under the coat: (1 - w max(coat albedo)), as Cycles'
    closure_layering_weight, times mix(1, tint^(1/cos_t), w), the tint's absorption
    along the refracted path."""
    reflected = b.math("MULTIPLY", s.coat_weight, ggx.max_channel(b, albedo, "coat albedo"))
    kept = b.math("SUBTRACT", 1.0, reflected, clamp=True, label="1 - coat reflection")
    NoV2 = b.math("MULTIPLY", s.coat_NoV, s.coat_NoV)
    inv_ior2 = b.math("DIVIDE", 1.0, b.math("MULTIPLY", s.coat_ior, s.coat_ior))
    cos_t = b.math("SQRT", b.math("SUBTRACT", 1.0, b.math("MULTIPLY", inv_ior2,
                                                          b.math("SUBTRACT", 1.0, NoV2))),
                   label="cos refracted")
    depth = b.math("DIVIDE", 1.0, b.math("MAXIMUM", cos_t, 1e-3), label="optical depth")
    absorbed = b.node("ShaderNodeGamma", "tint ^ depth", [s.coat_tint, depth]).outputs[0]
    tint = b.mix("RGBA", s.coat_weight, (1.0, 1.0, 1.0, 1.0), absorbed, label="coat absorption")
    return b.scale(tint, kept, "under the coat")
