"""The albedo of Cycles' random-walk subsurface, over the base colour it is given, in closed form.

Cycles (``bssrdf.h``; Chiang, Kutz & Burley 2016, "Practical and Controllable Subsurface
Scattering for Production Path Tracing") turns the base colour A into a single-scattering albedo
by a fit made for a walk without an interface; the Principled's walk enters and leaves through
its specular (GGX of alpha = roughness^2 and the IOR; the skin walk: alpha 1 and the Subsurface
IOR), scatters with the Subsurface Anisotropy g and stops after 256 steps. So a half-space reflects
k A, not A: 0.86 A for a dark colour at roughness 0.5, 0.97 A at A = 0.8, 0.91 for white (walks
cut at 256 steps). EEVEE's subsurface closure reflects its colour. k is a polynomial fitted to
Cycles' furnace (``tools/subsurface_albedo.py``):

    k(A, alpha, g, z) = sum of c_ijml A^i alpha^j g^m z^l,   z = sqrt((IOR - 1) / (IOR + 1))

The radius does not enter: a half-space's albedo does not depend on its scale. An object whose
size is within some 20-100 radii (at anisotropy g, 1 / (1 - g) times that) lets light through,
which Cycles renders and EEVEE's screen-space scattering does not; no closed form of the material
can carry that, and on such objects EEVEE's A is nearer Cycles than k A (docs/parity.md,
"Subsurface"). So the node does not apply k yet: the comparison uses it to say which part of a
subsurface sphere's difference is the material and which the light through the object.
"""

import numpy as np

METHODS = ("RANDOM_WALK", "RANDOM_WALK_SKIN")
A_DEGREE = 5
# fitted ranges: IOR 1.3-2.2 (z clamped to them), anisotropy 0-0.9 (as Cycles clamps it)
Z_RANGE = (float(np.sqrt(0.3 / 2.3)), float(np.sqrt(1.2 / 3.2)))
ANISOTROPY_MAX = 0.9
# (j, m, l): the powers of alpha, g and z in the coefficient of each power of A; the skin walk's
# alpha is 1 and its Subsurface IOR moves k by less than the noise (1.2-1.6 measured), so its k is
# a polynomial in A and g only
MONOMIALS = {
    "RANDOM_WALK": tuple((j, m, l) for j in range(3) for m in range(3 - j) for l in range(2)),
    "RANDOM_WALK_SKIN": tuple((0, m, 0) for m in range(3)),
}


def variables(roughness, ior, anisotropy):
    """(alpha, g, z) as the fit reads them."""
    alpha = np.clip(np.asarray(roughness, float), 0.0, 1.0) ** 2
    g = np.clip(np.asarray(anisotropy, float), 0.0, ANISOTROPY_MAX)
    ior = np.maximum(np.asarray(ior, float), 1.0)
    z = np.clip(np.sqrt((ior - 1.0) / (ior + 1.0)), *Z_RANGE)
    return alpha, g, z


def powers(A, roughness, ior, anisotropy, method):
    """A^i alpha^j g^m z^l, one column per (i, (j, m, l)), i major."""
    alpha, g, z = variables(roughness, ior, anisotropy)
    A = np.clip(np.asarray(A, float), 0.0, 1.0)
    return np.stack([A ** i * alpha ** j * g ** m * z ** l
                     for i in range(A_DEGREE + 1) for j, m, l in MONOMIALS[method]], axis=-1)


def ratio(A, roughness, ior, anisotropy, method, coefficients=None):
    """k: Cycles' half-space subsurface albedo over its (clamped) base colour ``A``."""
    coefficients = COEFFICIENTS[method] if coefficients is None else coefficients
    return powers(A, roughness, ior, anisotropy, method) @ np.ravel(coefficients)


# fitted to Cycles 5.3's furnace (tests/luts/subsurface_cycles_5.3.npy: 256 samples, albedos 0.05-1,
# roughness 0-1, IOR 1.3-2.2, anisotropy 0 / 0.45 / 0.9): one row per power of A, one column per
# MONOMIALS entry. Random walk: max error 0.023 (0.014 for albedos >= 0.2), rms 0.004; skin: 0.008
# at anisotropy 0, 0.033 at 0.45, 0.089 at 0.9, where Cycles' skin walk jumps from 1.15 A to 1.32 A
# between A = 0.6 and 0.7 (measured on greys too), which a quintic does not follow
COEFFICIENTS = {
    "RANDOM_WALK": (
        (0.94118, -0.23426, -0.26610, -0.39232, -0.29070, 0.28775, 0.03215, 0.18985, -0.05904,
         0.48308, -0.06415, 0.19568),
        (-0.20153, 0.15732, -0.34215, 1.10598, 6.02697, -3.00865, -0.38979, 0.78688, 0.00657,
         0.35948, 0.40915, -1.40761),
        (1.62763, 0.77205, 1.83092, -2.97918, -18.18809, 13.81528, 2.40661, -5.89249, 0.53632,
         -8.38402, -2.47105, 7.15442),
        (-4.26114, -2.92093, -2.29339, 7.21596, 24.71236, -27.86854, -6.56190, 15.50961,
         -0.73427, 18.71868, 6.62049, -17.36510),
        (5.24997, 4.01125, 1.73528, -8.27746, -17.22348, 25.36558, 7.40921, -17.43422, 0.10292,
         -16.34481, -7.26219, 18.12100),
        (-2.43947, -1.80987, -0.68991, 3.32872, 5.02301, -8.58413, -2.90725, 6.88414, 0.15091,
         5.15557, 2.77402, -6.70809),
    ),
    "RANDOM_WALK_SKIN": (
        (0.98693, 0.18613, -0.69856),
        (-0.39127, -4.52894, 13.39262),
        (3.26733, 24.67452, -70.81533),
        (-9.61536, -60.25028, 168.32429),
        (12.02723, 66.43837, -178.31505),
        (-5.36106, -26.59322, 68.22289),
    ),
}
