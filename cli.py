"""``blender -b FILE.blend -c compensated_pbr SUBCOMMAND ...``: the add-on's commands for
pipelines, acting on the open file.

Exit codes: 0 success, 1 a check failed, 2 a usage error or unreadable input, 3 an internal error
(each error one line on stderr; an internal error's traceback goes into the report). Progress goes
to stderr, results to stdout; ``--report PATH`` writes one JSON document with everything a
machine needs. Every option writing a file (``--save``, ``--out``, ``--report``) makes the folders
it needs.
"""

import argparse
import json
import os
import sys
import traceback

import bpy

SUCCESS, CHECK_FAILED, USAGE, INTERNAL = 0, 1, 2, 3
COMMAND = "compensated_pbr"
EXIT_CODES = "Exit codes: 0 success, 1 a check failed, 2 a usage error or unreadable input, 3 an internal error."


class _HelpWithDefaults(argparse.HelpFormatter):
    """Each option's help ends with its default, where it has one."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.option_strings and action.default not in (None, False, argparse.SUPPRESS) and "default" not in text:
            text += " (default: %(default)s)"
        return text


class UsageError(Exception):
    """Bad arguments or input this command cannot use: exit 2 with the message."""


def main(argv):
    """Run one subcommand; returns the exit code."""
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse has printed the help (0) or the usage error (2)
        return exc.code if isinstance(exc.code, int) else USAGE
    try:
        status, result = args.run(args)
    except (UsageError, OSError) as exc:
        print(f"{COMMAND} {args.command}: {exc}", file=sys.stderr)
        status, result = USAGE, {"error": str(exc)}
    except Exception as exc:  # a fault of the add-on's, not of the input: said in one line, kept whole in the report
        print(f"{COMMAND} {args.command}: internal error: {type(exc).__name__}: {exc}"
              + ("" if args.report else " (--report PATH keeps the traceback)"), file=sys.stderr)
        status, result = INTERNAL, {"error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc()}
    if args.report:
        from .scenes.files import atomic_write
        document = {"command": args.command, "status": status, "file": bpy.data.filepath,
                    "blender": bpy.app.version_string, **result}
        atomic_write(_output_path(args.report), json.dumps(document, indent=1))
    return status


def _output_path(path):
    """``path`` made absolute (Blender's // is the .blend's folder), its folder made if missing."""
    path = os.path.abspath(bpy.path.abspath(path))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    return path


def _parser():
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--report", metavar="PATH", help="also write the result as one JSON document "
                                                         "(its folders made if missing)")
    parser = argparse.ArgumentParser(
        prog=f"blender -b FILE.blend -c {COMMAND}", description=f"Compensated PBR for pipelines. {EXIT_CODES}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="SUBCOMMAND")

    def command(name, run, text):
        sub = commands.add_parser(name, parents=[common], help=text, description=f"{text} {EXIT_CODES}",
                                  formatter_class=_HelpWithDefaults)
        sub.set_defaults(run=run)
        return sub

    for name, run, verb in (("convert", _convert, "Give EEVEE an energy-compensated twin of each Principled, Glossy, "
                                                  "Metallic, Glass, Refraction and Sheen BSDF (Cycles and exporters "
                                                  "read the "
                                                  "materials as before)"),
                            ("restore", _restore, "Take out what convert added")):
        sub = command(name, run, f"{verb}; exit 1 where a material is left untouched." if name == "convert"
                      else f"{verb}.")
        sub.add_argument("--scope", choices=("ALL", "SCENE"), default="ALL",
                         help="every local material, or those of the active scene")
        if name == "convert":
            from .nodes import group
            sub.add_argument("--variant", choices=tuple(group.VARIANTS), default="KULLA_CONTY",
                             help="; ".join(f"{key}: {text}" for key, text in group.VARIANTS.items()))
        sub.add_argument("--save", metavar="PATH",
                         help="write the result to PATH, its folders made if missing (the open file is "
                              "overwritten only when PATH is that file); without it nothing is written")
    command("check", _check, "Check the packed LUT and every Compensated PBR group; exit 1 "
                             "naming each problem.")
    sub = command("furnace", _furnace, "Furnace test of the presets or the file's materials; with "
                                       "--fail-above, exit 1 where the node is further off.")
    sub.add_argument("--materials", choices=("presets", "file"), default="presets",
                     help="the presets (white metal, gold, copper, white, grey and red dielectric, a coated "
                          "red), or the file's own materials, measured on copies")
    sub.add_argument("--world", choices=("white", "grey", "scene"), default="white",
                     help="a uniform world of 1 or 0.5, or the active scene's own world as it is")
    sub.add_argument("--engine", choices=("EEVEE", "CYCLES", "BOTH"), default="BOTH",
                     help="which engines render the grid")
    sub.add_argument("--steps", type=int, default=6, choices=range(2, 12), metavar="2..11",
                     help="roughness steps from 0 to 1")
    sub.add_argument("--eevee-samples", type=int, default=4, help="EEVEE's render samples")
    sub.add_argument("--cycles-samples", type=int, default=64, help="Cycles' render samples")
    sub.add_argument("--out", metavar="DIR", help="where furnace.csv/json/png go, made if missing "
                                                  "(default: a furnace/ folder next to the .blend)")
    _fail_above(sub, "a Compensated PBR sphere's largest per-channel error against its expected "
                     "value (the world's value for white presets in a uniform world, else Cycles' "
                     "Multiscatter GGX)")
    sub = command("lookdev", _lookdev, "EEVEE against Cycles from the active camera; with "
                                       "--fail-above, exit 1 where they differ more.")
    sub.add_argument("--out", metavar="DIR", help="where the images and lookdev.json go, made if missing "
                                                  "(default: a lookdev/ folder next to the .blend)")
    sub.add_argument("--samples", type=int, default=128, help="Cycles' render samples")
    sub.add_argument("--eevee-samples", type=int, default=16, help="EEVEE's render samples")
    sub.add_argument("--match-lighting", action="store_true",
                     help="set EEVEE's lighting up from the scene first (on the comparison's copy)")
    sub.add_argument("--split", action="store_true",
                     help="also split the difference into the lamps' and world's light on each surface alone "
                          "and the light between objects")
    sub.add_argument("--ladder", action="store_true",
                     help="also time EEVEE as set, matched, and matched at 4x the samples, each against "
                          "the same Cycles render (ladder.csv)")
    _fail_above(sub, "the mean relative luminance difference, overall or of any material")
    return parser


def _fail_above(sub, what):
    sub.add_argument("--fail-above", type=float, metavar="PERCENT", help=f"exit 1 where {what} "
                                                                           "exceeds PERCENT")


def _progress(text):
    print(f"{COMMAND}: {text}", file=sys.stderr, flush=True)


def _run(job):
    """Every step of ``job`` (``jobs``), each said on stderr; its result."""
    from . import jobs
    return jobs.run(job, lambda done, total, what: _progress(f"{what} ({done + 1}/{total})"))


def _materials(scope):
    from .nodes import convert
    return convert.materials_in_scope(bpy.context, scope)


def _save(path):
    """Write the open file's current state to ``path``, leaving the open file's own path
    (and the file on disk) as they were; None without ``path``."""
    if not path:
        print("not saved (no --save)")
        return None
    path = _output_path(path)
    try:
        bpy.ops.wm.save_as_mainfile(filepath=path, copy=path != os.path.abspath(bpy.data.filepath or "."))
    except RuntimeError as exc:
        raise UsageError(f"cannot save to {path}: {exc}") from None
    print(f"saved: {path}")
    return path


def _conversion_result(report, done):
    for name in done:
        print(f"{'converted' if done is report.converted else 'restored'}: {name}")
    for name, why in report.skipped:
        print(f"left untouched: {name}: {why}")
    for note in report.notes:
        print(f"note: {note}")
    return {"materials": list(done), "skipped": [{"material": n, "reason": why} for n, why in report.skipped],
            "notes": list(report.notes)}


def _convert(args):
    from .nodes import convert
    report = convert.convert(_materials(args.scope), args.variant)
    result = _conversion_result(report, report.converted)
    result["saved"] = _save(args.save)
    return (CHECK_FAILED if report.skipped else SUCCESS), result


def _restore(args):
    from .nodes import convert
    report = convert.restore(_materials(args.scope))
    result = _conversion_result(report, report.restored)
    result["saved"] = _save(args.save)
    return (CHECK_FAILED if report.skipped else SUCCESS), result


def _check(args):
    from .nodes import identity, library, lut_image
    image = lut_image.find_image()
    groups = [tree for tree in bpy.data.node_groups if identity.is_local(tree)]
    if image is None and not groups:
        print("no Compensated PBR group or LUT in this file: nothing to check")
        return SUCCESS, {"problems": [], "groups": []}
    problems = []
    lut_problem = lut_image.problem(image)
    if lut_problem:
        problems.append(f"LUT: {lut_problem}")
    for tree in groups:
        reason = library.stale_reason(tree, image)
        if reason:
            problems.append(f"group '{tree.name}': {reason}")
    for problem in problems:
        print(f"problem: {problem}")
    if not problems:
        print(f"ok: the LUT and {len(groups)} group(s)")
    return (CHECK_FAILED if problems else SUCCESS), {"problems": problems,
                                                     "groups": [tree.name for tree in groups]}


def _furnace(args):
    from . import preferences
    from .nodes import identity
    from .scenes import furnace_job, report
    materials, skipped = None, []
    if args.materials == "file":
        materials, skipped = furnace_job.measurable(
            [m for m in bpy.data.materials if m.library is None and not m.get(identity.FURNACE)])
        if not materials:
            raise UsageError("the file has no material the furnace can show (a Principled, Glossy, Metallic, Glass, "
                             "Refraction or Sheen BSDF, or a converted one)" + "".join(f"; {n}: {why}" for n, why in skipped))
    for name, why in skipped:
        print(f"left out: {name}: {why}")
    world = bpy.context.scene.world
    if args.world == "scene" and world is None:
        raise UsageError("--world scene: the scene has no world")
    engines = ["EEVEE", "CYCLES"] if args.engine == "BOTH" else [args.engine]
    directory = preferences.directory("furnace", args.out)
    _, _, _, rows, paths = _run(furnace_job.job(materials, args.steps, args.world.upper(), world, engines,
                                                args.eevee_samples, args.cycles_samples, directory))
    for (material, mode), engine_errors in _worst(rows, engines).items():
        shown = ", ".join(f"{e} {'-' if v is None else f'{v:.2%}'}" for e, v in engine_errors.items())
        print(f"{material} | {mode}: max error {shown}")
    result = {"paths": paths, "skipped": [{"material": n, "reason": why} for n, why in skipped],
              "spheres": rows}
    if args.fail_above is None:
        return SUCCESS, result
    judged = [row for row in rows if row["mode"] == "NODE" and row["error_R"] is not None]
    if not judged:
        raise UsageError("--fail-above: nothing to judge; coloured materials are judged against "
                         "Cycles' render, so render both engines (--engine BOTH)")
    failed = sorted((row for row in judged if report.row_error(row) > args.fail_above / 100),
                    key=report.row_error, reverse=True)
    for row in failed[:10]:
        print(f"FAIL {row['material']} ({row['engine']}, roughness {row['roughness']}, "
              f"{row['band']}): {report.row_error(row):.2%} > {args.fail_above}%")
    print(f"{len(failed)} of {len(judged)} Compensated PBR readings above {args.fail_above}%")
    result["failed"] = failed
    return (CHECK_FAILED if failed else SUCCESS), result


def _worst(rows, engines):
    """{(material, mode label): {engine: worst |error| or None}} in the rows' order."""
    from .scenes import furnace, report
    per_engine = {engine: report.worst_errors(rows, engine) for engine in engines}
    keys = dict.fromkeys((row["material"], row["mode"]) for row in rows)
    return {(material, furnace.MODES[mode]): {e: per_engine[e].get((material, mode)) for e in engines}
            for material, mode in keys}


def _noise_and_blocks(values, block):
    """The block figures and the reference's noise floor of one row, where measured."""
    text = ""
    if values.get("block_mean") is not None:
        text += f"; per {block}x{block} block mean {values['block_mean']:.2%}, signed {values['block_signed']:+.2%}"
    if values.get("noise") is not None:
        text += f"; Cycles' noise floor {values['noise']:.2%} per pixel"
        if values.get("block_noise") is not None:
            text += f", {values['block_noise']:.2%} per block"
    return text


def _lookdev(args):
    from . import preferences
    from .lighting import world
    from .scenes import lookdev
    scene = bpy.context.scene
    if scene.camera is None:
        raise UsageError(f"scene '{scene.name}' has no active camera to compare from")
    directory = preferences.directory("lookdev", args.out)
    _progress(f"rendering '{scene.name}' in EEVEE ({args.eevee_samples} samples) and Cycles "
              f"({args.samples} samples)")
    try:
        everything = lookdev.compare(scene, directory, args.eevee_samples, args.samples,
                                     match_lighting=args.match_lighting, split=args.split, ladder=args.ladder)
    except world.LightingError as error:
        raise UsageError(f"lighting not matched, nothing rendered: {error}") from None
    stats = everything["eevee"]
    rows = [("overall", stats["overall"])] + list(stats["materials"].items())
    for name, values in rows:
        if values["mean"] is not None:
            print(f"{name}: mean {values['mean']:.2%}, 95th percentile {values['p95']:.2%}, signed {values['signed']:+.2%}"
                  + _noise_and_blocks(values, lookdev.BLOCK))
            if "paths_words" in values:
                print(f"  {values['paths_words']}")
    for share, values in everything.get("split", {}).items():
        print(f"{share.replace('_', ' ')} share: mean {values['overall']['mean']:.2%}"
              + _noise_and_blocks(values["overall"], lookdev.BLOCK))
    for line in lookdev.summary(everything)["ladder"]:
        print(line)
    print(f"wrote {directory}")
    result = {"directory": directory, "eevee": stats, "split": everything.get("split"),
              "ladder": everything.get("ladder")}
    if args.fail_above is None:
        return SUCCESS, result
    failed = [name for name, values in rows
              if values["mean"] is not None and values["mean"] > args.fail_above / 100]
    for name in failed:
        print(f"FAIL {name}: mean difference above {args.fail_above}%")
    result["failed"] = failed
    return (CHECK_FAILED if failed else SUCCESS), result


_handle = None


def register():
    global _handle
    _handle = bpy.utils.register_cli_command(COMMAND, main)


def unregister():
    global _handle
    bpy.utils.unregister_cli_command(_handle)
    _handle = None
