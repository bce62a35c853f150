"""Thin film on the dielectric and, where Cycles renders it (``compat.CYCLES_FILMS_METALS``), on
the metal: the colour Cycles' Belcour-Barla film gives the specular, as ``luts/thin_film``
computes it (the film's reflectance at the lobe's mean V.H, its interference damped by the
lobe's spread of V.H, over the bare interface's Fresnel there), with the sensitivity curves of
the running Blender's Cycles (``compat.THIN_FILM_SENSITIVITY``). EEVEE's own Principled ignores
the film; this multiplies the dielectric's albedo by that ratio and adds the difference to the
metal's single-scattering albedo (``luts/thin_film.metal_difference``)."""

import functools
import itertools
import math

from ...luts import thin_film as film
from ...luts.shading import F82_SCALE, F82_SCHLICK
from .. import compat
from . import ggx

TWO_PI_NM = 2e-9 * math.pi  # phase per nm of optical path, per unit of a term's position


class Film:
    """The air | film interface at the lobe's mean V.H and the film's sensitivities there,
    built once for the dielectric and the metal beneath it."""

    def __init__(self, b, s):
        self.b, self.model = b, compat.THIN_FILM_SENSITIVITY
        with b.new_frame("Thin film: air | film at the lobe's mean V.H (Belcour & Barla 2017)") as self.frame:
            NoV = b.math("ADD", s.NoV, 0.0, clamp=True, label="N.V in [0, 1]")
            self.VoH, spread = _lobe_view(b, NoV, s.roughness)
            self.ior = _faded_film_ior(b, s)
            self.r12, self.cos_film = _amplitudes(b, self.VoH, self.ior, "air | film")
            path = b.math("MULTIPLY", b.math("MULTIPLY", self.ior, s.film_thickness, label="n d"), 2.0, label="2 n d")
            self.OPD = b.math("MULTIPLY", path, self.cos_film, label="OPD = 2 n d cos (film)")
            # d cos(film) / d V.H = V.H / (n^2 cos(film)), Snell's law
            n2_cos = b.math("MULTIPLY", b.math("MULTIPLY", self.ior, self.ior), self.cos_film)
            slope = b.math("DIVIDE", self.VoH, b.math("MAXIMUM", n2_cos, 1e-6), label="d cos(film) / d V.H")
            self.sigma = b.math("MULTIPLY", b.math("MULTIPLY", path, spread), slope, label="spread of the OPD")

    @functools.cached_property
    def waves(self):
        """Per order m and term, (its damped amplitude, its phase position m k) (``_waves``)."""
        with self.b.in_frame(self.frame):
            return _waves(self.b, self.model, self.OPD, self.sigma)

    @functools.cached_property
    def cosines(self):
        """S(m OPD, m sigma), the real part, for m = 1..ORDERS."""
        with self.b.in_frame(self.frame):
            return _sums(self.b, self.waves, "COSINE", "S")

    @functools.cached_property
    def sines(self):
        """Im S(m OPD, m sigma), for m = 1..ORDERS (a conductor's phases are complex)."""
        with self.b.in_frame(self.frame):
            return _sums(self.b, self.waves, "SINE", "Im S")

    def rec709(self, summed):
        """The film's reflectance, in linear Rec.709 and in [0, 1]."""
        b = self.b
        if self.model.to_rgb != film.REC709_FIT.to_rgb:
            summed = b.node("ShaderNodeCombineXYZ", "film, linear Rec.709",
                            [b.vmath("DOT_PRODUCT", summed, row, label=f"XYZ -> {c}")
                             for c, row in zip("RGB", self.model.to_rgb)]).outputs[0]
        return b.vmath("MINIMUM", b.vmath("MAXIMUM", summed, (0.0, 0.0, 0.0)), (1.0, 1.0, 1.0), label="film reflectance")


def ratio(b, s):
    """Per channel, what the film makes of the dielectric's albedo at this pixel."""
    with b.new_frame("Thin film: Airy reflectance over the dielectric / bare Fresnel"):
        return _dielectric_ratio(b, s, s.film)


def _dielectric_ratio(b, s, f):
    (rs23, rp23), _ = _amplitudes(b, f.cos_film, b.math("DIVIDE", s.ior, f.ior, label="IOR / film IOR"), "film | base")
    K0, K = _airy_coefficients(b, f.r12, (rs23, rp23))
    summed = K0
    for m, S in enumerate(f.cosines, start=1):
        summed = b.vmath("MULTIPLY_ADD", S, K[m - 1], summed, label=f"+ K{m} S{m}")
    (rs, rp), _ = _amplitudes(b, f.VoH, s.ior, "air | base")
    bare = b.math("MULTIPLY", b.math("ADD", b.math("MULTIPLY", rs, rs), b.math("MULTIPLY", rp, rp)), 0.5,
                  label="bare Fresnel")
    return b.vmath("DIVIDE", f.rec709(summed), b.math("MAXIMUM", bare, 1e-6), label="film / bare")


def metal_difference(b, s, tint):
    """Per channel, what the film changes in the F82 metal's Fresnel (F0 = base colour, edge
    ``tint``, None: white) at the lobe's mean V.H: Cycles' metal under a film
    (``luts/thin_film.metal_reflectance``) less the bare metal's Fresnel there."""
    with b.new_frame("Thin film: Airy reflectance over the metal - bare Fresnel (n, k by Gulbrandsen 2014)"):
        return _metal_difference(b, s, s.film, tint)


def _metal_difference(b, s, f, tint):
    F0 = b.vmath("MINIMUM", s.base_color, (1.0, 1.0, 1.0), label="F0 <= 1")
    schlick_82 = b.vmath("MULTIPLY_ADD", F0, 1.0 - F82_SCHLICK, F82_SCHLICK, label="Schlick at 82 deg")
    F82 = schlick_82 if tint is None else b.vmath("MULTIPLY", schlick_82, tint, label="F82 = tint x Schlick")
    n, k = _gulbrandsen(b, F0, F82)
    R23, conjugates = _film_metal(b, f, n, k, F82)
    summed = None
    for (r12, polarisation), conjugate in zip(zip(f.r12, "sp"), conjugates):
        sign = b.math("MULTIPLY", b.math("SIGN", r12), -1.0, label=f"-sign r12 ({polarisation})")
        conjugate = tuple(b.scale(part, sign, label=f"exp(-i phi) ({polarisation}, {name})")
                          for part, name in zip(conjugate, ("re", "im")))
        R = _airy_complex(b, f, b.math("MULTIPLY", r12, r12, label=f"R12 ({polarisation})"), R23, conjugate,
                          polarisation)
        summed = R if summed is None else b.vmath("ADD", summed, R)
    rgb = f.rec709(b.scale(summed, 0.5, label="mean of s and p"))
    mu = b.math("SUBTRACT", 1.0, f.VoH, label="1 - V.H")
    mu5 = b.math("POWER", mu, 5.0, label="(1 - V.H)^5")
    bare = b.vmath("MULTIPLY_ADD", b.vmath("SUBTRACT", (1.0, 1.0, 1.0), F0), mu5, F0, label="Schlick (metal)")
    if tint is not None:
        b_air = b.scale(b.vmath("SUBTRACT", schlick_82, F82), F82_SCALE, label="b (F82 factor)")
        tail = b.math("MULTIPLY", b.math("MULTIPLY", mu5, mu), f.VoH, label="V.H (1 - V.H)^6")
        bare = b.vmath("MULTIPLY_ADD", b_air, b.math("MULTIPLY", tail, -1.0), bare, label="bare F82 Fresnel")
        bare = b.vmath("MINIMUM", b.vmath("MAXIMUM", bare, (0.0, 0.0, 0.0)), (1.0, 1.0, 1.0), label="in [0, 1]")
    return b.vmath("SUBTRACT", rgb, bare, label="film - bare (metal)")


def _gulbrandsen(b, F0, F82):
    """n and k of the metal, per channel, from r = F0 and g = F82 (Gulbrandsen 2014, eqs. 3, 4)."""
    r = b.vmath("MINIMUM", F0, (0.999, 0.999, 0.999), label="r = min(F0, 0.999)")
    sqrt_r = ggx.sqrt_color(b, r, "sqrt r")
    n_max = b.vmath("DIVIDE", b.vmath("ADD", sqrt_r, (1.0, 1.0, 1.0)), b.vmath("SUBTRACT", (1.0, 1.0, 1.0), sqrt_r),
                    label="(1 + sqrt r) / (1 - sqrt r)")
    n_min = b.vmath("DIVIDE", b.vmath("SUBTRACT", (1.0, 1.0, 1.0), r), b.vmath("ADD", r, (1.0, 1.0, 1.0)),
                    label="(1 - r) / (1 + r)")
    n = b.vmath("MULTIPLY_ADD", F82, b.vmath("SUBTRACT", n_min, n_max), n_max, label="n")
    above, below = b.vmath("ADD", n, (1.0, 1.0, 1.0)), b.vmath("SUBTRACT", n, (1.0, 1.0, 1.0))
    k2 = b.vmath("DIVIDE", b.vmath("SUBTRACT", b.vmath("MULTIPLY", r, b.vmath("MULTIPLY", above, above)),
                                   b.vmath("MULTIPLY", below, below)),
                 b.vmath("SUBTRACT", (1.0, 1.0, 1.0), r), label="k^2")
    return n, ggx.sqrt_color(b, b.vmath("MAXIMUM", k2, (0.0, 0.0, 0.0)), "k")


def _film_metal(b, f, n, k, F82):
    """The film | metal interface at the film's cosine: its reflectance, the F82 curve through
    F0' of n / eta, k / eta (eta the film's IOR) and the metal's F82 in air, and the conjugate
    phasors exp(-i phi23) of s and p (Born & Wolf 14.4.1 with n + ik, as
    ``luts/thin_film._conductor_phasors``), so that Re(exp(i m phi) S) = Re(conj^m) Re S + Im(conj^m) Im S."""
    eta, mu = f.ior, f.cos_film
    n_eta, k_eta = b.scale(n, b.math("DIVIDE", 1.0, eta), label="n / eta"), b.scale(k, b.math("DIVIDE", 1.0, eta),
                                                                                  label="k / eta")
    k_eta2 = b.vmath("MULTIPLY", k_eta, k_eta)
    minus, plus = b.vmath("SUBTRACT", n_eta, (1.0, 1.0, 1.0)), b.vmath("ADD", n_eta, (1.0, 1.0, 1.0))
    F0_film = b.vmath("DIVIDE", b.vmath("MULTIPLY_ADD", minus, minus, k_eta2),
                      b.vmath("MULTIPLY_ADD", plus, plus, k_eta2), label="F0 under the film")
    schlick_82 = b.vmath("MULTIPLY_ADD", F0_film, 1.0 - F82_SCHLICK, F82_SCHLICK, label="Schlick at 82 deg (film)")
    b_film = b.scale(b.vmath("SUBTRACT", schlick_82, F82), F82_SCALE, label="b under the film")
    one_minus = b.math("SUBTRACT", 1.0, mu, label="1 - cos (film)")
    fc = b.math("POWER", one_minus, 5.0, label="(1 - cos)^5")
    tail = b.math("MULTIPLY", b.math("MULTIPLY", fc, one_minus), mu, label="cos (1 - cos)^6")
    schlick = b.vmath("MULTIPLY_ADD", b.vmath("SUBTRACT", (1.0, 1.0, 1.0), F0_film), fc, F0_film)
    R23 = b.vmath("MULTIPLY_ADD", b_film, b.math("MULTIPLY", tail, -1.0), schlick, label="R23 (F82 under the film)")
    R23 = b.vmath("MINIMUM", b.vmath("MAXIMUM", R23, (0.0, 0.0, 0.0)), (1.0, 1.0, 1.0), label="R23 in [0, 1]")

    n2, kk = b.vmath("MULTIPLY", n, n, label="n^2"), b.vmath("MULTIPLY", k, k, label="k^2")
    real_eps = b.vmath("SUBTRACT", n2, kk, label="n^2 - k^2")
    two_nk = b.scale(b.vmath("MULTIPLY", n, k), 2.0, label="2 n k")
    eta_sin2 = b.math("MULTIPLY", b.math("MULTIPLY", eta, eta), b.math("SUBTRACT", 1.0, b.math("MULTIPLY", mu, mu)),
                      label="eta^2 sin^2")
    t1 = b.vmath("SUBTRACT", real_eps, eta_sin2, label="t1")
    t2 = ggx.sqrt_color(b, b.vmath("MULTIPLY_ADD", t1, t1, b.vmath("MULTIPLY", two_nk, two_nk)), "t2")
    u2 = b.vmath("MAXIMUM", b.scale(b.vmath("ADD", t2, t1), 0.5), (0.0, 0.0, 0.0), label="u^2")
    v2 = b.vmath("MAXIMUM", b.scale(b.vmath("SUBTRACT", t2, t1), 0.5), (0.0, 0.0, 0.0), label="v^2")
    u, v = ggx.sqrt_color(b, u2, "u"), ggx.sqrt_color(b, v2, "v")
    uv2 = b.vmath("ADD", u2, v2, label="u^2 + v^2")
    eta_mu = b.math("MULTIPLY", eta, mu, label="eta cos")
    s_re = b.vmath("SUBTRACT", b.math("MULTIPLY", eta_mu, eta_mu), uv2, label="s: re")
    s_im = b.scale(v, b.math("MULTIPLY", eta_mu, 2.0), label="s: -im")
    modulus = b.scale(b.vmath("ADD", n2, kk), mu, label="(n^2 + k^2) cos")
    p_re = b.vmath("SUBTRACT", b.vmath("MULTIPLY", modulus, modulus), b.scale(uv2, b.math("MULTIPLY", eta, eta)),
                   label="p: re")
    p_im = b.scale(b.vmath("SUBTRACT", b.vmath("MULTIPLY", real_eps, v), b.vmath("MULTIPLY", two_nk, u)),
                   b.math("MULTIPLY", eta_mu, 2.0), label="p: -im")
    return R23, [_unit(b, re, im, polarisation) for re, im, polarisation in ((s_re, s_im, "s"), (p_re, p_im, "p"))]


def _unit(b, re, im, label):
    """(re, im) / |re + i im|, per channel: the phase shift alone."""
    modulus = ggx.sqrt_color(b, b.vmath("MULTIPLY_ADD", re, re, b.vmath("MULTIPLY", im, im)), f"|phasor| ({label})")
    return (b.vmath("DIVIDE", re, modulus, label=f"exp(-i phi23) ({label}, re)"),
            b.vmath("DIVIDE", im, modulus, label=f"exp(-i phi23) ({label}, im)"))


def _airy_complex(b, f, R12, R23, conjugate, label):
    """One polarisation's R12 + Rs + sum_m 2 (Rs - T121) (R12 R23)^(m/2) Re(exp(i m phi) S_m)
    (``luts/thin_film._airy``), R23 and ``conjugate`` = exp(-i phi) per channel."""
    T121 = b.math("SUBTRACT", 1.0, R12, label=f"T121 ({label})")
    R123 = b.scale(R23, R12, label=f"R12 R23 ({label})")
    r123 = ggx.sqrt_color(b, R123, f"sqrt R12 R23 ({label})")
    Rs = b.vmath("DIVIDE", b.scale(R23, b.math("MULTIPLY", T121, T121)), b.vmath("SUBTRACT", (1.0, 1.0, 1.0), R123),
                 label=f"Rs ({label})")
    total = b.vmath("ADD", Rs, R12, label=f"R12 + Rs ({label})")
    term = b.scale(b.vmath("SUBTRACT", Rs, T121), 2.0, label=f"2 (Rs - T121) ({label})")
    power, phasor = conjugate, conjugate
    for m, (cosine, sine) in enumerate(zip(f.cosines, f.sines), start=1):
        term = b.vmath("MULTIPLY", term, r123, label=f"2 C{m} ({label})")
        real = b.vmath("MULTIPLY_ADD", power[1], sine, b.vmath("MULTIPLY", power[0], cosine),
                       label=f"Re(exp(i {m} phi) S{m}) ({label})")
        total = b.vmath("MULTIPLY_ADD", term, real, total, label=f"+ 2 C{m} Re(...) ({label})")
        if m < film.ORDERS:
            power = (b.vmath("SUBTRACT", b.vmath("MULTIPLY", power[0], phasor[0]), b.vmath("MULTIPLY", power[1], phasor[1]),
                             label=f"exp(-i {m + 1} phi) ({label}, re)"),
                     b.vmath("MULTIPLY_ADD", power[0], phasor[1], b.vmath("MULTIPLY", power[1], phasor[0]),
                             label=f"exp(-i {m + 1} phi) ({label}, im)"))
    return total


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


def _waves(b, model, OPD, sigma):
    """Per order m = 1..ORDERS and term, (amplitude exp(-m^2 (variance k^2 + (position s)^2 / 2)),
    position m k) (``luts/thin_film.sensitivity_phasor``), k = 2 pi 1e-9 OPD, s = 2 pi 1e-9
    sigma; the exponential of order m is that of order 1 raised to m^2."""
    k = b.math("MULTIPLY", OPD, TWO_PI_NM, label="phase k")
    k2 = b.math("MULTIPLY", k, k, label="k^2")
    s = b.math("MULTIPLY", sigma, TWO_PI_NM, label="s")
    s2 = b.math("MULTIPLY", s, s, label="s^2")
    orders = [k] + [b.math("MULTIPLY", k, float(m), label=f"{m} k") for m in range(2, film.ORDERS + 1)]
    waves = [[] for _ in range(film.ORDERS)]
    for t, (amplitude, position, variance) in enumerate(model.terms, start=1):
        exponent = b.vmath("MULTIPLY_ADD", tuple(-v for v in variance), k2,
                           b.scale(tuple(-0.5 * p * p for p in position), s2), label=f"term {t}: exponent")
        parts = b.node("ShaderNodeSeparateXYZ", f"term {t}: exponents", [exponent]).outputs
        damping = b.node("ShaderNodeCombineXYZ", f"term {t}: exp (m = 1)",
                         [b.math("EXPONENT", parts[c]) for c in range(3)]).outputs[0]
        damped = _powers(b, damping, [m * m for m in range(1, film.ORDERS + 1)], f"term {t}: exp")
        for m, (mk, damp) in enumerate(zip(orders, damped)):
            waves[m].append((b.vmath("MULTIPLY", damp, amplitude, label=f"term {t}: amplitude ({m + 1})"),
                             b.scale(position, mk, label=f"term {t}: position {m + 1} k")))
    return waves


def _sums(b, waves, operation, label):
    """Per order, the sum over terms of amplitude x ``operation`` (COSINE, SINE) of the phase."""
    sums = []
    for m, terms in enumerate(waves, start=1):
        total = None
        for t, (amplitude, phase) in enumerate(terms, start=1):
            wave = b.vmath(operation, phase, label=f"term {t}: {operation.lower()} ({m})")
            total = b.vmath("MULTIPLY", wave, amplitude, label=f"{label}{m}, term {t}") if total is None else \
                b.vmath("MULTIPLY_ADD", wave, amplitude, total, label=f"{label}{m}, + term {t}")
        sums.append(total)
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
