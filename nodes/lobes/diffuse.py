"""Rough diffuse (Diffuse Roughness), beneath the dielectric's specular. EEVEE draws the diffuse
Lambertian, whatever the roughness; Cycles (5.1 on, ``compat.CYCLES_DIFFUSE_IS_EON``) renders
Fujii's Oren-Nayar with EON's multiple scattering, which reflects less than rho for a colour
(``luts/diffuse.py``): a grey 0.2 at roughness 1 reads 0.82 of rho at normal incidence. The
node gives the diffuse closure that albedo; the lobe's shape (flatter, retroreflective) stays
EEVEE's."""

import math

from ...luts.diffuse import G_AVERAGE, OREN_NAYAR_C


def factor(b, s):
    """The rough diffuse's directional albedo over rho, per channel (rho the base colour)."""
    b.frame("Rough diffuse: Cycles' Oren-Nayar albedo (EON)")
    mu = b.math("MAXIMUM", s.NoV, 1e-6, label="N.V floored")
    theta = b.math("ARCCOSINE", mu, label="theta")
    sin = b.math("SQRT", b.math("MULTIPLY_ADD", mu, b.math("MULTIPLY", mu, -1.0), 1.0), label="sin theta")
    first = b.math("MULTIPLY", sin, b.math("SUBTRACT", b.math("SUBTRACT", theta, 2 / 3),
                                           b.math("MULTIPLY", sin, mu)), label="sin (theta - 2/3 - sin cos)")
    sin3 = b.math("MULTIPLY", sin, b.math("MULTIPLY", sin, sin), label="sin^3")
    second = b.math("MULTIPLY", b.math("DIVIDE", sin, mu, label="tan theta"),
                    b.math("MULTIPLY", b.math("SUBTRACT", 1.0, sin3), 2 / 3), label="2/3 tan (1 - sin^3)")
    G = b.math("ADD", first, second, label="G(N.V)")
    sigma = s.diffuse_roughness
    norm = b.math("DIVIDE", 1.0, b.math("MULTIPLY_ADD", sigma, OREN_NAYAR_C, math.pi), label="1 / (pi + C sigma)")
    E = b.math("MULTIPLY", b.math("MULTIPLY_ADD", sigma, G, math.pi), norm, label="E_FON")
    Eavg = b.math("MULTIPLY", b.math("MULTIPLY_ADD", sigma, G_AVERAGE, math.pi), norm, label="Eavg_FON")
    rho = s.clamped_base_color
    lost = b.math("SUBTRACT", 1.0, Eavg, label="1 - Eavg")
    denominator = b.vmath("MULTIPLY_ADD", rho, b.math("MULTIPLY", lost, -1.0), (1.0, 1.0, 1.0),
                          label="1 - rho (1 - Eavg)")
    ms_ratio = b.vmath("DIVIDE", b.scale(rho, Eavg, label="rho Eavg"), denominator, label="rho_ms / rho")
    return b.vmath("MULTIPLY_ADD", ms_ratio, b.math("SUBTRACT", 1.0, E, label="1 - E_FON"), E,
                   label="rough diffuse albedo / rho")
