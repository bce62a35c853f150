"""Principled BSDFs inside node groups: converted inside the group for every material that
uses it, shared groups copied only where a user does not take the change, and each user's
Cycles path still the original graph."""

import importlib
import json

import bpy
import pytest

from conftest import ADDON
from test_convert import snapshot
from test_graphs import SHADED, cycles_surface, expression, group_snapshots
from test_robustness import input_paths

GOLD = (1.0, 0.766, 0.336, 1.0)


@pytest.fixture
def convert(addon, empty_file):
    return importlib.import_module(ADDON + ".nodes.convert")


def new_group(name, inputs):
    """A shader group with ``inputs`` ([(name, socket type)]) and one shader output, and its
    Group Input and Group Output nodes."""
    group = bpy.data.node_groups.new(name, "ShaderNodeTree")
    for socket, kind in inputs:
        group.interface.new_socket(socket, in_out="INPUT", socket_type=kind)
    group.interface.new_socket("Shader", in_out="OUTPUT", socket_type="NodeSocketShader")
    return group, group.nodes.new("NodeGroupInput"), group.nodes.new("NodeGroupOutput")


def studio_gold():
    """A library-style group: Roughness in, a gold metal over a texture-masked red dielectric
    out."""
    if "Studio gold" in bpy.data.node_groups:
        return bpy.data.node_groups["Studio gold"]
    group, inputs, output = new_group("Studio gold", [("Roughness", "NodeSocketFloat")])
    gold, red = (group.nodes.new("ShaderNodeBsdfPrincipled") for _ in range(2))
    gold.name, red.name = "Gold", "Red"
    gold.inputs["Base Color"].default_value = GOLD
    gold.inputs["Metallic"].default_value = 1.0
    red.inputs["Base Color"].default_value = (0.8, 0.05, 0.05, 1.0)
    for node in (gold, red):
        group.links.new(inputs.outputs["Roughness"], node.inputs["Roughness"])
    mix, noise = group.nodes.new("ShaderNodeMixShader"), group.nodes.new("ShaderNodeTexNoise")
    group.links.new(noise.outputs["Fac"], mix.inputs["Fac"])
    group.links.new(gold.outputs[0], mix.inputs[1])
    group.links.new(red.outputs[0], mix.inputs[2])
    group.links.new(mix.outputs[0], output.inputs["Shader"])
    return group


def studio_layer():
    """A group around a group: takes a shader ("Under"), mixes it half and half with the
    Studio gold group inside."""
    if "Studio layer" in bpy.data.node_groups:
        return bpy.data.node_groups["Studio layer"]
    group, inputs, output = new_group("Studio layer", [("Under", "NodeSocketShader"),
                                                       ("Roughness", "NodeSocketFloat")])
    gold = group.nodes.new("ShaderNodeGroup")
    gold.node_tree = studio_gold()
    group.links.new(inputs.outputs["Roughness"], gold.inputs["Roughness"])
    mix = group.nodes.new("ShaderNodeMixShader")
    mix.inputs["Fac"].default_value = 0.5
    group.links.new(inputs.outputs["Under"], mix.inputs[1])
    group.links.new(gold.outputs[0], mix.inputs[2])
    group.links.new(mix.outputs[0], output.inputs["Shader"])
    return group


def group_material(name, roughness, group=None, under=None):
    """A material reading ``group`` (Studio gold by default) at ``roughness``; ``under``
    (Principled input values) feeds Studio layer's shader input from a Principled here."""
    material = bpy.data.materials.new(name)
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    tree.nodes.remove(tree.nodes["Principled BSDF"])
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group or studio_gold()
    node.inputs["Roughness"].default_value = roughness
    if under is not None:
        principled = tree.nodes.new("ShaderNodeBsdfPrincipled")
        for key, value in under.items():
            principled.inputs[key].default_value = value
        principled.inputs["Roughness"].default_value = roughness
        tree.links.new(principled.outputs[0], node.inputs["Under"])
    tree.links.new(node.outputs["Shader"], tree.nodes["Material Output"].inputs["Surface"])
    return material


def velvet(group):
    """A material the converter refuses (a Principled whose node width is animated) that also
    uses ``group``."""
    material = group_material("Velvet", 0.5, group)
    tree = material.node_tree
    sheen = tree.nodes.new("ShaderNodeBsdfPrincipled")
    sheen.inputs["Sheen Weight"].default_value = 1.0
    sheen.keyframe_insert("width", frame=1)
    add = tree.nodes.new("ShaderNodeAddShader")
    tree.links.new(tree.nodes["Group"].outputs[0], add.inputs[0])
    tree.links.new(sheen.outputs[0], add.inputs[1])
    tree.links.new(add.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    return material


def original_expression(material):
    return expression(cycles_surface(material.node_tree), lambda node, socket: None)


def converted_expression(convert, material):
    """The Cycles output's graph, each Compensated PBR node standing for its Principled (and
    asserting Cycles reads its Cycles BSDF)."""
    def stands_for(node, socket):
        if node.bl_idname == "ShaderNodeGroup" and "cpbr_restore" in node:
            assert socket.name == "Cycles BSDF", f"Cycles reads the EEVEE network of {node.name}"
            return SHADED
        return None
    return expression(cycles_surface(material.node_tree), stands_for)


def state(materials):
    return {m.name: snapshot(m.node_tree) for m in materials}, group_snapshots()


def test_a_library_group_converts_inside_for_every_material_and_restores(convert):
    materials = [group_material("Ring", 0.3), group_material("Coin", 0.8),
                 group_material("Layered", 0.5, studio_layer(), {"Base Color": (0.5, 0.5, 0.5, 1.0)})]
    originals = [original_expression(m) for m in materials]
    before = state(materials)
    report = convert.convert(materials)
    assert report.converted == ["Ring", "Coin", "Layered"] and not report.skipped and not report.notes
    gold = bpy.data.node_groups["Studio gold"]  # converted in place: every user takes it
    assert {n.name for n in gold.nodes if "cpbr_restore" in n} == {"Gold", "Red"}
    assert [i.name for i in gold.interface.items_tree if i.in_out == "OUTPUT"] == ["Shader", "Shader (Cycles)"]
    layer = bpy.data.node_groups["Studio layer"]
    assert [i.name for i in layer.interface.items_tree if i.in_out == "INPUT"] == \
        ["Under", "Roughness", "Under (Cycles)"]
    for material, original in zip(materials, originals):
        assert converted_expression(convert, material) == original, material.name
    layered = materials[2].node_tree.nodes["Group"]
    assert layered.inputs["Under (Cycles)"].links[0].from_socket.name == "Cycles BSDF"
    assert sorted(g.name for g in bpy.data.node_groups if "cpbr_version" not in g) == ["Studio gold", "Studio layer"]
    report = convert.restore(materials)
    assert report.restored == ["Ring", "Coin", "Layered"]
    assert state(materials) == before


def test_a_group_shared_with_a_refused_material_is_copied_for_the_converted_ones(convert):
    gold = studio_gold()
    materials = [group_material("Ring", 0.3), group_material("Coin", 0.8), velvet(gold)]
    before = state(materials)
    report = convert.convert(materials)
    assert report.converted == ["Ring", "Coin"]
    assert report.skipped == [("Velvet", "'Principled BSDF' animates width, which Compensated PBR lacks")]
    assert report.notes == ["group 'Studio gold' is also used by what this run does not change: "
                            "converted a copy, 'Studio gold (Compensated PBR)'"]
    copy = bpy.data.node_groups["Studio gold (Compensated PBR)"]
    assert [m.node_tree.nodes["Group"].node_tree for m in materials] == [copy, copy, gold]
    assert snapshot(materials[2].node_tree) == before[0]["Velvet"]
    assert group_snapshots()["Studio gold"] == before[1]["Studio gold"]  # the refused one's group as it was
    convert.restore(materials)
    assert "Studio gold (Compensated PBR)" not in bpy.data.node_groups  # users read the original again
    assert state(materials) == before


def test_converting_or_restoring_some_users_of_a_group_leaves_the_others_as_they_were(convert):
    ring, coin = group_material("Ring", 0.3), group_material("Coin", 0.8)
    originals = {m.name: original_expression(m) for m in (ring, coin)}
    before = state([ring, coin])
    convert.convert([ring])  # Coin is not in this run: it keeps the original group
    assert ring.node_tree.nodes["Group"].node_tree.name == "Studio gold (Compensated PBR)"
    assert snapshot(coin.node_tree) == before[0]["Coin"]
    convert.convert([coin])  # now Coin is the group's only user: converted in place
    assert coin.node_tree.nodes["Group"].node_tree.name == "Studio gold"
    for material in (ring, coin):
        assert converted_expression(convert, material) == originals[material.name]
    convert.restore([coin])
    assert converted_expression(convert, ring) == originals["Ring"]
    convert.restore([ring])  # the copy computes what the original does again: it goes
    assert state([ring, coin]) == before


def test_restoring_one_of_two_materials_sharing_a_converted_group(convert):
    ring, coin = group_material("Ring", 0.3), group_material("Coin", 0.8)
    originals = {m.name: original_expression(m) for m in (ring, coin)}
    before = state([ring, coin])
    convert.convert([ring, coin])
    report = convert.restore([ring])
    assert report.notes == ["group 'Studio gold' is also used by what this run does not change: "
                            "restored a copy, 'Studio gold (Principled)'"]
    assert original_expression(ring) == originals["Ring"]
    assert converted_expression(convert, coin) == originals["Coin"]  # Coin still converted, Cycles exact
    convert.restore([coin])
    assert state([ring, coin]) == before


def test_a_group_with_a_refused_principled_refuses_every_material_using_it(convert):
    fabric = bpy.data.node_groups.new("Fabric", "ShaderNodeTree")
    fabric.interface.new_socket("Shader", in_out="OUTPUT", socket_type="NodeSocketShader")
    sheen = fabric.nodes.new("ShaderNodeBsdfPrincipled")
    sheen.keyframe_insert("width", frame=1)
    fabric.links.new(sheen.outputs[0], fabric.nodes.new("NodeGroupOutput").inputs[0])
    fabric.interface.new_socket("Roughness", in_out="INPUT", socket_type="NodeSocketFloat")
    material = group_material("Cushion", 0.5, fabric)
    gold = material.node_tree.nodes.new("ShaderNodeBsdfPrincipled")  # its own Principled: not half-converted
    before = state([material])
    report = convert.convert([material])
    assert report.skipped == [("Cushion", "in group 'Fabric': 'Principled BSDF' animates width, "
                                          "which Compensated PBR lacks")]
    assert gold.bl_idname == "ShaderNodeBsdfPrincipled" and state([material]) == before


def test_a_group_linked_from_a_library_is_reported_and_left_alone(convert, tmp_path):
    studio_gold()
    path = str(tmp_path / "library.blend")
    bpy.data.libraries.write(path, {bpy.data.node_groups["Studio gold"]})
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(path, link=True) as (source, target):
        target.node_groups = ["Studio gold"]
    material = group_material("Linked ring", 0.3, target.node_groups[0])
    before = snapshot(material.node_tree)
    report = convert.convert([material])
    assert report.skipped == [("Linked ring", "group 'Studio gold' is linked from a library")]
    assert snapshot(material.node_tree) == before and not report.converted


def test_animation_inside_a_group_follows_and_a_copied_group_gets_its_own(convert):
    gold = studio_gold()
    coat = gold.nodes["Gold"].inputs["Coat Weight"]
    for frame, value in ((1, 0.1), (10, 0.9)):
        coat.default_value = value
        coat.keyframe_insert("default_value", frame=frame)
    driver = gold.nodes["Red"].inputs["IOR"].driver_add("default_value").driver
    driver.expression = "1.25 + frame * 0.01"
    materials = [group_material("Ring", 0.3), velvet(gold)]
    for material in materials:
        bpy.ops.mesh.primitive_cube_add()  # in the scene, so that the animation is evaluated
        bpy.context.active_object.data.materials.append(material)
    paths = input_paths(gold)
    convert.convert(materials)
    copy = bpy.data.node_groups["Studio gold (Compensated PBR)"]
    assert copy.animation_data.action != gold.animation_data.action
    assert input_paths(gold) == paths  # the original's curves still on its Principled
    assert all("Gold" in p or "Red" in p for p in input_paths(copy))
    node = copy.nodes["Gold"]
    assert node.bl_idname == "ShaderNodeGroup"
    values = []
    for frame in (1, 10):
        bpy.context.scene.frame_set(frame)
        values.append((node.inputs["Coat Weight"].default_value, copy.nodes["Red"].inputs["IOR"].default_value))
    assert values == [pytest.approx((0.1, 1.26)), pytest.approx((0.9, 1.35))]
    convert.restore(materials)
    assert "Studio gold (Compensated PBR)" not in bpy.data.node_groups
    assert input_paths(gold) == paths


def test_converting_a_converted_material_again_splits_it_once(convert):
    material = group_material("Ring", 0.3)
    original = original_expression(material)
    convert.convert([material])
    tree = material.node_tree
    extra = tree.nodes.new("ShaderNodeBsdfPrincipled")  # added after conversion
    add = tree.nodes.new("ShaderNodeAddShader")
    eevee = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial" and n.target == "EEVEE")
    tree.links.new(eevee.inputs["Surface"].links[0].from_socket, add.inputs[0])
    tree.links.new(extra.outputs[0], add.inputs[1])
    tree.links.new(add.outputs[0], eevee.inputs["Surface"])
    convert.convert([material])
    outputs = [n.target for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"]
    assert sorted(outputs) == ["CYCLES", "EEVEE"]
    expression_now = converted_expression(convert, material)
    assert expression_now[0] == "ShaderNodeAddShader" and expression_now[2] == original
    assert json.loads(tree["cpbr_engine_paths"])["outputs"][0]["target"] == "ALL"
