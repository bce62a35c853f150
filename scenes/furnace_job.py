"""The furnace-scene job behind the operator: what it builds, renders and writes."""

import json
import os

import bpy

from .. import jobs
from ..nodes import bsdfs, convert, identity, library, user_groups
from . import furnace, measure, picture, readout, report

SCENE_NAME = "Compensated PBR Furnace"
OWNER = "furnace_scene"
# uniform worlds by value; SCENE lights the spheres with the user's own world
WORLDS = {"WHITE": 1.0, "GREY": 0.5, "SCENE": None}
WHITE_PRESETS = {"White metal", "White dielectric"}


def measurable(materials):
    """(materials the furnace can show in all three modes, [(name, why not)] for the rest):
    converted ones, and ones the converter would convert."""
    chosen, skipped = [], []
    for material in materials:
        groups = user_groups.used_groups(material.node_tree) if material.node_tree else []
        if any(convert.holds_bsdf(g) or convert.holds_converted(g) for g in groups):
            skipped.append((material.name, "its BSDF is inside a node group: the furnace "
                                           "sweeps the roughness of a material's own BSDFs"))
            continue
        reason = convert.why_not_convertible(material)
        if reason:
            skipped.append((material.name, reason))
        else:
            chosen.append(material)
    return chosen, skipped


def material_rows(materials):
    """The user's materials, each as plain GGX, built-in Multiscatter GGX and the node, on
    copies: the originals are never changed."""
    rows, keys = [], []
    for material in materials:
        for mode in furnace.MODES:
            keys.append((material.name, mode))
            rows.append((f"{material.name} | {furnace.MODES[mode]}", _copy_builder(material, mode)))
    return keys, rows


def _copy_builder(material, mode):
    variant = next((node.node_tree.get(identity.VARIANT) for node in library.group_nodes(material)),
                   "KULLA_CONTY")

    def build(roughness):
        copy = material.copy()
        copy.name = f"{material.name} {mode} r{roughness:.2f}"
        copy[identity.FURNACE] = True
        convert.restore([copy])  # a converted material is measured from its Principled
        distribution = "MULTI_GGX" if mode == "NODE" else mode
        for node in convert.bsdf_nodes(copy.node_tree):
            if "Roughness" in node.inputs:
                for link in list(node.inputs["Roughness"].links):
                    copy.node_tree.links.remove(link)
                node.inputs["Roughness"].default_value = roughness
            if distribution in bsdfs.distributions(node):
                node.distribution = distribution
        if mode == "NODE":
            convert.convert([copy], variant)
        return copy
    return build


def remove_previous(keep):
    """Remove this operator's earlier furnace scenes, never a user's, nor ``keep``."""
    for scene in list(bpy.data.scenes):
        if scene.get(identity.OWNER) == OWNER and scene != keep:
            furnace.remove_scene(scene)


def job(materials=None, steps=6, world="WHITE", scene_world=None, engines=(), eevee_samples=4,
        cycles_samples=64, directory=None):
    """A new furnace scene, rendered in ``engines`` and read into ``directory``, as a job
    (``jobs``): returns (scene, grid, keys, rows, paths), rows and paths None without engines.
    The operator's earlier furnace scene goes once the new one is whole; closed before, the job
    removes what it built and the file is as it was."""
    progress = jobs.Counter(1 + len(engines))
    yield progress.next("building the scene")
    with jobs.new_data_kept_if_whole() as whole:
        scene, grid, keys = build(materials, steps, world, scene_world)
        rows = paths = None
        if engines:
            result = yield from measure.render_steps(scene, grid, keys, engines, eevee_samples, cycles_samples, progress)
            rows, paths = read(scene, grid, keys, result, eevee_samples, cycles_samples, directory)
        remove_previous(keep=scene)
        scene.name = SCENE_NAME
        whole()
    return scene, grid, keys, rows, paths


def build(materials=None, steps=6, world="WHITE", scene_world=None):
    """A new furnace scene, lit by a uniform ``world`` or, for 'SCENE', by ``scene_world`` as it is."""
    if world == "SCENE" and scene_world is None:
        raise ValueError("the scene has no world to light the furnace with")
    keys, rows = material_rows(materials) if materials else \
        measure.preset_rows(list(furnace.PRESETS), list(furnace.MODES))
    roughness = [i / (steps - 1) for i in range(steps)]
    uniform = WORLDS[world]
    scene, grid = furnace.build_scene(SCENE_NAME, rows, roughness, labelled=True,
                                      world=scene_world if uniform is None else uniform)
    scene[identity.OWNER] = OWNER
    if uniform is not None:  # a uniform world is what white materials must return
        scene[identity.WORLD] = uniform
    return scene, grid, keys


def read(scene, grid, keys, result, eevee_samples, cycles_samples, directory):
    """Read every sphere of ``result`` (``scene``'s Measurement), write PNG, CSV and JSON into
    ``directory``; returns (rows, paths)."""
    engines = list(result.pixels)
    pixels, means, seconds = result.pixels, result.means, result.seconds
    world = scene.get(identity.WORLD)

    def expected(name, band):
        if name in WHITE_PRESETS and world is not None:
            return [[world] * 3] * len(grid.roughness)
        if "CYCLES" in means and (name, "MULTI_GGX") in keys:
            return means["CYCLES"][band][keys.index((name, "MULTI_GGX"))]
        return None

    rows = report.readout_rows(result, expected)
    paths = {"csv": os.path.join(directory, "furnace.csv"),
             "json": os.path.join(directory, "furnace.json"),
             "png": os.path.join(directory, "furnace.png")}
    report.write_csv(paths["csv"], rows)
    meta = {"world": scene.world.name if world is None else world, "roughness": grid.roughness, "seconds": seconds,
            "samples": {"EEVEE": eevee_samples, "CYCLES": cycles_samples},
            "bands": readout.BANDS, "tolerance": report.TOLERANCE,
            "blender": bpy.app.version_string}
    report.write_json(paths["json"], rows, meta)
    picture.write_png(paths["png"], picture.side_by_side([picture.to_srgb8(pixels[e]) for e in engines], 16))
    worst = report.worst_errors(rows, engines[0])
    scene[identity.READOUT] = json.dumps({"engine": engines[0], "tolerance": report.TOLERANCE,
                                        "worst": [[m, mode, e] for (m, mode), e in worst.items()]})
    return rows, paths
