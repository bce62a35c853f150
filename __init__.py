"""Compensated PBR: energy-compensated GGX for EEVEE, matching Cycles' Multiscatter GGX."""


def register():
    from . import cli, nodes, scenes
    nodes.register()
    scenes.register()
    cli.register()


def unregister():
    from . import cli, nodes, scenes
    cli.unregister()
    scenes.unregister()
    nodes.unregister()
