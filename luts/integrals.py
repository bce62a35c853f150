"""The integrals behind the table, each one estimated over the same visible normals.

For a view direction at ``NoV = mu`` and GGX width ``alpha = roughness**2``, every
quantity here is an integral of the single-scattering BRDF ``f`` times ``N.L`` over the
hemisphere, estimated with visible-normal sampling (Heitz 2018): with ``H ~ D_V(H)``
and ``L = reflect(V, H)``, ``f(V, L) N.L / pdf(L) = G2(V, L) / G1(V)`` for F = 1.
The sample points are a Hammersley set (deterministic, low discrepancy).
"""

import numpy as np

from .microfacet import G1, G2_height_correlated, fresnel_conductor, fresnel_dielectric, schlick_weight


def hammersley(count):
    """Hammersley points ((i + 0.5) / n, radical inverse of i in base 2)."""
    i = np.arange(count, dtype=np.uint64)
    b = i.copy()
    b = ((b & 0x55555555) << 1) | ((b & 0xAAAAAAAA) >> 1)
    b = ((b & 0x33333333) << 2) | ((b & 0xCCCCCCCC) >> 2)
    b = ((b & 0x0F0F0F0F) << 4) | ((b & 0xF0F0F0F0) >> 4)
    b = ((b & 0x00FF00FF) << 8) | ((b & 0xFF00FF00) >> 8)
    b = ((b & 0x0000FFFF) << 16) | ((b & 0xFFFF0000) >> 16)
    return (i.astype(np.float64) + 0.5) / count, b.astype(np.float64) / 2.0**32


# Roughness below this is treated as this: the VNDF frame degenerates at alpha = 0,
# and at alpha = 1e-8 the lobe is a mirror to float precision.
ALPHA_MIN = 1e-8


# Heitz 2018 listing 1, written out for a view V = (sin, 0, cos) in the x-z plane:
# Nh = t1 T1 + t2 T2 + t3 Vh with T1 = (0, 1, 0), T2 = Vh x T1 = (-vz, 0, vx).
def visible_normals(NoV, alpha, count, slopes=False):
    """V.H and N.H of ``count`` visible normals per view, for views at ``NoV`` (n, 1) and
    widths ``alpha`` (n, 1): each (n, count); with ``slopes``, tan^2(theta_m) / alpha^2 too
    (from the unstretched normal: 1 - N.H^2 is lost to rounding at small alpha)."""
    u1, u2 = hammersley(count)
    sin_v = np.sqrt(np.maximum(1.0 - NoV * NoV, 0.0))
    norm = np.sqrt((alpha * sin_v) ** 2 + NoV * NoV)
    vx, vz = alpha * sin_v / norm, NoV / norm
    r = np.sqrt(u1)
    t1 = r * np.cos(2.0 * np.pi * u2)
    t2 = r * np.sin(2.0 * np.pi * u2)
    s = 0.5 * (1.0 + vz)
    t2 = (1.0 - s) * np.sqrt(np.maximum(1.0 - t1 * t1, 0.0)) + s * t2
    t3 = np.sqrt(np.maximum(1.0 - t1 * t1 - t2 * t2, 0.0))
    unstretched_x = t3 * vx - t2 * vz
    hx = alpha * unstretched_x
    hy = alpha * t1
    hz = np.maximum(t2 * vx + t3 * vz, 0.0)
    inv = 1.0 / np.sqrt(hx * hx + hy * hy + hz * hz)
    VoH = np.clip(sin_v * (hx * inv) + NoV * (hz * inv), 0.0, 1.0)
    if slopes:
        return VoH, hz * inv, (unstretched_x * unstretched_x + t1 * t1) / np.maximum(hz * hz, 1e-300)
    return VoH, hz * inv


class _Lobe:
    """Visible-normal samples of one lobe: for each (mu, roughness) pair, ``count`` values
    of V.H, N.L and the F = 1 weight ``G2 / G1(V)`` (zero where L is below the horizon)."""

    def __init__(self, NoV, roughness, count):
        NoV = np.asarray(NoV, dtype=np.float64).reshape(-1, 1)
        alpha = np.maximum(np.asarray(roughness, dtype=np.float64).reshape(-1, 1) ** 2, ALPHA_MIN)
        self.VoH, self.NoH = visible_normals(NoV, alpha, count)
        self.NoL = 2.0 * self.VoH * self.NoH - NoV
        above = self.NoL > 0.0
        NoL = np.where(above, self.NoL, 1.0)
        self.alpha, self.NoV, self.above, self.NoL_safe = alpha, NoV, above, NoL
        self.G1_V = G1(NoV, alpha)
        self.weight = np.where(above, G2_height_correlated(NoV, NoL, alpha) / self.G1_V, 0.0)

    def mean(self, integrand):
        return np.mean(integrand, axis=-1)


# A(mu, r) = integral f/F (1 - Fc) N.L dL,  B(mu, r) = integral f/F Fc N.L dL,
# Fc = (1 - V.H)^5, so that the Schlick lobe's albedo is F0 A + F90 B (Karis 2013).
def schlick_moments(lobe):
    Fc = schlick_weight(lobe.VoH)
    return lobe.mean(lobe.weight * (1.0 - Fc)), lobe.mean(lobe.weight * Fc)


# C(mu, r) = integral f/F V.H (1 - V.H)^6 N.L dL: the moment of the F82-tint term, so that a
# metal with Fresnel F0 + (1 - F0) (1 - V.H)^5 - b V.H (1 - V.H)^6 (Cycles'
# ``fresnel_f82tint``, after Kutz et al. 2021, Adobe Standard Material) has albedo F0 A + B - b C.
def f82_moment(lobe):
    return lobe.mean(lobe.weight * lobe.VoH * (1.0 - lobe.VoH) ** 6)


# E_c(mu, r; n, k) = integral f/F F_c(V.H) N.L dL: the albedo of a conductor of complex IOR
# n + ik (``microfacet.fresnel_conductor``), one channel.
def conductor_albedo(lobe, n, k):
    return lobe.mean(lobe.weight * fresnel_conductor(n, k, lobe.VoH))


# E_eevee(mu, r) = integral D G1(V) G1(L) / (4 N.V) dL: the albedo EEVEE's split-sum
# table gives a glossy closure, with separable (uncorrelated) Smith masking. Under VNDF
# sampling its weight is G1(L). Measured against EEVEE renders in
# tests/blender/test_render.py (test_eevee_applies_separable_smith_albedo_to_glossy).
def eevee_albedo(lobe):
    return lobe.mean(np.where(lobe.above, G1(lobe.NoL_safe, lobe.alpha), 0.0))


# R(mu, r, eta) = integral f_r N.L dL and T(mu, r, eta) = integral f_t |N.L| dL: the
# reflection and refraction of a GGX glass of relative IOR eta (Walter et al. 2007, eqs. 20-21,
# radiance not scaled by 1/eta^2, as Cycles). R, the reflection with the real Fresnel (eq. 22),
# is also the albedo of a dielectric specular lobe. With H ~ D_V(H) the refracted
# L = (V.H / eta - c) H - V / eta, c = sqrt(1 - (1 - V.H^2) / eta^2) (eq. 40), is weighted
# (1 - F) G2(V, L) / G1(V), G2 height-correlated on |N.L| (Heitz 2014 eq. 99); below 1 (light
# leaving the denser side) a microfacet past its critical angle reflects all (F = 1, no L).
def glass_albedo(lobe, eta):
    F, _, transmitted = _refraction(lobe, eta)
    return lobe.mean(lobe.weight * F), lobe.mean(transmitted)


def _refraction(lobe, eta):
    """Per sample: the Fresnel F, the refracted |N.L| and the refraction's weight."""
    F = fresnel_dielectric(lobe.VoH, eta)
    c2 = 1.0 - (1.0 - lobe.VoH ** 2) / eta ** 2
    c = np.sqrt(np.maximum(c2, 0.0))
    NoL = (lobe.VoH / eta - c) * lobe.NoH - lobe.NoV / eta
    below = (NoL < 0.0) & (c2 > 0.0)
    G2 = G2_height_correlated(lobe.NoV, np.where(below, -NoL, 1.0), lobe.alpha)
    return F, np.where(below, -NoL, 0.0), np.where(below, (1.0 - F) * G2, 0.0) / lobe.G1_V


# Eavg(r) = 2 integral_0^1 E(mu) mu dmu (Kulla & Conty 2017, slide 18), by Gauss-Legendre.
def average_albedo(roughness, count, nodes=32):
    x, w = np.polynomial.legendre.leggauss(nodes)
    mu, w = 0.5 * (x + 1.0), 0.5 * w
    r = np.asarray(roughness, dtype=np.float64).reshape(-1)
    lobe = _Lobe(np.tile(mu, r.size), np.repeat(r, nodes), count)
    A, B = schlick_moments(lobe)
    E = (A + B).reshape(r.size, nodes)
    return 2.0 * np.sum(E * mu * w, axis=-1)


# Eavg_g(r, eta) = 2 integral_0^1 (R + T)(mu) mu dmu: the glass's average albedo (Cycles'
# ``ggx_glass_Eavg``), by Gauss-Legendre: one row per roughness, one column per eta.
def glass_average_albedo(roughness, etas, count, nodes=32):
    x, w = np.polynomial.legendre.leggauss(nodes)
    mu, w = 0.5 * (x + 1.0), 0.5 * w
    r = np.asarray(roughness, dtype=np.float64).reshape(-1)
    lobe = _Lobe(np.tile(mu, r.size), np.repeat(r, nodes), count)
    return np.stack([2.0 * np.sum(sum(glass_albedo(lobe, eta)).reshape(r.size, nodes) * mu * w, axis=-1)
                     for eta in etas], axis=-1)


# Ebar_in(r, eta) = 2 integral_0^1 (R + T)(mu, r, 1/eta) mu dmu and Tbar_in = 2 integral_0^1
# T(mu, r, 1/eta) mu dmu: a glass of IOR eta seen from inside, its light spread over the
# hemisphere (a solid's interior after its first bounces), total internal reflection included.
# Gauss-Legendre on each side of the critical cosine mu_c = sqrt(1 - 1/eta^2), where a smooth
# surface's albedo jumps. Reciprocity (the BTDF's eta^2 symmetry) gives Tbar_in = Tbar_out / eta^2.
def glass_inside_average(roughness, eta, count, nodes=24):
    mu, w = _split_gauss_legendre(np.sqrt(1.0 - 1.0 / eta ** 2), nodes)
    R, T = _seen_from_inside(mu, roughness, eta, count)
    return 2.0 * np.sum((R + T) * mu * w, axis=-1), 2.0 * np.sum(T * mu * w, axis=-1)


def _split_gauss_legendre(mu_c, nodes):
    """Gauss-Legendre cosines and weights on [0, mu_c] and [mu_c, 1], ``nodes`` each."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    mu = np.concatenate([0.5 * (x + 1.0) * mu_c, mu_c + 0.5 * (x + 1.0) * (1.0 - mu_c)])
    return mu, np.concatenate([0.5 * w * mu_c, 0.5 * w * (1.0 - mu_c)])


def _seen_from_inside(mu, roughness, eta, count):
    """(R, T) of a glass of IOR eta seen from inside at cosines ``mu``: a row per roughness."""
    r = np.asarray(roughness, dtype=np.float64).reshape(-1)
    lobe = _Lobe(np.tile(mu, r.size), np.repeat(r, mu.size), count)
    return tuple(v.reshape(r.size, mu.size) for v in glass_albedo(lobe, 1.0 / eta))


# T1(mu, r, eta) = integral T(mu', r, 1/eta) p(mu') dmu' and E1 the same of (R + T)(mu', r, 1/eta),
# p(mu') = integral f_t |N.L| delta(|N.L| - mu') dL / T(mu, r, eta): where the light a solid
# sphere of glass refracts at N.V = mu first meets its surface from inside, and what that meeting
# lets out (T1) and keeps in all (E1). A sphere's chord meets the far side at the angle it makes
# with the near side's normal, so the refracted |N.L| is the cosine of that first meeting. R and T
# from inside on Gauss-Legendre cosines each side of the critical cosine, linear between them.
def glass_first_meeting(NoV, roughness, eta, count, nodes=48):
    mu, _ = _split_gauss_legendre(np.sqrt(1.0 - 1.0 / eta ** 2), nodes)
    mu = np.concatenate([[0.0], mu, [1.0]])
    R, T = _seen_from_inside(mu, roughness, eta, count)
    r = np.asarray(roughness, dtype=np.float64).reshape(-1)
    NoV = np.asarray(NoV, dtype=np.float64).reshape(-1)
    outside = _Lobe(np.tile(NoV, r.size), np.repeat(r, NoV.size), count)
    _, NoL, transmitted = _refraction(outside, eta)
    NoL, transmitted = NoL.reshape(r.size, NoV.size, count), transmitted.reshape(r.size, NoV.size, count)
    T1, E1 = (np.array([np.sum(np.interp(NoL[k], mu, y[k]) * transmitted[k], axis=-1) for k in range(r.size)])
              / np.maximum(np.sum(transmitted, axis=-1), 1e-30) for y in (T, R + T))
    return E1, T1


# E(mu, alpha_x, alpha_y, phi) = integral f/F N.L dL for V = (sin cos phi, sin sin phi, mu): the
# anisotropic GGX lobe's albedo with height-correlated Smith masking, Lambda(w) = (sqrt(1 +
# (ax^2 wx^2 + ay^2 wy^2) / wz^2) - 1) / 2 (Heitz 2014, eq. 86), seen at azimuth phi against the
# tangent. Visible normals sampled as Heitz 2018 (listing 1), in full.
def anisotropic_albedo_at(NoV, alpha_x, alpha_y, phi, count=2048):
    NoV, alpha_x, alpha_y, phi = (np.asarray(v, dtype=np.float64).reshape(-1, 1) for v in
                                  np.broadcast_arrays(NoV, alpha_x, alpha_y, phi))
    alpha_x, alpha_y = np.maximum(alpha_x, ALPHA_MIN), np.maximum(alpha_y, ALPHA_MIN)
    u1, u2 = hammersley(count)
    sin_v = np.sqrt(np.maximum(1.0 - NoV * NoV, 0.0))
    V = (sin_v * np.cos(phi), sin_v * np.sin(phi), NoV)
    stretched = np.stack([alpha_x * V[0], alpha_y * V[1], V[2] + 0.0 * alpha_x])
    Vh = stretched / np.linalg.norm(stretched, axis=0)
    lensq = Vh[0] ** 2 + Vh[1] ** 2
    inv = np.where(lensq > 0.0, 1.0 / np.sqrt(np.maximum(lensq, 1e-30)), 0.0)
    T1 = np.stack([np.where(lensq > 0.0, -Vh[1] * inv, 1.0), Vh[0] * inv, 0.0 * Vh[0]])
    T2 = np.cross(Vh, T1, axis=0)
    r = np.sqrt(u1)
    t1, t2 = r * np.cos(2.0 * np.pi * u2), r * np.sin(2.0 * np.pi * u2)
    s = 0.5 * (1.0 + Vh[2])
    t2 = (1.0 - s) * np.sqrt(np.maximum(1.0 - t1 * t1, 0.0)) + s * t2
    t3 = np.sqrt(np.maximum(1.0 - t1 * t1 - t2 * t2, 0.0))
    Nh = t1 * T1 + t2 * T2 + t3 * Vh
    H = np.stack([alpha_x * Nh[0], alpha_y * Nh[1], np.maximum(Nh[2], 0.0)])
    H = H / np.linalg.norm(H, axis=0)
    VoH = V[0] * H[0] + V[1] * H[1] + V[2] * H[2]
    L = [2.0 * VoH * H[i] - V[i] for i in range(3)]
    above = L[2] > 0.0

    def lambda_(w, wz):
        return 0.5 * (np.sqrt(1.0 + (alpha_x ** 2 * w[0] ** 2 + alpha_y ** 2 * w[1] ** 2) / (wz * wz)) - 1.0)
    lambda_V = lambda_(V, V[2] + 0.0 * alpha_x)
    lambda_L = lambda_(L, np.where(above, L[2], 1.0))
    return np.mean(np.where(above, (1.0 + lambda_V) / (1.0 + lambda_V + lambda_L), 0.0), axis=-1)


# E(mu, alpha_x, alpha_y) = (2 / pi) integral over phi in [0, pi/2] of E(mu, alpha_x, alpha_y,
# phi): averaged over the azimuth of V against the tangent, which a sphere's pixels sweep.
def anisotropic_albedo(NoV, alpha_x, alpha_y, count=2048, azimuths=8):
    return sum(anisotropic_albedo_at(NoV, alpha_x, alpha_y, phi, count)
               for phi in (np.arange(azimuths) + 0.5) / azimuths * (0.5 * np.pi)) / azimuths
