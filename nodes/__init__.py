"""Everything Blender-facing about the material: the node group, the LUT image,
operators, menus and the material panel."""

import bpy

from . import handlers, menus, operators, ui


def register():
    for cls in operators.CLASSES + ui.CLASSES:
        bpy.utils.register_class(cls)
    menus.register()
    handlers.register()


def unregister():
    handlers.unregister()
    menus.unregister()
    for cls in reversed(operators.CLASSES + ui.CLASSES):
        bpy.utils.unregister_class(cls)
