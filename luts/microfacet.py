"""GGX microfacet terms, in the tangent frame of the surface (N = +z).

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


def G1(cos_theta, alpha):
    """Smith masking of one direction, Heitz 2014 eq. 43."""
    return 1.0 / (1.0 + lambda_ggx(cos_theta, alpha))


def G2_height_correlated(NoV, NoL, alpha):
    """Height-correlated masking-shadowing, Heitz 2014 eq. 99 (what Cycles uses)."""
    return 1.0 / (1.0 + lambda_ggx(NoV, alpha) + lambda_ggx(NoL, alpha))


def sample_vndf(V, alpha, u1, u2):
    """Microfacet normals distributed as the visible normals seen from V.

    Heitz, "Sampling the GGX Distribution of Visible Normals" (JCGT 2018), listing 1.
    V: (..., 3) unit vectors with V.z > 0; u1, u2 uniform in [0, 1). Returns H (..., 3).
    """
    Vh = np.stack([alpha * V[..., 0], alpha * V[..., 1], V[..., 2]], axis=-1)
    Vh /= np.linalg.norm(Vh, axis=-1, keepdims=True)
    lensq = Vh[..., 0] ** 2 + Vh[..., 1] ** 2
    safe = lensq > 1e-14
    inv_len = np.where(safe, 1.0 / np.sqrt(np.where(safe, lensq, 1.0)), 0.0)
    T1 = np.stack([np.where(safe, -Vh[..., 1] * inv_len, 1.0),
                   np.where(safe, Vh[..., 0] * inv_len, 0.0),
                   np.zeros_like(lensq)], axis=-1)
    T2 = np.cross(Vh, T1)
    r = np.sqrt(u1)
    phi = 2.0 * np.pi * u2
    t1 = r * np.cos(phi)
    t2 = r * np.sin(phi)
    s = 0.5 * (1.0 + Vh[..., 2])
    t2 = (1.0 - s) * np.sqrt(np.maximum(1.0 - t1 * t1, 0.0)) + s * t2
    t3 = np.sqrt(np.maximum(1.0 - t1 * t1 - t2 * t2, 0.0))
    Nh = t1[..., None] * T1 + t2[..., None] * T2 + t3[..., None] * Vh
    H = np.stack([alpha * Nh[..., 0], alpha * Nh[..., 1], np.maximum(Nh[..., 2], 0.0)], axis=-1)
    return H / np.linalg.norm(H, axis=-1, keepdims=True)


def fresnel_dielectric(cos_i, eta):
    """Unpolarized Fresnel reflectance of a dielectric interface (outside to eta)."""
    c = np.abs(cos_i)
    g2 = eta * eta - 1.0 + c * c
    g = np.sqrt(np.maximum(g2, 0.0))
    a = (g - c) / (g + c)
    b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0)
    F = 0.5 * a * a * (1.0 + b * b)
    return np.where(g2 > 0.0, F, 1.0)


def schlick_weight(VoH):
    """Fc = (1 - V.H)^5, Schlick 1994."""
    return (1.0 - VoH) ** 5
