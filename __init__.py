"""Compensated PBR: energy-compensated GGX for EEVEE, matching Cycles' Multiscatter GGX."""


def register():
    from . import nodes, scenes
    nodes.register()
    scenes.register()


def unregister():
    from . import nodes, scenes
    scenes.unregister()
    nodes.unregister()
