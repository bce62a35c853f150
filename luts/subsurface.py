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

the IOR the walk's interface has: Cycles' ``ior_from_F0`` of the dielectric's F0, so Specular IOR
Level moves it (0: IOR 1, no interface), as the node reads it (z = F0^(1/4)).

The radius does not enter: a half-space's albedo does not depend on its scale. An object whose
size is within some 20-100 radii lets light through, which Cycles renders and EEVEE's
screen-space scattering does not: the walk leaves through the far side instead of being
absorbed, so a finite object reflects more than the half-space. On Cycles' furnace sphere of
radius R, at rho = radius x scale / R stretched by the anisotropy (s(g), fitted), that is

    albedo = min(k A T(rho, A), 1),   T(rho, A) = max(1 + sum of t_ij rho^i A^j, 1)  (i = 1..3, j = 0..4)

up to RHO_MAX. A cubic does not follow the walk further; there the light the object absorbs
falls as 1 / (1 + x), x growing with rho as light crosses more of the object unscattered (at
large radii a sphere reflects nearly all it receives, whatever its colour), from the albedo a_c
at RHO_MAX:

    albedo = 1 - (1 - a_c) (1 + x(RHO_MAX, A)) / (1 + x(rho, A)),
    x(rho, A) = rho max(sum of u_ij w^i A^j, 0),   w = rho / (1 + rho)  (i = 0..1, j = 0..2)

continuous at RHO_MAX, never below a_c, 1 as rho grows. The node takes R as half the object's
smallest dimension (EEVEE gives a shader no thickness; an Attribute node can read the object's
dimensions), an object with no size as a half-space.
"""

import numpy as np

METHODS = ("RANDOM_WALK", "RANDOM_WALK_SKIN")
A_DEGREE = 5
# fitted ranges: IOR 1-2.2 (z clamped to them; 1: no interface, as at Specular IOR Level 0),
# anisotropy 0-0.9 (as Cycles clamps it)
Z_RANGE = (0.0, float(np.sqrt(1.2 / 3.2)))
ANISOTROPY_MAX = 0.9
# (j, m, l): the powers of alpha, g and z in the coefficient of each power of A; the skin walk's
# alpha is 1 and its Subsurface IOR moves k by less than the noise (1.2-1.6 measured), so its k is
# a polynomial in A and g only
MONOMIALS = {
    "RANDOM_WALK": tuple((j, m, l) for j in range(3) for m in range(3 - j) for l in range(3)),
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


def stretch(anisotropy, method):
    """s(g): how much sooner light gets through at Subsurface Anisotropy g, fitted to Cycles'
    walk (1.77 and 6.05 at g = 0.45 and 0.9 for the random walk, 0.87 and 0.60 for the skin walk,
    which scatters differently)."""
    g = np.clip(np.asarray(anisotropy, float), 0.0, ANISOTROPY_MAX)
    if method == "RANDOM_WALK":
        return 1.0 / (1.0 - STRETCH[method][0] * g)
    return 1.0 + g * (STRETCH[method][0] + STRETCH[method][1] * g)


def through(rho, A, method, coefficients=None):
    """T(rho, A): what a sphere of radius R reflects over a half-space, rho the (stretched)
    radius over R, held at RHO_MAX."""
    coefficients = THROUGH[method] if coefficients is None else coefficients
    rho = np.clip(np.asarray(rho, float), 0.0, RHO_MAX)
    A = np.clip(np.asarray(A, float), 0.0, 1.0)
    return np.maximum(1.0 + through_powers(rho, A) @ np.ravel(coefficients), 1.0)


def through_powers(rho, A):
    """rho^i A^j, i = 1..3 major, j = 0..4."""
    return np.stack([rho ** i * A ** j for i in range(1, 4) for j in range(5)], axis=-1)


def absorbed_tail(rho, A, method, coefficients=None):
    """(1 + x(RHO_MAX, A)) / (1 + x(rho, A)): how the absorbed light falls past RHO_MAX (1 before)."""
    coefficients = TAIL[method] if coefficients is None else coefficients
    rho = np.maximum(np.asarray(rho, float), RHO_MAX)
    A = np.clip(np.asarray(A, float), 0.0, 1.0)
    x = lambda r: r * np.maximum(tail_powers(r, A) @ np.ravel(coefficients), 0.0)
    return (1.0 + x(np.full(rho.shape, RHO_MAX))) / (1.0 + x(rho))


def tail_powers(rho, A):
    """w^i A^j, w = rho / (1 + rho), i = 0..1 major, j = 0..2."""
    w = rho / (1.0 + rho)
    return np.stack([np.broadcast_to(w ** i * A ** j, np.broadcast(rho, A).shape)
                     for i in range(2) for j in range(3)], axis=-1)


def object_ratio(A, roughness, ior, anisotropy, radius, size, method, through_coefficients=None,
                 tail_coefficients=None):
    """Cycles' random walk's albedo over the base colour ``A`` on an object of smallest
    dimension ``size`` (0: a half-space), ``radius`` = Subsurface Radius x Scale:
    tail min(k T, 1 / A) + (1 - tail) / A, the albedo of the docstring over A."""
    A = np.clip(np.asarray(A, float), 0.0, 1.0)
    half = np.asarray(size, float) / 2.0
    rho = np.divide(radius, half, out=np.zeros(np.broadcast(radius, half).shape), where=half > 0)
    rho = rho * stretch(anisotropy, method)
    kT = ratio(A, roughness, ior, anisotropy, method) * through(rho, A, method, through_coefficients)
    inverse = np.divide(1.0, A, out=np.zeros(A.shape), where=A > 0)
    tail = absorbed_tail(rho, A, method, tail_coefficients)
    return tail * np.minimum(kT, np.where(A > 0, inverse, np.inf)) + (1.0 - tail) * inverse


def ratio(A, roughness, ior, anisotropy, method, coefficients=None):
    """k: Cycles' half-space subsurface albedo over its (clamped) base colour ``A``."""
    coefficients = COEFFICIENTS[method] if coefficients is None else coefficients
    return powers(A, roughness, ior, anisotropy, method) @ np.ravel(coefficients)


# fitted to Cycles 5.3's furnace (tests/luts/subsurface_cycles_5.3.npy: 256 samples, albedos 0.05-1,
# roughness 0-1, IOR 1-2.2, anisotropy 0 / 0.45 / 0.9): one row per power of A, one column per
# MONOMIALS entry. Random walk: max error 0.024 (0.015 for albedos >= 0.2), rms 0.004; skin: 0.008
# at anisotropy 0, 0.033 at 0.45, 0.089 at 0.9, where Cycles' skin walk jumps from 1.15 A to 1.32 A
# between A = 0.6 and 0.7 (measured on greys too), which a quintic does not follow
COEFFICIENTS = {
    "RANDOM_WALK": (
        (0.95734, -0.26923, 0.01050, -0.19193, -0.69248, 0.29374, -0.28168, 0.23863, 0.05938, 0.00348, 0.28113,
         -0.07049, 0.00436, 0.24233, 0.22437, 0.00170, -0.09892, 0.31130),
        (-0.22692, 0.16890, 0.05685, -0.86369, 3.52196, -2.60620, 6.03262, -2.94077, -0.14582, -0.03937,
         -0.27104, 0.75390, 0.04602, -0.11155, 0.70375, 0.00948, -0.07304, -1.08285),
        (1.76179, 0.74991, -0.37286, 3.00017, -9.91277, 8.56058, -18.19393, 14.35218, -0.94926, 0.27285,
         -0.50748, -2.66492, -0.42188, -3.33025, -5.88709, -0.11511, 1.09122, 3.13483),
        (-4.87407, -1.86957, 0.06712, -3.06537, 16.19803, -13.55253, 24.46731, -29.67533, 4.10353, -0.72094,
         0.71116, 7.34841, 1.10523, 9.13925, 11.11311, 0.30556, -1.48112, -7.70464),
        (6.11799, 2.06458, 0.69807, 1.39092, -13.41841, 10.36417, -16.72269, 27.25507, -5.12066, 0.82152,
         -0.10808, -9.40244, -1.17782, -9.24919, -8.51485, -0.35463, 0.46138, 8.91698),
        (-2.82012, -0.86395, -0.46669, -0.29453, 4.30506, -3.06219, 4.75964, -9.23134, 2.06463, -0.33980,
         -0.09258, 4.06193, 0.44349, 3.31506, 2.34246, 0.15531, 0.09754, -3.57491),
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

# T's stretch of rho by the anisotropy: the random walk 1 / (1 - a g), the skin walk 1 + g (a + b g)
STRETCH = {"RANDOM_WALK": (0.94,), "RANDOM_WALK_SKIN": (-0.138, -0.341)}
RHO_MAX = 0.25
# fitted to Cycles 5.3's furnace sphere (tests/luts/subsurface_through_cycles_5.3.npy: 256 samples,
# radius x scale 0.001-3.2 on the 0.9 sphere, albedos 0.025-1, anisotropy 0 / 0.45 / 0.9; the random
# walk at roughness 0 / 0.5 / 1, IOR 2.2 / 1.5 / 1.3): rows i = 1..3, columns j = 0..4. With k,
# over radius x scale 0.005-0.1 and albedos from 0.2: random walk within 1.5% at anisotropy 0 and
# 0.45, skin walk 0.9% at 0 (3.3% at 0.45, k's own error)
THROUGH = {
    "RANDOM_WALK": ((0.99234, 1.24615, -6.34896, 10.73454, -4.65821),
                    (-1.14791, 6.85671, 69.51159, -129.4437, 41.01023),
                    (17.52741, -112.49211, 132.08264, -168.84361, 159.62137)),
    "RANDOM_WALK_SKIN": ((3.25869, -19.80998, 48.47433, -51.42427, 19.49508),
                         (-16.58732, 180.76505, -536.39258, 615.69776, -243.45585),
                         (128.5679, -1219.47834, 3544.36387, -4086.87147, 1635.9146)),
}
# fitted to the same furnace spheres past RHO_MAX (every anisotropy, albedos from 0.1): rows i = 0..1,
# columns j = 0..2. With k and T, over radius x scale up to 0.8 past RHO_MAX and albedos from 0.2:
# random walk within 7.4% / 3.4% / 2.8% at anisotropy 0 / 0.45 / 0.9, skin walk 5.7% / 8.2% / 10%
# (T held at RHO_MAX: 53% / 65% / 73% and 47% / 42% / 27%); the random walk at anisotropy 0.9
# over radius x scale 0.005-0.1, mostly past RHO_MAX, 3.6% (held: 44%)
TAIL = {
    "RANDOM_WALK": ((-0.91924, 6.93146, -5.6091), (1.59762, -7.25597, 24.31916)),
    "RANDOM_WALK_SKIN": ((-1.08434, 7.05624, -8.92305), (2.37031, -7.03081, 8.52663)),
}
