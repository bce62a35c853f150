"""Material Properties panel: convert and restore, the Compensation amount, the variant and lobes
EEVEE draws each BSDF node with, and the LUT's health with a repair button."""

import bpy
from bpy.app.translations import pgettext_iface as iface_

from . import group, identity, library, lobes, lut_image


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
            layout.label(text=iface_("EEVEE draws this material itself"))
            return
        for node in nodes:
            box = layout.box()
            box.label(text=node.get(identity.TWIN_OF, node.label or node.name), icon="NODE_MATERIAL")
            box.prop(node.inputs["Compensation"], "default_value", text=iface_("Compensation"))
            variant = node.node_tree.get(identity.VARIANT, "?")
            box.label(text=iface_("Variant: {}").format(group.VARIANT_LABELS.get(variant, variant)))
            box.label(text=iface_("Lobes: {}").format(lobes.describe(library.carried(node.node_tree))))
            if library.is_legacy(node.node_tree):
                box.label(text=iface_("Converted by 0.1.0: Convert again to upgrade"), icon="INFO")
        problem = lut_image.cached_problem(lut_image.find_image())
        if problem:
            alert = layout.box()
            alert.alert = True
            alert.label(text=iface_("LUT problem: {}").format(problem), icon="ERROR")
            alert.operator("compensated_pbr.repair_lut", icon="FILE_REFRESH")


CLASSES = (COMPENSATED_PBR_PT_material,)
