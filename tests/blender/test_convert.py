"""Principled BSDF -> Compensated PBR -> Principled BSDF, losslessly."""

import importlib

import pytest


@pytest.fixture
def convert(addon, empty_file):
    return importlib.import_module(addon.__name__ + ".nodes.convert")


def snapshot(tree, leave_out=(), animated=(), sockets_left_out=()):
    """Everything that defines a node tree: its nodes in their order (settings, values, place),
    its links. ``leave_out``: nodes (by name) not to take, ``sockets_left_out``: (node name,
    socket identifier) whose links not to take; ``animated``: names of nodes whose input values
    animation sets (they hold whatever frame was last evaluated)."""
    nodes = []
    for node in tree.nodes:
        if node.name in leave_out:
            continue
        values = []
        for socket in node.inputs:
            if hasattr(socket, "default_value") and node.name not in animated:
                value = socket.default_value
                values.append(tuple(value) if hasattr(value, "__len__") else value)
        settings = {key: getattr(node, key) for key in
                    ("distribution", "subsurface_method", "target", "label", "hide", "mute", "width",
                     "is_active_output") if hasattr(node, key)}
        nodes.append((node.name, node.bl_idname, tuple(round(v, 3) for v in node.location),
                      node.parent.name if node.parent else None, settings, values, sorted(node.keys())))
    links = sorted((l.from_node.name, l.from_socket.identifier, l.to_node.name, l.to_socket.identifier)
                   for l in tree.links if l.from_node.name not in leave_out and l.to_node.name not in leave_out
                   and (l.from_node.name, l.from_socket.identifier) not in sockets_left_out
                   and (l.to_node.name, l.to_socket.identifier) not in sockets_left_out)
    return nodes, links


def added(tree):
    """The names of the nodes convert added to ``tree``."""
    import importlib

    from conftest import ADDON
    return {node.name for node in importlib.import_module(ADDON + ".nodes.engine_paths").added(tree)}


def outputs(tree):
    return {n.target: n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"}


def textured_material(name="Textured"):
    import bpy
    material = bpy.data.materials.new(name)
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    principled = tree.nodes["Principled BSDF"]
    principled.location = (123.0, -45.0)
    principled.label = "Painted metal"
    noise = tree.nodes.new("ShaderNodeTexNoise")
    bump = tree.nodes.new("ShaderNodeBump")
    tree.links.new(noise.outputs["Color"], principled.inputs["Base Color"])
    tree.links.new(noise.outputs["Fac"], principled.inputs["Roughness"])
    tree.links.new(noise.outputs["Fac"], bump.inputs["Height"])
    tree.links.new(bump.outputs["Normal"], principled.inputs["Normal"])
    tree.links.new(noise.outputs["Fac"], principled.inputs["Subsurface Radius"])  # weight 0: no lobe
    principled.inputs["Metallic"].default_value = 0.7
    principled.inputs["IOR"].default_value = 1.33
    principled.inputs["Coat Weight"].default_value = 0.2
    principled.inputs["Emission Strength"].default_value = 0.0
    principled.inputs["Sheen Tint"].default_value = (0.1, 0.2, 0.3, 1.0)  # weight 0: no lobe
    return material


def test_convert_adds_eevee_s_twin_beside_the_artist_s_nodes_and_leaves_them_as_they_were(convert):
    material = textured_material()
    tree = material.node_tree
    before = snapshot(tree)
    report = convert.convert([material])
    assert report.converted == ["Textured"] and not report.skipped
    ours = added(tree)
    assert ours == {"Principled BSDF (EEVEE)", "Material Output.001"}
    assert snapshot(tree, leave_out=ours) == before  # every node of the artist's as it was, in its order
    principled, twin = tree.nodes["Principled BSDF"], tree.nodes["Principled BSDF (EEVEE)"]
    assert twin.node_tree.name == "Compensated PBR (metal, dielectric, coat)"
    assert twin["cpbr_twin_of"] == "Principled BSDF" and twin.label == "Painted metal (EEVEE)" and twin.hide
    for name in ("Metallic", "IOR", "Coat Weight", "Sheen Tint", "Emission Strength"):
        value = principled.inputs[name].default_value
        assert tuple(twin.inputs[name].default_value) == tuple(value) if hasattr(value, "__len__") \
            else twin.inputs[name].default_value == pytest.approx(value), name
    for name, source in (("Base Color", "Color"), ("Roughness", "Fac"), ("Subsurface Radius", "Fac")):
        assert [l.from_socket.identifier for l in twin.inputs[name].links] == [source], name
    assert twin.inputs["Normal"].links[0].from_node.bl_idname == "ShaderNodeBump"
    assert twin.inputs["Compensation"].default_value == 1.0  # Multiscatter GGX
    found = outputs(tree)
    assert set(found) == {"ALL", "EEVEE"}
    assert found["ALL"].is_active_output and not found["EEVEE"].is_active_output  # exporters follow the artist's
    assert found["ALL"].inputs["Surface"].links[0].from_node == principled
    assert found["EEVEE"].inputs["Surface"].links[0].from_node == twin


def test_thin_wall_leaves_the_material_untouched(convert):
    material = textured_material("Thin glass")
    principled = material.node_tree.nodes["Principled BSDF"]
    if "Thin Wall" not in principled.inputs:
        pytest.skip("Thin Wall is an input of 5.3's Principled, not of 5.0's or older")
    principled.inputs["Thin Wall"].default_value = True
    before = snapshot(material.node_tree)
    report = convert.convert([material])
    assert report.converted == [] and report.skipped == [("Thin glass", "'Principled BSDF' uses Thin Wall")]
    assert "Thin glass ('Principled BSDF' uses Thin Wall)" in report.summary("Converted")
    assert snapshot(material.node_tree) == before


def test_every_other_feature_converts_and_restores_losslessly(convert):
    import bpy
    material = textured_material("Everything")
    principled = material.node_tree.nodes["Principled BSDF"]
    for name, value in (("Transmission Weight", 0.5), ("Subsurface Weight", 0.1), ("Sheen Weight", 1.0),
                        ("Anisotropic", 0.3), ("Thin Film Thickness", 100.0)):
        principled.inputs[name].default_value = value
    principled.subsurface_method = "BURLEY"
    before = snapshot(material.node_tree)
    assert convert.convert([material]).converted == ["Everything"]
    group = material.node_tree.nodes["Principled BSDF (EEVEE)"].node_tree
    full = "Compensated PBR (sheen, metal, anisotropic, transmission, dielectric, thin film, Burley subsurface, coat)"
    # before 5.0 a data-block name holds 63 characters
    assert group.name == (full if bpy.app.version >= (5, 0, 0) else "Compensated PBR (sheen, metal, anisotropic, transmission, ...)")
    convert.restore([material])
    assert snapshot(material.node_tree) == before


def test_tinted_metals_and_the_other_distribution_convert(convert):
    material = textured_material("Tinted")
    material.node_tree.nodes["Principled BSDF"].inputs["Specular Tint"].default_value = (1, 0.5, 0.5, 1)
    assert convert.convert([material]).converted == ["Tinted"]
    group = material.node_tree.nodes["Principled BSDF (EEVEE)"].node_tree
    assert group.name == "Compensated PBR (metal, edge tint, dielectric, coat)"
    other = textured_material("Old")
    other.node_tree.nodes["Principled BSDF"].distribution = "GGX"
    assert convert.convert([other]).converted == ["Old"]
    # Cycles renders a GGX Principled without compensation, and EEVEE's twin draws it so
    assert other.node_tree.nodes["Principled BSDF (EEVEE)"].inputs["Compensation"].default_value == 0.0


def test_operators_report_and_convert_the_scope(addon, convert):
    import bpy
    material = textured_material()
    bpy.ops.mesh.primitive_cube_add()
    bpy.context.active_object.data.materials.append(material)
    assert bpy.ops.compensated_pbr.convert_materials(scope="SELECTED") == {"FINISHED"}
    assert "Principled BSDF (EEVEE)" in material.node_tree.nodes
    assert bpy.ops.compensated_pbr.restore_materials(scope="ALL") == {"FINISHED"}
    assert "Principled BSDF (EEVEE)" not in material.node_tree.nodes
    summary = convert.convert([material]).summary("Converted")
    assert summary == "Converted 1 material(s)"


def test_the_operators_say_when_nothing_changed_and_take_the_preferred_variant(addon, convert, capfd):
    import bpy
    import importlib
    preferences = importlib.import_module(addon.__name__ + ".preferences").get()
    assert bpy.ops.compensated_pbr.convert_materials(scope="SELECTED") == {"CANCELLED"}  # nothing selected
    assert bpy.ops.compensated_pbr.restore_materials(scope="ALL") == {"CANCELLED"}
    out = capfd.readouterr().out
    assert "Nothing changed: Converted 0 material(s)" in out and "Nothing changed: Restored 0 material(s)" in out
    material = textured_material()
    bpy.ops.mesh.primitive_cube_add()
    bpy.context.active_object.data.materials.append(material)
    preferences.variant = "ARTICLE"
    try:
        assert bpy.ops.compensated_pbr.convert_materials(scope="ACTIVE") == {"FINISHED"}
        assert material.node_tree.nodes["Principled BSDF (EEVEE)"].node_tree["cpbr_variant"] == "ARTICLE"
        assert bpy.ops.compensated_pbr.convert_materials(scope="ACTIVE", variant="KULLA_CONTY") == {"FINISHED"}
        assert material.node_tree.nodes["Principled BSDF (EEVEE)"].node_tree["cpbr_variant"] == "KULLA_CONTY"
    finally:
        preferences.variant = "KULLA_CONTY"


def test_linked_materials_are_skipped(convert, tmp_path):
    import bpy
    textured_material("Library material")
    library_file = str(tmp_path / "library.blend")
    bpy.data.libraries.write(library_file, {bpy.data.materials["Library material"]})
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(library_file, link=True) as (data_from, data_to):
        data_to.materials = ["Library material"]
    linked = data_to.materials[0]
    assert linked.library is not None
    report = convert.convert([linked])
    assert report.skipped == [("Library material", "linked from a library")]


def test_each_scope_converts_exactly_its_materials(addon, convert):
    import bpy
    names = ("Selected", "In scene", "Elsewhere", "Orphan")
    materials = {name: textured_material(name) for name in names}
    for name in ("Selected", "In scene"):
        bpy.ops.mesh.primitive_cube_add()
        bpy.context.active_object.data.materials.append(materials[name])
    bpy.ops.object.select_all(action="DESELECT")
    selected = next(o for o in bpy.context.scene.objects if o.material_slots[0].material.name == "Selected")
    selected.select_set(True)
    bpy.context.view_layer.objects.active = selected
    other = bpy.data.scenes.new("Other scene")
    mesh = bpy.data.meshes.new("elsewhere")
    mesh.materials.append(materials["Elsewhere"])
    other.collection.objects.link(bpy.data.objects.new("Elsewhere", mesh))
    materials["Orphan"].use_fake_user = True

    def converted():
        return sorted(name for name, m in materials.items() if "Principled BSDF (EEVEE)" in m.node_tree.nodes)
    for scope, expected in (("SELECTED", ["Selected"]), ("SCENE", ["In scene", "Selected"]),
                            ("ALL", sorted(names))):
        assert bpy.ops.compensated_pbr.convert_materials(scope=scope) == {"FINISHED"}
        assert converted() == expected, scope
        assert bpy.ops.compensated_pbr.restore_materials(scope="ALL") == {"FINISHED"}
        assert converted() == []
    with bpy.context.temp_override(material=materials["In scene"]):  # the Properties editor's material
        assert bpy.ops.compensated_pbr.convert_materials(scope="ACTIVE") == {"FINISHED"}
    assert converted() == ["In scene"]
    with bpy.context.temp_override(material=materials["In scene"]):
        bpy.ops.compensated_pbr.restore_materials(scope="ACTIVE")
    assert converted() == []
    # from a script: the active object's active material
    assert bpy.ops.compensated_pbr.convert_materials(scope="ACTIVE") == {"FINISHED"}
    assert converted() == ["Selected"]


def layered_material(name, roughness=0.5, displacement=True):
    """Shader-combining graphs as artists build them: a texture-driven Mix of gold and a red
    dielectric, added to a dim emission through a reroute, inside a frame, mixed again with a
    grey Principled (nested), with displacement on the output (optional: EEVEE 4.2 bumps
    differently from Cycles, which is not what a render of the material should measure)."""
    import bpy
    material = bpy.data.materials.new(name)
    if material.node_tree is None:
        material.use_nodes = True
    tree = material.node_tree
    output = tree.nodes["Material Output"]
    gold = tree.nodes["Principled BSDF"]
    gold.name = "Gold"
    gold.inputs["Base Color"].default_value = (1.0, 0.766, 0.336, 1.0)
    gold.inputs["Metallic"].default_value = 1.0
    red, grey = (tree.nodes.new("ShaderNodeBsdfPrincipled") for _ in range(2))
    red.name, grey.name = "Red", "Grey"
    red.inputs["Base Color"].default_value = (0.8, 0.05, 0.05, 1.0)
    grey.inputs["Base Color"].default_value = (0.5, 0.5, 0.5, 1.0)
    for node in (gold, red, grey):
        node.inputs["Roughness"].default_value = roughness
    noise = tree.nodes.new("ShaderNodeTexNoise")
    mix = tree.nodes.new("ShaderNodeMixShader")
    tree.links.new(noise.outputs["Fac"], mix.inputs["Fac"])
    tree.links.new(gold.outputs[0], mix.inputs[1])
    tree.links.new(red.outputs[0], mix.inputs[2])
    frame = tree.nodes.new("NodeFrame")
    mix.parent = frame
    emission = tree.nodes.new("ShaderNodeEmission")
    emission.inputs["Strength"].default_value = 0.05
    reroute = tree.nodes.new("NodeReroute")
    tree.links.new(mix.outputs[0], reroute.inputs[0])
    add = tree.nodes.new("ShaderNodeAddShader")
    tree.links.new(reroute.outputs[0], add.inputs[0])
    tree.links.new(emission.outputs[0], add.inputs[1])
    outer = tree.nodes.new("ShaderNodeMixShader")
    outer.inputs["Fac"].default_value = 0.3
    tree.links.new(add.outputs[0], outer.inputs[1])
    tree.links.new(grey.outputs[0], outer.inputs[2])
    tree.links.new(outer.outputs[0], output.inputs["Surface"])
    if displacement:
        bump = tree.nodes.new("ShaderNodeDisplacement")
        tree.links.new(noise.outputs["Fac"], bump.inputs["Height"])
        tree.links.new(bump.outputs[0], output.inputs["Displacement"])
    return material


def shader_source(socket):
    """(node name, output identifier) feeding ``socket``, through reroutes."""
    link = socket.links[0]
    while link.from_node.bl_idname == "NodeReroute":
        link = link.from_node.inputs[0].links[0]
    return link.from_node, link.from_socket.identifier


def test_shader_chains_get_eevee_s_own_path_and_restore_exactly(convert):
    material = layered_material("Layered")
    tree = material.node_tree
    before = snapshot(tree)
    report = convert.convert([material])
    assert report.converted == ["Layered"] and not report.notes
    assert snapshot(tree, leave_out=added(tree)) == before  # Cycles and the exporters read what they read
    found = outputs(tree)
    assert set(found) == {"ALL", "EEVEE"}
    for target, shaders in (("ALL", "ShaderNodeBsdfPrincipled"), ("EEVEE", "ShaderNodeGroup")):
        outer, _ = shader_source(found[target].inputs["Surface"])
        assert outer.bl_idname == "ShaderNodeMixShader" and outer.inputs["Fac"].default_value == pytest.approx(0.3)
        grey, _ = shader_source(outer.inputs[2])
        assert grey.bl_idname == shaders and grey.name.startswith("Grey")
        add, _ = shader_source(outer.inputs[1])
        assert add.bl_idname == "ShaderNodeAddShader"
        assert shader_source(add.inputs[1])[0].bl_idname == "ShaderNodeEmission"  # shared
        mix, _ = shader_source(add.inputs[0])
        assert mix.inputs["Fac"].links[0].from_node.bl_idname == "ShaderNodeTexNoise"  # the texture kept
        assert mix.parent is not None and mix.parent.bl_idname == "NodeFrame"
        for index, name in ((1, "Gold"), (2, "Red")):
            node, _ = shader_source(mix.inputs[index])
            assert node.bl_idname == shaders and node.name.startswith(name)
        assert found[target].inputs["Displacement"].links[0].from_node.bl_idname == "ShaderNodeDisplacement"
    convert.restore([material])
    assert snapshot(tree) == before and "cpbr_eevee_path" not in tree


def test_a_shader_group_between_principled_and_output_is_copied_for_eevee(convert):
    import bpy
    layer = bpy.data.node_groups.new("Two layers", "ShaderNodeTree")
    for name in ("Under", "Over"):
        layer.interface.new_socket(name, in_out="INPUT", socket_type="NodeSocketShader")
    layer.interface.new_socket("Shader", in_out="OUTPUT", socket_type="NodeSocketShader")
    inside = layer.nodes.new("NodeGroupInput"), layer.nodes.new("ShaderNodeMixShader"), layer.nodes.new("NodeGroupOutput")
    layer.links.new(inside[0].outputs["Under"], inside[1].inputs[1])
    layer.links.new(inside[0].outputs["Over"], inside[1].inputs[2])
    layer.links.new(inside[1].outputs[0], inside[2].inputs["Shader"])
    material = layered_material("Grouped layers")
    tree = material.node_tree
    group = tree.nodes.new("ShaderNodeGroup")
    group.node_tree = layer
    tree.links.new(tree.nodes["Gold"].outputs[0], group.inputs["Under"])
    tree.links.new(tree.nodes["Red"].outputs[0], group.inputs["Over"])
    tree.links.new(group.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    before = snapshot(tree)
    assert convert.convert([material]).converted == ["Grouped layers"]
    copy = outputs(tree)["EEVEE"].inputs["Surface"].links[0].from_node
    assert copy.bl_idname == "ShaderNodeGroup" and copy.node_tree == layer and copy != group
    assert [l.from_node.name for s in copy.inputs for l in s.links] == ["Gold (EEVEE)", "Red (EEVEE)"]
    assert [l.from_node.name for s in group.inputs for l in s.links] == ["Gold", "Red"]
    convert.restore([material])
    assert snapshot(tree) == before
