"""Reading a sphere grid render back into numbers (numpy only).

Under an orthographic camera looking at a sphere of radius R, the pixel at distance d
from the sphere's centre sees N.V = sqrt(1 - (d / R)^2): each sphere's pixels cover every
N.V from 0 to 1, so the readout averages two bands, the centre and a ring near 0.6.
"""

import numpy as np

BANDS = {"centre": (0.97, 1.0), "ring": (0.55, 0.65)}


def nov_map(cell_px, radius_px):
    """N.V for each pixel of one grid cell (pixel centres), NaN off the sphere."""
    y, x = np.mgrid[0:cell_px, 0:cell_px] + 0.5
    d = np.hypot(x - cell_px / 2, y - cell_px / 2) / radius_px
    return np.where(d < 1.0, np.sqrt(np.clip(1.0 - d * d, 0.0, 1.0)), np.nan)


def disc_mask(cell_px, radius_px):
    """The sphere's pixels but the outermost ring, which is partly background after
    anti-aliasing."""
    return nov_map(cell_px, radius_px) > np.sqrt(1.0 - ((radius_px - 1.5) / radius_px) ** 2)


def band_masks(cell_px, radius_px):
    nov = nov_map(cell_px, radius_px)
    inside = disc_mask(cell_px, radius_px)
    return {name: (nov >= lo) & (nov <= hi) & inside for name, (lo, hi) in BANDS.items()}


def sphere_means(pixels, grid):
    """Mean RGB of each band of each sphere: {band: array (rows, columns, 3)}.

    ``pixels`` is (H, W, >= 3), top row first; ``grid`` places the spheres (furnace.Grid).
    """
    masks = band_masks(grid.cell_px, grid.radius_px)
    rows, columns = len(grid.rows), len(grid.roughness)
    out = {}
    for name, mask in masks.items():
        means = np.empty((rows, columns, 3))
        for r in range(rows):
            for c in range(columns):
                means[r, c] = grid.cell(pixels, r, c)[..., :3][mask].mean(axis=0)
        out[name] = means
    return out


def disc_means(pixels, grid):
    """Mean RGB of each sphere's disc (``disc_mask``): array (rows, columns, 3)."""
    inside = disc_mask(grid.cell_px, grid.radius_px)
    return np.array([[grid.cell(pixels, r, c)[..., :3][inside].mean(axis=0) for c in range(len(grid.roughness))]
                     for r in range(len(grid.rows))])


def relative_error(value, reference):
    return value / np.maximum(reference, 1e-6) - 1.0
