"""Independent references for the table: written here from the papers, sharing no code with
``luts`` (neither its microfacet terms, its sampler nor its point sets).

Estimator: visible normals drawn with spherical caps (Dupuy & Benyoub, "Sampling Visible GGX
Normals with Spherical Caps", HPG 2023, listing 3), not the table's Heitz 2018 construction,
over jittered strata of random numbers; ``L = reflect(V, H)``. Under visible-normal sampling
``f N.L / pdf(L) = F G(V, L) / G1(V)``, bounded by 1, so the estimate stays precise at grazing
angles where NDF sampling is not (its weights grow as 1 / N.V: seeds spread 1e-3 at N.V 0.02,
roughness 0.25, with 2^22 samples, measured).
"""

import numpy as np


def smith_lambda(mu, alpha):
    """GGX Smith Lambda in the form sqrt(alpha^2 + (1 - alpha^2) mu^2) / mu (Heitz 2014, eq. 72
    rearranged), not the tan form the table uses."""
    return 0.5 * (np.sqrt(alpha * alpha + (1.0 - alpha * alpha) * mu * mu) / mu - 1.0)


def fresnel_exact(cos_i, eta):
    """Unpolarised dielectric reflectance from Snell's law and the s and p amplitudes."""
    sin_t2 = (1.0 - cos_i * cos_i) / (eta * eta)
    cos_t = np.sqrt(np.maximum(1.0 - sin_t2, 0.0))
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    return np.where(sin_t2 < 1.0, 0.5 * (rs * rs + rp * rp), 1.0)


class Samples:
    """Visible-normal samples of one view direction V = (sin, 0, N.V): V.H and N.L (N.L <= 0
    marks a lost sample)."""

    def __init__(self, NoV, roughness, count=1 << 18, seed=1):
        rng = np.random.default_rng(seed)
        side = int(np.sqrt(count))
        i, j = np.meshgrid(np.arange(side), np.arange(side))
        u1 = ((i + rng.random(i.shape)) / side).ravel()
        u2 = ((j + rng.random(j.shape)) / side).ravel()
        self.alpha = alpha = max(roughness * roughness, 1e-7)
        sin_v = np.sqrt(1.0 - NoV * NoV)
        vh = np.array([alpha * sin_v, 0.0, NoV]) / np.hypot(alpha * sin_v, NoV)  # stretched view
        phi = 2.0 * np.pi * u1
        z = (1.0 - u2) * (1.0 + vh[2]) - vh[2]  # a point on the spherical cap, plus vh
        sin_theta = np.sqrt(np.clip(1.0 - z * z, 0.0, 1.0))
        hx, hy, hz = alpha * (sin_theta * np.cos(phi) + vh[0]), alpha * sin_theta * np.sin(phi), z + vh[2]
        length = np.sqrt(hx * hx + hy * hy + hz * hz)
        self.NoV, self.V = NoV, np.array([sin_v, 0.0, NoV])
        self.H = np.stack([hx, hy, hz]) / length
        self.VoH = (sin_v * hx + NoV * hz) / length
        self.NoL = 2.0 * self.VoH * hz / length - NoV
        self.ok = self.NoL > 0.0

    def mean(self, fresnel=1.0, masking="correlated"):
        NoL = np.where(self.ok, self.NoL, 1.0)
        lv, ll = smith_lambda(self.NoV, self.alpha), smith_lambda(NoL, self.alpha)
        # G / G1(V): height-correlated G2, or separable G1(V) G1(L)
        weight = (1.0 + lv) / (1.0 + lv + ll) if masking == "correlated" else 1.0 / (1.0 + ll)
        return float(np.mean(np.where(self.ok, fresnel * weight, 0.0)))


def albedo(NoV, roughness, count=1 << 18, fresnel=None, masking="correlated"):
    """E = integral f N.L over the hemisphere, F = fresnel(V.H) (1 when None)."""
    samples = Samples(NoV, roughness, count)
    F = 1.0 if fresnel is None else fresnel(np.clip(samples.VoH, 0.0, 1.0))
    return samples.mean(F, masking)


def average(function, nodes=24):
    """2 integral_0^1 function(mu) mu dmu by Gauss-Legendre."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    mu, w = 0.5 * (x + 1.0), 0.5 * w
    return 2.0 * sum(function(m) * m * wi for m, wi in zip(mu, w))


def glass_albedo(NoV, roughness, eta, count=1 << 18):
    """R + T of a GGX glass entering a denser medium: each visible normal reflects with the
    exact Fresnel F and refracts -V by Snell's law in vector form (GLSL's ``refract``) with the
    rest, 1 - F, weighted by height-correlated masking on |N.L| over G1(V)."""
    samples = Samples(NoV, roughness, count)
    VoH = np.clip(samples.VoH, 0.0, 1.0)
    F = fresnel_exact(VoH, eta)
    reflected = samples.mean(F)
    r = 1.0 / eta
    k = 1.0 - r * r * (1.0 - VoH * VoH)
    T = -r * samples.V[:, None] + (r * VoH - np.sqrt(np.maximum(k, 0.0))) * samples.H
    NoL = -T[2]
    ok = NoL > 0.0
    lv, ll = smith_lambda(NoV, samples.alpha), smith_lambda(np.where(ok, NoL, 1.0), samples.alpha)
    refracted = float(np.mean(np.where(ok, (1.0 - F) * (1.0 + lv) / (1.0 + lv + ll), 0.0)))
    return reflected + refracted
