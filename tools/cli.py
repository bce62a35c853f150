"""``./dev run tools/cli.py [FILE.blend] SUBCOMMAND [ARGS]``: what
``blender -b FILE.blend -c compensated_pbr SUBCOMMAND [ARGS]`` does, for the bpy module,
which has no ``-c``: open the file, run the add-on's command, exit with its code."""

import sys

import bpy
from common import addon_module


args = sys.argv[1:]
if args and args[0].endswith(".blend"):
    bpy.ops.wm.open_mainfile(filepath=args.pop(0))
sys.exit(addon_module("cli").main(args))
