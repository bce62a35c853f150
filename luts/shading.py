"""What the node group computes, in numpy: the energy-compensated albedos of a Principled-
style material, and the glossy colour EEVEE's closure receives. Tests predict rendered
pixels with these; the node group builds the same expressions out of shader nodes.

Each function takes arrays that broadcast against each other; colours are (..., 3).
"""

import numpy as np

from . import integrals
from .table import f0_of_ior

# shared with the node group (nodes/group.py imports them)
E_MIN = 0.05  # floor on table albedos before dividing: bounds 1/E at 20
F0_MAX = 0.99  # as Cycles' ior_from_F0


def compensation_factor(table, Favg, NoV, roughness, compensation=1.0, variant="KULLA_CONTY"):
    """1 + c Fms (1/E - 1), Fms = Favg Eavg / (1 - Favg (1 - Eavg)) (Kulla & Conty 2017).
    The article's fast variant passes F0 as ``Favg`` and uses it for Fms directly."""
    E = np.maximum(table.ess(NoV, roughness), E_MIN)[..., None]
    k = compensation * (1.0 / E - 1.0)
    if variant == "ARTICLE":
        return 1.0 + Favg * k
    Eavg = table.eavg(roughness)[..., None]
    Favg = np.minimum(Favg, 1.0)  # an over-range colour would turn the denominator negative
    return 1.0 + Favg * Eavg / (1.0 - Favg * (1.0 - Eavg)) * k


# Eavg(roughness) = 2 integral_0^1 E(mu, roughness) mu dmu (Kulla & Conty 2017, the lobe's average
# albedo), as a polynomial in roughness, highest power first: least squares through block 0's
# Eavg at the table's rows (fit_average_albedo), within 1e-4 of them. The node evaluates it, a
# function of one variable being cheaper computed than fetched (nodes/lobes/ggx.py).
EAVG_POLYNOMIAL = (-1.58635, 4.33762, -3.023, -0.320969, 0.00112986, 0.000625809, 0.999997)


def average_albedo(roughness):
    return np.clip(np.polyval(EAVG_POLYNOMIAL, np.clip(roughness, 0.0, 1.0)), 0.0, 1.0)


def fit_average_albedo(table, degree=len(EAVG_POLYNOMIAL) - 1):
    """EAVG_POLYNOMIAL from ``table``: (coefficients, the rows' roughness, their Eavg)."""
    roughness = np.linspace(0.0, 1.0, table.rows) ** 2
    Eavg = table.rgba[:table.rows, 0, 3].astype(np.float64)
    return np.polyfit(roughness, Eavg, degree), roughness, Eavg


# Favg = 2 integral_0^1 (F0 + (1 - F0) (1 - mu)^5) mu dmu = F0 + (1 - F0) / 21
# (Kulla & Conty 2017, slide 19: Schlick's Fresnel averaged over the hemisphere).
SCHLICK_EDGE_AVERAGE = 1.0 / 21.0  # 2 integral_0^1 (1 - mu)^5 mu dmu = 2 B(2, 6)


def schlick_average(F0):
    return F0 * (1.0 - SCHLICK_EDGE_AVERAGE) + SCHLICK_EDGE_AVERAGE


# Favg of a real dielectric of relative IOR eta >= 1, Kulla & Conty's fit as Cycles has it
# (``fresnel_dielectric_Fss``, intern/cycles/kernel/closure/bsdf_util.h):
# Favg = (eta - 1) / (DIELECTRIC_AVERAGE_FIT[0] + DIELECTRIC_AVERAGE_FIT[1] eta).
DIELECTRIC_AVERAGE_FIT = (4.08567, 1.00071)


def dielectric_average(eta):
    return (eta - 1.0) / (DIELECTRIC_AVERAGE_FIT[0] + DIELECTRIC_AVERAGE_FIT[1] * eta)


# F82 tint (Cycles' ``bsdf_microfacet_setup_fresnel_f82_tint``): F = Schlick(F0) - b mu (1 - mu)^6,
# b chosen so that F at cos = 1/7 (82 deg) is Schlick's value there times the tint:
# b = (F0 + (1 - F0) (6/7)^5) (1 - tint) / ((1/7) (6/7)^6).
F82_COS = 1.0 / 7.0
F82_SCHLICK = (1.0 - F82_COS) ** 5  # 0.46266436, Cycles' constant
F82_SCALE = 1.0 / (F82_COS * (1.0 - F82_COS) ** 6)  # 17.6513846


def f82_factor(F0, tint):
    return (F0 + (1.0 - F0) * F82_SCHLICK) * (1.0 - np.asarray(tint)) * F82_SCALE


# Favg = 2 integral_0^1 (Schlick(mu) - b mu (1 - mu)^6) mu dmu = F0 + (1 - F0)/21 - b/126,
# since 2 integral mu^2 (1 - mu)^6 dmu = 2 B(3, 7) = 1/126.
F82_MOMENT_AVERAGE = 1.0 / 126.0


def f82_average(F0, b):
    return schlick_average(F0) - b * F82_MOMENT_AVERAGE

def metal_albedo(table, base_color, NoV, roughness, compensation=1.0, variant="KULLA_CONTY",
                 tint=(1.0, 1.0, 1.0)):
    """F82-tint metal, F0 = base colour: (F0 A + B - b C) x compensation,
    Favg = F0 + (1 - F0)/21 - b/126; an untinted metal has b = 0 (plain Schlick)."""
    F0 = np.maximum(base_color, 0.0)
    b = f82_factor(F0, np.maximum(tint, 0.0))
    A, B = table.moments(NoV, roughness)
    C = table.f82_moment(NoV, roughness)[..., None]
    single = F0 * A[..., None] + B[..., None] - b * C
    Favg = F0 if variant == "ARTICLE" else f82_average(F0, b)
    return single * compensation_factor(table, Favg, NoV, roughness, compensation, variant)


def dielectric_f0(ior, specular_level):
    return np.minimum(f0_of_ior(ior) * 2.0 * np.maximum(specular_level, 0.0), F0_MAX)


def dielectric_albedo(table, ior, NoV, roughness, tint=(1.0, 1.0, 1.0), specular_level=0.5,
                      compensation=1.0, variant="KULLA_CONTY"):
    """Real dielectric Fresnel tinted at normal incidence, F = mix(F0 tint, 1, s):
    albedo E (F0 tint (1 - s) + s) x compensation, Favg from Kulla & Conty's fit."""
    F0 = dielectric_f0(ior, specular_level)
    eta_table = (1.0 + np.sqrt(F0)) / (1.0 - np.sqrt(F0))
    s = table.dielectric_s(NoV, roughness, eta_table)[..., None]
    E = np.maximum(table.ess(NoV, roughness), E_MIN)[..., None]
    F0_tint = np.asarray(F0)[..., None] * np.maximum(tint, 0.0)
    single = E * (F0_tint * (1.0 - s) + s)
    Favg = F0_tint if variant == "ARTICLE" else tinted_dielectric_average(F0, F0_tint, eta_table)
    return single * compensation_factor(table, Favg, NoV, roughness, compensation, variant)


def tinted_dielectric_average(F0, F0_tint, eta):
    """Favg of the Fresnel mix(F0 tint, 1, s): the tint's mix at the s of the untinted Favg."""
    s_avg = np.clip((dielectric_average(eta) - F0) / (1.0 - F0), 0.0, 1.0)
    return F0_tint * (1.0 - s_avg[..., None]) + s_avg[..., None]


def glass(table, ior, NoV, roughness, base_color, tint=(1.0, 1.0, 1.0), specular_level=0.5):
    """Cycles' Multiscatter GGX glass (its Principled's transmission): (reflection,
    refraction). The Fresnel is the dielectric's, tinted at normal incidence; the refraction
    is tinted c = sqrt(base colour); both scale by 1 + Fms (1/E_g - 1) with Fms from Favg = c
    ("the transmissive tint makes up most of the overall colour", Cycles'
    ``bsdf_microfacet_setup_fresnel_generalized_schlick``; the dielectric's Favg where c is
    black) and the glass's own E_g, Eavg_g (``microfacet_ggx_preserve_energy``). The refraction
    is E_g less the untinted reflection, T; a Specular Tint lowers F0 and Cycles refracts the
    rest: T (1 - F0 tint) / (1 - F0) (as if the lobe's refraction saw the reflection's mean s)."""
    F0 = dielectric_f0(ior, specular_level)
    eta = (1.0 + np.sqrt(F0)) / (1.0 - np.sqrt(F0))
    s = table.dielectric_s(NoV, roughness, eta)[..., None]
    E = table.ess(NoV, roughness)[..., None]
    F0 = np.asarray(F0)[..., None]
    F0_tint = F0 * np.maximum(tint, 0.0)
    untinted = E * (F0 * (1.0 - s) + s)
    inside = inside_reflection(untinted, ior, NoV, roughness)
    reflected = E * (F0_tint * (1.0 - s) + s) + inside - untinted
    E_g = table.glass_albedo(NoV, roughness, eta)[..., None]
    refracted = (E_g - inside) * np.maximum(1.0 - F0_tint, 0.0) / (1.0 - F0)
    c = np.sqrt(np.clip(base_color, 0.0, 1.0))
    Favg = np.where(np.any(c > 0.0, axis=-1, keepdims=True), c,
                    tinted_dielectric_average(F0[..., 0], F0_tint, eta))
    Eavg = table.glass_average(roughness, eta)[..., None]
    k = 1.0 + Favg * Eavg / (1.0 - Favg * (1.0 - Eavg)) * (1.0 / np.maximum(E_g, E_MIN) - 1.0)
    return reflected * k, np.maximum(refracted, 0.0) * c * k


# A solid glass's interior (its light past the first interface, until it leaves): in Cycles'
# Multiscatter GGX every interface the light meets inside scales by 1 + Fms (1/E_in - 1) with
# Fms from Favg = c, keeping e = E_in + Fms (1 - E_in) of what arrives (1 for a white glass),
# and a share t = T_in / E_in of that leaves, tinted c. The first meeting is directional: a
# sphere's chord meets the far side at the angle the refracted light left the near side at,
# which the view's N.V decides (E1, t1: ``integrals.glass_first_meeting``; at the centre most
# of the light leaves there, at the rim little). After it the light is taken as spread over the
# hemisphere (Ebar_in, Tbar_in: ``integrals.glass_inside_average``), where what leaves after
# n more meetings is t (1 - t)^(n - 1) e^n, so the interior factor over the c^2 of two smooth
# interfaces is
#
#     M(c) = e1 (t1 + (1 - t1) M_avg),   M_avg = t e / (1 - (1 - t) e)
#
# (M = 1 for a white glass and a smooth one). Ebar_in and Tbar_out = Tbar_in eta^2 are
# polynomials in roughness r and x = 1/eta (rows r^i, columns x^j; the loss 1 - Ebar_in from
# r^2): least squares through the integrals at IOR 1.01-3 (``fit_glass_inside``), within 0.009
# and 0.006 of them.
GLASS_INSIDE_LOSS = ((-1.63059, 8.43087, -16.9821, 10.361),
                     (12.9523, -64.5621, 125.077, -73.1408),
                     (-19.1291, 104.691, -197.456, 111.207),
                     (8.40687, -48.6657, 89.9404, -49.3341))
GLASS_OUTSIDE_TRANSMISSION = ((0.268718, 1.95424, -2.03449, 0.807938),
                              (0.0708695, -0.428761, 0.67107, -0.213177),
                              (0.136874, -0.032144, 0.87888, -1.35306),
                              (-0.289591, 0.138674, -0.919859, 1.17861))
GLASS_INSIDE_X = (1.0 / 3.0, 0.99)  # the fit's range of 1/IOR; the node clamps to it
# t1 and the loss 1 - E1 as polynomials in mu = N.V, r and x (t1[i][j][k] mu^i r^j x^k; the
# loss r^2 times its own; the node evaluates the two side by side), least squares through the
# integrals weighted by how far M moves with t1 at c = 0.3 (``fit_glass_first``).
GLASS_FIRST_DEGREES = {"t1": (3, 3, 2), "loss": (2, 2, 2)}
GLASS_FIRST_TRANSMITTED = (((-0.0717729, 0.850569, -1.18966), (0.678191, -4.87456, 6.19082),
                            (-1.0919, 6.99814, -7.20028), (0.522188, -3.05754, 2.94782)),
                           ((7.83636, -26.7794, 31.4756), (-24.0477, 87.9637, -108.839),
                            (27.6241, -111.59, 145.537), (-12.0291, 52.6196, -67.652)),
                           ((-27.2211, 112.926, -111.372), (89.1349, -383.245, 403.05),
                            (-102.776, 459.504, -508.992), (40.4852, -186.903, 212.455)),
                           ((23.1832, -94.9253, 86.6078), (-83.6521, 354.184, -339.555),
                            (99.2017, -432.447, 431.255), (-38.5693, 172.277, -176.286)))
GLASS_FIRST_LOSS = (((0.588612, -2.62171, 5.04221), (1.1565, 1.55606, -6.07507),
                     (-1.16919, 0.418258, 1.82013)),
                    ((-5.46215, 15.2498, -17.0709), (8.54606, -14.6839, 17.499),
                     (-3.13649, 1.71521, -3.81752)),
                    ((4.8145, -17.0829, 16.7619), (-8.64529, 27.1378, -27.4361),
                     (3.67008, -10.2326, 11.5048)))


# Cycles' own rough solid glass loses light inside at high IOR that the model here keeps: a white
# solid of IOR 2.42 at roughness 1 returns 0.80 of a white world on 5.3 (0.78 on 4.2), of IOR 3
# 0.62, nearly flat in N.V; at IOR 1.5 none on 5.3, 2% on 4.2 (tools/glass_albedo.py --white).
# The cause is Cycles' and not identified (light trapped inside by total internal reflection meets
# the surface many times, so a small per-meeting loss grows); the node takes it as measured: a
# white solid's refraction times w = 1 - r^2 sum c_ij r^i x^j, x = 1/IOR in GLASS_CYCLES_LOSS_X,
# fitted per release to Cycles' white solids (``fit_glass_cycles_loss``;
# tests/luts/glass_white_cycles_*.npy), spread over the meetings inside (``glass_interior``).
GLASS_CYCLES_LOSS_X = (1.0 / 3.0, 1.0 / 1.1)
GLASS_CYCLES_LOSS = {
    "5.3": ((6.44345, -18.90664, 17.05973, -4.41036), (-30.48931, 90.90001, -83.21289, 21.85431),
            (60.73722, -205.39645, 226.28516, -80.89734), (-33.32903, 119.49461, -141.20327, 54.97825)),
    "4.2": ((7.59589, -24.64894, 25.84602, -8.6548), (-34.01484, 110.96579, -114.14848, 36.44109),
            (63.46616, -223.51064, 254.65251, -94.12802), (-33.84147, 124.22242, -148.90002, 58.56922)),
}


def glass_cycles_kept(roughness, ior, loss):
    """w, what Cycles' rough solid interior keeps that the model does, from the fit ``loss``
    (a value of GLASS_CYCLES_LOSS)."""
    x = np.clip(1.0 / np.asarray(ior, dtype=np.float64), *GLASS_CYCLES_LOSS_X)
    r = np.clip(roughness, 0.0, 1.0)
    return np.clip(1.0 - r * r * (glass_inside_basis(r, x, False) @ np.ravel(loss)), 0.0, 1.0)


def fit_glass_cycles_loss(samples, table):
    """GLASS_CYCLES_LOSS's coefficients from white solid glass rows (IOR, base R, G, B, roughness,
    N.V, R, G, B, as tools/glass_albedo.py --white writes them), and the solid's W with them
    beside the measured one. Each row's per-meeting k is what makes a white interior,
    k (t1 + (1 - t1) t k / (1 - (1 - t) k)), the measured (W - reflection) / refraction (by
    bisection); 1 - k^N is fitted by least squares."""
    ior, roughness, NoV, W = samples[:, 0], samples[:, 4], samples[:, 5], samples[:, 6]
    reflection, refraction = (part[:, 0] for part in glass(table, ior, NoV, roughness, np.ones((len(ior), 3))))
    E, T = glass_inside_average(roughness, ior)
    t, (_, t1) = T / np.maximum(E, E_MIN), glass_first_meeting(NoV, roughness, ior)
    meetings = _meetings(E, T, t1)
    wanted = np.clip((W - reflection) / refraction, 0.0, 1.0)
    low, high = np.zeros_like(W), np.ones_like(W)
    for _ in range(40):
        k = 0.5 * (low + high)
        M = k * (t1 + (1.0 - t1) * t * k / (1.0 - (1.0 - t) * k))
        low, high = np.where(M < wanted, k, low), np.where(M < wanted, high, k)
    x = np.clip(1.0 / ior, *GLASS_CYCLES_LOSS_X)
    basis = glass_inside_basis(roughness, x, False) * (roughness * roughness)[:, None]
    loss = np.linalg.lstsq(basis, 1.0 - (0.5 * (low + high)) ** meetings, rcond=None)[0].reshape(4, 4)
    white = np.ones((len(ior), 3))
    return loss, reflection + refraction * glass_interior(NoV, roughness, ior, white, cycles_loss=loss)[:, 0]


def glass_inside_basis(roughness, x, loss):
    r, x = np.asarray(roughness, dtype=np.float64), np.asarray(x, dtype=np.float64)
    return np.stack([r ** (i + 2 * loss) * x ** j for i in range(4) for j in range(4)], axis=-1)


def fit_glass_inside(count=2048):
    """(GLASS_INSIDE_LOSS, GLASS_OUTSIDE_TRANSMISSION) refitted: 4 x 4 each, and the integrals
    (roughness, x, Ebar_in, Tbar_in) they were fitted through."""
    roughness = np.linspace(0.0, 1.0, 21)
    x = np.linspace(GLASS_INSIDE_X[1], GLASS_INSIDE_X[0], 23)
    E, T = np.array([integrals.glass_inside_average(roughness, 1.0 / xk, count) for xk in x]).transpose(1, 0, 2)
    r, X = np.meshgrid(roughness, x)
    fits = [np.linalg.lstsq(glass_inside_basis(r, X, loss).reshape(-1, 16), y.ravel(), rcond=None)[0].reshape(4, 4)
            for loss, y in ((True, 1.0 - E), (False, T / X ** 2))]
    return (*fits, r, X, E, T)


def glass_inside_average(roughness, ior):
    """(Ebar_in, Tbar_in) of a glass of IOR ``ior`` seen from inside, from the fits."""
    x = np.clip(1.0 / np.asarray(ior, dtype=np.float64), *GLASS_INSIDE_X)
    r = np.clip(roughness, 0.0, 1.0)
    loss = glass_inside_basis(r, x, True) @ np.ravel(GLASS_INSIDE_LOSS)
    T_out = glass_inside_basis(r, x, False) @ np.ravel(GLASS_OUTSIDE_TRANSMISSION)
    return np.minimum(1.0 - loss, 1.0), T_out * x * x


def glass_first_basis(NoV, roughness, x, degrees):
    mu, r, x = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (NoV, roughness, x)))
    return np.stack([mu ** i * r ** j * x ** k for i in range(degrees[0] + 1) for j in range(degrees[1] + 1)
                     for k in range(degrees[2] + 1)], axis=-1)


def fit_glass_first(count=2048):
    """(GLASS_FIRST_TRANSMITTED, GLASS_FIRST_LOSS) refitted, and the integrals (N.V, roughness,
    x, E1, t1) they were fitted through."""
    NoV, roughness = np.linspace(0.02, 1.0, 15), np.linspace(0.0, 1.0, 11)
    x = np.linspace(GLASS_INSIDE_X[1], GLASS_INSIDE_X[0], 10)
    E1, T1 = np.array([integrals.glass_first_meeting(NoV, roughness, 1.0 / xk, count)
                       for xk in x]).transpose(1, 0, 2, 3)
    X, r, mu = np.meshgrid(x, roughness, NoV, indexing="ij")
    t1 = T1 / E1
    # weighted by dM/dt1 over M at c = 0.3: (1 - M_avg) / (t1 + (1 - t1) M_avg)
    M_avg, _ = _spread_interior(*glass_inside_average(r, 1.0 / X), E1, 0.3, 1.0)
    weight = np.ravel((1.0 - M_avg) / (t1 + (1.0 - t1) * M_avg))
    fits = []
    for name, y, scale in (("t1", t1, 1.0), ("loss", 1.0 - E1, r ** 2)):
        degrees = GLASS_FIRST_DEGREES[name]
        basis = glass_first_basis(mu, r, X, degrees) * np.asarray(scale)[..., None]
        basis = basis.reshape(-1, basis.shape[-1]) * weight[:, None]
        fits.append(np.linalg.lstsq(basis, y.ravel() * weight, rcond=None)[0].reshape(np.add(degrees, 1)))
    return (*fits, mu, r, X, E1, t1)


def glass_first_meeting(NoV, roughness, ior):
    """(E1, t1) of a glass of IOR ``ior`` seen at ``NoV``, from the fits."""
    x = np.clip(1.0 / np.asarray(ior, dtype=np.float64), *GLASS_INSIDE_X)
    mu, r = np.clip(NoV, 0.0, 1.0), np.clip(roughness, 0.0, 1.0)
    t1 = glass_first_basis(mu, r, x, GLASS_FIRST_DEGREES["t1"]) @ np.ravel(GLASS_FIRST_TRANSMITTED)
    loss = r * r * (glass_first_basis(mu, r, x, GLASS_FIRST_DEGREES["loss"]) @ np.ravel(GLASS_FIRST_LOSS))
    return np.clip(1.0 - loss, E_MIN, 1.0), np.clip(t1, 0.0, 1.0)


def _spread_interior(E, T, E1, c, compensation, kept=1.0):
    """(M_avg, e1): the spread interior's factor and what the first meeting keeps, each meeting
    keeping ``kept`` more of it (``_kept_per_meeting``)."""
    Fms = c * E / (1.0 - c * (1.0 - E)) * compensation
    e = (E + Fms * (1.0 - E)) * kept
    t = T / np.maximum(E, E_MIN)
    return t * e / (1.0 - (1.0 - t) * e), (E1 + Fms * (1.0 - E1)) * kept


def glass_interior(NoV, roughness, ior, base_color, compensation=1.0, cycles_loss=None):
    """M(c), c = sqrt(base colour): the solid's interior over two smooth interfaces' c^2, Fms
    scaled by ``compensation`` (0: plain single-scattering GGX, every interface losing 1 - E_in),
    times ``glass_cycles_kept`` of ``cycles_loss`` (a value of GLASS_CYCLES_LOSS; None: 1);
    1 where the IOR is below 1 (a bubble: light leaves it into the denser side, no total
    internal reflection holds it)."""
    E, T = (np.asarray(v)[..., None] for v in glass_inside_average(roughness, ior))
    E1, t1 = (np.asarray(v)[..., None] for v in glass_first_meeting(NoV, roughness, ior))
    c = np.sqrt(np.clip(base_color, 0.0, 1.0))
    kept = 1.0
    if cycles_loss is not None:
        kept = _kept_per_meeting(np.asarray(glass_cycles_kept(roughness, ior, cycles_loss))[..., None], E, T, t1)
    M_avg, e1 = _spread_interior(E, T, E1, c, compensation, kept)
    M = e1 * (t1 + (1.0 - t1) * M_avg)
    return np.where(np.asarray(ior)[..., None] > 1.0, M, 1.0)


# Cycles' loss w of a white solid, spread over the N = 1 + (1 - t1) / t meetings a white light
# makes inside on average (the first, then 1/t more for the share 1 - t1 that stays): each keeps
# w^(1/N), so that a tinted light, which fades over fewer, loses less.
def _kept_per_meeting(w, E, T, t1):
    return w ** (1.0 / _meetings(E, T, t1))


def _meetings(E, T, t1):
    """N = 1 + (1 - t1) / t, t = T / E: the meetings a white light makes inside on average."""
    return 1.0 + (1.0 - t1) / np.maximum(T / np.maximum(E, E_MIN), 1e-3)


def solid_glass(table, ior, NoV, roughness, base_color, cycles_loss=None):
    """What EEVEE's refraction closure should draw for a solid glass: ``glass``'s reflection plus
    its refraction tinted c once more (the second interface) and by the interior's M(c)."""
    reflection, refraction = glass(table, ior, NoV, roughness, base_color)
    c = np.sqrt(np.clip(base_color, 0.0, 1.0))
    return reflection + refraction * c * glass_interior(NoV, roughness, ior, base_color, cycles_loss=cycles_loss)


def inside_reflection(table_reflection, ior, NoV, roughness):
    """A glass's reflection where its IOR is below 1 (light leaving the denser side): the table
    holds the IOR's inverse, which misses total internal reflection, so the reflection moves
    linearly in roughness from the exact Fresnel at N.V (at 0) to the table's (at 1); a
    heuristic, Cycles tabulating that side apart. ``table_reflection`` is (..., 1)."""
    ior, NoV = np.asarray(ior, dtype=np.float64), np.clip(NoV, 0.0, 1.0)
    eta = np.minimum(ior, 1.0)
    sin_t2 = (1.0 - NoV * NoV) / (eta * eta)
    cos_t = np.sqrt(np.clip(1.0 - sin_t2, 0.0, 1.0))
    rs = (NoV - eta * cos_t) / np.maximum(NoV + eta * cos_t, 1e-6)
    rp = (cos_t - eta * NoV) / np.maximum(cos_t + eta * NoV, 1e-6)
    F = np.where(sin_t2 > 1.0, 1.0, 0.5 * (rs * rs + rp * rp))
    weight = np.where(ior < 1.0, 1.0 - np.clip(roughness, 0.0, 1.0), 0.0)
    return table_reflection + (weight * (F - table_reflection[..., 0]))[..., None]


def principled(table, NoV, base_color, metallic, roughness, ior=1.5, specular_level=0.5,
               specular_tint=(1.0, 1.0, 1.0), compensation=1.0, variant="KULLA_CONTY"):
    """Furnace albedo (uniform white world, no coat) and what the EEVEE closures receive.

    Returns (total, glossy colour, diffuse colour); EEVEE's glossy closure multiplies its
    colour by E_eevee, so total = glossy colour x E_eevee + diffuse colour.
    """
    # N.V and roughness need no clamp here: every table lookup clamps them
    metallic = np.clip(metallic, 0.0, 1.0)[..., None]  # per pixel, against the colour axis
    base_color = np.maximum(base_color, 0.0)
    metal = metal_albedo(table, base_color, NoV, roughness, compensation, variant, specular_tint)
    dielectric = dielectric_albedo(table, ior, NoV, roughness, specular_tint, specular_level,
                                   compensation, variant)
    specular = dielectric * (1.0 - metallic) + metal * metallic
    diffuse = base_color * np.maximum(1.0 - dielectric.max(axis=-1, keepdims=True), 0.0) * (1.0 - metallic)
    E_eevee = np.maximum(table.eevee_albedo(NoV, roughness), E_MIN)[..., None]
    return specular + diffuse, specular / E_eevee, diffuse


# Cycles' Principled stretches its GGX lobes along the tangent (svm_closure.h): aspect =
# sqrt(1 - 0.9 a), alpha_x = r^2 / aspect, alpha_y = r^2 aspect, each clamped to [0, 1]
# (bsdf_microfacet_ggx_setup), and compensates them as an isotropic lobe of roughness
# r' = (alpha_x alpha_y)^(1/4) (microfacet_ggx_preserve_energy).
ANISOTROPY_STRETCH = 0.9


def anisotropic_alphas(roughness, anisotropy):
    aspect = np.sqrt(1.0 - ANISOTROPY_STRETCH * np.clip(anisotropy, 0.0, 1.0))
    alpha = np.clip(roughness, 0.0, 1.0) ** 2
    return np.minimum(alpha / aspect, 1.0), alpha * aspect


# EEVEE draws the lobe isotropic, of roughness r. The anisotropic lobe's albedo, averaged over
# the view's azimuth against the tangent (integrals.anisotropic_albedo), is close to that of an
# isotropic lobe of alpha_eff = ((alpha_x^p + alpha_y^p) / 2)^(1/p), so the node scales the
# albedo by E(mu, r_eff) / E(mu, r'), which for a white lobe is what Cycles' compensated
# anisotropic lobe reflects (the node compensates and draws the lobe at r', as Cycles
# compensates it). p = 1.75, fitted to the integral over roughness 0.1-1, anisotropy
# 0.2-1, N.V 0.05-1: within 3.1% of it up to anisotropy 0.8, 4.9% at 1 (0.3% at 0.2); the
# stretched lobe reflects up to 37% less than the isotropic one there.
ANISOTROPY_P = 1.75
# Per pixel the stretched lobe's albedo depends on the view's azimuth phi against the tangent:
# seen across the tangent the lobe spreads along its rough axis, and more of it leaves below the
# horizon, the more so the more grazing the view. So alpha_x weighs w = (1 + ANISOTROPY_AZIMUTH
# (1 - N.V) cos 2 phi) / 2 in the mean (1/2 averaged over phi), fitted to the integral at 8
# azimuths over roughness 0.2-1, anisotropy 0.2-1, N.V 0.05-1: its mean error 2.6% -> 1.5% (at
# a grazing N.V of 0.15 still up to 31%, against 42%); over an orthographic sphere with the
# radial tangent, the discs' albedo within 1.4% of the integral's at roughness 0.3-1,
# anisotropy 0.3-1, where the azimuth average read up to 2.7% dark.
ANISOTROPY_AZIMUTH = -0.8


def anisotropic_roughness(roughness, anisotropy, p=ANISOTROPY_P, NoV=1.0, cos_2phi=0.0):
    """(r_eff, r') of ``roughness`` at ``anisotropy``, seen at ``NoV`` and azimuth phi against
    the tangent (cos 2 phi = 0: the azimuth average)."""
    alpha_x, alpha_y = anisotropic_alphas(roughness, anisotropy)
    w = 0.5 * (1.0 + ANISOTROPY_AZIMUTH * (1.0 - np.asarray(NoV)) * cos_2phi)
    alpha_eff = (w * alpha_x ** p + (1.0 - w) * alpha_y ** p) ** (1.0 / p)
    return np.sqrt(alpha_eff), (alpha_x * alpha_y) ** 0.25


def anisotropic_factor(table, NoV, roughness, anisotropy, p=ANISOTROPY_P, cos_2phi=0.0):
    r_eff, r_prime = anisotropic_roughness(roughness, anisotropy, p, NoV, cos_2phi)
    return np.maximum(table.ess(NoV, r_eff), E_MIN) / np.maximum(table.ess(NoV, r_prime), E_MIN)
