"""The base layer: metal and dielectric specular in one GGX closure (EEVEE applies its albedo
once), the diffuse beneath the dielectric's specular, receiving what it does not reflect."""

from ...luts.shading import F82_SCALE, F82_SCHLICK
from . import Layer, ggx, weighted


def layer(b, s, reaching):
    metal, dielectric = "metal" in s.lobes, "dielectric" in s.lobes
    b.frame("Base layer: table lookups")
    lobe = ggx.lookup(b, s.image, s.table, s.NoV, s.roughness)
    if dielectric:
        ggx.dielectric_fresnel(b, s.image, s.table, lobe, s.ior, s.specular_level)
    b.frame("Base layer: compensated metal and dielectric albedo")
    if metal:
        metal_albedo = _metal_albedo(b, s, lobe)
    if dielectric:
        dielectric_albedo = ggx.dielectric_albedo(b, s.specular_tint, lobe, s.compensation, s.variant)
    if metal and dielectric:
        specular = b.mix("VECTOR", s.metallic, dielectric_albedo, metal_albedo, label="specular albedo")
    else:
        specular = metal_albedo if metal else dielectric_albedo
    b.frame("Base layer: EEVEE closures (colour = target albedo / what EEVEE applies)")
    glossy_color = weighted(b, b.vmath("DIVIDE", specular, lobe.E_eevee_floored, label="/ E_eevee"),
                            reaching, "glossy colour")
    carried = " + ".join(lobe for lobe, used in (("metal", metal), ("dielectric", dielectric)) if used)
    glossy = b.node("ShaderNodeBsdfGlossy", f"Specular ({carried})",
                    {"Color": glossy_color, "Roughness": s.roughness, "Normal": s.N}, distribution="GGX")
    shaders = [glossy.outputs[0]]
    if dielectric:
        kept = b.math("SUBTRACT", 1.0, ggx.max_channel(b, dielectric_albedo, "dielectric albedo"),
                      clamp=True, label="1 - specular")
        if metal:
            kept = b.math("MULTIPLY", kept, b.math("SUBTRACT", 1.0, s.metallic))
        diffuse_color = weighted(b, b.scale(s.base_color, kept, "diffuse albedo"), reaching, "diffuse colour")
        diffuse = b.node("ShaderNodeBsdfDiffuse", "Diffuse", {"Color": diffuse_color, "Normal": s.N})
        shaders.append(diffuse.outputs[0])
    return Layer(shaders)


def _metal_albedo(b, s, lobe):
    """Schlick metal, F0 = base colour, F90 = 1: albedo F0 A + B, Favg = F0 + (1 - F0)/21.
    With an edge tint, Cycles' F82 tint subtracts b V.H (1 - V.H)^6 from the Fresnel:
    albedo - b C, Favg - b/126 (luts/shading.py derives both)."""
    single = b.vmath("MULTIPLY_ADD", s.base_color, lobe.A, lobe.B, label="F0 A + B")
    Favg = b.vmath("MULTIPLY_ADD", s.base_color, 20.0 / 21.0, 1.0 / 21.0, label="Favg (metal)")
    if "edge tint" in s.lobes:
        F82_schlick = b.vmath("MULTIPLY_ADD", s.base_color, 1.0 - F82_SCHLICK, F82_SCHLICK,
                              label="Schlick at 82 deg")
        untinted = b.vmath("SUBTRACT", (1.0, 1.0, 1.0), s.specular_tint, label="1 - tint")
        f82 = b.scale(b.vmath("MULTIPLY", F82_schlick, untinted), F82_SCALE, label="b (F82 factor)")
        C = ggx.f82_moment(b, s.image, s.table, lobe)
        single = b.vmath("MULTIPLY_ADD", f82, b.math("MULTIPLY", C, -1.0, label="-C"), single,
                         label="F0 A + B - b C")
        Favg = b.vmath("MULTIPLY_ADD", f82, -1.0 / 126.0, Favg, label="Favg - b/126")
    factor = ggx.compensation(b, s.base_color, Favg, lobe, s.compensation, s.variant)
    return b.vmath("MULTIPLY", single, factor, label="metal albedo")
