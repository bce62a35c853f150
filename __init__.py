"""Compensated PBR: energy-compensated GGX for EEVEE, matching Cycles' Multiscatter GGX."""


def register():
    from . import cli, lighting, nodes, scenes
    nodes.register()
    lighting.register()
    scenes.register()
    cli.register()


def unregister():
    from . import cli, lighting, nodes, scenes
    cli.unregister()
    scenes.unregister()
    lighting.unregister()
    nodes.unregister()
