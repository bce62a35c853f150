"""Setting the user's EEVEE up to light a scene as Cycles does (Match Cycles Lighting): the
world read (``world``) and analysed (``analysis``, numpy only), the settings chosen with their
reasons and applied (``settings``). The one part of the add-on that changes the user's render
settings; ``scenes`` builds scenes of its own to measure materials."""

import bpy

from . import operators


def register():
    for cls in operators.CLASSES:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(operators.CLASSES):
        bpy.utils.unregister_class(cls)
