"""Group variants: each twin uses the group holding only the lobes its Principled's inputs call
for, shared between materials, and moves to another when they change."""

import contextlib
import importlib

import bpy
import numpy as np
import pytest

from conftest import ADDON

GOLD = {"Base Color": (1.0, 0.766, 0.336, 1.0), "Metallic": 1.0}
CASES = {  # name: (Principled inputs, lobes, texel fetches: 4 for a metal's GGX lobe (block 0), else 2
    # (E and E_eevee at cell corners), 2 more for its dielectric Fresnel, 2 for the F82 edge tint)
    "Gold": (GOLD, {"metal"}, 4),
    "White": ({"Metallic": 0.0}, {"dielectric"}, 4),
    "Half metal": ({"Metallic": 0.5}, {"metal", "dielectric"}, 6),
    "Tinted gold": (dict(GOLD, **{"Specular Tint": (0.9, 0.5, 0.2, 1.0)}), {"metal", "edge tint"}, 6),
    "Tinted white": ({"Specular Tint": (0.9, 0.5, 0.2, 1.0)}, {"dielectric"}, 4),  # tints F0 only
    "Coated": ({"Coat Weight": 0.3}, {"dielectric", "coat"}, 8),
    "Coated gold": (dict(GOLD, **{"Coat Weight": 1.0}), {"metal", "coat"}, 8),
    "Emissive": ({"Emission Strength": 2.0, "Emission Color": (1.0, 0.5, 0.0, 1.0)},
                 {"dielectric", "emission"}, 4),
    "Black emission": ({"Emission Strength": 2.0, "Emission Color": (0.0, 0.0, 0.0, 1.0)},
                       {"dielectric"}, 4),
    "Cut-out": ({"Alpha": 0.4}, {"dielectric", "alpha"}, 4),
    "NaN metallic": ({"Metallic": float("nan")}, {"metal", "dielectric"}, 6),
    "Sheen": ({"Sheen Weight": 0.5}, {"sheen", "dielectric"}, 4),
    "Black sheen": ({"Sheen Weight": 0.5, "Sheen Tint": (0.0, 0.0, 0.0, 1.0)}, {"dielectric"}, 4),
    "Skin": ({"Subsurface Weight": 1.0}, {"dielectric", "subsurface"}, 4),
    # the glass reads E_g and Eavg_g beside its Fresnel's lookups; beside a dielectric, whose Fresnel
    # Specular IOR Level moves and the glass's it does not, two more
    "Glass": ({"Transmission Weight": 1.0}, {"transmission"}, 8),
    "Half glass": ({"Transmission Weight": 0.5}, {"transmission", "dielectric"}, 10),
    "Glass skin": ({"Transmission Weight": 1.0, "Subsurface Weight": 1.0}, {"transmission"}, 8),
    "Gold glass": (dict(GOLD, **{"Transmission Weight": 1.0}), {"metal"}, 4),
    "Brushed gold": (dict(GOLD, Anisotropic=0.8), {"metal", "anisotropic"}, 5),  # E at r_eff (r' is the lobe's)
    "Negative anisotropy": (dict(GOLD, Anisotropic=-0.5), {"metal"}, 4),  # Cycles clamps it to 0
    "Thin film": ({"Thin Film Thickness": 500.0}, {"dielectric", "thin film"}, 4),
    # Cycles films a metal from 5.0 (before, it renders it bare: nodes/compat.py)
    "Filmed gold": (dict(GOLD, **{"Thin Film Thickness": 500.0}),
                    {"metal", "thin film"} if bpy.app.version >= (5, 0, 0) else {"metal"}, 4),
}


@pytest.fixture
def nodes(addon, empty_file):
    return importlib.import_module(ADDON + ".nodes")


def material(name, inputs, on_object=False):
    compat = importlib.import_module(ADDON + ".nodes.compat")
    m = compat.new_material(name)
    principled = next(n for n in m.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    for key, value in inputs.items():
        principled.inputs[key].default_value = value
    if on_object:
        bpy.ops.mesh.primitive_uv_sphere_add()
        bpy.context.object.data.materials.append(m)
    return m


def fetches(tree):
    return sum(n.bl_idname == "ShaderNodeTexImage" for n in tree.nodes)


def test_a_rough_diffuse_gets_its_lobe_where_cycles_renders_eon_s(nodes):
    """Diffuse Roughness (4.3 on) is a lobe where Cycles' rough diffuse is EON's (5.1 on), not
    under subsurface (EEVEE's own closure), and no texel fetch."""
    compat = importlib.import_module(ADDON + ".nodes.compat")
    if compat.VERSION < (4, 3, 0):
        pytest.skip("the Principled BSDF has Diffuse Roughness from 4.3 on")
    rough = {"dielectric", "rough diffuse"} if compat.CYCLES_DIFFUSE_IS_EON else {"dielectric"}
    for name, inputs, wanted in (("Rough", {"Diffuse Roughness": 0.5}, rough),
                                 ("Rough skin", {"Diffuse Roughness": 0.5, "Subsurface Weight": 1.0},
                                  {"dielectric", "subsurface"})):
        m = material(name, inputs)
        nodes.convert.convert([m])
        group = nodes.library.group_nodes(m)[0].node_tree
        assert nodes.library.carried(group) == wanted and fetches(group) == 4, name


@pytest.mark.parametrize("name", CASES)
def test_each_material_gets_the_group_holding_its_lobes(nodes, name):
    inputs, wanted, texels = CASES[name]
    m = material(name, inputs)
    assert nodes.convert.convert([m]).converted == [name]
    group = nodes.library.group_nodes(m)[0].node_tree
    assert nodes.library.carried(group) == wanted
    assert group.name == f"Compensated PBR ({nodes.lobes.describe(wanted)})"
    assert fetches(group) == texels


def test_materials_with_the_same_lobes_share_one_group(nodes):
    ms = [material(f"m{i}", {"Metallic": 1.0, "Roughness": 0.1 * i}) for i in range(3)]
    nodes.convert.convert(ms + [material("w", {})])
    assert len({nodes.library.group_nodes(m)[0].node_tree for m in ms}) == 1
    assert len(bpy.data.node_groups) == 2  # metal, dielectric


def test_linked_animated_and_driven_inputs_count_as_used(nodes):
    m = material("Animated", {})
    tree = m.node_tree
    principled = tree.nodes["Principled BSDF"]
    zero = tree.nodes.new("ShaderNodeValue")
    zero.outputs[0].default_value = 0.0
    tree.links.new(zero.outputs[0], principled.inputs["Coat Weight"])
    principled.inputs["Metallic"].keyframe_insert("default_value", frame=1)  # 0 at every frame
    driver = principled.inputs["Alpha"].driver_add("default_value")
    driver.driver.expression = "1.0"
    assert nodes.bsdfs.used(tree, principled) == {"metal", "dielectric", "coat", "alpha"}
    nodes.convert.convert([m])
    twin = nodes.library.group_nodes(m)[0]
    assert nodes.library.carried(twin.node_tree) == {"metal", "dielectric", "coat", "alpha"}
    paths = {(c.data_path, c.driver is not None) for c in nodes.animation.curves(tree)}
    index = {s.name: i for i, s in enumerate(twin.inputs)}
    assert {(f'nodes["{twin.name}"].inputs[{index["Metallic"]}].default_value', False),
            (f'nodes["{twin.name}"].inputs[{index["Alpha"]}].default_value', True)} <= paths  # copies


def test_a_twin_moves_to_the_group_its_principled_calls_for_keeping_links_and_values(nodes):
    m = material("Edited", {"Roughness": 0.35}, on_object=True)
    nodes.convert.convert([m])
    twin = nodes.library.group_nodes(m)[0]
    assert nodes.library.carried(twin.node_tree) == {"dielectric"}
    tree = m.node_tree
    principled = tree.nodes["Principled BSDF"]
    texture = tree.nodes.new("ShaderNodeTexNoise")
    tree.links.new(texture.outputs["Fac"], principled.inputs["Metallic"])
    principled.inputs["Coat Weight"].default_value = 0.5
    bpy.context.view_layer.update()  # what any edit in Blender's UI triggers
    assert nodes.library.carried(twin.node_tree) == {"metal", "dielectric", "coat"}
    assert twin.inputs["Metallic"].links[0].from_node == texture
    assert twin.inputs["Roughness"].default_value == pytest.approx(0.35)
    assert twin.inputs["Coat Weight"].default_value == pytest.approx(0.5)
    assert twin.outputs["BSDF"].links
    tree.links.remove(principled.inputs["Metallic"].links[0])
    principled.inputs["Coat Weight"].default_value = 0.0
    bpy.context.view_layer.update()
    assert nodes.library.carried(twin.node_tree) == {"dielectric"}
    ours = [g for g in bpy.data.node_groups if "cpbr_version" in g]
    assert len(ours) == 2  # the dielectric group again, not a new one


def test_a_group_edited_by_hand_is_not_switched(nodes):
    m = material("Hand tuned", {}, on_object=True)
    nodes.convert.convert([m])
    twin = nodes.library.group_nodes(m)[0]
    edited = twin.node_tree
    math = next(n for n in edited.nodes if n.bl_idname == "ShaderNodeMath")
    math.inputs[1].default_value += 0.25
    m.node_tree.nodes["Principled BSDF"].inputs["Coat Weight"].default_value = 0.5
    bpy.context.view_layer.update()
    assert twin.node_tree == edited


def test_groups_0_1_0_built_are_left_as_they_are_when_converting(nodes):
    old = nodes.library.ensure_group()
    old["cpbr_version"] = 2
    del old["cpbr_lobes"]
    old.name = "Compensated PBR"
    old["cpbr_fingerprint"] = nodes.library.fingerprint(old)
    m = material("old gold", {})
    node = m.node_tree.nodes.new("ShaderNodeGroup")  # added by hand in 0.1.0
    node.node_tree = old
    nodes.convert.convert([material("new", {})])
    assert node.node_tree == old and old["cpbr_version"] == 2 and not nodes.library.is_edited(old)


@contextlib.contextmanager
def variants_held(nodes):
    """Keep each twin on the group a test gives it: the add-on's edit handler off meanwhile."""
    bpy.app.handlers.depsgraph_update_post.remove(nodes.handlers.sync_edited)
    try:
        yield
    finally:
        bpy.app.handlers.depsgraph_update_post.append(nodes.handlers.sync_edited)


@pytest.mark.endpoints
def test_a_variant_renders_what_the_whole_group_renders(nodes):
    """EEVEE, same scene twice: each twin on its variant, then on the group with every lobe but
    glass and subsurface (their Principled's closures, even at weight 0, make EEVEE 4.2, not 4.5
    and later, render the rest otherwise: measured 0.59 apart, so no group holds them unused)
    and anisotropy and thin film (their factors are 1 at anisotropy 0 and thickness 0 to float
    rounding only: one pixel of 4.5's render moved by 5e-4, one of 5.3's by 2e-3 with the film;
    tests/luts holds both factors at 1)."""
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    names = ["Gold", "White", "Half metal", "Tinted gold", "Coated gold", "Emissive", "Cut-out"]
    rows = [(n, (lambda n: lambda r: furnace.principled_material(
        f"{n} {r}", dict(CASES[n][0], Roughness=r), r, "NODE"))(n)) for n in names]
    scene, _ = furnace.build_scene("Variants", rows, [0.2, 0.6], cell_px=32)
    with variants_held(nodes):
        variant = furnace.render(scene, "EEVEE", 4)
        everything = nodes.library.ensure_group(
            wanted=nodes.lobes.ALL - {"transmission", "subsurface", "anisotropic", "thin film"})
        for obj in scene.objects:
            for node in nodes.library.group_nodes(obj.material_slots[0].material) if obj.material_slots else ():
                node.node_tree = everything
        whole = furnace.render(scene, "EEVEE", 4)
    furnace.remove_scene(scene)
    assert variant.max() > 0.1
    # a dielectric alone reads E from the corner blocks, the whole group (a metal's moments)
    # sums block 0's A + B: the same to float rounding, which moves some half-float colours one
    # step (measured, 5.3: 224 of 57344 values, 0.11% at most)
    moved = np.abs(variant - whole) / np.maximum(whole, 1e-3)
    assert moved.max() <= 2.0 ** -9 and np.mean(moved > 1e-5) <= 0.01


def test_the_subsurface_method_is_part_of_the_variant(nodes):
    m = material("Burley", {"Subsurface Weight": 1.0}, on_object=True)
    principled = m.node_tree.nodes["Principled BSDF"]
    principled.subsurface_method = "BURLEY"
    nodes.convert.convert([m])
    twin = nodes.library.group_nodes(m)[0]
    group = twin.node_tree
    assert nodes.library.carried(group) == {"dielectric", "Burley subsurface"}
    assert group.name == "Compensated PBR (dielectric, Burley subsurface)"
    inside = [n for n in group.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled"]
    assert [n.subsurface_method for n in inside] == ["BURLEY"]  # EEVEE's diffuse and subsurface
    principled.inputs["Subsurface Weight"].default_value = 0.0
    bpy.context.view_layer.update()
    assert nodes.library.carried(twin.node_tree) == {"dielectric"}
    principled.inputs["Subsurface Weight"].default_value = 0.5  # the Principled's method still
    bpy.context.view_layer.update()
    assert twin.node_tree == group


def reads(tree):
    return {node.image for node in tree.nodes if node.bl_idname == "ShaderNodeTexImage"}


def test_a_table_repacked_in_a_newer_format_takes_every_older_group_with_it(nodes, monkeypatch):
    """A file from an older release: its groups address the older table's layout, so the first
    group this add-on makes there repacks the table and rebuilds them; where a group edited by
    hand (or 0.1.0's, test_legacy.py) reads it, the older table is kept for that group as it is,
    and the current one packed beside it."""
    fmt = importlib.import_module(ADDON + ".luts").FORMAT_VERSION
    m = material("Old glass", {"Transmission Weight": 1.0}, on_object=True)
    nodes.convert.convert([m])
    old = nodes.library.group_nodes(m)[0].node_tree
    image = nodes.lut_image.find_image()
    image["cpbr_lut"] = fmt - 1
    monkeypatch.setattr(nodes.group, "GROUP_VERSION", nodes.group.GROUP_VERSION + 1)
    edited = nodes.library.ensure_group(wanted=frozenset({"metal"}))  # no edited group yet: repacked in place
    assert image["cpbr_lut"] == fmt and nodes.lut_image.find_image() == image
    assert old["cpbr_version"] == nodes.group.GROUP_VERSION and not nodes.library.is_edited(old)
    monkeypatch.setattr(nodes.group, "GROUP_VERSION", nodes.group.GROUP_VERSION + 1)
    edited.nodes.new("ShaderNodeMath")  # edited since
    image["cpbr_lut"] = fmt - 1
    nodes.library.ensure_group(wanted=frozenset({"dielectric"}))
    current = nodes.lut_image.find_image()
    assert current != image and current["cpbr_lut"] == fmt and image["cpbr_lut"] == fmt - 1
    assert reads(edited) == {image} and edited["cpbr_version"] == nodes.group.GROUP_VERSION - 1
    assert reads(old) == {current} and old["cpbr_version"] == nodes.group.GROUP_VERSION
    assert nodes.library.group_nodes(m)[0].node_tree == old
    assert image.name == f"Compensated PBR LUT (format {fmt - 1})" and current.name == "Compensated PBR LUT"
    assert len([t for t in bpy.data.node_groups if "cpbr_version" in t]) == 3


def test_a_twin_on_an_older_group_moves_to_this_release_s_keeping_links_values_and_keyframes(nodes, monkeypatch):
    m = material("Older", {"Metallic": 0.25}, on_object=True)
    tree = m.node_tree
    principled = tree.nodes["Principled BSDF"]
    texture = tree.nodes.new("ShaderNodeTexNoise")
    tree.links.new(texture.outputs["Fac"], principled.inputs["Roughness"])
    coat = principled.inputs["Coat Weight"]
    for frame, value in ((1, 0.0), (10, 0.5)):
        coat.default_value = value
        coat.keyframe_insert("default_value", frame=frame)
    nodes.convert.convert([m])
    twin = nodes.library.group_nodes(m)[0]
    older = twin.node_tree
    older.nodes.remove(next(n for n in older.nodes if n.bl_idname == "ShaderNodeMath"))
    older["cpbr_fingerprint"] = nodes.library.fingerprint(older)
    older.name = "Compensated PBR (older)"
    monkeypatch.setattr(nodes.group, "GROUP_VERSION", nodes.group.GROUP_VERSION + 1)
    nodes.library.ensure_group(wanted=frozenset({"metal"}))  # a current group exists beside it: not in place
    principled.inputs["Metallic"].default_value = 0.3
    bpy.context.view_layer.update()
    assert twin.node_tree["cpbr_version"] == nodes.group.GROUP_VERSION
    assert twin.inputs["Roughness"].links[0].from_node == texture
    assert twin.inputs["Metallic"].default_value == pytest.approx(0.3)
    bpy.context.scene.frame_set(10)
    assert twin.inputs["Coat Weight"].default_value == pytest.approx(0.5)
