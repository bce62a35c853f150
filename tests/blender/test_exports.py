"""A converted material is still the artist's to every other tool: Blender's glTF, USD (preview
surface and MaterialX) and OBJ exporters and ``PrincipledBSDFWrapper`` (through which the FBX
exporter and many add-ons read materials) write and read exactly what they did before
converting, and again after restoring; a glTF asset imported, converted and exported again
writes what it wrote unconverted; an exported converted material imported back renders in
Cycles as the original did."""

import importlib
import json
import os
import re

import bpy
import numpy as np
import pytest
from bpy_extras.node_shader_utils import PrincipledBSDFWrapper

import artist_materials
from conftest import ADDON

WRAPPED = ("base_color", "metallic", "roughness", "specular", "specular_tint", "ior", "alpha", "transmission",
           "emission_color", "emission_strength", "normalmap_strength")
TEXTURES = ("base_color_texture", "metallic_texture", "roughness_texture", "normalmap_texture",
            "emission_color_texture", "alpha_texture")


@pytest.fixture
def convert(addon, empty_file):
    return importlib.import_module(ADDON + ".nodes.convert")


def usd_blocks(text, kind):
    """{name: text} of every ``def <kind> "name"`` block of a .usda file, in whatever order the
    exporter wrote them (it follows the depsgraph's, which differs between exports). Blender
    5.0's MaterialX writer numbers its nodes' names after the groups linked in the tree, a twin's
    too ("bnode_2_Principled_BSDF" for "bnode__Principled_BSDF", the network otherwise the same;
    5.3's does not, measured): on 5.0 the numbers are left out."""
    if (5, 0, 0) <= bpy.app.version < (5, 3, 0):
        text = re.sub(r"bnode_\d+_", "bnode__", text)
    found = {}
    for match in re.finditer(rf'def {kind} "([^"]+)"', text):
        start = text.index("{", match.end())
        depth, end = 0, start
        for end in range(start, len(text)):
            depth += {"{": 1, "}": -1}.get(text[end], 0)
            if depth == 0:
                break
        found[match[1]] = text[match.start():end + 1]
    return found


def mtl_blocks(text):
    return sorted(block.strip() for block in text.split("newmtl ")[1:])


def wrapped(material):
    wrapper = PrincipledBSDFWrapper(material, is_readonly=True)
    values = []
    for name in WRAPPED:
        value = getattr(wrapper, name)
        values.append(tuple(value) if hasattr(value, "__len__") else value)
    for name in TEXTURES:
        texture = getattr(wrapper, name)
        values.append(texture.image.name if texture is not None and texture.image is not None else None)
    return values


def exports(folder, materials):
    """What each exporter writes of the current file into ``folder``, as comparable values."""
    os.makedirs(folder, exist_ok=True)
    bpy.ops.export_scene.gltf(filepath=os.path.join(folder, "scene.gltf"), export_format="GLTF_SEPARATE")
    with open(os.path.join(folder, "scene.gltf")) as f:
        gltf = json.load(f)
    gltf.pop("asset")
    found = {"glTF": gltf}
    for kind, materialx in (("USD preview surface", False), ("USD MaterialX", True)):
        path = os.path.join(folder, f"scene{int(materialx)}.usda")
        bpy.ops.wm.usd_export(filepath=path, generate_preview_surface=True, generate_materialx_network=materialx)
        with open(path) as f:
            found[kind] = usd_blocks(f.read(), "Material")
    bpy.ops.wm.obj_export(filepath=os.path.join(folder, "scene.obj"), export_materials=True)
    with open(os.path.join(folder, "scene.mtl")) as f:
        found["OBJ"] = mtl_blocks(f.read())
    found["PrincipledBSDFWrapper"] = {m.name: wrapped(m) for m in materials}
    return found


def assert_same(found, expected, when):
    for kind in expected:
        assert found[kind] == expected[kind], f"{kind} {when}"


def test_every_exporter_writes_the_artist_s_materials_after_convert_and_after_restore(convert, tmp_path):
    materials = artist_materials.build_all()
    before = exports(str(tmp_path / "before"), materials)
    assert len(before["glTF"]["materials"]) == len(materials)
    gold = next(m for m in before["glTF"]["materials"] if m["name"] == "Coated gold")
    assert gold["extensions"]["KHR_materials_clearcoat"]["clearcoatFactor"] == 0.5
    assert any("UsdPreviewSurface" in block for block in before["USD preview surface"].values())
    if bpy.app.version >= (5, 3, 0):  # 4.2.23's USD exporter writes no MaterialX network (measured)
        assert any("mtlx" in block.lower() for block in before["USD MaterialX"].values())
    report = convert.convert(materials)
    assert len(report.converted) == len(materials) and not report.skipped, report.summary("Converted")
    assert_same(exports(str(tmp_path / "converted"), materials), before, "after convert")
    assert len(convert.restore(materials).restored) == len(materials)
    assert_same(exports(str(tmp_path / "restored"), materials), before, "after restore")


def test_an_imported_gltf_asset_converted_exports_as_it_was_imported(convert, tmp_path):
    artist_materials.build_all()
    asset = str(tmp_path / "asset.glb")
    bpy.ops.export_scene.gltf(filepath=asset)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=asset)
    imported = [m for m in bpy.data.materials if m.users]
    assert len(imported) == len(artist_materials.BUILDERS)
    before = exports(str(tmp_path / "imported"), imported)
    report = convert.convert(imported)
    assert len(report.converted) == len(imported) and not report.skipped, report.summary("Converted")
    assert_same(exports(str(tmp_path / "converted"), imported), before, "after convert")


def test_a_converted_material_exported_and_imported_back_renders_in_cycles_as_the_original(convert, tmp_path):
    furnace = importlib.import_module(ADDON + ".scenes.furnace")

    def imported_render(name):
        bpy.ops.wm.read_homefile(use_empty=True)
        bpy.ops.import_scene.gltf(filepath=str(tmp_path / f"{name}.glb"))
        materials = sorted((m for m in bpy.data.materials if m.users), key=lambda m: m.name)
        scene, _ = furnace.build_scene("Imported", [(m.name, lambda _r, m=m: m) for m in materials], [0.5], cell_px=24)
        return furnace.render(scene, "CYCLES", 4)

    for name in ("original", "converted"):
        bpy.ops.wm.read_homefile(use_empty=True)
        materials = artist_materials.build_all()
        if name == "converted":
            assert len(convert.convert(materials).converted) == len(materials)
        bpy.ops.export_scene.gltf(filepath=str(tmp_path / f"{name}.glb"))
    assert (tmp_path / "original.glb").read_bytes() == (tmp_path / "converted.glb").read_bytes()
    original, converted = imported_render("original"), imported_render("converted")
    assert original[..., :3].mean() > 0.05
    # Cycles renders these imported spheres twice in one process up to 6e-4 apart (4.2.23, measured)
    assert np.abs(original - converted).max() < 1e-3
