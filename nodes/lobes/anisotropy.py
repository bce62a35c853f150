"""Anisotropy, on the metal, dielectric and Glossy BSDF specular. EEVEE draws GGX isotropic (its
Principled ignores Anisotropic); Cycles stretches the lobe along the tangent, alpha_x = r^2 /
aspect and alpha_y = r^2 aspect, aspect = sqrt(1 - 0.9 a), each clamped to 1 (a Glossy BSDF by
its own mapping, ``_glossy_alphas``), and compensates it as an isotropic lobe of r' = (alpha_x
alpha_y)^(1/4) (``microfacet_ggx_preserve_energy``), which is below r where alpha_x clamps (r >
0.56 at a = 1). So the base lobe is compensated and drawn at r' (``roughness``), and its albedo
scaled by E(N.V, r_eff) / E(N.V, r'), r_eff the roughness of the isotropic lobe whose albedo
matches the stretched one's, seen at the view's N.V and azimuth against the tangent
(``luts/shading.anisotropic_roughness``): one texel fetch more (E(r') is the base lobe's own)."""

import math

from ...luts.shading import ANISOTROPY_AZIMUTH, ANISOTROPY_P, ANISOTROPY_STRETCH
from . import ggx

GLOSSY_ANISOTROPY_MAX = 0.99


def alphas(b, s):
    """(alpha_x, alpha_y) of Cycles' stretched lobe."""
    if "glossy" in s.lobes:
        return _glossy_alphas(b, s)
    b.frame("Anisotropy: the stretched lobe's roughness")
    aspect = b.math("SQRT", b.math("MULTIPLY_ADD", s.anisotropy, -ANISOTROPY_STRETCH, 1.0), label="aspect")
    alpha = b.math("MULTIPLY", s.roughness, s.roughness, label="alpha = r^2")
    alpha_x = b.math("MINIMUM", b.math("DIVIDE", alpha, aspect), 1.0, label="alpha_x <= 1")
    alpha_y = b.math("MULTIPLY", alpha, aspect, label="alpha_y")
    return alpha_x, alpha_y


def _glossy_alphas(b, s):
    """The Glossy BSDF's own mapping (its OSL source, ``node_glossy_bsdf.osl``): a in [-0.99, 0.99],
    alpha_x = alpha (1 - a), alpha_y = alpha / (1 - a) for a >= 0, alpha_x = alpha / (1 + a),
    alpha_y = alpha (1 + a) below; each clamped to 1 as every GGX closure's."""
    b.frame("Anisotropy: the Glossy BSDF's stretched lobe")
    a = s.glossy_anisotropy
    alpha = b.math("MULTIPLY", s.roughness, s.roughness, label="alpha = r^2")
    kept = b.math("SUBTRACT", 1.0, b.math("ABSOLUTE", a), label="1 - |a|")
    wide = b.math("MINIMUM", b.math("DIVIDE", alpha, kept), 1.0, label="alpha / (1 - |a|) <= 1")
    narrow = b.math("MULTIPLY", alpha, kept, label="alpha (1 - |a|)")
    along_y = b.math("GREATER_THAN", a, 0.0, label="a > 0: stretched along y")
    return (b.mix("FLOAT", along_y, wide, narrow, label="alpha_x"),
            b.mix("FLOAT", along_y, narrow, wide, label="alpha_y"))


def roughness(b, s):
    """r' = (alpha_x alpha_y)^(1/4): the isotropic roughness Cycles compensates the lobe as."""
    alpha_x, alpha_y = s.anisotropic_alphas
    return b.math("POWER", b.math("MULTIPLY", alpha_x, alpha_y), 0.25, label="r' = (ax ay)^1/4")


def factor(b, s):
    b.frame("Anisotropy: the stretched lobe's albedo against the isotropic one's")
    alpha_x, alpha_y = s.anisotropic_alphas
    x_p, y_p = b.math("POWER", alpha_x, ANISOTROPY_P), b.math("POWER", alpha_y, ANISOTROPY_P)
    mean = b.math("MULTIPLY_ADD", _alpha_x_weight(b, s), b.math("SUBTRACT", x_p, y_p), y_p,
                  label="w ax^p + (1 - w) ay^p")
    r_eff = b.math("POWER", mean, 0.5 / ANISOTROPY_P, label="r_eff = (w ax^p + (1 - w) ay^p)^(1/2p)")
    stretched = ggx.albedo(b, s.image, s.table, s.NoV, r_eff)
    return b.math("DIVIDE", stretched, s.lobe.E, label="E(r_eff) / E(r')")  # the base lobe is at r'


def _alpha_x_weight(b, s):
    """w = (1 + ANISOTROPY_AZIMUTH (1 - N.V) cos 2 phi) / 2, phi the view's azimuth against the
    tangent turned by the Anisotropic Rotation (as Cycles turns it, about the normal)."""
    with b.new_frame("Anisotropy: the view's azimuth against the tangent"):
        N, V = s.N, s.geometry["Incoming"]
        along = b.math("MULTIPLY", b.vmath("DOT_PRODUCT", s.tangent, N), -1.0, label="-T.N")
        T = b.vmath("NORMALIZE", b.vmath("MULTIPLY_ADD", N, along, s.tangent), label="T in the surface")
        B = b.vmath("CROSS_PRODUCT", N, T, label="B = N x T")
        angle = b.math("MULTIPLY", s.inputs["Anisotropic Rotation"], 2.0 * math.pi, label="rotation")
        turned = b.math("MULTIPLY_ADD", b.math("COSINE", angle), b.vmath("DOT_PRODUCT", V, T),
                        b.math("MULTIPLY", b.math("SINE", angle), b.vmath("DOT_PRODUCT", V, B)),
                        label="V . T turned")
        mu = b.math("MINIMUM", b.math("MAXIMUM", s.NoV, 0.0), 1.0, label="N.V in [0, 1]")
        sin2 = b.math("MAXIMUM", b.math("MULTIPLY_ADD", mu, b.math("MULTIPLY", mu, -1.0), 1.0), 1e-8,
                      label="|V in the surface|^2")
        cos_2phi = b.math("MULTIPLY_ADD", b.math("DIVIDE", b.math("MULTIPLY", turned, turned), sin2), 2.0, -1.0,
                          label="cos 2 phi")
        cos_2phi = b.math("MINIMUM", b.math("MAXIMUM", cos_2phi, -1.0), 1.0, label="cos 2 phi in [-1, 1]")
        grazing = b.math("MULTIPLY", b.math("SUBTRACT", 1.0, mu), 0.5 * ANISOTROPY_AZIMUTH, label="b (1 - N.V) / 2")
        return b.math("MULTIPLY_ADD", grazing, cos_2phi, 0.5, label="w")
