"""Compensated PBR: energy-compensated GGX for EEVEE, matching Cycles' Multiscatter GGX."""


def register():
    from . import nodes
    nodes.register()


def unregister():
    from . import nodes
    nodes.unregister()
