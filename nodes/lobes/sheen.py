"""Sheen, the top layer. EEVEE has no sheen closure: as its Principled does, the sheen's
colour (weight x tint x the sheen albedo) joins the diffuse closure and the layers beneath
receive 1 - max(that colour), as Cycles' ``closure_layering_weight``. The albedo is Cycles'
(``luts/sheen.py``: a cubic-over-cubic fitted to Cycles' renders), not EEVEE's hand fit, which
is 30% under it at normal incidence."""

from ...luts import sheen
from . import Layer, ggx, weighted


def layer(b, s, above):
    if "sheen" not in s.lobes:
        return None
    b.frame("Sheen: Cycles' albedo, into the diffuse closure")
    NoV = b.math("ADD", _sheen_NoV(b, s), 0.0, clamp=True, label="N.V (sheen) in [0, 1]")
    P = _polynomial(b, sheen.P, s.sheen_roughness, NoV, "P")
    Q = _polynomial(b, sheen.Q, s.sheen_roughness, NoV, "Q")
    albedo = b.math("DIVIDE", P, Q, clamp=True, label="sheen albedo")
    color = b.scale(s.sheen_tint, b.math("MULTIPLY", s.sheen_weight, albedo), label="sheen colour")
    kept = b.math("MAXIMUM", b.math("SUBTRACT", 1.0, ggx.max_channel(b, color, "sheen colour")), 0.0,
                  label="1 - sheen")
    return Layer([], weighted(b, kept, above.reaching, "under the sheen"),
                 weighted(b, color, above.reaching, "sheen colour, weighted"))


def _sheen_NoV(b, s):
    """N.V; under a coat EEVEE and Cycles bend the sheen's normal towards the coat's by the
    coat weight."""
    if "coat" not in s.lobes:
        return s.NoV
    bent = b.mix("VECTOR", s.coat_weight, s.N, s.coat_N, label="N towards coat N")
    N = b.vmath("NORMALIZE", bent, label="sheen normal")
    return b.vmath("DOT_PRODUCT", N, s.geometry["Incoming"], label="N.V (sheen)")


def _polynomial(b, coefficients, r, NoV, label):
    """sum of c_ij r^i N.V^j ({(i, j): c}), by Horner's rule in r over Horner's rule in N.V."""
    degree = max(i + j for i, j in coefficients)
    in_r = None
    for i in range(degree, -1, -1):
        in_NoV = None
        for j in range(degree - i, -1, -1):
            c = coefficients.get((i, j), 0.0)
            in_NoV = c if in_NoV is None else b.math("MULTIPLY_ADD", in_NoV, NoV, c)
        in_r = in_NoV if in_r is None else b.math("MULTIPLY_ADD", in_r, r, in_NoV)
    in_r.node.label = label
    return in_r
