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


def test_group_inputs_are_principled_inputs(addon, lib):
    import bpy
    group = lib.ensure_group()
    inputs = [s for s in group.interface.items_tree if s.item_type == "SOCKET" and s.in_out == "INPUT"]
    outputs = [s.name for s in group.interface.items_tree if s.item_type == "SOCKET" and s.in_out == "OUTPUT"]
    names = [s.name for s in inputs]
    probe = bpy.data.node_groups.new("probe", "ShaderNodeTree").nodes.new("ShaderNodeBsdfPrincipled")
    # every Principled input of this Blender, in its order, but the closure weight
    assert names == [s.name for s in probe.inputs if s.name != "Weight"] + ["Compensation"]
    assert {"Sheen Weight", "Subsurface Radius", "Transmission Weight", "Anisotropic", "Tangent",
            "Thin Film Thickness"} <= set(names)
    assert outputs == ["BSDF", "Cycles BSDF"]
    by_name = {s.name: s for s in probe.inputs}  # inputs[name] skips unavailable ones
    for socket in inputs[:-1]:
        if not socket.hide_value:
            expected = by_name[socket.name].default_value
            assert np.allclose(np.atleast_1d(socket.default_value), np.atleast_1d(expected)), socket.name
    assert inputs[-1].default_value == 1.0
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


def test_an_older_group_is_upgraded_in_place(addon, lib):
    import bpy
    group = lib.ensure_group(wanted=SMALL)
    group["cpbr_version"] = 0
    group.nodes.remove(group.nodes[0])
    group["cpbr_fingerprint"] = lib.fingerprint(group)  # an unedited group of an older add-on
    material_tree = bpy.data.node_groups.new("user", "ShaderNodeTree")
    user = material_tree.nodes.new("ShaderNodeGroup")
    user.node_tree = group
    value = material_tree.nodes.new("ShaderNodeValue")
    material_tree.links.new(value.outputs[0], user.inputs["Roughness"])
    upgraded = lib.ensure_group(wanted=SMALL)
    assert upgraded == group and group["cpbr_version"] == addon.nodes.group.GROUP_VERSION
    fresh = bpy.data.node_groups.new("fresh", "ShaderNodeTree")  # what this add-on builds
    addon.nodes.group.build(fresh, addon.nodes.lut_image.find_image(), addon.nodes.lut_image.shipped_table(),
                            carried=SMALL)
    assert lib.fingerprint(group) == lib.fingerprint(fresh)  # the removed node is back, all else too
    bpy.data.node_groups.remove(fresh)
    assert user.node_tree == group
    assert user.inputs["Roughness"].links[0].from_node == value  # the user's links survive
    assert len([g for g in bpy.data.node_groups if "cpbr_version" in g]) == 1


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


def upstream_inputs(socket):
    """The group-input sockets (by name) that feed ``socket``, through any nodes."""
    found, stack = set(), [socket]
    while stack:
        for link in stack.pop().links:
            if link.from_node.bl_idname == "NodeGroupInput":
                found.add(link.from_socket.name)
            else:
                stack += [s for s in link.from_node.inputs if s.is_linked]
    return found


@pytest.mark.parametrize("variant", ["KULLA_CONTY", "ARTICLE"])
def test_cycles_branch_is_principled_on_every_input(addon, lib, variant):
    import bpy
    group = lib.ensure_group(variant)
    probe_tree = bpy.data.node_groups.new("probe", "ShaderNodeTree")
    names = addon.nodes.group.exposed_inputs(probe_tree.nodes.new("ShaderNodeBsdfPrincipled"))
    bpy.data.node_groups.remove(probe_tree)
    output = next(n for n in group.nodes if n.bl_idname == "NodeGroupOutput")
    mix = output.inputs["Cycles BSDF"].links[0].from_node
    assert mix.bl_idname == "ShaderNodeMixShader"
    assert upstream_inputs(mix.inputs[0]) == {"Compensation"}
    single, multi = (mix.inputs[i].links[0].from_node for i in (1, 2))
    assert (single.bl_idname, single.distribution) == ("ShaderNodeBsdfPrincipled", "GGX")
    assert (multi.bl_idname, multi.distribution) == ("ShaderNodeBsdfPrincipled", "MULTI_GGX")
    for node in (single, multi):
        by_name = {s.name: s for s in node.inputs}  # inputs[name] skips unavailable ones
        for name in names:
            assert upstream_inputs(by_name[name]) == {name}, (node.name, name)
            if name not in ("Normal", "Coat Normal", "Tangent"):  # these fall back to the geometry's
                assert by_name[name].links[0].from_node.bl_idname == "NodeGroupInput", name
        assert [s.name for s in node.inputs if not s.is_linked] == ["Weight"]  # a closure weight


@pytest.mark.parametrize("variant", ["KULLA_CONTY", "ARTICLE"])
def test_add_node_places_one_selected_node_and_packs_the_lut(addon, lib, variant):
    import bpy
    from importlib import import_module
    lut_image = import_module(addon.__name__ + ".nodes.lut_image")
    material = bpy.data.materials.new("Hand made")
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    assert lut_image.find_image() is None
    node = lib.add_node(tree, (300.0, -120.0), variant)
    # a new Principled BSDF's lobes: dielectric only
    assert node.node_tree == lib.ensure_group(variant, frozenset({"dielectric"}))
    assert node.node_tree["cpbr_variant"] == variant
    assert tuple(node.location) == (300.0, -120.0) and tree.nodes.active == node
    assert [n for n in tree.nodes if n.select] == [node]
    assert lut_image.problem(lut_image.find_image()) is None
    assert "cpbr_restore" not in node  # added by hand: nothing to restore
