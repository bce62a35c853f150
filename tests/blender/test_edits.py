"""What users do between convert and restore: rename and relabel nodes, move them into and out
of frames, delete what convert added (or what they made), duplicate nodes by hand (Shift+D),
copy the material (Material.copy, a single-user copy), append it into another file, undo and
redo. Restore then gives back the original graph as the user left each node; where an edit
made that impossible, a valid Principled material and a note saying what was not put back."""

import importlib
import time

import bpy
import pytest

from conftest import ADDON
from test_convert import layered_material, snapshot
from test_graphs import UserEdits, renamed, restored_state, user_trees
from test_groups import group_material, studio_layer


@pytest.fixture
def convert(addon, empty_file):
    return importlib.import_module(ADDON + ".nodes.convert")


def animated_layers(name="Layers"):
    """layered_material with Gold's roughness keyframed, beside a Principled under the nested
    Studio layer group (a group in a group, taking a shader from outside)."""
    material = layered_material(name)
    tree = material.node_tree
    tree.nodes["Gold"].inputs["Roughness"].keyframe_insert("default_value", frame=1)
    layered = group_material(f"{name} group", 0.4, studio_layer(), {"Base Color": (0.2, 0.4, 0.6, 1.0)})
    group = tree.nodes.new("ShaderNodeGroup")
    group.node_tree = layered.node_tree.nodes["Group"].node_tree
    group.inputs["Roughness"].default_value = 0.4
    under = tree.nodes.new("ShaderNodeBsdfPrincipled")
    under.name = "Under"
    tree.links.new(under.outputs[0], group.inputs["Under"])
    add = tree.nodes.new("ShaderNodeAddShader")
    output = tree.nodes["Material Output"]
    tree.links.new(output.inputs["Surface"].links[0].from_socket, add.inputs[0])
    tree.links.new(group.outputs[0], add.inputs[1])
    tree.links.new(add.outputs[0], output.inputs["Surface"])
    bpy.data.materials.remove(layered)
    return material


def added_nodes(tree, before):
    """The nodes convert added to ``tree`` (``before``: its snapshot before convert)."""
    return [node for node in tree.nodes if node.name not in before[0]]


def principled_state(tree):
    return sorted((n.name, tuple(round(v, 5) for v in n.inputs["Base Color"].default_value))
                  for n in tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")


def duplicate_by_hand(tree, node):
    """Shift+D on ``node`` in a Node Editor showing ``tree``: Blender's own duplicate, which
    copies the node's custom properties too."""
    window = bpy.context.window_manager.windows[0]
    area = window.screen.areas[0]
    area.type, area.ui_type = "NODE_EDITOR", "ShaderNodeTree"
    area.spaces.active.node_tree = tree
    for other in tree.nodes:
        other.select = False
    node.select = True
    region = next(r for r in area.regions if r.type == "WINDOW")
    with bpy.context.temp_override(window=window, area=area, region=region, space_data=area.spaces.active):
        assert bpy.ops.node.duplicate() == {"FINISHED"}
    return next(n for n in tree.nodes if n.select and n != node)


def test_renaming_every_node_then_restoring_gives_back_the_original_tree(convert):
    material = animated_layers()
    user = UserEdits(user_trees(material))
    count = [len(tree.nodes) for tree in user.trees]
    assert convert.convert([material]).converted == ["Layers"]
    user.converted()
    for i, tree in enumerate(user.trees):
        for j, node in enumerate(list(tree.nodes)):
            node.name = f"Renamed {i}.{j}"
    expected = user.expected()
    report = convert.restore([material])
    assert report.restored == ["Layers"] and not report.notes, report.summary("Restored")
    assert [len(tree.nodes) for tree in user.trees] == count  # a Cycles copy left behind would add one
    assert [restored_state(tree) for tree in user.trees] == expected
    assert all("cpbr_mark" not in node for tree in user.trees for node in tree.nodes)


def test_labels_and_frames_set_after_convert_stay_after_restore(convert):
    material = animated_layers()
    tree = material.node_tree
    user = UserEdits(user_trees(material))
    convert.convert([material])
    user.converted()
    frame = tree.nodes.new("NodeFrame")
    frame.location = (300.0, -200.0)
    user.made[0].append(frame)
    for node in [n for n in tree.nodes if n.bl_idname != "NodeFrame"]:
        node.label = f"Tidied {node.name}"
        node.parent = frame
    tree.nodes["Mix Shader"].parent = None  # out of its frame and of the new one
    expected = user.expected()
    convert.restore([material])
    assert [restored_state(t) for t in user.trees] == expected
    assert tree.nodes["Gold"].parent == frame and tree.nodes["Gold"].label == "Tidied Gold"


@pytest.mark.parametrize("deleted", ["the Cycles output", "a copy on Cycles' path", "everything convert added"])
def test_deleting_what_convert_added_still_restores_the_original_tree(convert, deleted):
    material = animated_layers()
    tree = material.node_tree
    before = restored_state(tree)
    convert.convert([material])
    added = added_nodes(tree, before[0])
    cycles = next(n for n in added if n.bl_idname == "ShaderNodeOutputMaterial")
    copies = [n for n in added if n != cycles]
    assert copies, "Cycles reads copies of the Mix and Add Shaders"
    doomed = {"the Cycles output": [cycles], "a copy on Cycles' path": copies[:1]}.get(deleted, added)
    for node in doomed:
        tree.nodes.remove(node)
    report = convert.restore([material])
    assert report.restored == ["Layers"] and not report.notes
    assert restored_state(tree) == before


def test_deleting_the_user_s_output_or_a_source_restores_every_principled_and_says_what_was_lost(convert):
    material = layered_material("Lost")
    tree = material.node_tree
    weight = tree.nodes.new("ShaderNodeValue")  # feeds an input the group lacks (not drawn)
    tree.links.new(weight.outputs[0], next(s for s in tree.nodes["Red"].inputs if s.name == "Weight"))
    before = principled_state(tree)
    convert.convert([material])
    tree.nodes.remove(next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial" and n.target == "EEVEE"))
    tree.nodes.remove(weight)
    report = convert.restore([material])
    assert report.restored == ["Lost"]
    assert principled_state(tree) == before
    assert not any(n.bl_idname == "ShaderNodeGroup" for n in tree.nodes)
    assert not any(n.bl_idname == "ShaderNodeOutputMaterial" for n in tree.nodes)  # Cycles' went too
    summary = report.summary("Restored")
    assert "in 'Lost': the Material Output 'Material Output' was removed: its target (ALL) was not put back" in summary
    assert "in 'Lost': the link into 'Red's Weight from a removed node" in summary


def test_a_node_convert_added_and_duplicated_by_hand_stays_and_its_original_goes(convert):
    material = layered_material("Duplicated")
    tree = material.node_tree
    before = restored_state(tree)
    convert.convert([material])
    copy = next(n for n in added_nodes(tree, before[0]) if n.bl_idname == "ShaderNodeMixShader")
    duplicate = duplicate_by_hand(tree, copy)
    assert duplicate["cpbr_mark"] == copy["cpbr_mark"]  # Blender copied the mark
    duplicate.name = "Mine"
    convert.restore([material])
    nodes, links = snapshot(tree)
    assert "Mine" in nodes and "cpbr_mark" not in tree.nodes["Mine"]  # the user's, kept
    del nodes["Mine"]
    assert (nodes, [link for link in links if "Mine" not in (link[0], link[2])]) == before[0]


def test_a_converted_node_duplicated_by_hand_restores_to_a_second_principled(convert):
    material = layered_material("Twice")
    tree = material.node_tree
    convert.convert([material])
    duplicate = duplicate_by_hand(tree, tree.nodes["Red"])
    duplicate.name = "Red again"
    duplicate.inputs["Roughness"].default_value = 0.9
    report = convert.restore([material])
    assert report.restored == ["Twice"] and not report.notes
    again = tree.nodes["Red again"]
    assert again.bl_idname == "ShaderNodeBsdfPrincipled" and again.inputs["Roughness"].default_value == pytest.approx(0.9)
    assert tuple(again.inputs["Base Color"].default_value) == pytest.approx((0.8, 0.05, 0.05, 1.0))
    assert tree.nodes["Red"].bl_idname == "ShaderNodeBsdfPrincipled"


@pytest.mark.parametrize("how", ["Material.copy", "single-user copy"])
def test_a_copy_of_a_converted_material_restores_on_its_own(convert, how):
    material = animated_layers()
    before = restored_state(material.node_tree)
    convert.convert([material])
    converted = restored_state(material.node_tree)
    if how == "Material.copy":
        copy = material.copy()
    else:  # two objects share the material; Object > Relations > Make Single User on one
        bpy.ops.mesh.primitive_cube_add()
        first = bpy.context.active_object
        first.data.materials.append(material)
        second = first.copy()
        second.data = first.data.copy()
        bpy.context.collection.objects.link(second)
        first.select_set(False)
        second.select_set(True)
        bpy.ops.object.make_single_user(type="SELECTED_OBJECTS", object=False, obdata=False, material=True)
        copy = second.material_slots[0].material
    assert copy != material
    report = convert.restore([copy])
    assert report.restored == [copy.name]
    assert f"'{copy.name}' shared its animation with other data: it now has its own copy" in report.notes
    assert restored_state(copy.node_tree) == before
    assert restored_state(material.node_tree) == converted  # the original, animation included, untouched
    convert.restore([material])
    assert restored_state(material.node_tree) == before


def test_a_converted_material_appended_into_another_file_restores_there(convert, tmp_path):
    material = animated_layers("Appended")
    before = restored_state(material.node_tree)
    convert.convert([material])
    path = str(tmp_path / "library.blend")
    bpy.data.libraries.write(path, {material}, fake_user=True)
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(path, link=False) as (source, target):
        target.materials = ["Appended"]
    appended = bpy.data.materials["Appended"]
    assert convert.restore([appended]).restored == ["Appended"]
    assert restored_state(appended.node_tree) == before
    with bpy.data.libraries.load(path, link=True) as (source, target):
        target.materials = ["Appended"]
    linked = next(m for m in bpy.data.materials if m.library is not None)
    linked_state = restored_state(linked.node_tree)
    report = convert.restore([linked])
    assert report.skipped == [("Appended", "linked from a library")]
    assert restored_state(linked.node_tree) == linked_state


def test_undo_and_redo_between_convert_and_restore(convert):
    material = animated_layers("Undone")
    bpy.ops.mesh.primitive_cube_add()
    bpy.context.active_object.data.materials.append(material)
    bpy.ops.ed.undo_push(message="built")
    before = restored_state(material.node_tree)
    tree = lambda: bpy.data.materials["Undone"].node_tree  # noqa: E731  (undo reloads the data)
    assert bpy.ops.compensated_pbr.convert_materials(scope="ALL") == {"FINISHED"}
    bpy.ops.ed.undo_push(message="convert")  # as the window manager does after an undoable operator
    converted = restored_state(tree())
    tree().nodes["Mix Shader"].name = "Tidied mix"
    bpy.ops.ed.undo_push(message="rename")
    bpy.ops.ed.undo()
    assert restored_state(tree()) == converted
    bpy.ops.ed.redo()
    assert "Tidied mix" in tree().nodes
    assert bpy.ops.compensated_pbr.restore_materials(scope="ALL") == {"FINISHED"}
    bpy.ops.ed.undo_push(message="restore")
    restored = restored_state(tree())
    assert restored == renamed(before, {"Mix Shader": "Tidied mix"})
    bpy.ops.ed.undo()
    assert "Tidied mix" in tree().nodes and restored_state(tree()) != restored
    bpy.ops.ed.redo()
    assert restored_state(tree()) == restored


def diamond(name, depth):
    """One Principled feeding both inputs of a Mix Shader, that Mix both inputs of the next,
    ``depth`` deep: 2^depth paths through depth + 2 nodes."""
    material = bpy.data.materials.new(name)
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    shader = tree.nodes["Principled BSDF"].outputs[0]
    for _ in range(depth):
        mix = tree.nodes.new("ShaderNodeMixShader")
        tree.links.new(shader, mix.inputs[1])
        tree.links.new(shader, mix.inputs[2])
        shader = mix.outputs[0]
    tree.links.new(shader, tree.nodes["Material Output"].inputs["Surface"])
    return material


def test_a_diamond_of_depth_20_converts_and_restores_in_under_a_second(convert):
    convert.convert([diamond("Warm-up", 1)])  # builds the group once
    material = diamond("Diamond", 20)
    before = restored_state(material.node_tree)
    start = time.perf_counter()
    assert convert.convert([material]).converted == ["Diamond"]
    converted = time.perf_counter() - start
    assert len(material.node_tree.nodes) == 2 * 20 + 3  # each Mix copied once for Cycles, one output added
    start = time.perf_counter()
    convert.restore([material])
    restored = time.perf_counter() - start
    assert converted < 1.0 and restored < 1.0, (converted, restored)  # walking every path: minutes
    assert restored_state(material.node_tree) == before
