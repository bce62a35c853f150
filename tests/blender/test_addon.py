"""The extension as a user meets it: enable, disable, and files that outlive it."""

import importlib
import json
import os

import bpy
import numpy as np
import pytest

from conftest import ADDON, ROOT, run_blender_without_addon

OPERATORS = ("COMPENSATED_PBR_OT_convert_materials", "COMPENSATED_PBR_OT_restore_materials",
             "COMPENSATED_PBR_OT_add_node", "COMPENSATED_PBR_OT_repair_lut", "COMPENSATED_PBR_OT_load_lut",
             "COMPENSATED_PBR_OT_furnace_scene", "COMPENSATED_PBR_OT_lookdev_compare",
             "COMPENSATED_PBR_OT_match_cycles_lighting", "COMPENSATED_PBR_OT_restore_lighting")
PANELS = ("COMPENSATED_PBR_PT_material", "COMPENSATED_PBR_PT_render", "COMPENSATED_PBR_MT_render")
MENU_ENTRIES = {"NODE_MT_category_shader_shader": "draw_add_shader",
                "NODE_MT_node": "draw_node_menu",
                "MATERIAL_MT_context_menu": "draw_material_specials",
                "TOPBAR_MT_render": "draw_render_menu"}


def draw_functions(menu):
    return [f.__name__ for f in getattr(menu.draw, "_draw_funcs", [])]


def test_disable_and_enable_twice_leaves_nothing_behind(addon):
    ours = [name for name in dir(bpy.types) if name.startswith("COMPENSATED_PBR_")]
    assert sorted(ours) == sorted(OPERATORS + PANELS)  # every class the add-on registers
    for _ in range(2):
        bpy.ops.preferences.addon_disable(module=ADDON)
        assert ADDON not in bpy.context.preferences.addons
        assert not [name for name in dir(bpy.types) if name.startswith("COMPENSATED_PBR_")]
        for menu, draw in MENU_ENTRIES.items():
            assert draw not in draw_functions(getattr(bpy.types, menu)), menu
        bpy.ops.preferences.addon_enable(module=ADDON)
        assert all(hasattr(bpy.types, name) for name in OPERATORS + PANELS)
        for menu, draw in MENU_ENTRIES.items():
            assert draw_functions(getattr(bpy.types, menu)).count(draw) == 1, menu


@pytest.mark.endpoints
def test_converted_file_renders_the_same_without_the_addon(addon, tmp_path):
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    compat = importlib.import_module(ADDON + ".nodes.compat")
    bpy.ops.wm.read_homefile(use_empty=True)
    convert = importlib.import_module(ADDON + ".nodes.convert")
    from test_convert import layered_material
    from test_groups import group_material, studio_layer

    def layered(r):  # shader chains, with one path per engine
        material = layered_material(f"Layered {r}", r)
        assert convert.convert([material]).converted
        return material

    def grouped(r):  # the Principled inside shared, nested node groups
        return group_material(f"Library {r}", r, studio_layer(), {"Base Color": (0.5, 0.5, 0.5, 1.0)})
    rows = [(name, (lambda preset: lambda r: furnace.principled_material(
        f"{preset} {r}", furnace.PRESETS[preset], r, "NODE"))(name))
        for name in ("Gold", "Red dielectric")] + [("Layered", layered), ("Library group", grouped)]
    scene, _ = furnace.build_scene("Portable", rows, [0.3, 0.8], cell_px=32)
    library = [m for m in bpy.data.materials if m.name.startswith("Library")]
    report = convert.convert(library)  # together: the shared groups are converted in place
    assert len(report.converted) == 2 and not report.notes
    scene["cpbr_eevee_engine"] = compat.EEVEE_ENGINE
    furnace.configure(scene, "CYCLES", 8)
    furnace.configure(scene, "EEVEE", 1)
    blend = str(tmp_path / "converted.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend, copy=True)
    here = {"eevee": furnace.pixels.render_pixels(scene)}
    scene.render.engine = "CYCLES"
    here["cycles"] = furnace.pixels.render_pixels(scene)
    result = run_blender_without_addon(os.path.join(ROOT, "tools", "render_file.py"),
                                       blend, "Portable", str(tmp_path))
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    contents = json.loads((tmp_path / "contents.json").read_text())
    assert len(contents["converted"]) == 8 and contents["packed_lut"] == ["Compensated PBR LUT"]
    for name, pixels in here.items():
        there = np.load(tmp_path / f"{name}.npy")
        assert pixels[..., :3].mean() > 0.1  # spheres were rendered, not an empty frame
        print(f"{name}: max abs pixel difference without the add-on {np.abs(there - pixels).max():.2e}")
        assert np.array_equal(there, pixels), name  # bit for bit, as the user guide says


def test_the_zip_carries_the_extension_and_no_dev_files():
    import zipfile
    names = zipfile.ZipFile(os.environ["CPBR_EXTENSION_ZIP"]).namelist()
    assert {"blender_manifest.toml", "__init__.py", "LICENSE", "CHANGELOG.md", "luts/ggx_ess.exr", "nodes/group.py"} <= set(names)
    dev_only = ("tests/", "tools/", "docs/", "bench/", ".venv/", "dist/", ".ci/", "out/", ".git")
    # the rebake command writes the table into the extension's own folder: not for users
    assert not [n for n in names if n.startswith(dev_only) or n in ("dev", "README.md", "luts/__main__.py")]
