"""Material Properties panel: convert and restore, the Compensation amount, which table,
variant and lobes the material uses, and the LUT's health with a repair button."""

import bpy
from bpy.app.translations import pgettext_iface as iface_

from . import identity, library, lobes, lut_image


class COMPENSATED_PBR_PT_material(bpy.types.Panel):
    bl_label = "Compensated PBR"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "material"

    @classmethod
    def poll(cls, context):
        return getattr(context, "material", None) is not None

    def draw(self, context):
        layout = self.layout
        material = context.material
        row = layout.row(align=True)
        row.operator("compensated_pbr.convert_materials", text=iface_("Convert")).scope = "ACTIVE"
        row.operator("compensated_pbr.restore_materials", text=iface_("Restore")).scope = "ACTIVE"
        nodes = library.group_nodes(material)
        if not nodes:
            layout.label(text=iface_("No Compensated PBR node in this material"))
            return
        for node in nodes:
            box = layout.box()
            box.label(text=node.label or node.name, icon="NODE_MATERIAL")
            box.prop(node.inputs["Compensation"], "default_value", text=iface_("Compensation"))
            variant = node.node_tree.get(identity.VARIANT, "?")
            box.label(text=iface_("Variant: {}").format(variant.replace("_", "-").title()))
            box.label(text=iface_("Lobes: {}").format(lobes.describe(library.carried(node.node_tree))))
            box.label(text=iface_("Group version {}, table format {}").format(
                node.node_tree.get(identity.VERSION), node.node_tree.get(identity.TABLE_FORMAT)))
            if identity.RESTORE not in node:
                box.label(text=iface_("Added by hand: Restore does not apply"), icon="INFO")
        problem = lut_image.cached_problem(lut_image.find_image())
        if problem:
            alert = layout.box()
            alert.alert = True
            alert.label(text=iface_("LUT problem: {}").format(problem), icon="ERROR")
            alert.operator("compensated_pbr.repair_lut", icon="FILE_REFRESH")


CLASSES = (COMPENSATED_PBR_PT_material,)
