"""``./dev run tools/cli.py [FILE.blend] SUBCOMMAND [ARGS]``: what
``blender -b FILE.blend -c compensated_pbr SUBCOMMAND [ARGS]`` does, for the bpy module,
which has no ``-c``: open the file, run the add-on's command, exit with its code."""

import importlib
import sys

import bpy

ADDON = "bl_ext.user_default.compensated_pbr"

args = sys.argv[1:]
if args and args[0].endswith(".blend"):
    bpy.ops.wm.open_mainfile(filepath=args.pop(0))
sys.exit(importlib.import_module(ADDON + ".cli").main(args))
