"""Operators: thin wrappers that call the functions in ``convert`` and ``lut_image``, report
what they did in plain words, and are undoable."""

import bpy
from bpy.app.translations import pgettext_iface as iface_
from bpy.props import EnumProperty

from .. import preferences
from . import convert, lut_image

SCOPES = (
    ("ACTIVE", "Active Material", "The active object's active material"),
    ("SELECTED", "Selected Objects", "Materials of the selected objects"),
    ("SCENE", "Scene", "Materials used in the active scene"),
    ("ALL", "All Materials", "Every local material in the file"),
)
VARIANT_ITEMS = preferences.VARIANT_ITEMS


def report_run(operator, report, verb):
    """Say what a convert or restore ``report`` did: CANCELLED with a warning when nothing changed,
    a warning naming what was left when something was, else INFO."""
    done = report.converted if verb == "Converted" else report.restored
    if not done:
        operator.report({"WARNING"}, iface_("Nothing changed: {}").format(report.summary(verb)))
        return {"CANCELLED"}
    operator.report({"WARNING"} if report.skipped else {"INFO"}, iface_(report.summary(verb)))
    return {"FINISHED"}


class COMPENSATED_PBR_OT_convert_materials(bpy.types.Operator):
    """Give EEVEE an energy-compensated twin of each Principled, Glossy, Metallic, Glass, Refraction, Sheen BSDF, your nodes kept"""

    bl_idname = "compensated_pbr.convert_materials"
    bl_label = "Convert to Compensated PBR"
    bl_options = {"REGISTER", "UNDO"}

    scope: EnumProperty(name="Scope", items=SCOPES, default="SELECTED")
    variant: EnumProperty(name="Variant", items=VARIANT_ITEMS, default="KULLA_CONTY")

    def execute(self, context):
        preferences.fill(self, {"variant": "variant"})
        return report_run(self, convert.convert(convert.materials_in_scope(context, self.scope), self.variant),
                          "Converted")


class COMPENSATED_PBR_OT_restore_materials(bpy.types.Operator):
    """Take out what Convert added: EEVEE renders your BSDF nodes itself again"""

    bl_idname = "compensated_pbr.restore_materials"
    bl_label = "Restore Principled BSDF"
    bl_options = {"REGISTER", "UNDO"}

    scope: EnumProperty(name="Scope", items=SCOPES, default="SELECTED")

    def execute(self, context):
        return report_run(self, convert.restore(convert.materials_in_scope(context, self.scope)), "Restored")


class COMPENSATED_PBR_OT_add_node(bpy.types.Operator):
    """Add a Principled BSDF that EEVEE draws energy-compensated (converts the material)"""

    bl_idname = "compensated_pbr.add_node"
    bl_label = "Principled BSDF (Compensated PBR)"
    bl_options = {"REGISTER", "UNDO"}

    variant: EnumProperty(name="Variant", items=VARIANT_ITEMS, default="KULLA_CONTY")

    @classmethod
    def poll(cls, context):
        space = context.space_data
        if space is None or space.type != "NODE_EDITOR" or space.tree_type != "ShaderNodeTree":
            return False
        material = space.id if isinstance(space.id, bpy.types.Material) else None
        if material is None or space.edit_tree is None or space.edit_tree != material.node_tree:
            cls.poll_message_set("Only in a material's own node tree")
            return False
        return True

    def execute(self, context):
        preferences.fill(self, {"variant": "variant"})
        convert.add_principled(context.space_data.id, context.space_data.cursor_location, self.variant)
        self.report({"INFO"}, iface_("Added a Principled BSDF that EEVEE draws compensated"))
        return {"FINISHED"}


class COMPENSATED_PBR_OT_repair_lut(bpy.types.Operator):
    """Put the add-on's table back into this file's packed LUT image"""

    bl_idname = "compensated_pbr.repair_lut"
    bl_label = "Repair LUT"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        if lut_image.cached_problem(lut_image.find_image()) is None:
            cls.poll_message_set("The file's LUT is as the add-on packed it")
            return False
        return True

    def execute(self, context):
        image = lut_image.repair()
        self.report({"INFO"}, iface_("Repacked the table into '{}'").format(image.name))
        return {"FINISHED"}


class COMPENSATED_PBR_OT_load_lut(bpy.types.Operator):
    """Pack a table baked with `python -m luts` into this file, in place of the current one"""

    bl_idname = "compensated_pbr.load_lut"
    bl_label = "Load LUT"
    bl_options = {"REGISTER", "UNDO"}

    filepath: bpy.props.StringProperty(subtype="FILE_PATH")
    filter_glob: bpy.props.StringProperty(default="*.exr", options={"HIDDEN"})

    def invoke(self, context, event):
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def execute(self, context):
        from .. import luts
        try:
            image = lut_image.load_custom(bpy.path.abspath(self.filepath))
        except (luts.LUTError, OSError) as exc:
            self.report({"ERROR"}, iface_("Table not loaded, the packed one is kept: {}").format(exc))
            return {"CANCELLED"}
        self.report({"INFO"}, iface_("Packed '{}' into '{}'").format(self.filepath, image.name))
        return {"FINISHED"}


CLASSES = (COMPENSATED_PBR_OT_convert_materials, COMPENSATED_PBR_OT_restore_materials,
           COMPENSATED_PBR_OT_add_node, COMPENSATED_PBR_OT_repair_lut, COMPENSATED_PBR_OT_load_lut)
