"""Everything Blender-facing: the node group, the LUT image, operators and menus."""

import bpy

from . import menus, operators


def register():
    for cls in operators.CLASSES:
        bpy.utils.register_class(cls)
    menus.register()


def unregister():
    menus.unregister()
    for cls in reversed(operators.CLASSES):
        bpy.utils.unregister_class(cls)
