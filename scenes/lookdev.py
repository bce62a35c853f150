"""Lookdev comparison: the active camera's view rendered in EEVEE and in Cycles, compared.

Renders happen on a linked copy of the scene (same objects, its own render settings), so
the user's scene and its settings are never changed. Per-material statistics come from a
one-sample Cycles render of the Material Index pass, with each material's pass index set
for that render and put back afterwards.

Every figure comes with the noise floor of the Cycles reference it was measured against: the
reference is rendered as two halves of its samples with different seeds, their mean is the
reference and half their difference estimates its noise (for independent halves, the mean's
error has the spread of half their difference). Besides the per-pixel figures, the relative
difference of the light summed over 8 x 8-pixel blocks of each material says where the light
differs with the per-pixel noise averaged out, and its sign says whether EEVEE is darker.
Both engines also write their light passes, from which ``light_paths`` says which light
differs (diffuse or specular, the light received or the colour), overall and per material.
"""

import contextlib
import csv
import io
import os
import tempfile
import time

import bpy
import numpy as np

from .. import jobs, pixels
from ..lighting import analysis, settings, world as world_reading
from ..luts import exr
from ..nodes import compat, identity, library
from . import light_paths, picture, plot, report
from .files import atomic_write

SCALE = 0.10  # the heatmap spans -10% to +10% relative difference
BLOCK = 8  # pixels a side of the blocks the block figures sum light over


def luminance(rgb):
    return rgb[..., :3] @ analysis.LUMINANCE


def relative_difference(test, reference):
    """Signed (test - reference) / reference of luminance; 0 where the reference is black."""
    lum_t, lum_r = luminance(test), luminance(reference)
    return np.where(lum_r > 1e-4, (lum_t - lum_r) / np.maximum(lum_r, 1e-4), 0.0)


def statistics(difference, mask=None):
    """Mean and 95th percentile of |difference| over ``mask``, and the signed mean (below 0:
    EEVEE darker)."""
    values = difference if mask is None else difference[mask]
    if values.size == 0:
        return {"pixels": 0, "mean": None, "p95": None, "signed": None}
    magnitude = np.abs(values)
    return {"pixels": int(values.size), "mean": float(magnitude.mean()),
            "p95": float(np.percentile(magnitude, 95)), "signed": float(values.mean())}


def block_difference(test, reference, mask, block=BLOCK):
    """Signed relative difference of the luminance summed over the pixels of ``mask`` in each
    ``block`` x ``block`` tile (tiles at least half in the mask, reference not black)."""
    height, width = (mask.shape[0] // block) * block, (mask.shape[1] // block) * block

    def sums(values):
        tiles = np.where(mask, values, 0.0)[:height, :width].reshape(height // block, block, width // block, block)
        return tiles.sum(axis=(1, 3))
    count, t, r = sums(np.ones(mask.shape)), sums(luminance(test)), sums(luminance(reference))
    kept = (count >= block * block / 2) & (r > 1e-4 * count)
    return (t[kept] - r[kept]) / r[kept]


def block_statistics(test, reference, mask):
    values = block_difference(test, reference, mask)
    if values.size == 0:
        return {"blocks": 0, "block_mean": None, "block_signed": None}
    return {"blocks": int(values.size), "block_mean": float(np.abs(values).mean()),
            "block_signed": float(values.mean())}


def noise_floor(half_a, half_b, mask):
    """The reference's noise (the mean of the halves ``half_a``, ``half_b``) over ``mask``:
    per pixel and per block, half the relative difference of the halves."""
    pixel = statistics(relative_difference(half_a, half_b) / 2.0, mask)["mean"]
    blocks = block_difference(half_a, half_b, mask)
    return {"noise": pixel, "block_noise": float(np.abs(blocks).mean() / 2.0) if blocks.size else None}


def heatmap(difference, scale=SCALE):
    """Blue (EEVEE darker) - white - red (EEVEE brighter), 8-bit, with a colour bar below."""
    image = heatmap_rgb(difference / scale)
    return np.concatenate([image, colour_bar(image.shape[1], scale)], axis=0)


def colour_bar(width, scale, height=28):
    ramp = np.linspace(-1.0, 1.0, width)[None, :].repeat(12, axis=0)
    bar = heatmap_rgb(ramp)
    labels = np.full((height - 12, width, 3), 255, dtype=np.uint8)
    for text, align in ((f"-{scale:.0%}", 0.0), ("0", 0.5), (f"+{scale:.0%}", 1.0)):
        picture.draw_text(labels, text, int(2 + align * (width - picture.text_width(text) - 4)), 4)
    return np.concatenate([bar, labels], axis=0)


def heatmap_rgb(t):
    """-1 blue, 0 white, +1 red."""
    t = np.clip(t, -1.0, 1.0)[..., None]
    white, red, blue = np.ones(3), np.array([0.85, 0.1, 0.1]), np.array([0.1, 0.25, 0.85])
    rgb = np.where(t > 0, white + (red - white) * t, white + (blue - white) * -t)
    return np.round(rgb * 255).astype(np.uint8)


LIGHT_PASSES = ("use_pass_diffuse_direct", "use_pass_diffuse_indirect", "use_pass_diffuse_color",
                "use_pass_glossy_direct", "use_pass_glossy_indirect", "use_pass_glossy_color",
                "use_pass_transmission_direct", "use_pass_transmission_indirect", "use_pass_transmission_color")


def render_engine(scene, engine, samples):
    """``scene``'s first view layer rendered in ``engine``: the image (H, W, 4) and its
    light-path passes (``light_paths.passes_from_channels``). Each engine writes the passes it
    has; the flags are set on ``scene``, the comparison's own copy."""
    scene.render.engine = compat.EEVEE_ENGINE if engine == "EEVEE" else "CYCLES"
    if engine == "EEVEE":
        scene.eevee.taa_render_samples = samples
    else:
        scene.cycles.samples = samples
        scene.cycles.use_denoising = False
    view_layer = scene.view_layers[0]
    for flag in LIGHT_PASSES:
        setattr(view_layer, flag, True)
    channels = _render_channels(scene, view_layer)
    image = np.stack([channels[f"Combined.{c}"].astype(np.float32) for c in "RGBA"], axis=-1)
    return image, light_paths.passes_from_channels(channels)


def _render_channels(scene, view_layer):
    """Render ``view_layer`` to an uncompressed multilayer EXR: {"Pass.Channel": H x W array}."""
    image_settings = scene.render.image_settings
    fd, path = tempfile.mkstemp(suffix=".exr", dir=bpy.app.tempdir or None)
    os.close(fd)
    try:
        pixels.set_exr_output(image_settings, multilayer=True)
        image_settings.exr_codec = "NONE"  # what exr.read_uncompressed reads
        scene.render.filepath = path
        bpy.ops.render.render(write_still=True, scene=scene.name, layer=view_layer.name)
        with open(path, "rb") as f:
            channels = exr.read_uncompressed(f.read())
    finally:
        os.remove(path)
    prefix = f"{view_layer.name}."
    return {name[len(prefix):]: value for name, value in channels.items() if name.startswith(prefix)}


def material_index(scene):
    """Per-pixel material id (0 = none) from a one-sample Cycles Material Index pass."""
    materials = [m for m in bpy.data.materials if m.users]
    saved = {m.name: m.pass_index for m in materials}
    view_layer = scene.view_layers[0]
    try:
        for number, material in enumerate(materials, start=1):
            material.pass_index = number
        scene.render.engine = "CYCLES"
        scene.cycles.samples = 1
        scene.cycles.use_denoising = False
        view_layer.use_pass_material_index = True
        channels = _render_channels(scene, view_layer)
    finally:
        for material in materials:
            material.pass_index = saved[material.name]
    # the pass is called "IndexMA" before 5.0 and "Material Index" from 5.0
    key = next(name for name in channels if name in ("IndexMA.X", "Material Index.X"))
    ids = np.round(channels[key].astype(np.float32)).astype(int)
    return ids, {number: m.name for number, m in enumerate(materials, start=1)}


VISIBILITY = ("visible_diffuse", "visible_glossy", "visible_transmission", "visible_volume_scatter",
              "visible_shadow")


def compare(scene, directory, eevee_samples=16, cycles_samples=128, with_uncompensated=False,
            match_lighting=False, split=False, ladder=False):
    """Render ``scene``'s camera view in both engines and write images and statistics into
    ``directory``. ``match_lighting`` sets EEVEE's lighting up from the scene first (on the
    copy and a copy of its world); ``split`` renders both engines again with every object
    seeing only lamps and the world, which gives the share of the difference in the light of
    the lamps and the world on each surface alone (the rest is the light between objects:
    bounce, shadows, reflections of objects). ``ladder`` renders EEVEE set-ups from cheap to
    dear (``_ladder``), each timed, against the same Cycles reference. Returns the statistics."""
    return jobs.run(comparison(scene, directory, eevee_samples, cycles_samples, with_uncompensated,
                               match_lighting, split, ladder))


def comparison(scene, directory, eevee_samples=16, cycles_samples=128, with_uncompensated=False,
               match_lighting=False, split=False, ladder=False):
    """``compare`` as a job (``jobs``): one step a render (or a match, or a bake). Closed
    before its end it has written nothing, and the scene, its world, objects and materials are
    as they were."""
    if scene.camera is None:
        raise ValueError(f"scene '{scene.name}' has no camera")
    steps = jobs.Counter(3 + match_lighting + with_uncompensated + 3 * split + 1 + LADDER_STEPS * ladder)
    matched = []
    images, passes = {}, {}

    def keep(key, rendered):
        images[key], passes[key] = rendered
    with _copy_of(scene, own_world=match_lighting) as temp:
        if match_lighting:
            yield steps.next("matching Cycles' lighting")
            matched = settings.match(temp)
        start = time.perf_counter()
        for key, rendered in (yield from _cycles_halves(temp, cycles_samples, "cycles", steps)).items():
            keep(key, rendered)
        cycles_seconds = time.perf_counter() - start
        yield steps.next("rendering EEVEE")
        keep("eevee", render_engine(temp, "EEVEE", eevee_samples))
        if with_uncompensated:
            yield steps.next("rendering EEVEE uncompensated")
            nodes = [node for material in bpy.data.materials if material.library is None
                     for node in library.group_nodes(material)]
            saved = [node.inputs["Compensation"].default_value for node in nodes]
            try:
                for node in nodes:
                    node.inputs["Compensation"].default_value = 0.0
                keep("eevee_uncompensated", render_engine(temp, "EEVEE", eevee_samples))
            finally:
                for node, value in zip(nodes, saved):
                    node.inputs["Compensation"].default_value = value
        if split:
            for key, rendered in (yield from _isolated_renders(temp, eevee_samples, cycles_samples, steps)).items():
                keep(key, rendered)
        yield steps.next("reading which material each pixel shows")
        ids, names = material_index(temp)
    # after the copy's lighting is restored: the copy shares the scene's lamps, whose jitter its
    # match turned on, and the ladder's first rung is the scene as set
    rungs = (yield from _ladder(scene, eevee_samples, steps)) if ladder else None
    return _write(directory, images, ids, names, matched, passes,
                  None if rungs is None else dict(rungs, cycles_seconds=cycles_seconds, cycles_samples=cycles_samples))


LADDER_MORE_SAMPLES = 4  # the dearest rung: matched lighting at 4 times the EEVEE samples
LADDER_STEPS = 5  # its rungs' renders, its match and its bake


def _ladder(scene, eevee_samples, steps):
    """EEVEE set-ups from cheap to dear, each on a copy of ``scene`` and of its world: the
    scene's own settings ("as set"), Match Cycles Lighting's, with its bounce volume where the
    scene has one, and those at more samples. Each
    is timed after an untimed one-sample render of the same set-up (compiling shaders is not
    render time); the bounce volume's rung also carries the seconds its match and bake took.
    Returns {"rungs": [(label, samples, seconds, bake seconds or None, image)], "note": why
    rungs are missing, or None, "bounce_volume": the volume baked and why, or None}."""
    rungs, note, volume = [], None, None
    with _copy_of(scene, own_world=True) as copy:
        def timed(label, samples, bake_seconds=None):
            yield steps.next(f"timing EEVEE {label}")
            render_engine(copy, "EEVEE", 1)
            start = time.perf_counter()
            image, _ = render_engine(copy, "EEVEE", samples)
            rungs.append((label, samples, time.perf_counter() - start, bake_seconds, image))
        yield from timed("as set", eevee_samples)
        try:
            settings.match(copy, bounce=False)
        except world_reading.LightingError as error:
            note = f"lighting not matched: {error}"
        else:
            yield from timed("matched", eevee_samples)
            yield steps.next("baking the bounce volume")
            start = time.perf_counter()
            _, _, fitted, why = settings.match(copy)[-1]
            bake_seconds = time.perf_counter() - start
            bounce = fitted != "none"
            if bounce:
                yield from timed("matched, bounce volume", eevee_samples, bake_seconds)
                volume = f"{fitted}: {why}"
            else:
                note = f"no bounce volume: {why}"
            more = LADDER_MORE_SAMPLES * eevee_samples
            yield from timed(f"matched{', bounce volume' if bounce else ''}, {more} samples", more)
    return {"rungs": rungs, "note": note, "bounce_volume": volume}


@contextlib.contextmanager
def _copy_of(scene, own_world):
    """A linked copy of ``scene`` (same objects, its own render settings), with a copy of its
    world where ``own_world`` (lighting to be matched on it), removed afterwards. The user's own
    Match Cycles Lighting record is not carried: their match and restore are theirs."""
    copy = scene.copy()
    copy.name = f"{scene.name} (lookdev)"
    copy.pop(identity.MATCHED_LIGHTING, None)
    world = copy.world.copy() if own_world and copy.world is not None else None
    try:
        if world is not None:
            copy.world = world
        yield copy
    finally:
        if settings.is_matched(copy):
            settings.restore(copy)  # removes the bounce volume match added to the copy
        bpy.data.scenes.remove(copy)
        if world is not None:
            bpy.data.worlds.remove(world)


def _write_ladder(directory, ladder, reference, masks, block_noise):
    """Each rung's time, against Cycles', and its block figures against the Cycles
    ``reference``, overall (``masks[None]``) and per material: ladder.csv, ladder.png (error
    over time, the reference's ``block_noise`` marked) and the statistics' "ladder" entry."""
    cycles_seconds, cycles_samples = ladder["cycles_seconds"], ladder["cycles_samples"]
    materials = sorted(name for name in masks if name is not None)
    rows = []
    for label, samples, seconds, bake_seconds, image in ladder["rungs"]:
        overall = block_statistics(image, reference, masks[None])
        rows.append({"setup": label, "eevee_samples": samples, "seconds": seconds, "bake_seconds": bake_seconds,
                     "of_cycles": seconds / cycles_seconds if cycles_seconds > 0 else None,
                     "block_mean": overall["block_mean"], "block_signed": overall["block_signed"],
                     "materials": {name: block_statistics(image, reference, masks[name])["block_mean"]
                                   for name in materials}})
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["setup", "eevee_samples", "seconds", "bake_seconds", "of_cycles_time", "block_mean",
                     "block_signed"] + materials)
    writer.writerow(["Cycles", cycles_samples, round(cycles_seconds, 3), "", 1.0, 0.0, 0.0] + [0.0] * len(materials))
    for row in rows:
        bake = "" if row["bake_seconds"] is None else round(row["bake_seconds"], 3)
        writer.writerow([row["setup"], row["eevee_samples"], round(row["seconds"], 3), bake, _rounded(row["of_cycles"]),
                         _rounded(row["block_mean"]), _rounded(row["block_signed"])]
                        + [_rounded(row["materials"][name]) for name in materials])
    atomic_write(os.path.join(directory, "ladder.csv"), buffer.getvalue())
    written = {"cycles_seconds": cycles_seconds, "cycles_samples": cycles_samples, "rungs": rows,
               "block_noise": block_noise, "note": ladder["note"], "bounce_volume": ladder["bounce_volume"]}
    picture.write_png(os.path.join(directory, "ladder.png"), plot.ladder_plot(written))
    return written


def _rounded(value):
    return None if value is None else round(value, 5)


def _isolated_renders(scene, eevee_samples, cycles_samples, steps):
    """Both engines with every object seen by the camera only (furnace-style ray visibility):
    each surface lit by the lamps and the world alone. Lamps keep theirs (a lamp's ray
    visibility switches its light off). EEVEE's screen-space effects (ray tracing, fast GI) see
    every object on screen whatever its ray visibility (a metal sphere would still reflect the
    floor), so they are off for these renders, and EEVEE's shadows with them (Cycles' surfaces
    alone cast none), and light probes are hidden (a baked volume holds the light between
    objects). The objects are shared with the user's scene, so their visibility is put back
    afterwards."""
    objects = [obj for obj in scene.objects if obj.type != "LIGHT"]
    saved = [[getattr(obj, key) for key in VISIBILITY + ("hide_render",)] for obj in objects]
    effects = {name: getattr(scene.eevee, name) for name in compat.EEVEE_EFFECT_SWITCHES if hasattr(scene.eevee, name)}
    try:
        for obj in objects:
            for key in VISIBILITY:
                setattr(obj, key, False)
            obj.hide_render = obj.hide_render or obj.type == "LIGHT_PROBE"
        compat.disable_eevee_effects(scene.eevee)
        halves = yield from _cycles_halves(scene, cycles_samples, "cycles_isolated", steps)
        yield steps.next("rendering EEVEE, each surface alone")
        return dict(halves, eevee_isolated=render_engine(scene, "EEVEE", eevee_samples))
    finally:
        for obj, values in zip(objects, saved):
            for key, value in zip(VISIBILITY + ("hide_render",), values):
                setattr(obj, key, value)
        for name, value in effects.items():
            setattr(scene.eevee, name, value)


def _cycles_halves(scene, samples, key, steps):
    """Cycles at half of ``samples`` twice, seeds 0 and 1: {key: their mean, key + "_a", key + "_b"},
    each an (image, passes) pair."""
    halves = []
    for seed in (0, 1):
        yield steps.next(f"rendering Cycles, half {seed + 1} of 2" + (", each surface alone" if "isolated" in key else ""))
        scene.cycles.seed = seed
        halves.append(render_engine(scene, "CYCLES", max(1, samples // 2)))
    (image_a, passes_a), (image_b, passes_b) = halves
    return {key: ((image_a + image_b) / 2.0, light_paths.mean_passes(passes_a, passes_b)),
            f"{key}_a": halves[0], f"{key}_b": halves[1]}


def _write(directory, images, ids, names, matched=(), passes=None, ladder=None):
    """Statistics of every EEVEE image against the Cycles reference, each with the reference's
    noise floor when its two halves are in ``images`` (the between-objects share's noise is the sum
    of the full and the isolated reference's, an upper bound), and split by light path where
    ``passes`` holds the renders' passes; the ``ladder``'s rungs (``_ladder``, with Cycles'
    seconds and samples) where given; pictures and lookdev.json."""
    os.makedirs(directory, exist_ok=True)
    stats, passes = {}, passes or {}
    masks = dict({None: ids > 0}, **{names[i]: ids == i for i in sorted(set(np.unique(ids)) - {0})})

    def noise(reference, mask):
        if f"{reference}_a" not in images:
            return {"noise": None, "block_noise": None}
        return noise_floor(images[f"{reference}_a"], images[f"{reference}_b"], mask)

    def per_mask(row):
        rows = {name: row(mask) for name, mask in masks.items()}
        return {"overall": rows.pop(None), "materials": rows}

    def paths(test, reference, mask):
        if not {test, f"{reference}_a", f"{reference}_b"} <= passes.keys():
            return {}
        rows = light_paths.with_noise(passes[test], passes[f"{reference}_a"], passes[f"{reference}_b"], mask)
        return {"paths": rows, "paths_words": light_paths.describe(rows)}

    def compared(difference, test, reference):
        return per_mask(lambda mask: dict(statistics(difference, mask),
                                          **block_statistics(images[test], images[reference], mask),
                                          **noise(reference, mask), **paths(test, reference, mask)))
    for key in [k for k in images if k.startswith("eevee") and not k.endswith("_isolated")]:
        difference = relative_difference(images[key], images["cycles"])
        stats[key] = compared(difference, key, "cycles")
        picture.write_png(os.path.join(directory, f"{key}_difference.png"), heatmap(difference))
    if "eevee_isolated" in images:
        alone = relative_difference(images["eevee_isolated"], images["cycles_isolated"])
        between = relative_difference(images["eevee"], images["cycles"]) - alone

        def between_row(mask):  # a difference of differences: no image of its own to sum in blocks
            full, isolated = noise("cycles", mask), noise("cycles_isolated", mask)
            return dict(statistics(between, mask), blocks=None, block_mean=None, block_signed=None,
                        **{k: None if None in (full[k], isolated[k]) else full[k] + isolated[k] for k in full})
        stats["split"] = {"lamps_and_world": compared(alone, "eevee_isolated", "cycles_isolated"),
                          "between_objects": per_mask(between_row)}
        picture.write_png(os.path.join(directory, "lamps_and_world_difference.png"), heatmap(alone))
        picture.write_png(os.path.join(directory, "between_objects_difference.png"), heatmap(between))
    for key, image in images.items():
        if not key.endswith(("_a", "_b")):
            picture.write_png(os.path.join(directory, f"{key}.png"), picture.to_srgb8(image))
    path_maps = []
    if {"eevee", "cycles"} <= passes.keys():  # the light each path receives: which light differs, where
        for path in light_paths.PATHS:
            path_maps.append(heatmap(light_paths.light_difference(passes["eevee"], passes["cycles"], path)))
            picture.write_png(os.path.join(directory, f"{path}_light_difference.png"), path_maps[-1])
    order = [k for k in ("eevee", "cycles", "eevee_uncompensated") if k in images]
    sheet = [picture.to_srgb8(images[k]) for k in order] + path_maps
    if "eevee_isolated" in images:
        sheet += [heatmap(alone), heatmap(between)]  # the lamps' and world's share, then the rest's
    picture.write_png(os.path.join(directory, "contact_sheet.png"), picture.side_by_side(sheet, gap=16))
    if ladder is not None:
        stats["ladder"] = _write_ladder(directory, ladder, images["cycles"], masks,
                                        noise("cycles", masks[None])["block_noise"])
    report.write_json(os.path.join(directory, "lookdev.json"), stats,
                      {"heatmap_scale": SCALE, "blender": bpy.app.version_string,
                       "matched_lighting": [[label, str(old), str(new), why] for label, old, new, why in matched]},
                      key="renders")
    return stats


def summary(stats):
    """What the panel and the operator's report show: [(label, mean)] overall and per material,
    the Cycles reference's noise floor of each overall figure (None where not measured), the
    compensated render's light paths in words, overall and per material (where measured), and
    the ladder's rungs as lines ("matched: 2.8% at 1/24 of Cycles' time", block figures)."""
    rows = [(key.replace("_", " "), value) for key, value in stats.items() if key.startswith("eevee")]
    rows += [(f"{share.replace('_', ' ')} share", value) for share, value in stats.get("split", {}).items()]
    materials = sorted({name for _, value in rows for name in value["materials"]})
    return {"overall": [(label, value["overall"]["mean"] or 0.0) for label, value in rows],
            "noise": [(label, value["overall"].get("noise")) for label, value in rows],
            "materials": [[name] + [(value["materials"].get(name) or {}).get("mean") or 0.0 for _, value in rows]
                          for name in materials],
            "labels": [label for label, _ in rows],
            "paths": [[name, value["paths_words"]] for name, value in
                      [("overall", stats["eevee"]["overall"])] + sorted(stats["eevee"]["materials"].items())
                      if "paths_words" in value],
            "ladder": [f"{row['setup']}: {row['block_mean']:.1%} at {_share_of_time(row['of_cycles'])}"
                       for row in stats.get("ladder", {}).get("rungs", []) if row["of_cycles"] and row["block_mean"] is not None]}


def _share_of_time(of_cycles):
    """0.04 -> "1/25 of Cycles' time", 0.64 -> "0.64 of Cycles' time", 2.7 -> "2.7 times Cycles' time"."""
    if of_cycles <= 0.5:
        return f"1/{1.0 / of_cycles:.0f} of Cycles' time"
    return f"{of_cycles:.2g} of Cycles' time" if of_cycles < 1.0 else f"{of_cycles:.2g} times Cycles' time"
