"""Ways to estimate the GGX directional albedo E(N.V, roughness), for the bake study.

Each returns E on a (roughness x N.V) grid. All integrate f N.L over the hemisphere with F = 1.
"""

import numpy as np

from luts import integrals, microfacet


def _random(count, seed):
    rng = np.random.default_rng(seed)
    return rng.random(count), rng.random(count)


def uniform_random(NoV, roughness, samples, seed=0):
    """Plain Monte Carlo: L uniform on the hemisphere (pdf 1 / 2 pi), random points.
    E = mean(f(V, L) N.L 2 pi)."""
    u1, u2 = _random(samples, seed)
    cos_l = u1
    sin_l = np.sqrt(1.0 - cos_l * cos_l)
    L = np.stack([sin_l * np.cos(2 * np.pi * u2), sin_l * np.sin(2 * np.pi * u2), cos_l], -1)
    return _integrate(NoV, roughness, lambda mu, alpha: _brdf_cos(mu, alpha, L) * 2 * np.pi)


def ndf_hammersley(NoV, roughness, samples):
    """The source article's bake: Hammersley points, GGX NDF importance sampling,
    E = mean(G2 V.H / (N.V N.H))."""
    u1, u2 = integrals.hammersley(samples)
    return _integrate(NoV, roughness, lambda mu, alpha: ndf_sampled_albedo(mu, alpha, u1, u2))


# E(mu, r) by NDF importance sampling, the source article's bake: H from the GGX normal
# distribution (tan^2 theta_h = alpha^2 u / (1 - u), pdf(H) = D N.H), L = reflect(V, H),
# f N.L / pdf(L) = G2 V.H / (N.V N.H). The article's method, not what the table uses.
def ndf_sampled_albedo(NoV, alpha, u1, u2):
    cos_h = 1.0 / np.sqrt(1.0 + alpha * alpha * u1 / np.maximum(1.0 - u1, 1e-12))
    sin_h = np.sqrt(1.0 - cos_h * cos_h)
    VoH = np.sqrt(1.0 - NoV * NoV) * sin_h * np.cos(2.0 * np.pi * u2) + NoV * cos_h
    NoL = 2.0 * VoH * cos_h - NoV
    ok = (NoL > 0) & (VoH > 0)
    G2 = microfacet.G2_height_correlated(NoV, np.where(ok, NoL, 1.0), alpha)
    return float(np.mean(np.where(ok, G2 * VoH / (NoV * cos_h), 0.0)))


def vndf_hammersley(NoV, roughness, samples):
    """What the add-on ships: visible-normal sampling over Hammersley points, E = mean(G2/G1)."""
    M, R = np.meshgrid(NoV, roughness)
    mu, r = M.ravel(), R.ravel()
    E = np.empty(mu.size)
    step = max(1, (1 << 22) // samples)  # as the shipped bake: bounded memory
    for lo in range(0, mu.size, step):
        A, B = integrals.schlick_moments(integrals._Lobe(mu[lo:lo + step], r[lo:lo + step], samples))
        E[lo:lo + step] = A + B
    return E.reshape(M.shape)


def _brdf_cos(mu, alpha, L):
    V = np.array([np.sqrt(1.0 - mu * mu), 0.0, mu])
    H = L + V
    H /= np.linalg.norm(H, axis=-1, keepdims=True)
    NoH, NoL = H[:, 2], L[:, 2]
    D = alpha * alpha / (np.pi * (1.0 + (alpha * alpha - 1.0) * NoH * NoH) ** 2)
    G2 = microfacet.G2_height_correlated(mu, NoL, alpha)
    return D * G2 / (4.0 * mu)


def _integrate(NoV, roughness, per_sample):
    out = np.empty((len(roughness), len(NoV)))
    for j, r in enumerate(roughness):
        alpha = max(r * r, integrals.ALPHA_MIN)
        for i, mu in enumerate(NoV):
            out[j, i] = np.mean(per_sample(mu, alpha))
    return out


METHODS = {"uniform random": uniform_random, "NDF + Hammersley (article)": ndf_hammersley,
           "VNDF + Hammersley (shipped)": vndf_hammersley}
