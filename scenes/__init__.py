"""Scenes the add-on builds of its own to measure materials: the furnace grid, the lookdev
comparison, their renders and readouts. Nothing here changes the user's scene."""

import bpy

from . import operators, ui


def register():
    for cls in operators.CLASSES + ui.CLASSES:
        bpy.utils.register_class(cls)
    for menu, draw in ui.MENUS:
        menu.append(draw)


def unregister():
    for menu, draw in ui.MENUS:
        menu.remove(draw)
    for cls in reversed(operators.CLASSES + ui.CLASSES):
        bpy.utils.unregister_class(cls)
