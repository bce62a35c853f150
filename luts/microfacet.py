"""GGX and Beckmann microfacet terms, in the tangent frame of the surface (N = +z).

Conventions follow Heitz, "Understanding the Masking-Shadowing Function in
Microfacet-Based BRDFs" (JCGT 2014): ``alpha`` is the GGX width, ``alpha =
roughness**2`` for Blender's Principled roughness.
"""

import numpy as np


def lambda_ggx(cos_theta, alpha):
    """Smith Lambda for GGX, Heitz 2014 eq. 72."""
    cos2 = np.clip(cos_theta * cos_theta, 1e-12, 1.0)
    tan2 = (1.0 - cos2) / cos2
    return 0.5 * (np.sqrt(1.0 + alpha * alpha * tan2) - 1.0)


# Lambda_B(a) = (1 - 1.259 a + 0.396 a^2) / (3.535 a + 2.181 a^2) for a = 1 / (alpha tan) < 1.6,
# else 0: Walter et al. 2007's rational fit below eq. 27 of Beckmann's erf form (Heitz 2014 eq.
# 69), as Cycles evaluates it (``bsdf_lambda_from_sqr_alpha_tan_n``, bsdf_microfacet.h).
def lambda_beckmann(cos_theta, alpha):
    cos2 = np.clip(cos_theta * cos_theta, 1e-12, 1.0)
    alpha2_tan2 = alpha * alpha * (1.0 - cos2) / cos2
    a = 1.0 / np.sqrt(np.maximum(alpha2_tan2, 0.39))
    return np.where(alpha2_tan2 < 0.39, 0.0, ((0.396 * a - 1.259) * a + 1.0) / ((2.181 * a + 3.535) * a))


# D_B(m) / D_GGX(m) = exp(-x) (1 + x)^2, x = tan^2(theta_m) / alpha^2: Beckmann's
# exp(-tan^2 / alpha^2) / (pi alpha^2 cos^4) over GGX's alpha^2 / (pi cos^4 (alpha^2 + tan^2)^2),
# at most 4 / e (x = 1): GGX's visible normals sample Beckmann's with bounded weights.
def beckmann_over_ggx(x):
    return np.exp(-x) * (1.0 + x) ** 2


def G1(cos_theta, alpha):
    """Smith masking of one direction, Heitz 2014 eq. 43."""
    return 1.0 / (1.0 + lambda_ggx(cos_theta, alpha))


def G2_height_correlated(NoV, NoL, alpha):
    """Height-correlated masking-shadowing, Heitz 2014 eq. 99 (what Cycles uses)."""
    return 1.0 / (1.0 + lambda_ggx(NoV, alpha) + lambda_ggx(NoL, alpha))


def fresnel_dielectric(cos_i, eta):
    """Unpolarized Fresnel reflectance at a dielectric of relative IOR ``eta`` (Walter et al.
    2007 eq. 22); 1 beyond the critical angle where eta < 1 (total internal reflection)."""
    c = np.abs(cos_i)
    g2 = eta * eta - 1.0 + c * c
    g = np.sqrt(np.maximum(g2, 0.0))
    a = (g - c) / (g + c)
    b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0)
    return np.where(g2 > 0.0, 0.5 * a * a * (1.0 + b * b), 1.0)


# F(mu) for n + ik, unpolarised: the average of
#   R_s = (a^2 + b^2 - 2 a mu + mu^2) / (a^2 + b^2 + 2 a mu + mu^2)
#   R_p = R_s (a^2 + b^2 - 2 a s t + s^2 t^2) / (a^2 + b^2 + 2 a s t + s^2 t^2),
# s = sin, t = tan of the angle, 2 a^2 = sqrt((n^2 - k^2 - s^2)^2 + 4 n^2 k^2) + n^2 - k^2 - s^2,
# 2 b^2 = the same with - (n^2 - k^2 - s^2) (Born & Wolf, as in pbrt's FrComplex written out).
def fresnel_conductor(n, k, mu):
    n, k = np.asarray(n, dtype=np.float64), np.asarray(k, dtype=np.float64)
    mu = np.clip(np.asarray(mu, dtype=np.float64), 1e-6, 1.0)
    s2 = 1.0 - mu * mu
    d = n * n - k * k - s2
    root = np.sqrt(d * d + 4.0 * n * n * k * k)
    a2, b2 = 0.5 * (root + d), 0.5 * (root - d)
    a = np.sqrt(np.maximum(a2, 0.0))
    Rs = (a2 + b2 - 2.0 * a * mu + mu * mu) / (a2 + b2 + 2.0 * a * mu + mu * mu)
    st = s2 / mu  # sin * tan
    Rp = Rs * (a2 + b2 - 2.0 * a * st + st * st) / (a2 + b2 + 2.0 * a * st + st * st)
    return 0.5 * (Rs + Rp)


def schlick_weight(VoH):
    """Fc = (1 - V.H)^5, Schlick 1994."""
    return (1.0 - VoH) ** 5
