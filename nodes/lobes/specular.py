"""The base layer: metal and dielectric specular in one GGX closure (EEVEE applies its albedo
once), the diffuse (and subsurface) beneath the dielectric's specular, receiving what it does
not reflect; the sheen's colour joins that diffuse closure, as in EEVEE's Principled."""

from ...luts.shading import F82_SCALE, F82_SCHLICK
from . import Layer, anisotropy, ggx, glass_holds_the_base, subsurface, thin_film, weighted


def layer(b, s, above):
    metal, dielectric = "metal" in s.lobes, "dielectric" in s.lobes
    if glass_holds_the_base(s.lobes):  # EEVEE 4.2: the glass Principled draws them (transmission.py)
        metal = dielectric = False
    reaching, shaders = above.reaching, []
    if metal or dielectric:
        lobe, specular, dielectric_albedo = _albedo(b, s, metal, dielectric)
        if "anisotropic" in s.lobes:
            specular = b.scale(specular, anisotropy.factor(b, s), label="specular, stretched")
        shaders.append(_glossy(b, s, lobe, specular, reaching, metal, dielectric))
    diffuse_color = above.diffuse
    if dielectric:
        kept = b.math("SUBTRACT", 1.0, ggx.max_channel(b, dielectric_albedo, "dielectric albedo"),
                      clamp=True, label="1 - specular")
        share = _dielectric_share(b, s)
        if share is not None:
            kept = b.math("MULTIPLY", kept, share, label="dielectric share, kept")
        beneath = subsurface.diffuse_and_subsurface(b, s, kept, reaching)
        if beneath is not None:
            shaders.append(beneath)  # the sheen's colour, if any, stays a diffuse closure of its own
        else:
            diffuse_color = weighted(b, b.scale(s.base_color, kept, "diffuse albedo"), reaching, "diffuse colour")
            if above.diffuse is not None:
                diffuse_color = b.vmath("ADD", diffuse_color, above.diffuse, label="+ sheen")
    if diffuse_color is not None:
        b.frame("Base layer: diffuse closure")
        shaders.append(b.node("ShaderNodeBsdfDiffuse", "Diffuse", {"Color": diffuse_color, "Normal": s.N}).outputs[0])
    return Layer(shaders)


def _albedo(b, s, metal, dielectric):
    """(the table values, the specular albedo of metal and dielectric together, the
    dielectric's own or None)."""
    b.frame("Base layer: table lookups")
    lobe = ggx.lookup(b, s.image, s.table, s.NoV, s.roughness)
    if dielectric:
        ggx.dielectric_fresnel(b, s.image, s.table, lobe, s.ior, s.specular_level)
    b.frame("Base layer: compensated metal and dielectric albedo")
    metal_albedo = _metal_albedo(b, s, lobe) if metal else None
    if not dielectric:
        return lobe, metal_albedo, None
    dielectric_albedo = ggx.dielectric_albedo(b, s.specular_tint, lobe, s.compensation, s.variant)
    if "thin film" in s.lobes:
        dielectric_albedo = b.vmath("MULTIPLY", dielectric_albedo, thin_film.ratio(b, s), label="dielectric, filmed")
    dielectric_part = dielectric_albedo
    if "transmission" in s.lobes:
        dielectric_part = b.scale(dielectric_albedo, s.not_transmitted, label="(1 - t) dielectric")
    if metal:
        return lobe, b.mix("VECTOR", s.metallic, dielectric_part, metal_albedo, label="specular albedo"), \
            dielectric_albedo
    return lobe, dielectric_part, dielectric_albedo


def _glossy(b, s, lobe, specular, reaching, metal, dielectric):
    b.frame("Base layer: EEVEE closures (colour = target albedo / what EEVEE applies)")
    glossy_color = weighted(b, b.vmath("DIVIDE", specular, lobe.E_eevee_floored, label="/ E_eevee"),
                            reaching, "glossy colour")
    carried = " + ".join(name for name, used in (("metal", metal), ("dielectric", dielectric)) if used)
    return b.node("ShaderNodeBsdfGlossy", f"Specular ({carried})",
                  {"Color": glossy_color, "Roughness": s.roughness, "Normal": s.N}, distribution="GGX").outputs[0]


def _dielectric_share(b, s):
    """What of the base the dielectric holds, (1 - metallic) (1 - transmission), or None: all."""
    share = None
    if "metal" in s.lobes:
        share = s.not_metallic
    if "transmission" in s.lobes:
        rest = s.not_transmitted
        share = rest if share is None else b.math("MULTIPLY", share, rest, label="x (1 - t)")
    return share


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
