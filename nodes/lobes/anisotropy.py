"""Anisotropy, on the metal and dielectric specular. EEVEE draws GGX isotropic (its Principled
ignores Anisotropic); Cycles stretches the lobe along the tangent, alpha_x = r^2 / aspect and
alpha_y = r^2 aspect, aspect = sqrt(1 - 0.9 a), each clamped to 1, and compensates it as an
isotropic lobe of r' = (alpha_x alpha_y)^(1/4) (``microfacet_ggx_preserve_energy``), which is
below r where alpha_x clamps (r > 0.56 at a = 1). So the base lobe is compensated and drawn
at r' (``roughness``), and its albedo scaled by E(N.V, r_eff) / E(N.V, r'), r_eff the
roughness of the isotropic lobe whose albedo matches the stretched one's, averaged over the
view's azimuth against the tangent (``luts/shading.anisotropic_roughness``): one texel fetch
more (E(r') is the base lobe's own)."""

from ...luts.shading import ANISOTROPY_P, ANISOTROPY_STRETCH
from . import ggx


def alphas(b, s):
    """(alpha_x, alpha_y) of Cycles' stretched lobe."""
    b.frame("Anisotropy: the stretched lobe's roughness")
    aspect = b.math("SQRT", b.math("MULTIPLY_ADD", s.anisotropy, -ANISOTROPY_STRETCH, 1.0), label="aspect")
    alpha = b.math("MULTIPLY", s.roughness, s.roughness, label="alpha = r^2")
    alpha_x = b.math("MINIMUM", b.math("DIVIDE", alpha, aspect), 1.0, label="alpha_x <= 1")
    alpha_y = b.math("MULTIPLY", alpha, aspect, label="alpha_y")
    return alpha_x, alpha_y


def roughness(b, s):
    """r' = (alpha_x alpha_y)^(1/4): the isotropic roughness Cycles compensates the lobe as."""
    alpha_x, alpha_y = s.anisotropic_alphas
    return b.math("POWER", b.math("MULTIPLY", alpha_x, alpha_y), 0.25, label="r' = (ax ay)^1/4")


def factor(b, s):
    b.frame("Anisotropy: the stretched lobe's albedo against the isotropic one's")
    alpha_x, alpha_y = s.anisotropic_alphas
    mean = b.math("MULTIPLY", b.math("ADD", b.math("POWER", alpha_x, ANISOTROPY_P),
                                     b.math("POWER", alpha_y, ANISOTROPY_P)), 0.5)
    r_eff = b.math("POWER", mean, 0.5 / ANISOTROPY_P, label="r_eff = ((ax^p + ay^p) / 2)^(1/2p)")
    stretched = ggx.albedo(b, s.image, s.table, s.NoV, r_eff)
    return b.math("DIVIDE", stretched, s.lobe.E, label="E(r_eff) / E(r')")  # the base lobe is at r'
