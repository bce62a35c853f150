"""Thin film on the dielectric: the colour Cycles' Belcour-Barla film gives the specular,
as ``luts/thin_film.albedo_ratio`` computes it (the film's reflectance at the lobe's mean V.H,
its interference damped by the lobe's spread of V.H, over the bare interface's Fresnel there),
with the sensitivity curves of the running Blender's Cycles (``compat.THIN_FILM_SENSITIVITY``).
EEVEE's own Principled ignores the film; this multiplies the dielectric albedo by that ratio."""

import itertools
import math

from ...luts import thin_film as film
from .. import compat

TWO_PI_NM = 2e-9 * math.pi  # phase per nm of optical path, per unit of a term's position


def ratio(b, s):
    """Per channel, what the film makes of the dielectric's albedo at this pixel."""
    b.frame("Thin film: Airy reflectance over the lobe / bare Fresnel (Belcour & Barla 2017)")
    NoV = b.math("ADD", s.NoV, 0.0, clamp=True, label="N.V in [0, 1]")
    VoH, spread = _lobe_view(b, NoV, s.roughness)
    n_film = _faded_film_ior(b, s)
    (rs12, rp12), cos_film = _amplitudes(b, VoH, n_film, "air | film")
    (rs23, rp23), _ = _amplitudes(b, cos_film, b.math("DIVIDE", s.ior, n_film, label="IOR / film IOR"),
                                  "film | base")
    K0, K = _airy_coefficients(b, (rs12, rp12), (rs23, rp23))
    path = b.math("MULTIPLY", b.math("MULTIPLY", n_film, s.film_thickness, label="n d"), 2.0, label="2 n d")
    OPD = b.math("MULTIPLY", path, cos_film, label="OPD = 2 n d cos (film)")
    # d cos(film) / d V.H = V.H / (n^2 cos(film)), Snell's law
    slope = b.math("DIVIDE", VoH, b.math("MAXIMUM", b.math("MULTIPLY", b.math("MULTIPLY", n_film, n_film),
                                                           cos_film), 1e-6), label="d cos(film) / d V.H")
    sigma = b.math("MULTIPLY", b.math("MULTIPLY", path, spread), slope, label="spread of the OPD")
    model = compat.THIN_FILM_SENSITIVITY
    summed = K0
    for m, S in enumerate(_sensitivities(b, model, OPD, sigma), start=1):
        summed = b.vmath("MULTIPLY_ADD", S, K[m - 1], summed, label=f"+ K{m} S{m}")
    if model.to_rgb != film.REC709_FIT.to_rgb:
        summed = b.node("ShaderNodeCombineXYZ", "film, linear Rec.709",
                        [b.vmath("DOT_PRODUCT", summed, row, label=f"XYZ -> {c}")
                         for c, row in zip("RGB", model.to_rgb)]).outputs[0]
    rgb = b.vmath("MINIMUM", b.vmath("MAXIMUM", summed, (0.0, 0.0, 0.0)), (1.0, 1.0, 1.0), label="film reflectance")
    (rs, rp), _ = _amplitudes(b, VoH, s.ior, "air | base")
    bare = b.math("MULTIPLY", b.math("ADD", b.math("MULTIPLY", rs, rs), b.math("MULTIPLY", rp, rp)), 0.5,
                  label="bare Fresnel")
    return b.vmath("DIVIDE", rgb, b.math("MAXIMUM", bare, 1e-6), label="film / bare")


def _lobe_view(b, NoV, roughness):
    """(mean, spread) of V.H over the lobe: the fits VOH_MEAN and VOH_SPREAD side by side in
    one vector (x: mean - N.V, y: spread), by Horner's rule in N.V and then in roughness."""
    rows = [b.vmath("MULTIPLY_ADD", b.vmath("MULTIPLY_ADD", NoV, (mean[2], spread[2], 0.0), (mean[1], spread[1], 0.0)),
                    NoV, (mean[0], spread[0], 0.0), label=f"r^{i + 1} terms")
            for i, (mean, spread) in enumerate(itertools.zip_longest(film.VOH_MEAN, film.VOH_SPREAD,
                                                                     fillvalue=(0.0, 0.0, 0.0)))]
    poly = rows[-1]
    for row in reversed(rows[:-1]):
        poly = b.vmath("MULTIPLY_ADD", poly, roughness, row)
    poly = b.node("ShaderNodeSeparateXYZ", "V.H fits", [b.vmath("MULTIPLY", poly, roughness)]).outputs
    VoH = b.math("MINIMUM", b.math("MAXIMUM", b.math("ADD", NoV, poly[0]), film.VOH_MIN), 1.0, label="mean V.H")
    return VoH, b.math("MAXIMUM", poly[1], 0.0, label="spread of V.H")


def _faded_film_ior(b, s):
    fade = b.node("ShaderNodeMapRange", "film fade-in (0 to 30 nm)", [s.film_thickness, 0.0, film.FADE_NM, 0.0, 1.0],
                  interpolation_type="SMOOTHSTEP", clamp=True).outputs[0]
    return b.math("MULTIPLY_ADD", b.math("SUBTRACT", s.film_ior, 1.0), fade, 1.0, label="film IOR, faded")


def _amplitudes(b, cos_i, eta, label):
    """Signed Fresnel amplitudes (r_s, r_p) of an interface of relative index ``eta`` and the
    transmitted cosine (0 under total internal reflection: the amplitudes are then +-1)."""
    sin_t2 = b.math("DIVIDE", b.math("SUBTRACT", 1.0, b.math("MULTIPLY", cos_i, cos_i)),
                    b.math("MULTIPLY", eta, eta), label=f"sin^2 t ({label})")
    cos_t = b.math("SQRT", b.math("MAXIMUM", b.math("SUBTRACT", 1.0, sin_t2), 0.0), label=f"cos t ({label})")
    eta_cos_t = b.math("MULTIPLY", eta, cos_t)
    eta_cos_i = b.math("MULTIPLY", eta, cos_i)
    rs = b.math("DIVIDE", b.math("SUBTRACT", cos_i, eta_cos_t), b.math("ADD", cos_i, eta_cos_t), label=f"r_s ({label})")
    rp = b.math("DIVIDE", b.math("SUBTRACT", eta_cos_i, cos_t), b.math("ADD", eta_cos_i, cos_t), label=f"r_p ({label})")
    return (rs, rp), cos_t


def _airy_coefficients(b, r12, r23):
    """K0 = the mean over s and p of R12 + Rs, and K_m = their sum of (Rs - T121) rho^m (the mean's
    1/2 times the series' 2), rho = -r12 r23: s and p side by side in a vector's x and y."""
    r12 = b.node("ShaderNodeCombineXYZ", "r12 (s, p)", [*r12, 0.0]).outputs[0]
    r23 = b.node("ShaderNodeCombineXYZ", "r23 (s, p)", [*r23, 0.0]).outputs[0]
    R12 = b.vmath("MULTIPLY", r12, r12, label="R12")
    R23 = b.vmath("MULTIPLY", r23, r23, label="R23")
    T121 = b.vmath("SUBTRACT", (1.0, 1.0, 0.0), R12, label="T121")
    Rs = b.vmath("DIVIDE", b.vmath("MULTIPLY", b.vmath("MULTIPLY", T121, T121), R23),
                 b.vmath("SUBTRACT", (1.0, 1.0, 1.0), b.vmath("MULTIPLY", R12, R23)), label="Rs")
    K0 = b.vmath("DOT_PRODUCT", b.vmath("ADD", R12, Rs), (0.5, 0.5, 0.0), label="K0")
    rho = b.scale(b.vmath("MULTIPLY", r12, r23), -1.0, label="rho = -r12 r23")
    term, K = b.vmath("SUBTRACT", Rs, T121, label="Rs - T121"), []
    for m in range(1, film.ORDERS + 1):
        term = b.vmath("MULTIPLY", term, rho, label=f"(Rs - T121) rho^{m}")
        K.append(b.vmath("DOT_PRODUCT", term, (1.0, 1.0, 0.0), label=f"K{m}"))
    return K0, K


def _sensitivities(b, model, OPD, sigma):
    """S(m OPD, m sigma) for m = 1..ORDERS (``luts/thin_film.sensitivity``): per term and channel
    amplitude cos(position m k) exp(-m^2 (variance k^2 + (position s)^2 / 2)), k = 2 pi 1e-9 OPD,
    s = 2 pi 1e-9 sigma; the exponential of order m is that of order 1 raised to m^2."""
    k = b.math("MULTIPLY", OPD, TWO_PI_NM, label="phase k")
    k2 = b.math("MULTIPLY", k, k, label="k^2")
    s = b.math("MULTIPLY", sigma, TWO_PI_NM, label="s")
    s2 = b.math("MULTIPLY", s, s, label="s^2")
    orders = [k] + [b.math("MULTIPLY", k, float(m), label=f"{m} k") for m in range(2, film.ORDERS + 1)]
    sums = [None] * film.ORDERS
    for t, (amplitude, position, variance) in enumerate(model.terms, start=1):
        exponent = b.vmath("MULTIPLY_ADD", tuple(-v for v in variance), k2,
                           b.scale(tuple(-0.5 * p * p for p in position), s2), label=f"term {t}: exponent")
        parts = b.node("ShaderNodeSeparateXYZ", f"term {t}: exponents", [exponent]).outputs
        damping = b.node("ShaderNodeCombineXYZ", f"term {t}: exp (m = 1)",
                         [b.math("EXPONENT", parts[c]) for c in range(3)]).outputs[0]
        damped = _powers(b, damping, [m * m for m in range(1, film.ORDERS + 1)], f"term {t}: exp")
        for m, (mk, damp) in enumerate(zip(orders, damped)):
            cosines = b.vmath("COSINE", b.scale(position, mk), label=f"term {t}: cos (position {m + 1} k)")
            wave = b.vmath("MULTIPLY", cosines, damp)
            sums[m] = b.vmath("MULTIPLY", wave, amplitude, label=f"S{m + 1}, term {t}") if sums[m] is None else \
                b.vmath("MULTIPLY_ADD", wave, amplitude, sums[m], label=f"S{m + 1}, + term {t}")
    return sums


def _powers(b, base, exponents, label):
    """``base`` raised to each of ``exponents`` (integers >= 1) by repeated squaring: base^9 is
    ((base^2)^2)^2 base, four multiplications."""
    squares = [base]
    while 2 ** len(squares) <= max(exponents):
        squares.append(b.vmath("MULTIPLY", squares[-1], squares[-1], label=f"{label}^{2 ** len(squares)}"))
    powers = []
    for n in exponents:
        factors = [squares[i] for i in reversed(range(len(squares))) if n >> i & 1]
        power = factors[0]
        for factor in factors[1:]:
            power = b.vmath("MULTIPLY", power, factor, label=f"{label}^{n}")
        powers.append(power)
    return powers
