"""Thin-film interference on a dielectric, as Cycles' Principled BSDF renders its Thin Film
inputs, and what of it a GGX lobe reflects.

The film's reflectance is Belcour & Barla 2017, *A Practical Extension to Microfacet Theory for
the Modeling of Varying Iridescence*, eq. 10: the Airy summation over path-order differences,
truncated after m = 3 as Cycles does. Its colour integrates cos(2 pi OPD / lambda) against
sensitivity curves (eq. 11), which each Cycles writes as Gaussians in Fourier space:

* ``XYZ_FIT`` (Cycles 4.2 and 4.5): Belcour & Barla's fit of the CIE XYZ curves, converted to
  linear Rec.709 with Illuminant E adapted by the white point;
* ``REC709_FIT`` (Cycles 5.0 on): Cycles tabulates the Rec.709 curves themselves (CIE 1931 2 deg
  through the XYZ to Rec.709 matrix, each normalised to 1 at OPD 0); three Gaussians per channel
  fitted to them here (test_luts holds the fit against tests/luts/cie1931.npy).

Renders of a mirror in a white furnace land on each within 5e-4 (tests/luts/thin_film_*.npy).
Layers: air (1) | film (``film_ior``, ``thickness`` nm) | substrate (``ior``).
"""

from dataclasses import dataclass

import numpy as np

from .shading import F82_SCALE, F82_SCHLICK, f82_factor


@dataclass(frozen=True)
class Sensitivity:
    """S(OPD) = to_rgb . sum over terms of amplitude cos(position k) exp(-variance k^2), per
    channel, k = 2 pi 1e-9 OPD: each term a triple of 3-vectors (amplitude, position, variance)."""
    terms: tuple
    to_rgb: tuple


XYZ_TO_REC709 = np.array([[3.2404542, -1.5371385, -0.4985314],
                          [-0.9692660, 1.8760108, 0.0415560],
                          [0.0556434, -0.2040259, 1.0572252]])
WHITE_XYZ = np.array([0.95047, 1.0, 1.08883])
_XYZ_NORM = 1.0685e-7
_XYZ_VAR = np.array([4.3278e+09, 9.3046e+09, 6.6121e+09])
# Belcour & Barla's supplemental ``evalSensitivity``: one Gaussian per XYZ channel, a second for X
XYZ_FIT = Sensitivity(
    terms=((tuple(np.array([5.4856e-13, 4.4201e-13, 5.2481e-13]) * np.sqrt(2.0 * np.pi * _XYZ_VAR) / _XYZ_NORM),
            (1.6810e+06, 1.7953e+06, 2.2084e+06), tuple(_XYZ_VAR)),
           ((1.64408e-8 / _XYZ_NORM, 0.0, 0.0), (2.2399e+06, 0.0, 0.0), (4.5282e+09, 0.0, 0.0))),
    to_rgb=tuple(map(tuple, XYZ_TO_REC709 * WHITE_XYZ)))
# least squares over OPD 0..12000 nm (scipy, 30 random starts per channel): within 0.04 of the
# tabulated curves (the XYZ fit is 0.31 from them in R)
REC709_FIT = Sensitivity(
    terms=(((1.38472, 1.28502, 1.06465), (1.64977e6, 1.8347e6, 2.20611e6), (2.95397e9, 6.68365e9, 5.65466e9)),
           ((-0.44005, -0.18972, -0.14259), (1.9225e6, 1.62633e6, 1.79601e6), (4.38212e9, 2.08664e9, 5.3242e9)),
           ((0.05969, -0.09246, 0.07436), (2.29045e6, 2.26675e6, 2.31805e6), (2.19511e9, 3.46838e9, 0.84879e9))),
    to_rgb=((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)))
# below this thickness the film fades into the bare interface: the Airy model needs a film
# thicker than the light's coherence length (Cycles blends its IOR towards 1 over 0..30 nm)
FADE_NM = 30.0
ORDERS = 3
# V.H over a GGX dielectric lobe, weighted by what it reflects (the lobe's F = 1 weight times the
# Fresnel of IOR 1.5, so that the film's ratio is averaged where the reflected light is):
# mean - N.V = sum over i = 1..3 and spread (standard deviation) = sum over i = 1..4, j = 0..2,
# of c[i-1][j] r^i (N.V)^j. Least squares over N.V in [0.2, 1], roughness in [0, 1], the spread's
# relative to 0.01 + itself, so that the narrow lobes are fitted too (fit_lobe_view): within
# 0.013 and 0.008 of the integrals there
VOH_MEAN = ((-0.2072, -0.1671, 0.4537), (1.5969, -1.6336, -0.4326), (-0.92, 1.4655, -0.2588))
VOH_SPREAD = ((0.0573, -0.0275, -0.0373), (0.506, 3.6758, -3.5358), (-0.0839, -8.1527, 7.2076),
              (-0.2192, 4.4379, -3.7543))
FIT_IOR = 1.5
VOH_MIN = 0.01


def film_ior_faded(thickness, film_ior):
    """The film's IOR, blended to the air's below FADE_NM (smoothstep)."""
    x = np.clip(np.asarray(thickness, dtype=np.float64) / FADE_NM, 0.0, 1.0)
    return 1.0 + (np.asarray(film_ior, dtype=np.float64) - 1.0) * x * x * (3.0 - 2.0 * x)


def safe_divide(a, b):
    """a / b, and 0 where b is 0, as a shader node's Divide."""
    a, b = np.broadcast_arrays(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64))
    return np.divide(a, b, out=np.zeros_like(a), where=b != 0.0)


def amplitudes(cos_i, eta):
    """Fresnel amplitudes (r_s, r_p) of an interface of relative index ``eta`` (signed: a
    negative one shifts the phase by pi), and the transmitted cosine (0 under total internal
    reflection, where the amplitudes are +-1)."""
    cos_t = np.sqrt(np.maximum(1.0 - safe_divide(1.0 - cos_i**2, eta**2), 0.0))
    return (safe_divide(cos_i - eta * cos_t, cos_i + eta * cos_t),
            safe_divide(eta * cos_i - cos_t, eta * cos_i + cos_t)), cos_t


# S(OPD) = the colour of exp(i 2 pi OPD / lambda) against the sensitivity curves, S(0) = 1
# (Belcour & Barla, eq. 11): each term a Gaussian in wavenumber, whose transform is
# amplitude exp(i position k) exp(-variance k^2). Over a lobe the OPD spreads with standard
# deviation sigma: each phasor's average is damped by exp(-(position s)^2 / 2), the Gaussian's
# characteristic function. Returns (real part, imaginary part), each (..., 3).
def sensitivity_phasor(OPD, sigma=0.0, model=REC709_FIT):
    k = 2e-9 * np.pi * np.asarray(OPD, dtype=np.float64)[..., None]
    s = 2e-9 * np.pi * np.asarray(sigma, dtype=np.float64)[..., None]
    re = im = 0.0
    for amplitude, position, variance in (np.array(term) for term in model.terms):
        envelope = amplitude * np.exp(-variance * k**2 - 0.5 * (position * s) ** 2)
        re, im = re + envelope * np.cos(position * k), im + envelope * np.sin(position * k)
    to_rgb = np.array(model.to_rgb).T
    return re @ to_rgb, im @ to_rgb


def sensitivity(OPD, sigma=0.0, model=REC709_FIT):
    """The real part of ``sensitivity_phasor``: the colour of cos(2 pi OPD / lambda)."""
    return sensitivity_phasor(OPD, sigma, model)[0]


# Per polarisation R = R12 + Rs + sum_m 2 C_m Re(exp(i m phi) S(m OPD)),
# Rs = T121^2 R23 / (1 - R12 R23), C_m = (Rs - T121) (R12 R23)^(m/2), exp(i phi) the phase
# shifts at both interfaces, exp(i phi23) times -sign(r12) (Belcour & Barla 2017, eq. 10).
# ``R23`` and the phasor's parts broadcast against (..., 3).
def _airy(R12, R23, phasor, OPD, sigma, model):
    T121 = 1.0 - R12
    r123 = np.sqrt(R12 * R23)
    Rs = safe_divide(T121**2 * R23, 1.0 - R12 * R23)
    total, term = R12 + Rs, Rs - T121
    power = phasor
    for m in range(1, ORDERS + 1):
        term = term * r123
        re, im = sensitivity_phasor(m * OPD, m * sigma, model)
        total = total + 2.0 * term * (power[0] * re - power[1] * im)
        power = (power[0] * phasor[0] - power[1] * phasor[1], power[0] * phasor[1] + power[1] * phasor[0])
    return total


def _film_layer(cos_theta, thickness, film_ior, spread):
    """The air | film interface: the faded film IOR, its signed amplitudes, the cosine in the
    film, the OPD 2 n d cos(film) and its spread over a lobe whose cosine spreads by ``spread``."""
    film_ior = film_ior_faded(thickness, film_ior)
    r12, cos_film = amplitudes(cos_theta, film_ior)
    OPD = 2.0 * film_ior * thickness * cos_film
    # d cos_film / d cos_theta = cos_theta / (film_ior^2 cos_film), by Snell's law
    sigma = 2.0 * film_ior * thickness * spread * cos_theta / np.maximum(film_ior**2 * cos_film, 1e-6)
    return film_ior, r12, cos_film, OPD, sigma


def reflectance(cos_theta, thickness, film_ior=1.33, ior=1.5, spread=0.0, model=REC709_FIT):
    """Linear Rec.709 reflectance of the film over a dielectric at incidence cosine
    ``cos_theta``, shape (..., 3), with ``model``'s sensitivities; with ``spread``, the standard
    deviation of the cosine over a lobe, its average there. At dielectric interfaces the phases
    are 0 or pi: exp(i phi) = -sign(r12 r23)."""
    cos_theta, thickness, film_ior, ior, spread = np.broadcast_arrays(
        *(np.asarray(v, dtype=np.float64) for v in (cos_theta, thickness, film_ior, ior, spread)))
    film_ior, r12, cos_film, OPD, sigma = _film_layer(cos_theta, thickness, film_ior, spread)
    r23, _ = amplitudes(cos_film, safe_divide(ior, film_ior))
    rgb = 0.0
    for a12, a23 in zip(r12, r23):  # s, then p
        phasor = (-np.sign(a12 * a23)[..., None], 0.0)
        rgb = rgb + 0.5 * _airy((a12**2)[..., None], (a23**2)[..., None], phasor, OPD, sigma, model)
    return np.clip(rgb, 0.0, 1.0)


# Cycles' Principled (and Metallic F82) metal under a film: n and k per channel from F0 and
# F82 = F(1/7) by Gulbrandsen 2014, "Artist Friendly Metallic Fresnel", eqs. 3 and 4 (r = F0,
# g = F82): n = g (1 - r)/(1 + r) + (1 - g) (1 + sqrt r)/(1 - sqrt r),
# k = sqrt((r (n + 1)^2 - (n - 1)^2) / (1 - r)).
def gulbrandsen_nk(F0, F82):
    r = np.minimum(F0, 0.999)
    sqrt_r = np.sqrt(r)
    n = F82 * (1.0 - r) / (1.0 + r) + (1.0 - F82) * (1.0 + sqrt_r) / (1.0 - sqrt_r)
    k = np.sqrt(np.maximum((r * (n + 1.0) ** 2 - (n - 1.0) ** 2) / (1.0 - r), 0.0))
    return n, k


# The film | metal interface (Born & Wolf 14.4.1, with n + ik): the phase shifts of s and p as
# unit phasors; u^2, v^2 the real and imaginary parts of sqrt(n~^2 - eta1^2 sin^2) squared. Its
# reflectance is the F82 curve through F0' of n / eta1, k / eta1 and the metal's F82 in air, as
# Cycles' ``fresnel_conductor_polarized`` computes it when given an F82.
def _conductor_phasors(cos_i, eta1, n, k):
    t1 = n**2 - k**2 - eta1**2 * (1.0 - cos_i**2)
    t2 = np.sqrt(t1**2 + (2.0 * n * k) ** 2)
    u2, v2 = np.maximum(0.5 * (t2 + t1), 0.0), np.maximum(0.5 * (t2 - t1), 0.0)
    u, v = np.sqrt(u2), np.sqrt(v2)

    def unit(re, im):
        magnitude = np.hypot(re, im)
        zero = magnitude == 0.0
        return np.where(zero, 1.0, re / np.where(zero, 1.0, magnitude)), np.where(zero, 0.0, im / np.where(zero, 1.0, magnitude))
    s = unit(-u2 - v2 + (eta1 * cos_i) ** 2, -2.0 * eta1 * cos_i * v)
    p = unit(((n**2 + k**2) * cos_i) ** 2 - eta1**2 * (u2 + v2),
             2.0 * eta1 * cos_i * (2.0 * n * k * u - (n**2 - k**2) * v))
    return s, p


def metal_reflectance(cos_theta, thickness, F0, F82, film_ior=1.33, spread=0.0, model=REC709_FIT):
    """Linear Rec.709 reflectance of the film over the F82 metal of ``F0`` and ``F82`` (each
    (..., 3), F82 its Fresnel at cos 1/7 in air) at incidence cosine ``cos_theta``, as Cycles
    renders the Principled's metal from 5.0; ``spread`` as for ``reflectance``."""
    cos_theta, thickness, film_ior, spread = np.broadcast_arrays(
        *(np.asarray(v, dtype=np.float64) for v in (cos_theta, thickness, film_ior, spread)))
    F0, F82 = np.asarray(F0, dtype=np.float64), np.asarray(F82, dtype=np.float64)
    film_ior, r12, cos_film, OPD, sigma = _film_layer(cos_theta, thickness, film_ior, spread)
    n, k = gulbrandsen_nk(F0, F82)
    eta1, mu = film_ior[..., None], cos_film[..., None]
    F0_film = ((n / eta1 - 1.0) ** 2 + (k / eta1) ** 2) / ((n / eta1 + 1.0) ** 2 + (k / eta1) ** 2)
    b = F82_SCALE * (F0_film + (1.0 - F0_film) * F82_SCHLICK - F82)
    R23 = np.clip(F0_film + (1.0 - F0_film) * (1.0 - mu) ** 5 - b * mu * (1.0 - mu) ** 6, 0.0, 1.0)
    rgb = 0.0
    for a12, (re, im) in zip(r12, _conductor_phasors(mu, eta1, n, k)):
        sign = -np.sign(a12)[..., None]
        rgb = rgb + 0.5 * _airy((a12**2)[..., None], R23, (re * sign, im * sign), OPD, sigma, model)
    return np.clip(rgb, 0.0, 1.0)


def metal_difference(NoV, roughness, thickness, F0, tint, film_ior=1.33, model=REC709_FIT):
    """What the film changes in the F82 metal's Fresnel (``F0``, edge ``tint``, each (..., 3)),
    per channel: the film's reflectance at the lobe's mean V.H (oscillations damped by its
    spread) less the bare metal's there. The lobe's albedo E times it, added to the bare single
    scattering, follows the filmed Fresnel integrated over the lobe (test_luts: 1% / 2% / 4% on
    average at roughness 0.1 / 0.3 / 0.6); unlike a ratio it holds where the bare metal is black."""
    VoH, spread = lobe_view(NoV, roughness)
    F0, tint = np.asarray(F0, dtype=np.float64), np.asarray(tint, dtype=np.float64)
    F82 = tint * (F0 + (1.0 - F0) * F82_SCHLICK)
    mu = VoH[..., None]
    bare = np.clip(F0 + (1.0 - F0) * (1.0 - mu) ** 5 - f82_factor(F0, tint) * mu * (1.0 - mu) ** 6, 0.0, 1.0)
    return metal_reflectance(VoH, thickness, F0, F82, film_ior, spread, model) - bare


def _polynomial(c, NoV, roughness):
    return sum(roughness ** (i + 1) * sum(cij * NoV**j for j, cij in enumerate(ci)) for i, ci in enumerate(c))


def lobe_view(NoV, roughness):
    """(mean, standard deviation) of V.H over the GGX lobe at (N.V, roughness), weighted by
    what it reflects, from the fit."""
    NoV, roughness = np.asarray(NoV, dtype=np.float64), np.asarray(roughness, dtype=np.float64)
    mean = np.clip(NoV + _polynomial(VOH_MEAN, NoV, roughness), VOH_MIN, 1.0)
    return mean, np.maximum(_polynomial(VOH_SPREAD, NoV, roughness), 0.0)


def albedo_ratio(NoV, roughness, thickness, film_ior=1.33, ior=1.5, model=REC709_FIT):
    """What the film makes of a GGX lobe's dielectric albedo, per channel: the film's
    reflectance averaged over the lobe's V.H (at its mean, oscillations damped by its spread),
    over the bare interface's Fresnel at that mean. Near the integral of the filmed Fresnel over
    the lobe (test_luts: within 5% on average, worst near grazing), unlike the ratio at N.V."""
    VoH, spread = lobe_view(NoV, roughness)
    film = reflectance(VoH, thickness, film_ior, ior, spread, model)
    (r_s, r_p), _ = amplitudes(VoH, np.asarray(ior, dtype=np.float64))
    return film / np.maximum(0.5 * (r_s**2 + r_p**2), 1e-6)[..., None]


def fit_lobe_view(count=4096):
    """Least-squares VOH_MEAN and VOH_SPREAD from the lobe integrals (what the constants are),
    with the grid, the integrals and the fits' values: (mean c, spread c, NoV, r, mean, spread)."""
    from .integrals import _Lobe
    from .microfacet import fresnel_dielectric
    NoV, roughness = (g.ravel() for g in np.meshgrid(np.linspace(0.2, 1.0, 33), np.linspace(0.0, 1.0, 41),
                                                     indexing="ij"))
    lobe = _Lobe(NoV, roughness, count)
    reflected = lobe.weight * fresnel_dielectric(lobe.VoH, FIT_IOR)
    E = lobe.mean(reflected)
    mean = lobe.mean(reflected * lobe.VoH) / E
    spread = np.sqrt(np.maximum(lobe.mean(reflected * lobe.VoH**2) / E - mean**2, 0.0))

    def powers(degree):
        return np.stack([roughness**i * NoV**j for i in range(1, degree + 1) for j in range(3)], axis=1)
    mean_c = np.linalg.lstsq(powers(3), mean - NoV, rcond=None)[0].reshape(3, 3)
    relative = 1.0 / (0.01 + spread)
    spread_c = np.linalg.lstsq(powers(4) * relative[:, None], spread * relative, rcond=None)[0].reshape(4, 3)
    return mean_c, spread_c, NoV, roughness, mean, spread
