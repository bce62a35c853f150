"""The artist goes on editing a converted material's Principled BSDF, not a copy of it: every
edit reaches EEVEE's twin through the add-on's handlers (after each edit, before each save, on
opening a file): a value, a link, a weight that calls for another lobe, the Distribution and
Subsurface Method, a keyframe, a new Principled in the chain, Node Wrangler's Principled Texture
Setup. A file saved so renders the same without the add-on."""

import importlib
import os

import bpy
import numpy as np
import pytest

from conftest import ADDON
from test_convert import layered_material, outputs, textured_material
from test_graphs import expression, rendered_surface, twin_stands_for


@pytest.fixture
def convert(addon, empty_file):
    return importlib.import_module(ADDON + ".nodes.convert")


def on_object(material):
    """``material`` on a cube in the scene: the depsgraph evaluates it, and the handlers see it."""
    bpy.ops.mesh.primitive_cube_add()
    bpy.context.active_object.data.materials.append(material)
    return material


def edited():
    """What the window manager does after an edit: evaluate the depsgraph, whose update handler
    the add-on keeps EEVEE's path in step from."""
    bpy.context.view_layer.update()


def twin(material, name="Principled BSDF"):
    return material.node_tree.nodes[name + " (EEVEE)"]


def test_values_links_and_weights_set_on_the_principled_reach_its_twin(convert):
    material = on_object(textured_material())
    convert.convert([material])
    tree = material.node_tree
    principled = tree.nodes["Principled BSDF"]
    principled.inputs["Metallic"].default_value = 0.25
    principled.inputs["Emission Color"].default_value = (0.1, 0.2, 0.3, 1.0)
    edited()
    assert twin(material).inputs["Metallic"].default_value == pytest.approx(0.25)
    assert tuple(twin(material).inputs["Emission Color"].default_value) == pytest.approx((0.1, 0.2, 0.3, 1.0))
    wave = tree.nodes.new("ShaderNodeTexWave")
    tree.links.new(wave.outputs["Fac"], principled.inputs["Coat Roughness"])
    tree.links.remove(principled.inputs["Base Color"].links[0])
    before = twin(material)
    edited()
    assert twin(material) == before  # the same twin, its links mirrored (EEVEE's path is not made again)
    assert twin(material).inputs["Coat Roughness"].links[0].from_node == wave
    assert not twin(material).inputs["Base Color"].is_linked
    assert "sheen" not in twin(material).node_tree.name
    principled.inputs["Sheen Weight"].default_value = 0.5
    principled.inputs["Sheen Tint"].default_value = (0.8, 0.3, 0.3, 1.0)
    edited()
    assert twin(material).node_tree.name == "Compensated PBR (sheen, metal, dielectric, coat)"
    principled.inputs["Sheen Weight"].default_value = 0.0
    edited()
    assert twin(material).node_tree.name == "Compensated PBR (metal, dielectric, coat)"


def test_distribution_and_subsurface_method_follow_and_the_artist_s_compensation_stays(convert):
    material = on_object(textured_material())
    convert.convert([material])
    principled = material.node_tree.nodes["Principled BSDF"]
    principled.distribution = "GGX"
    edited()
    assert twin(material).inputs["Compensation"].default_value == 0.0
    principled.distribution = "MULTI_GGX"
    edited()
    assert twin(material).inputs["Compensation"].default_value == 1.0
    twin(material).inputs["Compensation"].default_value = 0.5  # the artist's own amount
    principled.inputs["Roughness"].default_value = 0.9
    principled.name = "Renamed"  # the path is made again, the twin too
    edited()
    assert twin(material, "Renamed").inputs["Compensation"].default_value == 0.5
    principled.inputs["Subsurface Weight"].default_value = 1.0
    principled.inputs["Metallic"].default_value = 0.0
    for method, lobe in (("RANDOM_WALK_SKIN", "skin subsurface"), ("BURLEY", "Burley subsurface")):
        principled.subsurface_method = method
        edited()
        assert lobe in twin(material, "Renamed").node_tree.name, method


def test_a_mix_factor_set_after_converting_reaches_eevee_s_copy_of_the_mix(convert):
    material = on_object(layered_material("Layers"))
    convert.convert([material])
    tree = material.node_tree
    outer = tree.nodes["Material Output"].inputs["Surface"].links[0].from_node
    copy = outputs(tree)["EEVEE"].inputs["Surface"].links[0].from_node
    assert outer.bl_idname == copy.bl_idname == "ShaderNodeMixShader" and outer != copy
    outer.inputs["Fac"].default_value = 0.85
    edited()
    assert copy.inputs["Fac"].default_value == pytest.approx(0.85)
    assert outputs(tree)["EEVEE"].inputs["Surface"].links[0].from_node == copy  # not made again


def test_keyframes_added_after_converting_play_on_the_twin(convert):
    material = on_object(textured_material())
    convert.convert([material])
    coat = material.node_tree.nodes["Principled BSDF"].inputs["Coat Weight"]
    for frame, value in ((1, 0.1), (10, 0.9)):
        coat.default_value = value
        coat.keyframe_insert("default_value", frame=frame)
    edited()
    for frame, value in ((1, 0.1), (10, 0.9), (5, None)):
        bpy.context.scene.frame_set(frame)
        expected = coat.default_value if value is None else value
        assert twin(material).inputs["Coat Weight"].default_value == pytest.approx(expected), frame


def test_a_principled_mixed_in_after_converting_gets_a_twin_on_eevee_s_path(convert):
    material = on_object(layered_material("Layers"))
    convert.convert([material])
    tree = material.node_tree
    extra = tree.nodes.new("ShaderNodeBsdfPrincipled")
    extra.name = "Varnish"
    add = tree.nodes.new("ShaderNodeAddShader")
    output = tree.nodes["Material Output"]
    tree.links.new(output.inputs["Surface"].links[0].from_socket, add.inputs[0])
    tree.links.new(extra.outputs[0], add.inputs[1])
    tree.links.new(add.outputs[0], output.inputs["Surface"])
    edited()
    assert "Varnish (EEVEE)" in tree.nodes
    assert expression(rendered_surface(tree, "EEVEE"), twin_stands_for) == \
        expression(rendered_surface(tree, "CYCLES"), lambda node, socket: None)


def test_node_wrangler_s_principled_texture_setup_reaches_the_twin(convert, tmp_path):
    material = on_object(textured_material())
    convert.convert([material])
    tree = material.node_tree
    for name in ("wood_basecolor", "wood_roughness", "wood_normal"):
        image = bpy.data.images.new(name, 4, 4)
        image.filepath_raw = str(tmp_path / f"{name}.png")
        image.file_format = "PNG"
        image.save()
    bpy.ops.preferences.addon_enable(module="node_wrangler")
    window = bpy.context.window_manager.windows[0]
    area = window.screen.areas[0]
    area.type, area.ui_type = "NODE_EDITOR", "ShaderNodeTree"
    area.spaces.active.node_tree = tree
    principled = tree.nodes["Principled BSDF"]
    for node in tree.nodes:
        node.select = node == principled
    tree.nodes.active = principled
    region = next(r for r in area.regions if r.type == "WINDOW")
    with bpy.context.temp_override(window=window, area=area, region=region, space_data=area.spaces.active):
        assert bpy.ops.node.nw_add_textures_for_principled(
            directory=str(tmp_path) + os.sep, relative_path=False,
            files=[{"name": f"wood_{kind}.png"} for kind in ("basecolor", "roughness", "normal")]) == {"FINISHED"}
    edited()
    for name in ("Base Color", "Roughness", "Normal"):
        assert principled.inputs[name].is_linked, name
        assert [l.from_socket for l in twin(material).inputs[name].links] == \
            [l.from_socket for l in principled.inputs[name].links], name


class Handlers:
    """The add-on's handlers of some kinds taken out for a while: edits the add-on does not see."""

    def __init__(self, *kinds):
        handlers = importlib.import_module(ADDON + ".nodes.handlers")
        self.taken = [(getattr(bpy.app.handlers, kind), handler) for kind in kinds
                      for handler in (handlers.sync_edited, handlers.sync_every_tree)
                      if handler in getattr(bpy.app.handlers, kind)]

    def __enter__(self):
        for handlers, handler in self.taken:
            handlers.remove(handler)

    def __exit__(self, *_):
        for handlers, handler in self.taken:
            handlers.append(handler)


def test_saving_and_opening_bring_eevee_s_path_in_step_with_edits_the_add_on_did_not_see(convert, tmp_path):
    material = on_object(textured_material())
    convert.convert([material])
    path = str(tmp_path / "saved.blend")
    with Handlers("depsgraph_update_post", "load_post"):
        material.node_tree.nodes["Principled BSDF"].inputs["Metallic"].default_value = 0.375
        edited()
        assert twin(material).inputs["Metallic"].default_value != pytest.approx(0.375)
        bpy.ops.wm.save_as_mainfile(filepath=path)  # save_pre brings it in step
        bpy.ops.wm.open_mainfile(filepath=path)
    assert twin(bpy.data.materials["Textured"]).inputs["Metallic"].default_value == pytest.approx(0.375)
    with Handlers("depsgraph_update_post", "save_pre", "load_post"):  # as in a Blender without the add-on
        bpy.data.materials["Textured"].node_tree.nodes["Principled BSDF"].inputs["Metallic"].default_value = 0.5
        bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)  # load_post brings it in step
    assert twin(bpy.data.materials["Textured"]).inputs["Metallic"].default_value == pytest.approx(0.5)


@pytest.mark.endpoints
def test_eevee_renders_an_edited_converted_material_as_one_converted_after_the_edits(convert):
    """Roughness, a coat, the Distribution and the Subsurface Method changed on a converted
    Principled: EEVEE renders it pixel for pixel as the same material converted afterwards
    (Cycles renders the Principled itself)."""
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    inputs = {"Base Color": (0.8, 0.5, 0.3, 1.0), "Subsurface Weight": 1.0, "Subsurface Radius": (0.5, 0.3, 0.2)}
    edited_first = furnace.principled_material("Edited", inputs, 0.3, "NODE")
    converted_after = furnace.principled_material("Converted after", inputs, 0.3, "MULTI_GGX")
    scene, grid = furnace.build_scene("Edits", [("Edited", lambda r: edited_first)], [0.8], cell_px=32)
    bpy.context.window.scene = scene
    edited()
    for material in (edited_first, converted_after):
        principled = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
        principled.inputs["Roughness"].default_value = 0.8
        principled.inputs["Coat Weight"].default_value = 1.0
        principled.distribution = "GGX"
        principled.subsurface_method = "RANDOM_WALK_SKIN"
    edited()
    convert.convert([converted_after])
    twin = next(n for n in edited_first.node_tree.nodes if "cpbr_twin_of" in n)
    assert "skin subsurface" in twin.node_tree.name and twin.inputs["Compensation"].default_value == 0.0
    first = furnace.render(scene, "EEVEE", 4)
    sphere = next(obj for obj in scene.objects if obj.type == "MESH")
    sphere.material_slots[0].material = converted_after
    second = furnace.render(scene, "EEVEE", 4)
    assert first[..., :3].mean() > 0.1 and np.array_equal(first, second)
