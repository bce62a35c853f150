"""Emission, beneath the coat (Cycles' Principled dims it by what the coat takes)."""

from . import Layer, weighted


def layer(b, s, above):
    if "emission" not in s.lobes:
        return None
    b.frame("Emission")
    color = weighted(b, s.emission, above.reaching, "emission colour")
    return Layer([b.node("ShaderNodeEmission", "Emission", {"Color": color, "Strength": 1.0}).outputs[0]])
