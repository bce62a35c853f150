"""Cycles' rough diffuse (Principled Diffuse Roughness, 5.1 on): Fujii's improved Oren-Nayar
with the energy-preserving multiple-scattering term of OpenPBR's EON (Portsmouth, Kutz and Hill
2024, "EON: A practical energy-preserving rough diffuse BRDF"). EEVEE draws the diffuse
Lambertian; in a uniform world only the directional albedo counts, and that the node can give
the diffuse closure's colour."""

import numpy as np

# Fujii: f = rho (A + B s / t), s = L.V - N.L N.V, t = max(N.L, N.V) where s > 0 (else 1),
# A = 1 / (pi + C sigma), B = sigma A, C = pi/2 - 2/3 (Cycles' bsdf_oren_nayar_setup)
OREN_NAYAR_C = np.pi / 2 - 2 / 3


# E_FON(mu) = integral f/rho N.L dL = (pi + sigma G(mu)) / (pi + C sigma), with
# G(mu) = integral (s / t) N.L dL, in closed form (as EON gives it):
# G = sin(theta) (theta - 2/3 - sin(theta) cos(theta)) + 2/3 tan(theta) (1 - sin(theta)^3)
def G(NoV):
    mu = np.clip(NoV, 1e-6, 1.0)
    theta = np.arccos(mu)
    sin = np.sqrt(1.0 - mu * mu)
    return sin * (theta - 2 / 3 - sin * mu) + 2 / 3 * (sin / mu) * (1.0 - sin ** 3)


# G_avg = 2 integral_0^1 G(mu) mu dmu (Gauss-Legendre; 0.22773)
def _average_G(nodes=64):
    x, w = np.polynomial.legendre.leggauss(nodes)
    mu = 0.5 * (x + 1.0)
    return float(np.sum(G(mu) * mu * w))


G_AVERAGE = _average_G()


def single_albedo(NoV, sigma):
    """E_FON(mu, sigma): the single-scattering lobe's albedo for rho = 1."""
    return (np.pi + sigma * G(NoV)) / (np.pi + OREN_NAYAR_C * sigma)


def average_albedo(sigma):
    """Eavg_FON(sigma) = 2 integral E_FON(mu) mu dmu."""
    return (np.pi + sigma * G_AVERAGE) / (np.pi + OREN_NAYAR_C * sigma)


# The multiple-scattering lobe f_ms = rho_ms / pi (1 - E(N.L)) (1 - E(N.V)) / (1 - Eavg),
# rho_ms = rho^2 Eavg / (1 - rho (1 - Eavg)) (EON's multiple-scattering lobe), reflects rho_ms (1 - E(mu)), so
# the directional albedo is rho E(mu) + rho_ms (1 - E(mu)): rho for white, less for a colour.
def albedo_factor(NoV, sigma, rho):
    """The rough diffuse's directional albedo over rho, per channel of ``rho``."""
    E, Eavg = single_albedo(NoV, sigma), average_albedo(sigma)
    rho = np.asarray(rho, dtype=np.float64)
    return E + rho * Eavg / (1.0 - rho * (1.0 - Eavg)) * (1.0 - E)
