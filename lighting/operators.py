"""The Match Cycles Lighting operator."""

import bpy
from bpy.app.translations import pgettext_iface as iface_

from . import settings, world


class COMPENSATED_PBR_OT_match_cycles_lighting(bpy.types.Operator):
    """Set EEVEE's world and scene lighting up from this scene's own world and objects, so that
    EEVEE lights the scene as Cycles does (sun extraction, world probe, clamp, shadows, ray
    tracing); Cycles' settings are not touched"""

    bl_idname = "compensated_pbr.match_cycles_lighting"
    bl_label = "Match Cycles Lighting"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        try:
            rows = settings.match(context.scene)
        except world.LightingError as error:
            self.report({"ERROR"}, iface_("Nothing changed: {}").format(error))
            return {"CANCELLED"}
        changed = [row for row in rows if row[1] != row[2]]
        for label, old, new, why in rows:
            self.report({"INFO"}, f"{label}: {old} -> {new} ({why})" if old != new else f"{label}: {new} ({why})")
        self.report({"INFO"}, iface_("Matched Cycles lighting: {} setting(s) changed").format(len(changed)))
        return {"FINISHED"}


CLASSES = (COMPENSATED_PBR_OT_match_cycles_lighting,)
