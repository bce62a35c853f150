"""Principled BSDFs inside node groups: converted inside the group, in place, for every
material that uses it; the group's own outputs untouched, so that a material not converted reads
it as before, and each converted user's EEVEE path the original graph with twins."""

import importlib

import bpy
import pytest

from conftest import ADDON
from test_convert import snapshot
from test_graphs import expression, group_snapshots, rendered_surface, twin_stands_for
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


def original_expression(material, engine="CYCLES"):
    return expression(rendered_surface(material.node_tree, engine), lambda node, socket: None)


def eevee_expression(material):
    """The graph EEVEE renders, each twin standing for its Principled."""
    return expression(rendered_surface(material.node_tree, "EEVEE"), twin_stands_for)


def state(materials):
    return {m.name: snapshot(m.node_tree) for m in materials}, group_snapshots()


def test_a_library_group_converts_inside_for_every_material_and_restores(convert):
    materials = [group_material("Ring", 0.3), group_material("Coin", 0.8),
                 group_material("Layered", 0.5, studio_layer(), {"Base Color": (0.5, 0.5, 0.5, 1.0)})]
    originals = [original_expression(m) for m in materials]
    before = state(materials)
    report = convert.convert(materials)
    assert report.converted == ["Ring", "Coin", "Layered"] and not report.skipped and not report.notes
    gold = bpy.data.node_groups["Studio gold"]  # converted in place: every user reads its EEVEE output
    assert {n["cpbr_twin_of"] for n in gold.nodes if "cpbr_twin_of" in n} == {"Gold", "Red"}
    assert [i.name for i in gold.interface.items_tree if i.in_out == "OUTPUT"] == ["Shader", "Shader (EEVEE)"]
    layer = bpy.data.node_groups["Studio layer"]
    assert [i.name for i in layer.interface.items_tree if i.in_out == "INPUT"] == \
        ["Under", "Roughness", "Under (EEVEE)"]
    for material, original in zip(materials, originals):
        assert original_expression(material) == original, material.name  # Cycles as before
        assert eevee_expression(material) == original, material.name
    layered = materials[2].node_tree.nodes["Group"]
    assert layered.inputs["Under (EEVEE)"].links[0].from_node.name == "Principled BSDF (EEVEE)"
    assert sorted(g.name for g in bpy.data.node_groups if "cpbr_version" not in g) == ["Studio gold", "Studio layer"]
    report = convert.restore(materials)
    assert report.restored == ["Ring", "Coin", "Layered"] and not report.notes
    assert state(materials) == before


def test_a_material_not_converted_reads_a_converted_group_as_before(convert):
    ring, coin = group_material("Ring", 0.3), group_material("Coin", 0.8)
    originals = {m.name: (original_expression(m), original_expression(m, "EEVEE")) for m in (ring, coin)}
    before = state([ring, coin])
    convert.convert([ring])
    assert ring.node_tree.nodes["Group"].node_tree.name == "Studio gold"  # in place, no copy
    assert snapshot(coin.node_tree) == before[0]["Coin"]
    assert (original_expression(coin), original_expression(coin, "EEVEE")) == originals["Coin"]
    assert eevee_expression(ring) == originals["Ring"][0]
    convert.restore([ring])  # its only converted user restored: the group is restored too
    assert state([ring, coin]) == before


def test_restoring_one_of_two_materials_sharing_a_converted_group_keeps_it_for_the_other(convert):
    ring, coin = group_material("Ring", 0.3), group_material("Coin", 0.8)
    originals = {m.name: original_expression(m) for m in (ring, coin)}
    before = state([ring, coin])
    convert.convert([ring, coin])
    report = convert.restore([ring])
    assert report.restored == ["Ring"] and not report.notes
    assert snapshot(ring.node_tree) == before[0]["Ring"]
    assert eevee_expression(coin) == originals["Coin"]  # Coin still converted
    convert.restore([coin])
    assert state([ring, coin]) == before


def test_a_group_with_a_principled_the_group_does_not_model_refuses_every_material_using_it(convert):
    fabric = bpy.data.node_groups.new("Fabric", "ShaderNodeTree")
    fabric.interface.new_socket("Shader", in_out="OUTPUT", socket_type="NodeSocketShader")
    thin = fabric.nodes.new("ShaderNodeBsdfPrincipled")
    if "Thin Wall" not in thin.inputs:
        pytest.skip("Thin Wall is an input of 5.3's Principled, not of 5.0's or older")
    thin.inputs["Thin Wall"].default_value = True
    fabric.links.new(thin.outputs[0], fabric.nodes.new("NodeGroupOutput").inputs[0])
    fabric.interface.new_socket("Roughness", in_out="INPUT", socket_type="NodeSocketFloat")
    material = group_material("Cushion", 0.5, fabric)
    material.node_tree.nodes.new("ShaderNodeBsdfPrincipled")  # its own Principled: not half-converted
    before = state([material])
    report = convert.convert([material])
    assert report.skipped == [("Cushion", "in group 'Fabric': 'Principled BSDF' uses Thin Wall")]
    assert state([material]) == before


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


def test_animation_inside_a_group_plays_on_its_twins(convert):
    gold = studio_gold()
    coat = gold.nodes["Gold"].inputs["Coat Weight"]
    for frame, value in ((1, 0.1), (10, 0.9)):
        coat.default_value = value
        coat.keyframe_insert("default_value", frame=frame)
    driver = gold.nodes["Red"].inputs["IOR"].driver_add("default_value").driver
    driver.expression = "1.25 + frame * 0.01"
    materials = [group_material("Ring", 0.3), group_material("Coin", 0.8)]
    for material in materials:
        bpy.ops.mesh.primitive_cube_add()  # in the scene, so that the animation is evaluated
        bpy.context.active_object.data.materials.append(material)
    paths = input_paths(gold)
    convert.convert(materials[:1])
    copies = sorted(set(input_paths(gold)) - set(paths))
    assert copies == ['nodes["Gold (EEVEE)"].inputs[%d].default_value' % index(gold.nodes["Gold (EEVEE)"], "Coat Weight"),
                      'nodes["Red (EEVEE)"].inputs[%d].default_value' % index(gold.nodes["Red (EEVEE)"], "IOR")]
    values = []
    for frame in (1, 10):
        bpy.context.scene.frame_set(frame)
        values.append((gold.nodes["Gold (EEVEE)"].inputs["Coat Weight"].default_value,
                       gold.nodes["Red (EEVEE)"].inputs["IOR"].default_value))
    assert values == [pytest.approx((0.1, 1.26)), pytest.approx((0.9, 1.35))]
    convert.restore(materials)
    assert input_paths(gold) == paths


def index(node, name):
    return next(i for i, socket in enumerate(node.inputs) if socket.name == name)


def test_converting_a_converted_material_again_after_edits_gives_one_eevee_path(convert):
    material = group_material("Ring", 0.3)
    convert.convert([material])
    tree = material.node_tree
    extra = tree.nodes.new("ShaderNodeBsdfPrincipled")  # added after conversion, in the artist's chain
    add = tree.nodes.new("ShaderNodeAddShader")
    output = tree.nodes["Material Output"]
    tree.links.new(output.inputs["Surface"].links[0].from_socket, add.inputs[0])
    tree.links.new(extra.outputs[0], add.inputs[1])
    tree.links.new(add.outputs[0], output.inputs["Surface"])
    convert.convert([material])
    targets = sorted(n.target for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    assert targets == ["ALL", "EEVEE"]
    assert eevee_expression(material) == original_expression(material)
    assert eevee_expression(material)[0] == "ShaderNodeAddShader"
