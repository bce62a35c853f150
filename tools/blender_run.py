"""Run SCRIPT [ARGS] inside headless Blender, as ``blender -b --python SCRIPT`` would with
the extension installed: the zip named by $CPBR_EXTENSION_ZIP (if any) is installed and
enabled first, in the isolated user profile that ./dev sets up. Exits with SCRIPT's code.
"""

import os
import runpy
import sys
import traceback

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # also under blender --python
from common import ADDON  # noqa: E402


def script_args():
    argv = sys.argv
    return argv[argv.index("--") + 1:] if "--" in argv else argv[1:]


def install_extension(path):
    bpy.ops.extensions.package_install_files(filepath=path, repo="user_default",
                                             enable_on_install=True)
    if ADDON not in bpy.context.preferences.addons:
        raise RuntimeError(f"installing {path} did not enable the extension")


def main():
    args = script_args()
    if not args:
        print("usage: blender_run.py SCRIPT [ARGS...]", file=sys.stderr)
        return 2
    zip_path = os.environ.get("CPBR_EXTENSION_ZIP")
    if zip_path:
        install_extension(zip_path)
    sys.argv = args
    sys.path.insert(0, os.path.dirname(os.path.abspath(args[0])))  # as Python does for a script
    try:
        runpy.run_path(args[0], run_name="__main__")
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except Exception:
        traceback.print_exc()
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
