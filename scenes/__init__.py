"""Scenes the add-on builds to measure materials: the furnace grid, its renders, readouts."""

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
