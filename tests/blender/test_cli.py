"""The pipeline commands (``blender -b FILE -c compensated_pbr ...``), called as Blender
calls them: ``cli.main(argv)`` on the open file, judged by exit code and output."""

import importlib
import json

import bpy
import numpy as np
import pytest

from conftest import ADDON
from test_convert import snapshot

SUBCOMMANDS = ("convert", "restore", "check", "furnace", "lookdev")


@pytest.fixture
def cli(addon, empty_file):
    return importlib.import_module(ADDON + ".cli")


def principled(name, color, metallic, roughness):
    material = bpy.data.materials.new(name)
    if material.node_tree is None:  # before 5.0
        material.use_nodes = True
    node = material.node_tree.nodes["Principled BSDF"]
    node.inputs["Base Color"].default_value = (*color, 1.0)
    node.inputs["Metallic"].default_value = metallic
    node.inputs["Roughness"].default_value = roughness
    material.use_fake_user = True
    return material


@pytest.fixture
def source_file(cli, tmp_path):
    """A saved file of a rough gold and a red dielectric, not converted."""
    principled("Rough gold", (1.0, 0.766, 0.336), 1.0, 0.8)
    principled("Red dielectric", (0.8, 0.05, 0.05), 0.0, 0.4)
    path = str(tmp_path / "asset.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    return path


def trees(path):
    bpy.ops.wm.open_mainfile(filepath=path)
    return {m.name: snapshot(m.node_tree) for m in bpy.data.materials}


def test_convert_save_writes_a_converted_copy_and_leaves_the_source(cli, source_file, tmp_path, capsys):
    before = trees(source_file)
    target = str(tmp_path / "converted.blend")
    report = tmp_path / "convert.json"
    assert cli.main(["convert", "--save", target, "--report", str(report)]) == 0
    out = capsys.readouterr().out
    assert "converted: Rough gold" in out and "converted: Red dielectric" in out
    assert bpy.data.filepath == source_file  # the open file stays the source
    document = json.loads(report.read_text())
    assert document["status"] == 0 and sorted(document["materials"]) == ["Red dielectric", "Rough gold"]
    assert document["saved"] == target and document["skipped"] == []
    assert trees(source_file) == before  # nothing written over the source
    bpy.ops.wm.open_mainfile(filepath=target)
    for material in bpy.data.materials:  # each Principled with its twin beside it
        assert "Principled BSDF (EEVEE)" in material.node_tree.nodes, material.name
    assert cli.main(["restore", "--save", str(tmp_path / "restored.blend")]) == 0
    assert trees(str(tmp_path / "restored.blend")) == before


def test_convert_exits_1_naming_what_it_left(cli, capsys, tmp_path):
    principled("Glass", (1, 1, 1), 0.0, 0.1)
    library = str(tmp_path / "library.blend")
    bpy.data.libraries.write(library, {bpy.data.materials["Glass"]})
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(library, link=True) as (source, target):
        target.materials = ["Glass"]  # linked from a library: refused
    principled("Gold", (1.0, 0.766, 0.336), 1.0, 0.5)
    assert cli.main(["convert"]) == 1
    out = capsys.readouterr().out
    assert "converted: Gold" in out
    assert "left untouched: Glass: linked from a library" in out
    assert "not saved (no --save)" in out


def test_check_passes_a_good_file_and_fails_a_zeroed_lut(cli, source_file, tmp_path, capsys):
    assert cli.main(["check"]) == 0
    assert "nothing to check" in capsys.readouterr().out
    assert cli.main(["convert", "--save", source_file]) == 0  # PATH is the open file: saved in place
    bpy.ops.wm.open_mainfile(filepath=source_file)
    assert cli.main(["check"]) == 0
    assert "ok: the LUT and 2 group(s)" in capsys.readouterr().out  # dielectric, metal
    image = importlib.import_module(ADDON + ".nodes.lut_image").find_image()
    image.pixels.foreach_set(np.zeros(len(image.pixels), dtype=np.float32))
    image.pack()  # the zeroed pixels are what the file now carries
    bpy.ops.wm.save_mainfile()
    bpy.ops.wm.open_mainfile(filepath=source_file)
    report = tmp_path / "check.json"
    assert cli.main(["check", "--report", str(report)]) == 1
    assert "problem: LUT: 'Compensated PBR LUT' was replaced" in capsys.readouterr().out
    assert json.loads(report.read_text())["problems"][0].startswith("LUT: ")


def test_check_names_an_edited_group(cli, source_file, capsys):
    cli.main(["convert"])
    tree = next(t for t in bpy.data.node_groups if "cpbr_version" in t)
    tree.nodes.new("ShaderNodeMath")
    assert cli.main(["check"]) == 1
    assert f"problem: group '{tree.name}': edited by hand" in capsys.readouterr().out


@pytest.mark.endpoints
def test_furnace_of_the_files_materials_is_judged_by_its_threshold(cli, source_file, tmp_path, capsys):
    cli.main(["convert", "--save", source_file])
    bpy.ops.wm.open_mainfile(filepath=source_file)
    out_dir = tmp_path / "furnace"
    args = ["furnace", "--materials", "file", "--steps", "2", "--cycles-samples", "16",
            "--out", str(out_dir)]
    assert cli.main(args + ["--fail-above", "50", "--report", str(tmp_path / "f.json")]) == 0
    data = json.loads((out_dir / "furnace.json").read_text())
    spheres = data["spheres"]
    assert {s["material"] for s in spheres} == {"Rough gold", "Red dielectric"}
    assert {s["mode"] for s in spheres} == {"GGX", "MULTI_GGX", "NODE"}
    assert {s["engine"] for s in spheres} == {"EEVEE", "CYCLES"}
    node = [s for s in spheres if s["mode"] == "NODE" and s["engine"] == "EEVEE"]
    assert len(node) == 2 * 2 * 2 and all(s["error_R"] is not None for s in node)
    assert max(abs(s[f"error_{c}"]) for s in node for c in "RGB") < 0.05
    assert json.loads((tmp_path / "f.json").read_text())["status"] == 0
    out = capsys.readouterr().out
    assert "Rough gold | Compensated PBR: max error EEVEE" in out and "0 of 16" in out
    # the built-in's rows are reported, not judged: its gold is further off than 0.001% too
    assert cli.main(args + ["--fail-above", "0.001"]) == 1
    out = capsys.readouterr().out
    assert "FAIL " in out and "of 16 Compensated PBR readings above 0.001%" in out


def test_furnace_without_a_reference_cannot_judge(cli, source_file, capsys):
    args = ["furnace", "--materials", "file", "--steps", "2", "--engine", "EEVEE", "--fail-above", "5"]
    assert cli.main(args) == 2
    assert "render both engines" in capsys.readouterr().err


def test_furnace_in_the_scenes_own_world_needs_one(cli, capsys):
    bpy.context.scene.world = None
    assert cli.main(["furnace", "--world", "scene"]) == 2
    assert "the scene has no world" in capsys.readouterr().err


def test_lookdev_needs_a_camera(cli, capsys):
    assert cli.main(["lookdev"]) == 2
    assert "has no active camera" in capsys.readouterr().err


def test_usage_errors_exit_2_with_a_message(cli, capsys):
    assert cli.main(["bogus"]) == 2
    assert "invalid choice: 'bogus'" in capsys.readouterr().err
    assert cli.main([]) == 2
    assert cli.main(["furnace", "--steps", "1"]) == 2
    assert cli.main(["furnace", "--materials", "file"]) == 2  # an empty file
    assert "no material the furnace can show" in capsys.readouterr().err


def test_every_option_writing_a_file_makes_the_folders_it_needs(cli, source_file, tmp_path):
    saved, report = tmp_path / "new" / "deeper" / "asset.blend", tmp_path / "reports" / "a" / "convert.json"
    assert cli.main(["convert", "--save", str(saved), "--report", str(report)]) == 0
    assert saved.is_file() and json.loads(report.read_text())["saved"] == str(saved)


def test_an_internal_error_exits_3_in_one_line_with_the_traceback_in_the_report(cli, source_file, tmp_path,
                                                                                 capsys, monkeypatch):
    convert = importlib.import_module(ADDON + ".nodes.convert")

    def broken(*_args):  # a fault of the add-on's own, not of the file or the arguments
        raise KeyError("a twin's socket")
    monkeypatch.setattr(convert, "convert", broken)
    report = tmp_path / "convert.json"
    assert cli.main(["convert", "--report", str(report)]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["compensated_pbr convert: internal error: KeyError: \"a twin's socket\""]
    document = json.loads(report.read_text())
    assert document["status"] == 3 and "Traceback" in document["traceback"] and "broken" in document["traceback"]
    assert cli.main(["convert"]) == 3
    assert "(--report PATH keeps the traceback)" in capsys.readouterr().err


@pytest.mark.parametrize("subcommand", SUBCOMMANDS)
def test_each_subcommand_has_help(cli, subcommand, capsys):
    assert cli.main([subcommand, "--help"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: blender -b FILE.blend -c compensated_pbr {subcommand}")
    assert "--report PATH" in out and "3 an internal error" in " ".join(out.split())
    sub = cli._parser()._subparsers._group_actions[0].choices[subcommand]
    for action in (a for a in sub._actions if a.dest != "help"):  # every option: what it does, its default
        assert action.help, f"{subcommand} {action.option_strings[0]} has no help"
        if action.default not in (None, False):
            assert f"(default: {action.default})" in " ".join(out.split()), (subcommand, action.dest)


def test_the_command_is_registered_once_across_disable_and_enable(addon, capfd):
    cli = importlib.import_module(ADDON + ".cli")
    assert cli._handle is not None
    for _ in range(3):
        bpy.ops.preferences.addon_disable(module=ADDON)
        assert cli._handle is None
        bpy.ops.preferences.addon_enable(module=ADDON)
    cli = importlib.import_module(ADDON + ".cli")
    assert cli._handle is not None
    assert "already registered" not in capfd.readouterr().err
