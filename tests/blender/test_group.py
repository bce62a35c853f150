"""The node group and the packed LUT image in a .blend."""

import numpy as np
import pytest


# a group of two lobes: what a test of groups in general needs, built in a fraction of the time
# the group of every lobe takes (each change Blender makes to a tree costs in its size)
SMALL = frozenset({"metal", "dielectric"})


@pytest.fixture
def lib(addon, empty_file):
    from importlib import import_module
    return import_module(addon.__name__ + ".nodes.library")


def test_the_group_s_interface_is_the_running_principled_s_panels_ranges_subtypes_and_tooltips(addon, lib):
    import bpy
    from declared import socket_range
    principled = addon.nodes.principled
    group = lib.ensure_group(wanted=SMALL)
    items = [i for i in group.interface.items_tree if i.item_type == "SOCKET"]
    assert [i.name for i in items if i.in_out == "OUTPUT"] == ["BSDF"]
    inputs = [i for i in items if i.in_out == "INPUT"]
    compensation = inputs.pop(0)
    assert (compensation.name, compensation.default_value, compensation.min_value, compensation.max_value) == \
        ("Compensation", 1.0, 0.0, 1.0) and compensation.description
    panels = [i for i in group.interface.items_tree if i.item_type == "PANEL"]
    assert panels and all(panel.default_closed for panel in panels)
    probe_tree = bpy.data.node_groups.new("probe", "ShaderNodeTree")
    probe = probe_tree.nodes.new("ShaderNodeBsdfPrincipled")
    node = probe_tree.nodes.new("ShaderNodeGroup")
    node.node_tree = group
    theirs = [s for s in probe.inputs if s.name != "Weight"]  # a group node has no closure weight
    assert [i.name for i in inputs] == [s.name for s in theirs]  # every input, in its order
    ours = {s.name: s for s in node.inputs}
    for item, socket in zip(inputs, theirs):
        panel = item.parent.name if item.parent is not None and item.parent.item_type == "PANEL" else ""
        assert panel == principled.PANEL_OF[socket.name], socket.name
        assert ours[socket.name].bl_idname == socket.bl_idname, socket.name  # type and subtype, as drawn
        assert item.hide_value == socket.hide_value, socket.name
        assert item.description == principled.TOOLTIPS.get(socket.name, ""), socket.name
        if not socket.hide_value:
            assert np.allclose(np.atleast_1d(item.default_value), np.atleast_1d(socket.default_value)), socket.name
        if socket.type in ("VALUE", "VECTOR") and not socket.hide_value:
            declared = socket_range(socket)  # what the running Blender declares
            assert (item.min_value, item.max_value) == pytest.approx(declared), socket.name
    assert {"Subsurface", "Specular", "Transmission", "Coat", "Sheen", "Emission", "Thin Film"} <= \
        {panel.name for panel in panels}
    assert len([t for t in principled.TOOLTIPS if t in {s.name for s in theirs}]) >= 20
    assert group["cpbr_version"] == addon.nodes.group.GROUP_VERSION


def test_lut_image_is_packed_non_color_and_equals_the_table(addon, lib):
    from importlib import import_module
    lut_image = import_module(addon.__name__ + ".nodes.lut_image")
    luts = import_module(addon.__name__ + ".luts")
    group = lib.ensure_group(wanted=SMALL)
    images = {n.image for n in group.nodes if n.bl_idname == "ShaderNodeTexImage"}
    assert len(images) == 1
    image = images.pop()
    assert image.packed_file is not None and image.colorspace_settings.name == "Non-Color"
    assert image.alpha_mode == "CHANNEL_PACKED"
    assert np.array_equal(lut_image.pixels(image), luts.load().rgba)
    assert lut_image.problem(image) is None


def test_group_and_image_are_reused_not_duplicated(lib):
    import bpy
    first = lib.ensure_group(wanted=SMALL)
    assert lib.ensure_group(wanted=SMALL) == first
    fast = lib.ensure_group("ARTICLE", SMALL)
    assert fast != first
    assert len([i for i in bpy.data.images if "cpbr_lut" in i]) == 1
    assert len(bpy.data.node_groups) == 2


def test_an_edited_group_is_left_alone(lib):
    import bpy
    group = lib.ensure_group(wanted=SMALL)
    math = next(n for n in group.nodes if n.bl_idname == "ShaderNodeMath")
    math.inputs[1].default_value += 0.25  # an artist's tweak
    edited_value = math.inputs[1].default_value
    fresh = lib.ensure_group(wanted=SMALL)
    assert fresh != group and not lib.is_edited(fresh)
    assert group.nodes[math.name].inputs[1].default_value == edited_value
    assert len(bpy.data.node_groups) == 2


def test_an_older_group_is_upgraded_in_place_and_one_0_1_0_built_is_left_alone(addon, lib, monkeypatch):
    import bpy
    legacy = lib.ensure_group(wanted=SMALL)
    legacy["cpbr_version"] = addon.nodes.group.LEGACY_VERSION  # 0.1.0's, with a Cycles output
    fresh = lib.ensure_group(wanted=SMALL)
    assert fresh != legacy and legacy["cpbr_version"] == addon.nodes.group.LEGACY_VERSION
    monkeypatch.setattr(addon.nodes.group, "GROUP_VERSION", addon.nodes.group.GROUP_VERSION + 1)
    fresh.nodes.remove(fresh.nodes[0])
    fresh["cpbr_fingerprint"] = lib.fingerprint(fresh)  # an unedited group of an older release
    material_tree = bpy.data.node_groups.new("user", "ShaderNodeTree")
    user = material_tree.nodes.new("ShaderNodeGroup")
    user.node_tree = fresh
    value = material_tree.nodes.new("ShaderNodeValue")
    material_tree.links.new(value.outputs[0], user.inputs["Roughness"])
    upgraded = lib.ensure_group(wanted=SMALL)
    assert upgraded == fresh and fresh["cpbr_version"] == addon.nodes.group.GROUP_VERSION
    built = bpy.data.node_groups.new("built", "ShaderNodeTree")  # what this add-on builds
    addon.nodes.group.build(built, addon.nodes.lut_image.find_image(), addon.nodes.lut_image.shipped_table(),
                            carried=SMALL)
    assert lib.fingerprint(fresh) == lib.fingerprint(built)  # the removed node is back, all else too
    bpy.data.node_groups.remove(built)
    assert user.node_tree == fresh
    assert user.inputs["Roughness"].links[0].from_node == value  # links into it survive
    assert legacy["cpbr_version"] == addon.nodes.group.LEGACY_VERSION  # never rebuilt


def test_group_layout_reads_left_to_right(lib):
    group = lib.ensure_group()
    positions = {(round(n.location[0]), round(n.location[1])) for n in group.nodes
                 if n.bl_idname != "NodeFrame"}
    assert len(positions) == len([n for n in group.nodes if n.bl_idname != "NodeFrame"])
    for link in group.links:
        assert link.from_node.location[0] < link.to_node.location[0], (link.from_node.name, link.to_node.name)
    assert all(n.parent is not None for n in group.nodes if n.bl_idname != "NodeFrame")


@pytest.mark.parametrize("damage, expected", [
    ("garbage", "not an EXR file"),
    ("unpacked", "is not packed"),
    ("deleted", "the LUT image is missing"),
])
def test_damaged_lut_is_detected_and_repaired(addon, lib, damage, expected):
    import bpy
    from importlib import import_module
    lut_image = import_module(addon.__name__ + ".nodes.lut_image")
    group = lib.ensure_group(wanted=SMALL)
    image = lut_image.find_image()
    if damage == "garbage":
        junk = b"definitely not a table" * 10
        image.pack(data=junk, data_len=len(junk))
    elif damage == "unpacked":
        image.unpack(method="REMOVE")
    else:
        bpy.data.images.remove(image)
    assert expected in lut_image.problem(lut_image.find_image())
    assert bpy.ops.compensated_pbr.repair_lut() == {"FINISHED"}
    repaired = lut_image.find_image()
    assert lut_image.problem(repaired) is None
    assert all(n.image == repaired for n in group.nodes if n.bl_idname == "ShaderNodeTexImage")


def test_the_group_draws_for_eevee_alone(lib):
    group = lib.ensure_group(wanted=SMALL)
    assert not [n for n in group.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled"]  # Cycles renders the artist's
    output = next(n for n in group.nodes if n.bl_idname == "NodeGroupOutput")
    assert [s.name for s in output.inputs if s.is_linked] == ["BSDF"]


@pytest.mark.parametrize("variant", ["KULLA_CONTY", "ARTICLE"])
def test_the_add_menu_places_one_selected_principled_and_converts_the_material(addon, empty_file, variant):
    import bpy
    from importlib import import_module
    convert = import_module(addon.__name__ + ".nodes.convert")
    lut_image = import_module(addon.__name__ + ".nodes.lut_image")
    material = bpy.data.materials.new("Hand made")
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    tree.nodes.remove(tree.nodes["Principled BSDF"])
    node = convert.add_principled(material, (300.0, -120.0), variant)
    assert node.bl_idname == "ShaderNodeBsdfPrincipled"
    assert tuple(node.location) == (300.0, -120.0) and tree.nodes.active == node
    assert [n for n in tree.nodes if n.select] == [node]
    assert "cpbr_eevee_path" in tree and lut_image.find_image() is None  # nothing to draw yet
    tree.links.new(node.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    convert.sync([tree])  # as the add-on does once the artist links it
    twin = tree.nodes[node.name + " (EEVEE)"]
    assert twin.node_tree == import_module(addon.__name__ + ".nodes.library").ensure_group(
        variant, frozenset({"dielectric"}))  # a new Principled BSDF's lobes
    assert lut_image.problem(lut_image.find_image()) is None
