"""Which light differs: the lookdev difference split by light path, from the render passes
both engines write (numpy only).

Both engines compose their image from passes, per pixel and per path p (diffuse; specular,
which is glossy and transmission, as EEVEE's Specular passes hold both):

    combined = sum_p  light_p * colour_p  +  the rest (emission, the world seen directly)

colour_p is what the closures report as their directional albedo, light_p the light they
receive (Cycles splits it into direct: lamps and the world; and indirect: from other surfaces).
Over a region (a material's pixels, or all of them) with luminance sums S[.],

    S[light_p * colour_p] = S[colour_p] * light_p,   light_p := S[light_p * colour_p] / S[colour_p]

so the region's ratio EEVEE / Cycles of a path's share is the product of its colour ratio and
its light ratio exactly: the *material* is the colour's, the *lighting* the light's. A path's
part of the whole difference is (S_eevee[light_p colour_p] - S_cycles[light_p colour_p]) /
S_cycles[combined], and these parts add up to the region's difference.
"""

import numpy as np

from ..lighting.analysis import LUMINANCE

PATHS = ("diffuse", "specular")
WITHIN = 0.01  # a figure this close to 0 (or within its noise, if larger) reads "within"
SMALL_PATH = 0.05  # a path carrying less of Cycles' light than this is not described


# channel names of the passes: long from Blender 5.0 ("Diffuse Direct"), short before ("DiffDir")
PASS_NAMES = {part: {kind: (f"{long} {long_kind}", f"{short}{short_kind}")
                     for kind, long_kind, short_kind in (("colour", "Color", "Col"), ("direct", "Direct", "Dir"),
                                                         ("indirect", "Indirect", "Ind"))}
              for part, long, short in (("diffuse", "Diffuse", "Diff"), ("glossy", "Glossy", "Gloss"),
                                        ("transmission", "Transmission", "Trans"))}


def passes_from_channels(channels):
    """{"combined": (H, W, 3), "diffuse" / "specular": {"light_colour", "colour", "indirect"
    (None for EEVEE, which does not split)}} from a multilayer EXR's channels. Cycles' glossy and
    transmission passes add up into specular; EEVEE writes all its light into the Direct passes.
    ``channels``: one view layer's, named "Pass.Channel"."""
    def rgb(*names):
        name = next((name for name in names if f"{name}.R" in channels), None)
        if name is None:
            return None
        return np.stack([channels[f"{name}.{c}"].astype(np.float64) for c in "RGB"], axis=-1)
    combined = rgb("Combined")
    zero = np.zeros_like(combined)
    result = {"combined": combined}
    for path, parts in (("diffuse", ("diffuse",)), ("specular", ("glossy", "transmission"))):
        light_colour, colour, indirect, split = zero, zero, zero, False
        for part in parts:
            c, direct, other = (rgb(*PASS_NAMES[part][kind]) for kind in ("colour", "direct", "indirect"))
            if c is None or direct is None:
                continue
            light_colour, colour = light_colour + (direct if other is None else direct + other) * c, colour + c
            if other is not None:
                split, indirect = True, indirect + other * c
        result[path] = {"light_colour": light_colour, "colour": colour, "indirect": indirect if split else None}
    return result


def mean_passes(a, b):
    """The passes of the mean of two renders (every pass is linear in the samples)."""
    def mean(x, y):
        return None if x is None else (x + y) / 2.0
    return {"combined": mean(a["combined"], b["combined"]),
            **{p: {k: mean(a[p][k], b[p][k]) for k in a[p]} for p in PATHS}}


def _sum(rgb, mask):
    return float((rgb[mask] @ LUMINANCE).sum())


def figures(test, reference, mask):
    """Per path: colour and light (test / reference - 1), part of the whole difference, weight
    (the path's part of the reference's light), indirect (the part of the reference's light on
    the path that came from other surfaces; None where not split) and over_direct (the test's
    light against the reference's direct light alone: near 0 where the test lacks just the
    indirect light), summed over ``mask``."""
    total = _sum(reference["combined"], mask)
    rows = {}
    for path in PATHS:
        t, r = test[path], reference[path]
        t_lc, r_lc, t_c, r_c = (_sum(x, mask) for x in (t["light_colour"], r["light_colour"], t["colour"], r["colour"]))
        if r_c <= 0.0 or r_lc <= 0.0:
            rows[path] = None
            continue
        light_t = t_lc / t_c if t_c > 0.0 else 0.0
        indirect = None if r["indirect"] is None else _sum(r["indirect"], mask) / r_lc
        rows[path] = {"colour": t_c / r_c - 1.0, "light": light_t / (r_lc / r_c) - 1.0,
                      "part": (t_lc - r_lc) / total if total > 0.0 else None,
                      "weight": r_lc / total if total > 0.0 else None, "indirect": indirect,
                      "over_direct": None if indirect is None or indirect >= 1.0
                      else light_t / (r_lc * (1.0 - indirect) / r_c) - 1.0}
    rest = [_sum(x["combined"], mask) - sum(_sum(x[p]["light_colour"], mask) for p in PATHS) for x in (test, reference)]
    rows["rest"] = {"part": (rest[0] - rest[1]) / total if total > 0.0 else None}
    return rows


def with_noise(test, half_a, half_b, mask):
    """``figures`` against the mean of the reference's halves, each number with its noise: half
    the difference of the same figure against either half."""
    rows = figures(test, mean_passes(half_a, half_b), mask)
    rows_a, rows_b = figures(test, half_a, mask), figures(test, half_b, mask)
    for path, row in rows.items():
        if row is None or rows_a[path] is None or rows_b[path] is None:
            continue
        row["noise"] = {key: None if value is None else abs(rows_a[path][key] - rows_b[path][key]) / 2.0
                        for key, value in row.items()}
    return rows


def light_difference(test, reference, path):
    """Per pixel, the relative difference of the light a path receives (luminance of
    light x colour over luminance of colour); 0 where the reference's path is dark."""
    def light(x):
        colour = x[path]["colour"] @ LUMINANCE
        return np.where(colour > 1e-4, (x[path]["light_colour"] @ LUMINANCE) / np.maximum(colour, 1e-4), 0.0)
    t, r = light(test), light(reference)
    return np.where(r > 1e-4, (t - r) / np.maximum(r, 1e-4), 0.0)


def describe(rows):
    """The figures in words, e.g. "diffuse light 12% darker in EEVEE (Cycles: 15% of it from
    other surfaces; EEVEE's within 3% of Cycles' direct light alone); specular light within 1%;
    colours within 1%"."""
    phrases, colours = [], []
    for path in PATHS:
        row = rows.get(path)
        if row is None or (row["weight"] or 0.0) < SMALL_PATH:
            continue
        noise = row.get("noise", {})
        phrase = f"{path} light {_amount(row['light'], noise.get('light'))}"
        if row["indirect"] is not None and row["indirect"] >= SMALL_PATH:
            over_direct = _amount(row["over_direct"], noise.get("over_direct")).replace(" in EEVEE", "")
            phrase += (f" (Cycles: {row['indirect']:.0%} of it from other surfaces; EEVEE's {over_direct}"
                       f" {'of' if over_direct.startswith('within') else 'than'} Cycles' direct light alone)")
        phrases.append(phrase)
        colours.append((path, row["colour"], noise.get("colour")))
    if not phrases:
        return "no diffuse or specular light to compare"
    if all(abs(value) <= _tolerance(noise) for _, value, noise in colours):
        phrases.append(f"colours within {max(_tolerance(noise) for _, _, noise in colours):.0%}")
    else:
        phrases += [f"{path} colour {_amount(value, noise)}" for path, value, noise in colours]
    return "; ".join(phrases)


def _tolerance(noise):
    return max(WITHIN, 2.0 * (noise or 0.0))


def _amount(value, noise):
    tolerance = _tolerance(noise)
    if abs(value) <= tolerance:
        return f"within {tolerance:.0%}"
    return f"{abs(value):.0%} {'darker' if value < 0 else 'brighter'} in EEVEE"
