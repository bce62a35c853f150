"""What artists do between convert and restore, on their own nodes and on what convert added:
rename and relabel nodes, move them into and out of frames, delete what convert added,
duplicate nodes by hand (Shift+D), copy the material (Material.copy, a single-user copy),
append it into another file, undo and redo. Restore then gives back each tree exactly as the
artist left their nodes, and nothing of what convert added."""

import importlib
import time

import bpy
import pytest

from conftest import ADDON
from test_convert import added, layered_material, outputs, snapshot
from test_graphs import renamed, restored_state, user_trees
from test_groups import group_material, studio_layer


@pytest.fixture
def convert(addon, empty_file):
    return importlib.import_module(ADDON + ".nodes.convert")


def artist_states(material):
    """restored_state of ``material``'s tree and of every user group, leaving out what convert
    added: what restore must give back."""
    return [restored_state(tree, added(tree)) for tree in user_trees(material)]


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


def test_renaming_every_node_then_restoring_gives_back_the_trees_as_renamed(convert):
    material = animated_layers()
    counts = [len(tree.nodes) for tree in user_trees(material)]
    assert convert.convert([material]).converted == ["Layers"]
    for i, tree in enumerate(user_trees(material)):
        for j, node in enumerate(list(tree.nodes)):
            node.name = f"Renamed {i}.{j}"
    convert.sync(user_trees(material))  # as the add-on does after the edit
    expected = artist_states(material)
    report = convert.restore([material])
    assert report.restored == ["Layers"] and not report.notes, report.summary("Restored")
    assert [len(tree.nodes) for tree in user_trees(material)] == counts  # nothing of convert's left
    assert [restored_state(tree) for tree in user_trees(material)] == expected
    assert all(not node.keys() for tree in user_trees(material) for node in tree.nodes)


def test_labels_and_frames_set_after_convert_stay_after_restore(convert):
    material = animated_layers()
    tree = material.node_tree
    convert.convert([material])
    frame = tree.nodes.new("NodeFrame")
    frame.location = (300.0, -200.0)
    for node in [n for n in tree.nodes if n.bl_idname != "NodeFrame"]:
        node.label = f"Tidied {node.name}"
        node.parent = frame
    tree.nodes["Mix Shader"].parent = None  # out of its frame and of the new one
    convert.sync([tree])
    expected = artist_states(material)
    convert.restore([material])
    assert [restored_state(t) for t in user_trees(material)] == expected
    assert tree.nodes["Gold"].parent == frame and tree.nodes["Gold"].label == "Tidied Gold"


@pytest.mark.parametrize("deleted", ["the EEVEE output", "a copy on EEVEE's path", "a twin", "everything convert added"])
def test_deleting_what_convert_added_still_restores_the_original_tree(convert, deleted):
    material = animated_layers()
    tree = material.node_tree
    before = restored_state(tree)
    convert.convert([material])
    ours = [tree.nodes[name] for name in sorted(added(tree))]
    eevee = outputs(tree)["EEVEE"]
    copies = [n for n in ours if n.bl_idname in ("ShaderNodeMixShader", "ShaderNodeAddShader")]
    twins = [n for n in ours if "cpbr_twin_of" in n]
    assert copies and twins, "EEVEE reads copies of the Mix and Add Shaders, fed by twins"
    doomed = {"the EEVEE output": [eevee], "a copy on EEVEE's path": copies[:1], "a twin": twins[:1]}.get(deleted, ours)
    for node in doomed:
        tree.nodes.remove(node)
    report = convert.restore([material])
    assert report.restored == ["Layers"] and not report.notes
    assert restored_state(tree) == before


def test_what_convert_added_and_the_artist_deleted_comes_back_with_the_next_edit(convert):
    material = animated_layers()
    tree = material.node_tree
    convert.convert([material])
    converted = snapshot(tree)
    tree.nodes.remove(outputs(tree)["EEVEE"])
    tree.nodes.remove(tree.nodes["Red (EEVEE)"])
    assert convert.sync([tree]) == 1
    assert snapshot(tree)[1] == converted[1]  # every link as before: the path is whole again


def test_restore_puts_back_the_artist_s_own_eevee_output_and_says_when_it_was_deleted(convert):
    material = layered_material("Own output")
    tree = material.node_tree
    output = tree.nodes["Material Output"]
    output.target = "EEVEE"  # EEVEE renders this one; Cycles an output of its own
    cycles = tree.nodes.new("ShaderNodeOutputMaterial")
    cycles.target = "CYCLES"
    tree.links.new(tree.nodes["Grey"].outputs[0], cycles.inputs["Surface"])
    before = restored_state(tree)
    convert.convert([material])
    assert set(outputs(tree)) == {"EEVEE", "CYCLES"}  # no output added: the artist's reads the path
    assert output.inputs["Surface"].links[0].from_node.name in added(tree)
    assert cycles.inputs["Surface"].links[0].from_node.name == "Grey"
    convert.restore([material])
    assert restored_state(tree) == before
    convert.convert([material])
    tree.nodes.remove(output)
    report = convert.restore([material])
    assert "in 'Own output': the Material Output 'Material Output' was removed" in report.summary("Restored")
    assert not added(tree) and "cpbr_eevee_path" not in tree


def test_a_node_convert_added_and_duplicated_by_hand_stays_and_its_original_goes(convert):
    material = layered_material("Duplicated")
    tree = material.node_tree
    before = restored_state(tree)
    convert.convert([material])
    copy = next(tree.nodes[name] for name in sorted(added(tree)) if tree.nodes[name].bl_idname == "ShaderNodeMixShader")
    duplicate = duplicate_by_hand(tree, copy)
    assert duplicate["cpbr_mark"] == copy["cpbr_mark"]  # Blender copied the mark
    duplicate.name = "Mine"
    convert.restore([material])
    assert "Mine" in tree.nodes and "cpbr_mark" not in tree.nodes["Mine"]  # the artist's, kept
    assert restored_state(tree, {"Mine"}) == before


def test_a_principled_duplicated_by_hand_gets_a_twin_and_stays_after_restore(convert):
    material = layered_material("Twice")
    tree = material.node_tree
    convert.convert([material])
    duplicate = duplicate_by_hand(tree, tree.nodes["Red"])
    duplicate.name = "Red again"
    duplicate.inputs["Roughness"].default_value = 0.9
    tree.links.new(duplicate.outputs[0], tree.nodes["Mix Shader"].inputs[2])
    convert.sync([tree])
    twin = tree.nodes["Red again (EEVEE)"]
    assert twin.inputs["Roughness"].default_value == pytest.approx(0.9)
    expected = artist_states(material)
    report = convert.restore([material])
    assert report.restored == ["Twice"] and not report.notes
    assert [restored_state(t) for t in user_trees(material)] == expected
    again = tree.nodes["Red again"]
    assert again.bl_idname == "ShaderNodeBsdfPrincipled" and not again.keys()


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
    if how == "Material.copy":  # it shares the original's action, which holds the twins' curves
        assert report.notes == [f"'{copy.name}' shared its animation with other data: it now has its own copy"]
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
    assert len(material.node_tree.nodes) == 2 * 20 + 4  # each Mix copied once for EEVEE, a twin, an output
    start = time.perf_counter()
    convert.restore([material])
    restored = time.perf_counter() - start
    assert converted < 1.0 and restored < 1.0, (converted, restored)  # walking every path: minutes
    assert restored_state(material.node_tree) == before
