"""Bad input and damaged state: clear messages, nothing lost; lifecycle."""

import importlib

import bpy
import numpy as np
import pytest

from conftest import ADDON
from test_convert import snapshot, textured_material


METAL = frozenset({"metal"})  # the smallest group reading the table: what these tests need


@pytest.fixture
def lut_image(addon, empty_file):
    module = importlib.import_module(ADDON + ".nodes.lut_image")
    importlib.import_module(ADDON + ".nodes.library").ensure_group(wanted=METAL)
    return module


def write_bad(tmp_path, kind):
    luts = importlib.import_module(ADDON + ".luts")
    exr = importlib.import_module(ADDON + ".luts.exr")
    table = luts.load()
    path = str(tmp_path / f"{kind}.exr")
    with open(luts.SHIPPED_PATH, "rb") as f:
        data = f.read()
    if kind in ("truncated", "version"):  # made from the shipped file's bytes, no writer needed
        if kind == "truncated":
            data, message = data[:5000], "truncated"
        else:
            attribute = b"cpbr_format\0string\0\x01\0\0\0"
            shipped = str(luts.FORMAT_VERSION).encode()
            assert data.count(attribute + shipped) == 1
            later = str(luts.FORMAT_VERSION + 1)  # a format of a later add-on (one character, as the attribute's size)
            data, message = data.replace(attribute + shipped, attribute + later.encode()), \
                f"format version {later} is not supported"
        with open(path, "wb") as f:
            f.write(data)
        return path, message
    rgba, meta = table.rgba[::-1].copy(), dict(table.metadata)
    if kind == "nan":
        rgba[0, 0, 0] = np.nan
        message = "values are NaN"
    else:  # a valid table of another size
        rgba, meta["cpbr_resolution"] = rgba[:luts.table.Layout(16, table.z_slices).height, :16], "16"
        message = "differs from the node group's"
    try:
        import OpenEXR  # noqa: F401 (the writer needs it; Blender's Python lacks it)
    except ImportError:
        pytest.skip("OpenEXR is not importable in this Blender's Python")
    exr.write(path, rgba, meta)
    return path, message


@pytest.mark.parametrize("kind", ["truncated", "nan", "version", "size"])
def test_bad_lut_files_are_refused_and_the_packed_table_kept(lut_image, tmp_path, kind):
    image = lut_image.find_image()
    before = lut_image.pixels(image).copy()
    path, message = write_bad(tmp_path, kind)
    with pytest.raises(RuntimeError, match="Table not loaded, the packed one is kept") as info:
        bpy.ops.compensated_pbr.load_lut(filepath=path)
    assert message in str(info.value) and path in str(info.value)
    assert np.array_equal(lut_image.pixels(lut_image.find_image()), before)
    assert lut_image.problem(lut_image.find_image()) is None


def test_a_valid_custom_table_is_packed_and_kept(lut_image, tmp_path):
    luts = importlib.import_module(ADDON + ".luts")
    path = str(tmp_path / "custom.exr")
    custom = luts.bake(samples=256)
    luts.save(custom, path)
    assert bpy.ops.compensated_pbr.load_lut(filepath=path) == {"FINISHED"}
    image = lut_image.find_image()
    assert np.array_equal(lut_image.pixels(image), custom.rgba) and lut_image.problem(image) is None
    importlib.import_module(ADDON + ".nodes.library").ensure_group(wanted=METAL)  # no silent re-upgrade
    assert np.array_equal(lut_image.pixels(lut_image.find_image()), custom.rgba)


def test_a_replaced_packed_table_is_detected(lut_image, tmp_path):
    luts = importlib.import_module(ADDON + ".luts")
    path = str(tmp_path / "other.exr")
    luts.save(luts.bake(samples=16), path)
    with open(path, "rb") as f:
        data = f.read()
    image = lut_image.find_image()
    image.pack(data=data, data_len=len(data))  # a valid table, but not the one it was made from
    assert lut_image.problem(image) == ("'Compensated PBR LUT' was replaced: its packed data is "
                                        "not the table it was made from")


def test_edited_pixels_are_detected(lut_image):
    image = lut_image.find_image()
    image.pixels[0] = 0.5
    assert "pixels differ" in lut_image.problem(image)


def test_save_and_reopen_keeps_the_packed_table(lut_image, tmp_path):
    path = str(tmp_path / "saved.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    image = lut_image.find_image()
    assert image.packed_file is not None and lut_image.problem(image) is None


@pytest.fixture
def convert(addon, empty_file):
    return importlib.import_module(ADDON + ".nodes.convert")


def test_several_principled_in_frames_with_reroutes_round_trip(convert):
    material = textured_material("Busy")
    tree = material.node_tree
    frame = tree.nodes.new("NodeFrame")
    first = tree.nodes["Principled BSDF"]
    first.parent = frame
    second = tree.nodes.new("ShaderNodeBsdfPrincipled")
    second.location = (0, -700)
    reroute = tree.nodes.new("NodeReroute")
    tree.links.new(tree.nodes["Noise Texture"].outputs["Color"], reroute.inputs[0])
    tree.links.new(reroute.outputs[0], second.inputs["Base Color"])
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(first.outputs[0], mix.inputs[1])
    tree.links.new(second.outputs[0], mix.inputs[2])
    tree.links.new(mix.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    before = snapshot(tree)
    report = convert.convert([material])
    assert report.converted == ["Busy"]
    assert tree.nodes["Principled BSDF (EEVEE)"].parent == frame  # beside its Principled, in its frame
    assert tree.nodes["Principled BSDF.001 (EEVEE)"].inputs["Base Color"].links[0].from_node == reroute
    eevee = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial" and n.target == "EEVEE")
    mix_copy = eevee.inputs["Surface"].links[0].from_node  # EEVEE reads a copy of the Mix...
    assert mix_copy.bl_idname == "ShaderNodeMixShader" and mix_copy != mix
    assert {link.from_node.name for s in mix_copy.inputs[1:] for link in s.links} == \
        {"Principled BSDF (EEVEE)", "Principled BSDF.001 (EEVEE)"}  # ...fed by the twins
    convert.restore([material])
    assert snapshot(tree) == before


def input_paths(tree):
    compat = importlib.import_module(ADDON + ".nodes.compat")
    data = tree.animation_data
    curves = [c for action, slot in compat.animation_actions(data) for c in compat.action_fcurves(action, slot)]
    return sorted(c.data_path for c in curves + list(data.drivers))


@pytest.mark.parametrize("where", ["action", "nla"])
def test_keyframes_and_drivers_play_on_the_twin_and_go_with_it(convert, where):
    material = textured_material("Animated")
    bpy.ops.mesh.primitive_cube_add()  # in the scene, so that its animation is evaluated
    bpy.context.active_object.data.materials.append(material)
    tree = material.node_tree
    principled = tree.nodes["Principled BSDF"]
    coat = principled.inputs["Coat Weight"]
    coat.default_value = 0.1
    coat.keyframe_insert("default_value", frame=1)
    coat.default_value = 0.9
    coat.keyframe_insert("default_value", frame=10)
    driver = principled.inputs["IOR"].driver_add("default_value").driver
    driver.expression = "1.25 + frame / 100"
    if where == "nla":  # the keyframes pushed down into an NLA strip
        data = tree.animation_data
        track = data.nla_tracks.new()
        track.strips.new("coat", 1, data.action)
        data.action = None
    bpy.context.scene.frame_set(2)
    bpy.context.scene.frame_set(1)  # animated values as frame 1 has them, for the snapshot
    before, paths = snapshot(tree), input_paths(tree)
    report = convert.convert([material])
    assert report.converted == ["Animated"]
    twin = tree.nodes["Principled BSDF (EEVEE)"]
    index = {name: i for i, name in enumerate(s.name for s in twin.inputs)}
    assert input_paths(tree) == sorted(paths + [f'nodes["Principled BSDF (EEVEE)"].inputs[{index[name]}].default_value'
                                                for name in ("Coat Weight", "IOR")])
    for frame, coat_value in ((10, 0.9), (1, 0.1)):
        bpy.context.scene.frame_set(frame)
        assert twin.inputs["Coat Weight"].default_value == pytest.approx(coat_value)
        assert twin.inputs["IOR"].default_value == pytest.approx(1.25 + frame / 100)
    convert.restore([material])
    assert input_paths(tree) == paths
    bpy.context.scene.frame_set(2)
    bpy.context.scene.frame_set(1)
    assert snapshot(tree) == before
    assert "Compensated PBR (EEVEE)" not in channel_groups(tree)  # the copies' channel group went with them


def channel_groups(tree):
    """The names of the channel groups of ``tree``'s actions (of its slot's channel bags, 4.4 on)."""
    found = []
    for action, slot in importlib.import_module(ADDON + ".nodes.compat").animation_actions(tree.animation_data):
        if getattr(action, "layers", None):
            bags = [strip.channelbag(slot) for layer in action.layers for strip in layer.strips]
            found += [group.name for bag in bags if bag is not None for group in bag.groups]
        else:
            found += [group.name for group in action.groups]
    return found


def test_a_principled_animated_beyond_its_inputs_converts(convert):
    # a node property (here its width) is not mirrored: the twin draws the material, whatever its width
    material = textured_material("Animated width")
    material.node_tree.nodes["Principled BSDF"].keyframe_insert("width", frame=1)
    report = convert.convert([material])
    assert report.converted == ["Animated width"]


def test_a_material_without_a_node_tree_is_reported(convert):
    material = bpy.data.materials.new("Bare")
    report = convert.convert([material])
    if material.node_tree is None:  # Blender before 5.0
        assert report.skipped == [("Bare", "no node tree")]
    else:  # from 5.0 every material has a tree, with a Principled BSDF
        assert report.converted == ["Bare"]


def test_enable_and_disable_fifty_times(addon):
    for _ in range(50):
        bpy.ops.preferences.addon_disable(module=ADDON)
        bpy.ops.preferences.addon_enable(module=ADDON)
    assert hasattr(bpy.types, "COMPENSATED_PBR_OT_convert_materials")
    draws = [f.__name__ for f in bpy.types.TOPBAR_MT_render.draw._draw_funcs]
    assert draws.count("draw_render_menu") == 1
    handlers = [h.__name__ for h in (*bpy.app.handlers.render_pre, *bpy.app.handlers.depsgraph_update_post)]
    assert handlers.count("check_lut_before_render") == 1 and handlers.count("sync_edited") == 1
    for kind in ("save_pre", "load_post"):
        assert [h.__name__ for h in getattr(bpy.app.handlers, kind)].count("sync_every_tree") == 1, kind


@pytest.mark.skipif(bpy.app.version < (5, 0, 0), reason=(
    "the bpy module of 4.2 crashes (4.5 hangs) on exit after script.reload, with no add-on "
    "installed at all (./dev run --no-addon, measured)"))
def test_reload_scripts_keeps_the_addon_working(addon):
    bpy.ops.script.reload()
    assert ADDON in bpy.context.preferences.addons
    assert bpy.ops.compensated_pbr.convert_materials.poll()


def test_a_render_with_a_damaged_lut_warns(lut_image, capfd):
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    rows = [("gold", lambda r: furnace.principled_material("w", furnace.PRESETS["Gold"], r, "NODE"))]
    scene, _ = furnace.build_scene("Warn", rows, [0.5], cell_px=16)
    furnace.render(scene, "EEVEE", 1)
    assert "Compensated PBR WARNING" not in capfd.readouterr().out
    junk = b"not a table" * 20
    lut_image.find_image().pack(data=junk, data_len=len(junk))
    furnace.render(scene, "EEVEE", 1)
    assert "Compensated PBR WARNING: not an EXR file" in capfd.readouterr().out
    assert len(bpy.app.handlers.render_pre) >= 1


def test_disabling_removes_the_render_check(addon):
    names = lambda: [h.__name__ for h in bpy.app.handlers.render_pre]  # noqa: E731
    assert names().count("check_lut_before_render") == 1
    bpy.ops.preferences.addon_disable(module=ADDON)
    assert "check_lut_before_render" not in names()
    bpy.ops.preferences.addon_enable(module=ADDON)
    assert names().count("check_lut_before_render") == 1
