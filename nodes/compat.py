"""Every difference between the supported Blender versions (4.2 LTS to 5.3), in one place,
except the EXR output switch, which is in pixels.py: that file must also load in a
Blender without the add-on."""

import bpy

from ..luts import shading, thin_film

VERSION = bpy.app.version

# EEVEE draws a refraction closure of colour t (it squares it, for a solid's two interfaces) beside
# a diffuse closure of colour d, in a white furnace: from 4.5 on as t t (a_t + a_d) / a_t, a the
# mean of a colour (the two share a closure slot, drawn by mean weight); on 4.2 as 2 t t, d black
# or not (drawn half and half). Measured: t 0.5 beside d 0.2 reads 0.55 on 4.5 to 5.3, 0.70 on 4.2.
EEVEE_SHARES_REFRACTION_BY_WEIGHT = VERSION >= (4, 5, 0)

# The sensitivity curves Cycles' thin film integrates against: Belcour & Barla's XYZ fit before
# 5.0, tabulated Rec.709 curves from 5.0 (mirror renders: within 2e-6 of the first on 4.2 and
# 4.5, 5e-4 of the second on 5.0 and 5.3; luts/thin_film.py).
THIN_FILM_SENSITIVITY = thin_film.XYZ_FIT if VERSION < (5, 0, 0) else thin_film.REC709_FIT
# Cycles films the Principled's (and the Metallic BSDF's) metal from 5.0; 4.2 and 4.5 render it bare
# (mirror renders: 4.5 within 3e-6 of the bare F82 metal, 5.0 and 5.3 within 2e-3 of
# luts/thin_film.metal_reflectance)
CYCLES_FILMS_METALS = VERSION >= (5, 0, 0)

# What Cycles' rough solid glass loses inside at high IOR (luts/shading.GLASS_CYCLES_LOSS), fitted
# to white solids on 4.2.23 and 5.3.0: 5.3's holds all light at IOR 1.5, 4.2's loses 2% there, as
# 4.5 and 5.0 do (their white Glass BSDF reads as 4.2's); 5.1 and 5.2 are not measured
GLASS_CYCLES_LOSS = shading.GLASS_CYCLES_LOSS["5.3" if VERSION >= (5, 3, 0) else "4.2"]

# Cycles' Principled Diffuse Roughness: Fujii's Oren-Nayar with EON's multiple scattering
# (luts/diffuse.py) from 5.1 on; its furnace albedo at N.V 0.985 and 0.6 within 5e-4 of the
# maths on 5.3 (grey 0.2-1, roughness 0.5 and 1). 4.5 and 5.0 read darker (grey 0.2 at roughness
# 1: 0.78 of rho at the centre, 5.3 0.82) by a model not identified, so there the node leaves
# the diffuse as EEVEE draws it.
CYCLES_DIFFUSE_IS_EON = VERSION >= (5, 1, 0)

# Cycles' Random Walk subsurface as luts/subsurface.py fits it (5.3's) from 5.2 on: a sphere of
# base (0.9, 0.5, 0.3), no specular, the default radius x 0.05 reads (0.947, 0.494, 0.292) on 5.2
# and 5.3, (0.907, 0.492, 0.291) on 5.0 and 5.1, (0.906, 0.493, 0.300) on 4.2 (Cycles 256, disc
# means). Before 5.2 the node leaves that walk's colour as EEVEE's; the skin walk reads the same
# on every release (within 0.5%).
CYCLES_RANDOM_WALK_AS_FITTED = VERSION >= (5, 2, 0)

# The Principled's declared Subsurface Anisotropy range (what its slider offers): [0, 1] on 4.2, 4.5
# and 5.0, [-1, 1] on 5.3 (read from each release's declaration; 5.1 and 5.2 not measured).
SUBSURFACE_ANISOTROPY_RANGE = (-1.0, 1.0) if VERSION >= (5, 3, 0) else (0.0, 1.0)

# The longest data-block name: 63 bytes before 5.0, 255 from 5.0.
MAX_ID_NAME = 63 if VERSION < (5, 0, 0) else 255

# The Metallic BSDF is new in 4.3 (4.2 has none to convert).
HAS_METALLIC_BSDF = hasattr(bpy.types, "ShaderNodeBsdfMetallic")

# EEVEE's engine id is BLENDER_EEVEE_NEXT in 4.2 and BLENDER_EEVEE from 4.3 on.
EEVEE_ENGINE = next(item.identifier for item in
                    bpy.types.RenderSettings.bl_rna.properties["engine"].enum_items
                    if item.identifier.startswith("BLENDER_EEVEE"))


def enable_node_tree(idblock):
    """Give a material, world or light its node tree. ``use_nodes`` is deprecated from 5.0,
    where every material and world has a tree; before 5.0 it must be switched on, and so must a
    light's in 5.0 (5.0.1: a new light's tree is None; 5.3.0: it has one)."""
    if VERSION < (5, 0, 0) or idblock.node_tree is None:
        idblock.use_nodes = True
    return idblock.node_tree


def new_material(name):
    material = bpy.data.materials.new(name)
    enable_node_tree(material)
    return material


def new_world(name):
    world = bpy.data.worlds.new(name)
    enable_node_tree(world)
    return world


def new_socket(tree, name, in_out, socket_type, subtype=None, parent=None):
    """A group interface socket (in the panel ``parent``); float subtypes are a property of the
    socket since 4.0."""
    socket = tree.interface.new_socket(name, in_out=in_out, socket_type=socket_type, parent=parent)
    if subtype:
        socket.subtype = subtype
    return socket


# EEVEE effect switches a measurement turns off. Fast GI is use_gtao in 4.2 and
# use_fast_gi from 4.3; the rest are absent from some releases, so each is set if present.
EEVEE_EFFECT_SWITCHES = ("use_shadows", "use_raytracing", "use_fast_gi", "use_gtao",
                         "use_bloom", "use_ssr", "use_volumetric_shadows")


def disable_eevee_effects(eevee):
    for name in EEVEE_EFFECT_SWITCHES:
        if hasattr(eevee, name):
            setattr(eevee, name, False)



def action_fcurves(action, slot):
    """The F-curves of ``action`` for ``slot``: layered actions (4.4 and later) keep them per
    slot in channel bags; older actions list them directly (and have no slots)."""
    if action is None:
        return []
    if getattr(action, "layers", None):
        return [fcurve for layer in action.layers for strip in layer.strips
                for fcurve in (strip.channelbag(slot).fcurves if slot and strip.channelbag(slot) else [])]
    return list(getattr(action, "fcurves", ()))


def new_fcurve(action, slot, data_path, index, group):
    """A new F-curve of ``action`` for ``slot``: layered actions (4.4 and later) keep curves per
    slot in a strip's channel bag, in the channel group ``group`` from 5.0 on (a group emptied by
    a node's removal goes with it there); older actions keep them directly, with no group (4.2.23
    crashes making a curve in a group whose curves a node's removal freed)."""
    if getattr(action, "layers", None):
        bag = action.layers[0].strips[0].channelbag(slot, ensure=True)
        if "group_name" in bag.fcurves.bl_rna.functions["new"].parameters:
            return bag.fcurves.new(data_path, index=index, group_name=group)
        return bag.fcurves.new(data_path, index=index)
    return action.fcurves.new(data_path, index=index)


def remove_fcurve(action, slot, fcurve):
    """Remove ``fcurve`` from ``action`` (its ``slot``'s channel bag on 4.4 and later)."""
    if getattr(action, "layers", None):
        for layer in action.layers:
            for strip in layer.strips:
                bag = strip.channelbag(slot) if slot else None
                if bag is not None and any(c == fcurve for c in bag.fcurves):
                    bag.fcurves.remove(fcurve)
                    return
        return
    action.fcurves.remove(fcurve)


def animation_actions(animation_data):
    """(action, slot) of the active action and of every NLA strip; no slot before 4.4."""
    pairs = [(animation_data.action, getattr(animation_data, "action_slot", None))]
    pairs += [(strip.action, getattr(strip, "action_slot", None))
              for track in animation_data.nla_tracks for strip in track.strips]
    return [(action, slot) for action, slot in pairs if action is not None]


def copy_actions(animation_data):
    """Give a copied ID its own actions (active and NLA strips', keeping their slots on 4.4+),
    so that re-pointing its curves leaves the original's animation as it was."""
    if animation_data is None:
        return
    holders = [animation_data] + [strip for track in animation_data.nla_tracks for strip in track.strips]
    for holder in holders:
        if holder.action is None:
            continue
        slot = getattr(holder, "action_slot", None)
        holder.action = holder.action.copy()
        if slot is not None:
            holder.action_slot = next(s for s in holder.action.slots if s.identifier == slot.identifier)


def set_equirectangular(camera):
    """A panoramic camera's projection: on the camera from 4.x's Cycles settings on, kept in
    ``camera.cycles`` by older releases."""
    if hasattr(camera, "panorama_type"):
        camera.panorama_type = "EQUIRECTANGULAR"
    else:
        camera.cycles.panorama_type = "EQUIRECTANGULAR"
