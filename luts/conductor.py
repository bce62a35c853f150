"""The F82-tint metal that stands for a conductor of complex IOR n + ik (its Fresnel: ``microfacet.fresnel_conductor``).

Cycles' Metallic BSDF renders the Physical Conductor with the exact Fresnel of n + ik per
channel; EEVEE has no complex Fresnel, and the group's metal is Cycles' F82-tint one (Kutz et
al. 2021, Adobe Standard Material; Hoffman 2019, "Fresnel Equations Considered Harmful"). The
F82-tint metal whose albedo is fitted to the conductor's (``f82_metal``) stands for it: over a
sphere's disc within 0.6% of the exact albedo for gold, copper, aluminium, silver and iron at
roughness 0.05 to 1 (tests/luts/test_luts.py).
"""

import functools

import numpy as np

from . import integrals
from .shading import F82_SCHLICK, f82_factor


# The F82-tint metal's albedo is linear in (F0, b): F0 A + B - b C (``integrals.schlick_moments``,
# ``integrals.f82_moment``). So (F0, b) per channel are the least-squares fit of the conductor's
# albedo E_c(mu, r) = integral f/F F_c(V.H) N.L dL over N.V and roughness, weighted by sqrt(N.V)
# (a sphere's disc sees N.V with density 2 N.V): the fitted curve may leave F0 to follow the
# conductor where it is seen most, which the curve through F(0) and F(82 deg) cannot (gold's blue).
FIT_NOV = (np.arange(24) + 0.5) / 24
FIT_ROUGHNESS = np.linspace(0.1, 1.0, 10)
FIT_SAMPLES = 1024


@functools.lru_cache(maxsize=1)
def _fit_lobe():
    NoV, roughness = (grid.ravel() for grid in np.meshgrid(FIT_NOV, FIT_ROUGHNESS))
    lobe = integrals._Lobe(NoV, roughness, FIT_SAMPLES)
    A, B = integrals.schlick_moments(lobe)
    return lobe, A, B, integrals.f82_moment(lobe), np.sqrt(NoV)


@functools.lru_cache(maxsize=256)
def f82_metal(n, k):
    """(F0, edge tint) per channel, tuples, of the F82-tint metal whose albedo fits the conductor
    n + ik's (``n``, ``k``: tuples of three); F0 in [0, 1], the tint >= 0 (above 1 where the
    conductor's edge is brighter than Schlick's)."""
    lobe, A, B, C, w = _fit_lobe()
    F0s, tints = [], []
    for n_c, k_c in zip(n, k):
        E = integrals.conductor_albedo(lobe, n_c, k_c)
        (F0, b), *_ = np.linalg.lstsq(np.stack([A, -C], axis=1) * w[:, None], (E - B) * w, rcond=None)
        F0 = float(np.clip(F0, 0.0, 1.0))
        F0s.append(F0)
        tints.append(max(1.0 - float(b) / f82_factor(F0, 0.0), 0.0))
    return tuple(F0s), tuple(tints)


# Under a thin film Cycles takes a metal's n and k from its F0 and F82 (Gulbrandsen 2014,
# ``thin_film.gulbrandsen_nk``), which is one to one: r = F0 = ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2)
# and g from n = g n_min + (1 - g) n_max, n_min = (1 - r)/(1 + r), n_max = (1 + sqrt r)/(1 - sqrt r).
# The F82 metal of that (r, g) has the film see the conductor's own n + ik.
def gulbrandsen_metal(n, k):
    """(F0, edge tint) per channel, tuples, of the F82 metal whose Gulbrandsen n, k are the
    conductor's ``n``, ``k`` (tuples of three); the tint g / Schlick's F82, >= 0."""
    n, k = np.asarray(n, dtype=np.float64), np.asarray(k, dtype=np.float64)
    r = ((n - 1.0) ** 2 + k**2) / ((n + 1.0) ** 2 + k**2)
    sqrt_r = np.sqrt(r)
    n_min, n_max = (1.0 - r) / (1.0 + r), (1.0 + sqrt_r) / (1.0 - sqrt_r)
    g = np.clip((n_max - n) / (n_max - n_min), 0.0, 1.0)
    tint = g / (r + (1.0 - r) * F82_SCHLICK)
    return tuple(float(v) for v in r), tuple(float(v) for v in tint)
