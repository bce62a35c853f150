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
used.

EEVEE extracts one sun, so a world lit by several separate bright regions (a studio's
softboxes, a night street's lamps) has none by that rule. Such a world gets ``lamps``: at each
of ``LAMP_THRESHOLDS`` the region above it falls apart (8-connected, across the image's left
and right edges) into regions; where at most ``MAX_LAMPS`` of them hold ``MIN_SHARE`` or more,
each no wider than ``MAX_ANGLE``, each of those can stand in as a sun lamp, the smaller ones
staying in EEVEE's world as they are. Of those thresholds the one whose lamps leave EEVEE's
diffuse light closest to the world's (``diffuse_error``: each lamp a sun at its region's
direction, the world below the threshold through its de-ringed L1 bands, the way EEVEE lights a
diffuse surface) is used, the lowest of those within ``SAME_ERROR`` of the closest, and only
where that beats the world left whole by more than ``SAME_ERROR``. Shape is not asked: a small
region lights a diffuse surface by its direction and energy (studio.exr's fourth softbox, a
strip twice as spread as a disc, is a sun's 6 deg). The lamps are the add-on's, not EEVEE's
sun, so their thresholds start below EEVEE's default: what a lamp takes reaches a diffuse
surface as a sun's light, not through the bands.
"""

import functools

import numpy as np

from .bounds import fibonacci_directions

LUMINANCE = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709 weights, Blender's scene-linear default
THRESHOLDS = (10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0)  # 10 is EEVEE's default
COMPACT = 1.5
MIN_SHARE = 0.01
MAX_ANGLE = np.radians(20.0)
MAX_LAMPS = 8
LAMP_THRESHOLDS = (1.0, 2.0, 5.0) + THRESHOLDS
NORMALS = 64  # the directions, all round, over which diffuse_error compares a split
SAME_ERROR = 0.005  # splits whose diffuse_error differs by less are alike to the eye


class Sun:
    """A bright region above ``threshold``: its angular diameter, share of the world's energy,
    unit direction and irradiance RGB (of its excess)."""

    def __init__(self, threshold, angle, share, direction, irradiance=None):
        self.threshold, self.angle, self.share, self.direction = threshold, angle, share, direction
        self.irradiance = irradiance


class WorldLight:
    """``energy``: the integral of luminance over the sphere; ``peak``, ``floor``: the
    brightest and darkest luminance; ``sun``: the Sun to extract, or None; ``lamps``: where no
    sun, the Suns of several separate regions, or []; ``lamp_regions``: their pixels, an (H, W)
    mask, or None; ``reason``: why (not)."""

    def __init__(self, energy, peak, floor, sun, reason, lamps=(), lamp_regions=None):
        self.energy, self.peak, self.floor, self.sun, self.reason = energy, peak, floor, sun, reason
        self.lamps, self.lamp_regions = list(lamps), lamp_regions

    @property
    def uniform(self):
        """Within 1% everywhere: a world probe of any resolution holds it exactly."""
        return self.peak <= 1.01 * self.floor


@functools.lru_cache(maxsize=4)  # one analysis asks for one image's geometry a dozen times
def pixel_geometry(height, width):
    """Unit direction (H, W, 3) and exact solid angle (H, W) of each pixel of an
    equirectangular image, top row towards +Z, mapped as Blender maps an Environment Texture
    (column u looks along azimuth pi - 2 pi u: the middle column along +X); read-only."""
    top, bottom = np.arange(height) / height * np.pi, (np.arange(height) + 1) / height * np.pi
    solid_angle = (np.cos(top) - np.cos(bottom)) * 2.0 * np.pi / width
    theta = (np.arange(height) + 0.5) / height * np.pi
    phi = np.pi - (np.arange(width) + 0.5) / width * 2.0 * np.pi
    T, P = np.meshgrid(theta, phi, indexing="ij")
    directions = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], axis=-1)
    directions.flags.writeable = False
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
        sun = _region_sun(above, excess, directions, dw, energy, threshold)
        if sun is not None:
            return WorldLight(energy, peak, floor, sun, f"{np.degrees(sun.angle):.1f} deg above {threshold:g}, "
                                                        f"{100 * share:.0f}% of the world's energy")
    if peak <= LAMP_THRESHOLDS[0]:
        return WorldLight(energy, peak, floor, None, f"no pixel above {LAMP_THRESHOLDS[0]:g} (brightest {peak:.3g})")
    lamps, lamp_regions, closest, whole = _separate_regions(rgb, Y, directions, dw, energy)
    if lamps:
        widths = ", ".join(f"{np.degrees(lamp.angle):.1f}" for lamp in lamps)
        return WorldLight(energy, peak, floor, None,
                          f"{len(lamps)} separate bright regions above {lamps[0].threshold:g} ({widths} deg), "
                          f"{100 * sum(lamp.share for lamp in lamps):.0f}% of the world's energy", lamps, lamp_regions)
    if closest is not None:
        return WorldLight(energy, peak, floor, None,
                          f"its separate bright regions as lamps would light a diffuse surface no closer to the world "
                          f"({100 * closest:.1f}% off all round, {100 * whole:.1f}% with the world whole)")
    return WorldLight(energy, peak, floor, None, "no compact bright region holds 1% or more of the world's energy")


def _region_sun(region, excess, directions, dw, energy, threshold, compact=COMPACT):
    """The Sun of ``region`` (a mask) where it is ``compact`` and no wider than MAX_ANGLE, else None."""
    weight, seen = excess[region], directions[region]  # the region's pixels alone
    mean = weight @ seen
    mean /= np.linalg.norm(mean)
    alpha = 2.0 * np.arccos(1.0 - dw[region].sum() / (2.0 * np.pi))
    if alpha > MAX_ANGLE:
        return None
    angles = np.arccos(np.clip(seen @ mean, -1.0, 1.0))
    rms = np.sqrt((weight * angles ** 2).sum() / weight.sum())
    if rms > compact * alpha / (2.0 * np.sqrt(2.0)):
        return None
    return Sun(threshold, alpha, float(weight.sum()) / energy, mean)


def _separate_regions(rgb, Y, directions, dw, energy):
    """(Suns, regions, closest, whole): the Suns, largest first, of the lamp threshold whose
    separate regions as lamps leave EEVEE's diffuse light closest to the world's (the lowest of
    those within SAME_ERROR of the closest), [] where the world left whole is within SAME_ERROR
    of it; their pixels (a mask, or None); the closest split's diffuse_error (None where no
    threshold parts into lamps) and the world whole's. EEVEE's world keeps the world outside the
    lamps' regions whole (``world_less_lamps``), so no light is lost in regions too small to be
    lamps."""
    normals = fibonacci_directions(NORMALS)
    exact = lambert_radiance(rgb, normals)
    splits = [([], None, diffuse_error(lambert_radiance_l1(rgb, normals, dering=True), exact))]
    for threshold in LAMP_THRESHOLDS:
        above = Y > threshold
        excess = (Y - threshold) * dw * above
        if excess.sum() < MIN_SHARE * energy:
            break
        labels = regions(above)
        ids, inverse = np.unique(labels[above], return_inverse=True)
        shares = np.bincount(inverse, weights=excess[above]) / energy
        masks = [labels == i for i in ids[shares >= MIN_SHARE]]
        if not masks or len(masks) > MAX_LAMPS:
            continue
        suns = [_region_sun(mask, excess, directions, dw, energy, threshold, np.inf) for mask in masks]
        if any(sun is None for sun in suns):
            continue
        lamp_regions = np.any(masks, axis=0)
        kept = world_less_lamps(rgb, threshold, lamp_regions)
        light = lambert_radiance_l1(kept, normals, dering=True)
        for sun, mask in zip(suns, masks):
            sun.irradiance = ((rgb - kept) * (dw * mask)[..., None]).sum(axis=(0, 1))  # what EEVEE's world gives up
            light = light + np.maximum(normals @ sun.direction, 0.0)[:, None] * sun.irradiance / np.pi
        splits.append((sorted(suns, key=lambda sun: -sun.share), lamp_regions, diffuse_error(light, exact)))
    whole = splits[0][2]
    if len(splits) == 1:
        return [], None, None, whole
    least = min(error for _, _, error in splits[1:])
    # no lamps where they are not clearly closer; else the lowest threshold (the most light as lamps)
    suns, lamp_regions, _ = next(split for split in splits if split[2] <= min(least, whole) + SAME_ERROR)
    return suns, lamp_regions, least, whole


# L_eevee = L min(1, t / Y) in the lamps' regions, L elsewhere: the world EEVEE keeps beside its
# lamps, each region's light above t given by its lamp, the rest (smaller regions' too) its own.
def world_less_lamps(radiance, threshold, lamp_regions):
    probe, _ = probe_and_sun(radiance, threshold)
    return np.where(lamp_regions[..., None], probe, np.asarray(radiance, dtype=np.float64)[..., :3])


# e = mean over normals n and channels of |L_d'(n) - L_d(n)| / mean L_d: how far a white
# Lambertian surface, facing every way in turn, is lit by a split (L_d') from the world's own
# light (L_d, ``lambert_radiance``), against the light it receives on average.
def diffuse_error(light, exact):
    return float(np.abs(light - exact).mean() / exact.mean())


def regions(mask):
    """A label per pixel of ``mask`` (H, W): pixels 8-connected within it share one (the lowest
    flat index among them), the image's first and last columns neighbours (the same
    directions); -1 outside it."""
    height, width = mask.shape
    pixels = np.flatnonzero(mask)  # only the mask's pixels take part, in flat order
    y, x = np.divmod(pixels, width)
    position = np.full(mask.size, -1)
    position[pixels] = np.arange(len(pixels))
    first, second = [], []
    for dy, dx in ((0, 1), (1, -1), (1, 0), (1, 1)):  # each neighbouring pair once
        below = y + dy < height
        other = position[(y[below] + dy) * width + (x[below] + dx) % width]
        linked = other >= 0
        first.append(np.flatnonzero(below)[linked])
        second.append(other[linked])
    first, second = np.concatenate(first), np.concatenate(second)
    label = np.arange(len(pixels))
    while True:
        lowest = np.minimum(label[first], label[second])
        hooked = label.copy()
        np.minimum.at(hooked, first, lowest)
        np.minimum.at(hooked, second, lowest)
        hooked = hooked[hooked]  # pointer jumping: a label's own label
        if np.array_equal(hooked, label):
            break
        label = hooked
    labels = np.full(mask.size, -1)
    labels[pixels] = pixels[label]
    return labels.reshape(height, width)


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
def extracted_sun(radiance, threshold, angle):
    """The Sun, of angular diameter ``angle``, that a Sun Threshold of ``threshold`` extracts
    from ``radiance`` (``probe_and_sun``); None where it extracts nothing."""
    _, sun = probe_and_sun(radiance, threshold)
    directions, dw = pixel_geometry(*sun.shape[:2])
    weight = (sun @ LUMINANCE) * dw
    if weight.sum() <= 0.0:
        return None
    direction = (weight[..., None] * directions).sum(axis=(0, 1))
    share = weight.sum() / ((np.asarray(radiance)[..., :3] @ LUMINANCE) * dw).sum()
    return Sun(threshold, angle, float(share), direction / np.linalg.norm(direction),
               (sun * dw[..., None]).sum(axis=(0, 1)))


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
