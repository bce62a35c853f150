"""Compensated PBR: energy-compensated GGX for EEVEE, matching Cycles' Multiscatter GGX."""


def register():
    import bpy
    from . import cli, lighting, nodes, preferences, scenes
    for cls in preferences.CLASSES:
        bpy.utils.register_class(cls)
    nodes.register()
    lighting.register()
    scenes.register()
    cli.register()


def unregister():
    import bpy
    from . import cli, lighting, nodes, preferences, scenes
    cli.unregister()
    scenes.unregister()
    lighting.unregister()
    nodes.unregister()
    for cls in reversed(preferences.CLASSES):
        bpy.utils.unregister_class(cls)
