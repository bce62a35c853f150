"""Transmission (glass) beside the dielectric: Cycles' Multiscatter GGX glass, compensated with
the glass's own tables (``luts/shading.glass``). With c = sqrt(base colour) the refraction's tint
and k = 1 + Fms (1/E_g - 1), Fms = Favg Eavg_g / (1 - Favg (1 - Eavg_g)) (Cycles'
``microfacet_ggx_preserve_energy``), Favg = c (the dielectric's Favg where c is black):

    reflection  = E (F0 tint (1 - s) + s) k                      (the dielectric's Fresnel)
    refraction  = (E_g - E (F0 (1 - s) + s)) (1 - F0 tint) / (1 - F0) c k

at its surface. EEVEE's refraction closure stands for the whole solid, entering and leaving (it
squares the closure's colour for that, and its Principled feeds it sqrt(base colour)), so the node
tints the refraction c at both interfaces, c^2 = base colour, times the interior's M(c)
(``luts.shading.glass_interior``): each interface the light meets inside keeps e = E_in + Fms
(1 - E_in) of it, t = T_in / E_in leaving; the first meeting at the angle the view's N.V sends the
light in at (e1, t1), the later ones with the light spread (M_avg = t e / (1 - (1 - t) e)),
M = e1 (t1 + (1 - t1) M_avg), 1 for a white glass (which in a furnace reads 1) and for a smooth one.

each weighted by (1 - metallic) x transmission x what reaches it. A Glass BSDF (``tinted glass``)
is the same glass with c its colour, which also tints the reflection. The reflection joins the base
layer's glossy closure (one GGX closure, as EEVEE's Principled builds it); the base layer draws
the refraction beside its diffuse, since EEVEE renders a refraction closure's colour by what lies
beside it (``specular.py``). The dielectric and diffuse keep the rest."""

import itertools

from . import Layer, ggx
from .. import compat
from ...luts.shading import (GLASS_CYCLES_LOSS_X, GLASS_FIRST_LOSS, GLASS_FIRST_TRANSMITTED, GLASS_INSIDE_LOSS,
                             GLASS_INSIDE_X, GLASS_OUTSIDE_TRANSMISSION)


def layer(b, s, above):
    if "transmission" not in s.lobes:
        return None
    lobe = s.glass_lobe
    b.frame("Transmission: compensated glass")
    E_g = ggx.glass_albedo(b, s.image, s.table, lobe)
    k_g = b.math("SUBTRACT", b.math("DIVIDE", 1.0, b.math("MAXIMUM", E_g, ggx.E_MIN), label="1/E_g"), 1.0,
                 label="1/E_g - 1")
    Eavg_g = ggx.glass_average(b, s.image, s.table, lobe)
    tint, solid = _tints(b, s)
    F0_tint, reflected = ggx.dielectric_single(b, s.specular_tint, lobe)
    # Favg = c, the dielectric's where c is black (Cycles' generalized Schlick set-up)
    black = b.math("LESS_THAN", ggx.max_channel(b, tint, "c"), 1e-8, label="c black")
    Favg = b.mix("VECTOR", black, tint, ggx.dielectric_average(b, lobe, F0_tint), label="Favg (glass)")
    k = ggx.compensation(b, tint, Favg, k_g, Eavg_g, s.compensation, s.variant)
    untinted = b.math("MULTIPLY", lobe.E, b.math("MULTIPLY_ADD", lobe.F0, b.math("SUBTRACT", 1.0, lobe.s), lobe.s),
                      label="reflection, untinted")
    reflection = _inside_reflection(b, s, untinted)
    reflected = b.vmath("ADD", reflected, b.math("SUBTRACT", reflection, untinted), label="+ total internal reflection")
    refracted = b.math("SUBTRACT", E_g, reflection, clamp=True, label="T = E_g - reflection")
    # a Specular Tint lowers F0, and what it does not reflect refracts: T (1 - F0 tint) / (1 - F0)
    not_reflected = b.vmath("MAXIMUM", b.vmath("MULTIPLY_ADD", F0_tint, (-1.0, -1.0, -1.0), (1.0, 1.0, 1.0)),
                            (0.0, 0.0, 0.0), label="1 - F0 tint >= 0")
    kept = b.vmath("DIVIDE", not_reflected, b.math("SUBTRACT", 1.0, lobe.F0), label="(1 - F0 tint) / (1 - F0)")
    # EEVEE's refraction closure stands for the solid, both its interfaces: tinted c at each
    refracted = b.vmath("MULTIPLY", b.scale(kept, refracted), solid, label="refraction x c^2")
    with b.new_frame("Transmission: the solid's interior"):
        interior = _interior(b, s, lobe, tint, tint if "tinted glass" in s.lobes else None)
    refracted = b.vmath("MULTIPLY", refracted, interior, label="refraction x c^2 M(c)")
    share = s.transmission
    if "metal" in s.lobes:
        share = b.math("MULTIPLY", share, s.not_metallic, label="(1 - metallic) t")
    if "tinted glass" in s.lobes:
        reflected = b.vmath("MULTIPLY", reflected, tint, label="reflection x c")
    weight = b.scale(k, share, label="k x share")
    if above.reaching is not None:
        weight = b.vmath("MULTIPLY", weight, above.reaching, label="k x share x reaching")
    return Layer([], glossy=b.vmath("MULTIPLY", reflected, weight, label="glass reflection"),
                 refraction=b.vmath("MULTIPLY", refracted, weight, label="glass refraction"))


def _tints(b, s):
    """(c, the tint at each interface; c^2, the solid's): c = sqrt(base colour) for the
    Principled's glass; the colour itself for a Glass BSDF (``tinted glass``), which also tints
    its reflection by it (``generalized_schlick_bsdf`` with reflection and transmission tint = colour)."""
    if "tinted glass" in s.lobes:
        c = s.clamped_base_color
        return c, b.vmath("MULTIPLY", c, c, label="c^2")
    return ggx.sqrt_color(b, s.clamped_base_color, "c = sqrt(base colour)"), s.clamped_base_color


def _interior(b, s, lobe, c, reflection_tint=None):
    """M(c), what the solid's interior keeps of the light it refracts (``luts.shading.
    glass_interior``): the first meeting inside (E1, t1) from its fits in N.V, roughness and
    x = 1/eta, the spread light after it (Ebar_in, Tbar_in) from theirs in roughness and x, Fms
    scaled by the Compensation amount as every lobe's; 1 where the IOR is below 1. A Glass BSDF
    tints every reflection inside by ``reflection_tint`` too: each bounce back in keeps r e."""
    x = b.math("DIVIDE", 1.0, lobe.eta, label="x = 1/eta")
    x = b.math("MINIMUM", b.math("MAXIMUM", x, GLASS_INSIDE_X[0]), GLASS_INSIDE_X[1], label="x in the fit's range")
    r = s.roughness
    r2 = b.math("MULTIPLY", r, r, label="r^2")
    spread_loss, T_out, _ = _side_by_side(b, (GLASS_INSIDE_LOSS, GLASS_OUTSIDE_TRANSMISSION), (r, x),
                                          "(1 - Ebar_in) / r^2, Tbar_out")
    E = b.math("MAXIMUM", b.math("SUBTRACT", 1.0, b.math("MULTIPLY", spread_loss, r2, label="1 - Ebar_in"), clamp=True),
               ggx.E_MIN, label="Ebar_in")
    T = b.math("MULTIPLY", T_out, b.math("MULTIPLY", x, x), label="Tbar_in = Tbar_out / eta^2")
    t = b.math("DIVIDE", T, E, label="t = Tbar_in / Ebar_in")
    mu = b.math("ADD", s.NoV, 0.0, clamp=True, label="N.V in [0, 1]")
    t1, first_loss, _ = _side_by_side(b, (GLASS_FIRST_TRANSMITTED, GLASS_FIRST_LOSS), (mu, r, x), "t1, (1 - E1) / r^2")
    t1 = b.math("ADD", t1, 0.0, clamp=True, label="t1 in [0, 1]")
    kept = _kept_per_meeting(b, r, r2, lobe, t, t1)
    Fms = b.vmath("DIVIDE", b.scale(c, E), b.vmath("MULTIPLY_ADD", c, b.math("SUBTRACT", E, 1.0), (1.0, 1.0, 1.0)),
                  label="Fms = c E / (1 - c (1 - E))")
    Fms = b.scale(Fms, s.compensation, label="Fms amount")
    e = b.vmath("MULTIPLY_ADD", Fms, b.math("SUBTRACT", 1.0, E), E, label="E + Fms amount (1 - E)")
    e = b.scale(e, kept, label="e = (E + Fms amount (1 - E)) k")
    bounced = e if reflection_tint is None else b.vmath("MULTIPLY", e, reflection_tint, label="r e")
    left = b.vmath("MULTIPLY_ADD", bounced, b.math("SUBTRACT", t, 1.0), (1.0, 1.0, 1.0), label="1 - (1 - t) r e")
    M_avg = b.vmath("DIVIDE", b.scale(e, t), left, label="M_avg = t e / (1 - (1 - t) e)")
    E1 = b.math("MAXIMUM", b.math("SUBTRACT", 1.0, b.math("MULTIPLY", first_loss, r2, label="1 - E1"), clamp=True),
                ggx.E_MIN, label="E1")
    e1 = b.vmath("MULTIPLY_ADD", Fms, b.math("SUBTRACT", 1.0, E1), E1, label="E1 + Fms amount (1 - E1)")
    e1 = b.scale(e1, kept, label="e1 = (E1 + Fms amount (1 - E1)) k")
    if reflection_tint is not None:
        M_avg = b.vmath("MULTIPLY", M_avg, reflection_tint, label="r M_avg")
    stays = b.vmath("MULTIPLY_ADD", M_avg, b.math("SUBTRACT", 1.0, t1), t1, label="t1 + (1 - t1) r M_avg")
    M = b.vmath("MULTIPLY", e1, stays, label="M = e1 (t1 + (1 - t1) M_avg)")
    bubble = b.math("LESS_THAN", s.ior, 1.0, label="IOR < 1")
    return b.mix("VECTOR", bubble, M, (1.0, 1.0, 1.0), label="M (1 below IOR 1)")


def _kept_per_meeting(b, r, r2, lobe, t, t1):
    """k = w^(1/N), what each meeting inside keeps of Cycles' own loss w at high IOR
    (``luts.shading.glass_cycles_kept`` with this release's ``compat.GLASS_CYCLES_LOSS``), over
    the N = 1 + (1 - t1) / t meetings a white light makes (``shading._kept_per_meeting``)."""
    x = b.math("DIVIDE", 1.0, lobe.eta)
    x = b.math("MINIMUM", b.math("MAXIMUM", x, GLASS_CYCLES_LOSS_X[0]), GLASS_CYCLES_LOSS_X[1],
               label="x in the loss fit's range")
    loss = _side_by_side(b, (compat.GLASS_CYCLES_LOSS,), (r, x), "Cycles' loss inside / r^2")[0]
    w = b.math("SUBTRACT", 1.0, b.math("MULTIPLY", loss, r2), clamp=True, label="w = 1 - r^2 loss")
    meetings = b.math("ADD", b.math("DIVIDE", b.math("SUBTRACT", 1.0, t1), b.math("MAXIMUM", t, 1e-3)), 1.0,
                      label="N = 1 + (1 - t1) / t")
    return b.math("POWER", w, b.math("DIVIDE", 1.0, meetings), label="k = w^(1/N)")


def _side_by_side(b, fits, variables, label):
    """Up to three polynomial fits (coefficients nested a variable a level, the last variable
    innermost; a fit of lower degree padded with zeros), one a component of a vector, by Horner's
    rule in each variable: their values, x, y, z."""
    def stacked(parts, depth):
        if depth == len(variables):
            return tuple(parts) + (0.0,) * (3 - len(parts))
        parts = [() if isinstance(part, (int, float)) else part for part in parts]  # 0: no terms here
        return [stacked(inner, depth + 1) for inner in itertools.zip_longest(*parts, fillvalue=0.0)]

    def horner(coefficients, rest):
        if not rest:
            return coefficients
        value = None
        for inner in reversed(coefficients):
            term = horner(inner, rest[1:])
            value = term if value is None else b.vmath("MULTIPLY_ADD", value, rest[0], term)
        return value
    return b.node("ShaderNodeSeparateXYZ", label, [horner(stacked(fits, 0), variables)]).outputs


def _inside_reflection(b, s, table_reflection):
    """The reflection of a glass of IOR below 1 (light leaving the denser side). The table holds
    the IOR's inverse, which misses total internal reflection; the exact Fresnel at N.V (Walter
    et al. 2007, eq. 22, cos_t^2 = 1 - (1 - N.V^2) / IOR^2, 1 where that is negative) is the
    smooth surface's. The reflection moves from the second at roughness 0 to the first at 1,
    linearly: a heuristic (Cycles tabulates that side apart), against the lobe integral with
    total internal reflection a mean error of 0.085 at IOR 0.75 (0.035 at 0.9, 0.135 at 0.6;
    the table alone 0.37, 0.21, 0.48), 0.34 at most."""
    NoV = b.math("MAXIMUM", s.NoV, 0.0, clamp=True, label="N.V in [0, 1]")
    eta = b.math("MINIMUM", s.ior, 1.0, label="IOR <= 1")
    sin_t2 = b.math("DIVIDE", b.math("SUBTRACT", 1.0, b.math("MULTIPLY", NoV, NoV)), b.math("MULTIPLY", eta, eta),
                    label="sin_t^2")
    cos_t = b.math("SQRT", b.math("SUBTRACT", 1.0, sin_t2, clamp=True), label="cos_t")
    # the IOR is the far medium's over the near one's: r_s = (N.V - IOR cos_t) / (N.V + IOR cos_t),
    # r_p = (IOR N.V - cos_t) / (IOR N.V + cos_t)
    a, c = b.math("MULTIPLY", eta, NoV), b.math("MULTIPLY", eta, cos_t)
    rp = b.math("DIVIDE", b.math("SUBTRACT", cos_t, a), b.math("MAXIMUM", b.math("ADD", cos_t, a), 1e-6), label="r_p")
    rs = b.math("DIVIDE", b.math("SUBTRACT", NoV, c), b.math("MAXIMUM", b.math("ADD", NoV, c), 1e-6), label="r_s")
    F = b.math("MULTIPLY", b.math("ADD", b.math("MULTIPLY", rs, rs), b.math("MULTIPLY", rp, rp)), 0.5, label="F")
    F = b.mix("FLOAT", b.math("GREATER_THAN", sin_t2, 1.0, label="total internal reflection"), F, 1.0,
              label="F (IOR below 1)")
    smooth = b.math("SUBTRACT", 1.0, s.roughness, label="1 - roughness")
    weight = b.math("MULTIPLY", smooth, b.math("LESS_THAN", s.ior, 1.0, label="IOR < 1"), label="exact share")
    return b.mix("FLOAT", weight, table_reflection, F, label="reflection (IOR below 1)")

