"""Cycles' Refraction BSDF as a solid sphere reflects it in a white furnace.

The refraction-only closure (``MicrofacetFresnel::NONE``, ``bsdf_microfacet.h``) transmits all
that its GGX lobe refracts, with no Fresnel, and a path that meets total internal reflection
ends (there is no reflection to take it). A ray entering a sphere therefore leaves it at the
first interface it meets inside, or never: A = E_in[T_out(mu_chord)], where each interface's
refraction albedo is T(mu, eta) = integral G2 / G1(V) over the visible normals that refract
(Heitz 2014, eq. 99, height-correlated masking), and a chord of a sphere meets the far side at
the angle it left the near one (|N.L| at entry is the cosine at exit).
"""

import numpy as np

from .integrals import ALPHA_MIN, visible_normals
from .microfacet import beckmann_over_ggx, lambda_beckmann, lambda_ggx


# T(mu, r, eta) = integral over visible normals m of G2(V, L) / G1(V), L = V refracted at m by
# eta = n_beyond / n_here, where it refracts (Walter et al. 2007 eq. 40 for L). For Beckmann
# the normals are GGX's visible ones, each weighted by D_B / D_GGX (``beckmann_over_ggx``):
# T = integral D_B / D_GGX G2_B(V, L) / G1_GGX(V).
def transmitted(NoV, roughness, eta, count=2048, distribution="GGX"):
    """Per view: (the weight each sample carries through, N.L of the refracted direction, <= 0),
    each (n, count), for views at ``NoV`` through an interface of relative IOR ``eta``, GGX or
    BECKMANN normals."""
    NoV = np.asarray(NoV, dtype=np.float64).reshape(-1, 1)
    alpha = np.maximum(np.asarray(roughness, dtype=np.float64).reshape(-1, 1) ** 2, ALPHA_MIN)
    normals = visible_normals(NoV, alpha, count, slopes=distribution == "BECKMANN")  # GGX needs no slopes
    VoH, NoH = normals[:2]
    inv = 1.0 / np.asarray(eta, dtype=np.float64).reshape(-1, 1)
    k = 1.0 - inv * inv * (1.0 - VoH * VoH)
    # L = (inv V.H - sqrt k) m - inv V, its z component
    NoL = (inv * VoH - np.sqrt(np.maximum(k, 0.0))) * NoH - inv * NoV
    below = (k > 0.0) & (NoL < 0.0)
    cos_L = np.where(below, -NoL, 1.0)
    lambda_V = 1.0 + lambda_ggx(NoV, alpha)  # 1 / G1_GGX(V)
    if distribution == "GGX":
        weight = lambda_V / (lambda_V + lambda_ggx(cos_L, alpha))
    else:
        weight = beckmann_over_ggx(normals[2]) * lambda_V / (
            1.0 + lambda_beckmann(NoV, alpha) + lambda_beckmann(cos_L, alpha))
    return np.where(below, weight, 0.0), np.where(below, NoL, 0.0)


def albedo(NoV, roughness, eta, count=2048, distribution="GGX"):
    """T(N.V, roughness, eta): what one refraction-only interface lets through."""
    return transmitted(NoV, roughness, eta, count, distribution)[0].mean(axis=-1)


def solid_sphere(NoV, roughness, ior, count=2048, nodes=512, distribution="GGX"):
    """A = E_in[T_out(mu_chord)]: what a solid sphere of the Refraction BSDF (white, GGX or
    BECKMANN) returns to a white world at N.V, per ``NoV``, ``roughness``, ``ior`` (T_out tabulated
    once per roughness and IOR over ``nodes`` cosines, and as many again either side of the
    critical angle, where a smooth interface's T_out steps from 0 to 1)."""
    NoV, roughness, ior = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (NoV, roughness, ior)))
    out = np.empty(NoV.shape)
    for r, eta in set(zip(roughness.ravel().tolist(), ior.ravel().tolist())):
        here = (roughness == r) & (ior == eta)
        weight, NoL = transmitted(NoV[here], np.full(here.sum(), r), np.full(here.sum(), eta), count, distribution)
        mu = _cosines(eta, nodes)
        T_out = albedo(mu, np.full(mu.size, r), np.full(mu.size, 1.0 / eta), count, distribution)
        out[here] = np.mean(weight * np.interp(-NoL, mu, T_out), axis=-1)
    return out


def _cosines(eta, nodes):
    """Cosines inside to tabulate T_out at: ``nodes`` evenly over [0, 1] and ``nodes`` either
    side of the critical cosine sqrt(1 - 1/eta^2), closing in on it geometrically (a chord of a
    smooth sphere leaves at the cosine it entered at, never below the critical one)."""
    critical = np.sqrt(max(1.0 - 1.0 / (eta * eta), 0.0))
    offsets = np.geomspace(1e-9, 1.0, nodes)
    near = np.concatenate([critical + offsets * (1.0 - critical), critical - offsets * critical])
    return np.unique(np.clip(np.concatenate([(np.arange(nodes) + 0.5) / nodes, near]), 0.0, 1.0))
