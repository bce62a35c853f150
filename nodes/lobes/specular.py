"""The base layer: metal (or a Glossy BSDF's coloured GGX) and dielectric specular and the
glass's reflection in one GGX closure (EEVEE applies its albedo once), the diffuse (and
subsurface) beneath the dielectric's specular, receiving what it does not reflect; the sheen's
colour joins that diffuse closure, as in EEVEE's Principled; the glass's refraction beside them."""

from ...luts.shading import F82_MOMENT_AVERAGE, F82_SCALE, F82_SCHLICK, SCHLICK_EDGE_AVERAGE
from .. import compat
from . import Layer, ggx, weighted


def layer(b, s, above):
    metal, dielectric = bool({"metal", "glossy"} & s.lobes), "dielectric" in s.lobes
    reaching, shaders = above.reaching, []
    if metal or dielectric:
        lobe, specular, dielectric_albedo = _albedo(b, s, metal, dielectric)
        if s.stretch is not None:
            specular = b.scale(specular, s.stretch, label="specular, stretched")
        shaders.append(_glossy(b, s, lobe, weighted(b, specular, reaching, "specular reaching"),
                               above.glossy, metal, dielectric))
    elif above.glossy is not None:  # a pure glass: its reflection alone
        shaders.append(_glossy(b, s, s.lobe, None, above.glossy, False, False))
    diffuse_color, beneath = above.diffuse, above.diffuse  # beneath: every diffuse colour
    if dielectric:
        kept = b.math("SUBTRACT", 1.0, ggx.max_channel(b, dielectric_albedo, "dielectric albedo"),
                      clamp=True, label="1 - specular")
        share = _dielectric_share(b, s)
        if share is not None:
            kept = b.math("MULTIPLY", kept, share, label="dielectric share, kept")
        albedo = weighted(b, b.scale(s.base_color, kept, "diffuse albedo"), reaching, "diffuse colour")
        if s.rough_diffuse is not None:
            albedo = b.vmath("MULTIPLY", albedo, s.rough_diffuse, label="diffuse colour, rough")
        beneath = albedo if above.diffuse is None else b.vmath("ADD", albedo, above.diffuse, label="+ sheen")
        subsurface = s.diffuse_and_subsurface(albedo)
        if subsurface is not None:  # the sheen's colour, if any, stays a diffuse closure of its own
            shaders.append(subsurface)
        else:
            diffuse_color = beneath
    if diffuse_color is not None:
        b.frame("Base layer: diffuse closure")
        shaders.append(b.node("ShaderNodeBsdfDiffuse", "Diffuse", {"Color": diffuse_color, "Normal": s.N}).outputs[0])
    if above.refraction is not None:
        shaders.append(_refraction(b, s, above.refraction, beneath))
    return Layer(shaders)


def _refraction(b, s, albedo, beside):
    """The Refraction closure EEVEE renders at ``albedo`` beside a diffuse closure of colour
    ``beside`` (None: no diffuse closure). EEVEE squares a refraction's colour t, and beside a
    diffuse d draws t t (a_t + a_d) / a_t, a the mean of a colour, or on 4.2 2 t t
    (``compat.EEVEE_SHARES_REFRACTION_BY_WEIGHT``; EEVEE's Principled feeds it sqrt(base colour)
    for the square). So t = sqrt(albedo) / q: q = 1 alone; (beta + sqrt(beta^2 + 4)) / 2,
    beta = a_d / mean(sqrt albedo), beside a diffuse; sqrt 2 beside one on 4.2."""
    b.frame("Base layer: the glass's refraction (colour = what EEVEE renders at its albedo)")
    color = ggx.sqrt_color(b, albedo, "sqrt refraction")
    if beside is not None and not compat.EEVEE_SHARES_REFRACTION_BY_WEIGHT:
        color = b.scale(color, 0.5 ** 0.5, label="sqrt refraction / sqrt 2")
    elif beside is not None:
        beta = b.math("DIVIDE", ggx.mean_channel(b, beside, "diffuse"),
                      b.math("MAXIMUM", ggx.mean_channel(b, color, "sqrt refraction"), 1e-6), label="beta")
        q = b.math("MULTIPLY", b.math("ADD", beta, b.math("SQRT", b.math("MULTIPLY_ADD", beta, beta, 4.0))), 0.5,
                   label="q")
        color = b.scale(color, b.math("DIVIDE", 1.0, q, label="1 / q"), label="sqrt refraction / q")
    refraction = b.node("ShaderNodeBsdfRefraction", "Refraction (glass)",
                        {"Color": color, "Roughness": s.roughness, "IOR": s.ior,
                         "Normal": s.N}, distribution="GGX")
    return refraction.outputs[0]


def _albedo(b, s, metal, dielectric):
    """(the table values, the specular albedo of metal and dielectric together, the
    dielectric's own or None)."""
    lobe = s.dielectric_lobe if dielectric else s.lobe
    b.frame("Base layer: compensated metal and dielectric albedo")
    metal_albedo = _metal_albedo(b, s, lobe) if metal else None
    if not dielectric:
        if "transmission" in s.lobes:  # a metal beside a glass (Transmission Weight 1): its share
            metal_albedo = b.scale(metal_albedo, s.metallic, label="metallic x metal")
        return lobe, metal_albedo, None
    dielectric_albedo = ggx.dielectric_albedo(b, s.specular_tint, lobe, s.compensation, s.variant)
    if s.film_ratio is not None:
        dielectric_albedo = b.vmath("MULTIPLY", dielectric_albedo, s.film_ratio, label="dielectric, filmed")
    dielectric_part = dielectric_albedo
    if "transmission" in s.lobes:
        dielectric_part = b.scale(dielectric_albedo, s.not_transmitted, label="(1 - t) dielectric")
    if metal:
        return lobe, b.mix("VECTOR", s.metallic, dielectric_part, metal_albedo, label="specular albedo"), \
            dielectric_albedo
    return lobe, dielectric_part, dielectric_albedo


def _glossy(b, s, lobe, specular, glass, metal, dielectric):
    """The one GGX closure of the base layer's ``specular`` and the ``glass``'s reflection
    (albedos already weighted by what reaches them; either may be None)."""
    b.frame("Base layer: EEVEE closures (colour = target albedo / what EEVEE applies)")
    target = glass if specular is None else specular
    if specular is not None and glass is not None:
        target = b.vmath("ADD", specular, glass, label="+ glass reflection")
    glossy_color = b.vmath("DIVIDE", target, lobe.E_eevee_floored, label="glossy colour (/ E_eevee)")
    carried = " + ".join(name for name, used in (("glossy" if "glossy" in s.lobes else "metal", metal),
                                                 ("dielectric", dielectric),
                                                 ("glass", glass is not None)) if used)
    return b.node("ShaderNodeBsdfGlossy", f"Specular ({carried})",
                  {"Color": glossy_color, "Roughness": s.base_roughness, "Normal": s.N}, distribution="GGX").outputs[0]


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
    albedo - b C, Favg - b/126 (luts/shading.py derives both). A Glossy BSDF's Fresnel is its
    colour at every angle (Cycles' ``microfacet_multi_ggx_aniso`` weighted by it): albedo
    colour E, Favg = colour."""
    if "glossy" in s.lobes:
        b.frame("Base layer: the Glossy BSDF's colour, its Fresnel at every angle")
        factor = ggx.compensation(b, s.base_color, s.base_color, lobe.k, lobe.Eavg, s.compensation, s.variant)
        return b.vmath("MULTIPLY", b.scale(s.base_color, lobe.E, label="colour E"), factor, label="glossy albedo")
    single = b.vmath("MULTIPLY_ADD", s.base_color, lobe.A, lobe.B, label="F0 A + B")
    Favg = b.vmath("MULTIPLY_ADD", s.base_color, 1.0 - SCHLICK_EDGE_AVERAGE, SCHLICK_EDGE_AVERAGE,
                   label="Favg (metal)")
    tint = s.specular_tint if "edge tint" in s.lobes else None
    if tint is not None:
        F82_schlick = b.vmath("MULTIPLY_ADD", s.base_color, 1.0 - F82_SCHLICK, F82_SCHLICK,
                              label="Schlick at 82 deg")
        untinted = b.vmath("SUBTRACT", (1.0, 1.0, 1.0), tint, label="1 - tint")
        f82 = b.scale(b.vmath("MULTIPLY", F82_schlick, untinted), F82_SCALE, label="b (F82 factor)")
        C = ggx.f82_moment(b, s.image, s.table, lobe)
        single = b.vmath("MULTIPLY_ADD", f82, b.math("MULTIPLY", C, -1.0, label="-C"), single,
                         label="F0 A + B - b C")
        Favg = b.vmath("MULTIPLY_ADD", f82, -F82_MOMENT_AVERAGE, Favg, label="Favg - b/126")
    film = s.metal_film_difference(tint)
    if film is not None:  # the film's change at the lobe's mean V.H, over the lobe (its albedo E)
        single = b.vmath("MULTIPLY_ADD", film, lobe.E, single, label="+ film change x E")
    factor = ggx.compensation(b, s.base_color, Favg, lobe.k, lobe.Eavg, s.compensation, s.variant)
    return b.vmath("MULTIPLY", single, factor, label="metal albedo")
