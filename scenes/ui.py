"""The add-on's submenu of the Render menu, and its panel in the Render Properties: the furnace
test, the lookdev comparison and matched lighting, with the scene's last lookdev figures and, in a
furnace scene, its readout as a table."""

import json

import bpy
from bpy.app.translations import pgettext_iface as iface_

from ..lighting.operators import COMPENSATED_PBR_OT_match_cycles_lighting, COMPENSATED_PBR_OT_restore_lighting
from ..nodes import identity
from .operators import COMPENSATED_PBR_OT_furnace_scene, COMPENSATED_PBR_OT_lookdev_compare


def draw_entries(layout):
    """The add-on's four measuring entries, as the submenu and the panel both show them."""
    layout.operator(COMPENSATED_PBR_OT_furnace_scene.bl_idname, icon="SHADING_RENDERED").render = "BOTH"
    layout.operator(COMPENSATED_PBR_OT_lookdev_compare.bl_idname, icon="IMAGE_REFERENCE")
    layout.operator(COMPENSATED_PBR_OT_match_cycles_lighting.bl_idname, icon="LIGHT_SUN")
    layout.operator(COMPENSATED_PBR_OT_restore_lighting.bl_idname, icon="LOOP_BACK")


class COMPENSATED_PBR_MT_render(bpy.types.Menu):
    bl_label = "Compensated PBR"

    def draw(self, context):
        draw_entries(self.layout)


def draw_render_menu(self, context):
    self.layout.separator()
    self.layout.menu(COMPENSATED_PBR_MT_render.__name__)


class COMPENSATED_PBR_PT_render(bpy.types.Panel):
    bl_label = "Compensated PBR"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"

    def draw(self, context):
        layout = self.layout
        draw_entries(layout.column(align=True))
        lookdev = context.scene.get(identity.LOOKDEV)
        if lookdev:
            data = json.loads(lookdev)
            layout.label(text=iface_("Lookdev, mean difference from Cycles"))
            grid = layout.grid_flow(row_major=True, columns=len(data["labels"]) + 1, even_columns=False)
            grid.label(text="")
            for label in data["labels"]:
                grid.label(text=label)
            grid.label(text=iface_("overall"))
            for _, mean in data["overall"]:
                grid.label(text=f"{100 * mean:.1f}%")
            if "noise" in data:
                grid.label(text=iface_("Cycles' noise"))
                for _, noise in data["noise"]:
                    grid.label(text="-" if noise is None else f"{100 * noise:.1f}%")
            for name, *means in data["materials"]:
                grid.label(text=name)
                for mean in means:
                    grid.label(text=f"{100 * mean:.1f}%")
            if data.get("ladder"):
                layout.label(text=iface_("Accuracy against time (per 8 x 8 block)"))
                for line in data["ladder"]:
                    layout.label(text=f"    {line}")
            if data.get("paths"):
                layout.label(text=iface_("Which light differs (EEVEE against Cycles)"))
                for name, words in data["paths"]:
                    box = layout.column(align=True)
                    box.label(text=name)
                    for phrase in words.split("; "):
                        box.label(text=f"    {phrase}")
        readout = context.scene.get(identity.READOUT)
        if not readout:
            return
        data = json.loads(readout)
        layout.label(text=iface_("Worst error per row ({}, tolerance {:.0%})").format(
            data["engine"], data["tolerance"]))
        grid = layout.grid_flow(row_major=True, columns=3, even_columns=False)
        for material, mode, error in data["worst"]:
            flagged = error > data["tolerance"]
            grid.label(text=material)
            grid.label(text=mode.replace("_", " ").title())
            grid.label(text=f"{100 * error:.1f}%", icon="ERROR" if flagged else "CHECKMARK")


CLASSES = (COMPENSATED_PBR_MT_render, COMPENSATED_PBR_PT_render)
MENUS = ((bpy.types.TOPBAR_MT_render, draw_render_menu),)
