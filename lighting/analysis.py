"""What a world's light is made of, read from its equirectangular radiance (numpy only): its
energy, and whether a compact bright region holds enough of it for EEVEE to extract as a sun.

EEVEE keeps world radiance up to ``sun_threshold`` in its world probe and turns the excess
into one sun of angular diameter ``sun_angle``, aimed where the excess is. That stands in
well for what Cycles integrates when the excess is one disc-like region; a region spread over
the sky (a bright overcast, a row of windows) is better left in the probe. So:

- for a threshold ``t``, the excess is ``sum(max(Y - t, 0) dw)``, ``Y`` the luminance, ``dw``
  each pixel's solid angle;
- the region above ``t`` covers ``Omega = sum(dw)``; a disc of that solid angle has the
  angular diameter ``alpha = 2 acos(1 - Omega / 2 pi)``, the sun angle to give EEVEE;
- the region is compact when the excess-weighted RMS angle of its pixels from their mean
  direction is at most ``COMPACT`` times that of a uniform disc of diameter ``alpha``
  (``alpha / (2 sqrt 2)``).

The lowest threshold, from EEVEE's default up, whose region is compact, no wider than
``MAX_ANGLE`` (a wider region is a bright sky around a sun, as a Sky Texture's at strength 1:
55 deg above 10, 4.2 deg above 50) and carries at least ``MIN_SHARE`` of the world's energy is
used; none: nothing is extracted.
"""

import numpy as np

LUMINANCE = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709 weights, Blender's scene-linear default
THRESHOLDS = (10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0)  # 10 is EEVEE's default
COMPACT = 1.5
MIN_SHARE = 0.01
MAX_ANGLE = np.radians(20.0)


class Sun:
    def __init__(self, threshold, angle, share, direction):
        self.threshold, self.angle, self.share, self.direction = threshold, angle, share, direction


class WorldLight:
    """``energy``: the integral of luminance over the sphere; ``peak``, ``floor``: the
    brightest and darkest luminance; ``sun``: the Sun to extract, or None; ``reason``: why (not)."""

    def __init__(self, energy, peak, floor, sun, reason):
        self.energy, self.peak, self.floor, self.sun, self.reason = energy, peak, floor, sun, reason

    @property
    def uniform(self):
        """Within 1% everywhere: a world probe of any resolution holds it exactly."""
        return self.peak <= 1.01 * self.floor


def pixel_geometry(height, width):
    """Unit direction (H, W, 3) and exact solid angle (H, W) of each pixel of an
    equirectangular image, top row towards +Z, mapped as Blender maps an Environment Texture
    (column u looks along azimuth pi - 2 pi u: the middle column along +X)."""
    top, bottom = np.arange(height) / height * np.pi, (np.arange(height) + 1) / height * np.pi
    solid_angle = (np.cos(top) - np.cos(bottom)) * 2.0 * np.pi / width
    theta = (np.arange(height) + 0.5) / height * np.pi
    phi = np.pi - (np.arange(width) + 0.5) / width * 2.0 * np.pi
    T, P = np.meshgrid(theta, phi, indexing="ij")
    directions = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], axis=-1)
    return directions, np.broadcast_to(solid_angle[:, None], (height, width))


def analyse(radiance):
    """A WorldLight from ``radiance`` (H, W, >= 3), equirectangular, top row first. Raises
    ValueError for an image with no light or with non-finite pixels."""
    rgb = np.asarray(radiance, dtype=np.float64)[..., :3]
    if rgb.ndim != 3 or rgb.shape[0] < 2 or rgb.shape[1] < 2:
        raise ValueError(f"the world image has no pixels to read (shape {rgb.shape})")
    if not np.isfinite(rgb).all():
        raise ValueError(f"the world image has {int((~np.isfinite(rgb)).sum())} NaN or infinite values")
    Y = np.maximum(rgb @ LUMINANCE, 0.0)
    directions, dw = pixel_geometry(*Y.shape)
    energy = float((Y * dw).sum())
    if energy <= 0.0:
        raise ValueError("the world is black: it gives no light")
    peak, floor = float(Y.max()), float(Y.min())
    for threshold in THRESHOLDS:
        if threshold >= peak:
            break
        above = Y > threshold
        excess = (Y - threshold) * dw * above
        share = float(excess.sum()) / energy
        if share < MIN_SHARE:
            break
        mean = (excess[..., None] * directions).sum(axis=(0, 1))
        mean /= np.linalg.norm(mean)
        alpha = 2.0 * np.arccos(1.0 - dw[above].sum() / (2.0 * np.pi))
        if alpha > MAX_ANGLE:
            continue
        angles = np.arccos(np.clip(directions[above] @ mean, -1.0, 1.0))
        rms = np.sqrt((excess[above] * angles ** 2).sum() / excess[above].sum())
        if rms <= COMPACT * alpha / (2.0 * np.sqrt(2.0)):
            return WorldLight(energy, peak, floor, Sun(threshold, alpha, share, mean),
                              f"{np.degrees(alpha):.1f} deg above {threshold:g}, "
                              f"{100 * share:.0f}% of the world's energy")
    if peak <= THRESHOLDS[0]:
        reason = f"no pixel above {THRESHOLDS[0]:g} (brightest {peak:.3g})"
    else:
        reason = "no compact bright region holds 1% or more of the world's energy"
    return WorldLight(energy, peak, floor, None, reason)


def block_mean(radiance, factor):
    """``radiance`` (H, W, >= 3) shrunk ``factor`` times each way, each pixel the mean of its block."""
    height, width = radiance.shape[0] // factor * factor, radiance.shape[1] // factor * factor
    return radiance[:height, :width, :3].reshape(height // factor, factor, width // factor, factor, 3).mean(axis=(1, 3))


def probe_and_sun(radiance, threshold):
    """``radiance`` split at a Sun Threshold (0: no split) as ``analyse`` counts the excess: each
    pixel's colour scaled to keep luminance up to ``threshold`` in the probe, the rest for the
    sun (EEVEE's own split may weigh the channels otherwise)."""
    rgb = np.asarray(radiance, dtype=np.float64)[..., :3]
    if not threshold:
        return rgb, np.zeros_like(rgb)
    Y = np.maximum(rgb @ LUMINANCE, 1e-12)
    sun = rgb * np.where(Y > threshold, 1.0 - threshold / Y, 0.0)[..., None]
    return rgb - sun, sun


# E_sun = integral over the sun's part of the world of L_sun(w) dw: the irradiance a surface
# facing the sun receives from it (the sun small: its cosine about 1 over the region), which is
# what a Sun lamp's Strength is (W/m^2); its direction the light-weighted mean of the region's.
def sun_irradiance(radiance, threshold):
    """(irradiance RGB, unit direction) of the part of ``radiance`` a Sun Threshold of
    ``threshold`` extracts (``probe_and_sun``); None where it extracts nothing."""
    _, sun = probe_and_sun(radiance, threshold)
    directions, dw = pixel_geometry(*sun.shape[:2])
    weight = (sun @ LUMINANCE) * dw
    if weight.sum() <= 0.0:
        return None
    direction = (weight[..., None] * directions).sum(axis=(0, 1))
    return (sun * dw[..., None]).sum(axis=(0, 1)), direction / np.linalg.norm(direction)


# L_d(n) = (1 / pi) integral L(w) max(0, n.w) dw: what a white Lambertian surface of normal n
# reflects under the world, as a sum over the image's pixels (what Cycles integrates).
def lambert_radiance(radiance, normals, chunk=256):
    directions, dw = pixel_geometry(*radiance.shape[:2])
    directions, weighted = directions.reshape(-1, 3).T, radiance.reshape(-1, 3) * dw.reshape(-1, 1) / np.pi
    normals = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    return np.concatenate([np.maximum(normals[k:k + chunk] @ directions, 0.0) @ weighted
                           for k in range(0, len(normals), chunk)])


# The same from the world's first two spherical-harmonic bands (Ramamoorthi & Hanrahan 2001,
# eq. 8-9: A0 = pi, A1 = 2 pi / 3): L_d(n) = L00 Y00 + (2/3) sum_m L1m Y1m(n), Y00 = 1 / (2 sqrt pi),
# Y1m = sqrt(3 / (4 pi)) (x, y, z). EEVEE lights diffuse surfaces by the world's L1 harmonics
# (``spherical_harmonics_evaluate_lambert``), de-ringed first (``dering``): with ``dering``
# this is what its world light can be at best, without it what the bands hold.
Y00, Y1 = 0.5 / np.sqrt(np.pi), np.sqrt(3.0 / (4.0 * np.pi))


def lambert_radiance_l1(radiance, normals, dering=False):
    L00, L1 = harmonics_l1(radiance)
    scale = dering_factor(L00, L1) if dering else 1.0
    return Y00 * L00 + (2.0 / 3.0) * Y1 * scale * (np.asarray(normals) @ L1)


def harmonics_l1(radiance):
    """The world's L00 (3,) and L1 (rows x, y, z; columns R, G, B) radiance coefficients."""
    directions, dw = pixel_geometry(*radiance.shape[:2])
    weighted = radiance[..., :3].reshape(-1, 3) * dw.reshape(-1, 1)
    return Y00 * weighted.sum(axis=0), Y1 * directions.reshape(-1, 3).T @ weighted


# EEVEE's de-ringing (``spherical_harmonics_dering``, eevee_spherical_harmonics_lib.glsl): the L1
# band scaled by f = min over channels of |L00| / max_m |L1m| x Y00 / Y1, where f < 1, so that the
# radiance the bands stand for stays positive; one factor for all channels, so no colour drift.
# A single bright direction d gives f = 1 / (3 max_i |d_i|): a third along an axis.
def dering_factor(L00, L1):
    f = np.min(np.abs(L00) / np.maximum(1e-8, np.abs(L1).max(axis=0))) * Y00 / Y1
    return float(min(f, 1.0))
