"""The furnace-scene job behind the operator: what it builds, renders and writes."""

import json
import os

import bpy

from . import furnace, measure, picture, readout, report

SCENE_NAME = "Compensated PBR Furnace"
OWNER = "furnace_scene"
WORLDS = {"WHITE": 1.0, "GREY": 0.5}
WHITE_PRESETS = {"White metal", "White dielectric"}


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
    def build(roughness):
        copy = material.copy()
        copy.name = f"{material.name} {mode} r{roughness:.2f}"
        copy["cpbr_furnace"] = True
        for node in copy.node_tree.nodes:
            if node.bl_idname == "ShaderNodeBsdfPrincipled":
                for link in list(node.inputs["Roughness"].links):
                    copy.node_tree.links.remove(link)
                node.inputs["Roughness"].default_value = roughness
                node.distribution = "MULTI_GGX" if mode == "NODE" else mode
        if mode == "NODE":
            from ..nodes import convert
            convert.convert([copy])
        return copy
    return build


def remove_previous():
    for scene in list(bpy.data.scenes):
        if scene.get("cpbr_owner") == OWNER:
            furnace.remove_scene(scene)


def build(materials=None, steps=6, world="WHITE"):
    """A new furnace scene (replacing this operator's earlier one, never a user's)."""
    remove_previous()
    keys, rows = material_rows(materials) if materials else \
        measure.preset_rows(list(furnace.PRESETS), list(furnace.MODES))
    roughness = [i / (steps - 1) for i in range(steps)]
    scene, grid = furnace.build_scene(SCENE_NAME, rows, roughness, world=WORLDS[world], labelled=True)
    scene["cpbr_owner"] = OWNER
    scene["cpbr_world"] = WORLDS[world]
    return scene, grid, keys


def render_and_read(scene, grid, keys, engines, eevee_samples, cycles_samples, directory,
                    progress=lambda step, total: None):
    """Render ``scene`` in each engine, read every sphere, write PNG, CSV and JSON into
    ``directory``; returns (rows, paths)."""
    result = measure.render_all(scene, grid, keys, engines, eevee_samples, cycles_samples, progress)
    pixels, means, seconds = result.pixels, result.means, result.seconds
    world = scene["cpbr_world"]

    def expected(name, band):
        if name in WHITE_PRESETS:
            return [[world] * 3] * len(grid.roughness)
        if "CYCLES" in means and (name, "MULTI_GGX") in keys:
            return means["CYCLES"][band][keys.index((name, "MULTI_GGX"))]
        return None

    rows = report.readout_rows(result, expected)
    paths = {"csv": os.path.join(directory, "furnace.csv"),
             "json": os.path.join(directory, "furnace.json"),
             "png": os.path.join(directory, "furnace.png")}
    report.write_csv(paths["csv"], rows)
    meta = {"world": world, "roughness": grid.roughness, "seconds": seconds,
            "samples": {"EEVEE": eevee_samples, "CYCLES": cycles_samples},
            "bands": readout.BANDS, "tolerance": report.TOLERANCE,
            "blender": bpy.app.version_string}
    report.write_json(paths["json"], rows, meta)
    picture.write_png(paths["png"], picture.side_by_side([picture.to_srgb8(pixels[e]) for e in engines], 16))
    worst = report.worst_errors(rows, engines[0])
    scene["cpbr_readout"] = json.dumps({"engine": engines[0], "tolerance": report.TOLERANCE,
                                        "worst": [[m, mode, e] for (m, mode), e in worst.items()]})
    return rows, paths
