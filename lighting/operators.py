"""The Match Cycles Lighting and Restore Lighting operators."""

import bpy
from bpy.app.translations import pgettext_iface as iface_

from .. import jobs
from . import settings, world


class COMPENSATED_PBR_OT_match_cycles_lighting(jobs.Steps, bpy.types.Operator):
    """Set EEVEE's world and scene lighting up from this scene's own world and objects, so that
    EEVEE lights the scene as Cycles does (sun extraction, world probe, clamp, shadows, ray
    tracing, jittered shadows for lamps with a size, a baked probe volume for the light between
    objects); Cycles' settings are not touched"""

    bl_idname = "compensated_pbr.match_cycles_lighting"
    bl_label = "Match Cycles Lighting"
    bl_options = {"REGISTER", "UNDO"}

    bounce: bpy.props.BoolProperty(
        name="Bake Bounce Light",
        description="Where objects light one another, add a Light Probe Volume around them and bake it "
                    "(EEVEE's only light from other objects off screen; the bake takes a while)",
        default=True)

    @classmethod
    def poll(cls, context):
        if context.scene is None or context.scene.world is None:
            cls.poll_message_set("The scene has no world to match EEVEE's lighting to")
            return False
        return True

    failures = (world.LightingError,)
    failure_message = "Nothing changed: {}"

    def execute(self, context):
        return self.start(context, settings.matching(context.scene, bounce=self.bounce))

    def finish(self, context, rows):
        changed = [row for row in rows if row[1] != row[2]]
        for label, old, new, why in rows:
            self.report({"INFO"}, f"{label}: {old} -> {new} ({why})" if old != new else f"{label}: {new} ({why})")
        if not changed:
            self.report({"WARNING"}, iface_("Nothing changed: EEVEE's lighting already matches"))
            return {"CANCELLED"}
        self.report({"INFO"}, iface_("Matched Cycles lighting: {} setting(s) changed").format(len(changed)))
        return {"FINISHED"}


class COMPENSATED_PBR_OT_restore_lighting(bpy.types.Operator):
    """Put back every EEVEE lighting setting Match Cycles Lighting changed in this scene, its
    world and its lamps, to the values from before the first match, and remove the probe volume it added"""

    bl_idname = "compensated_pbr.restore_lighting"
    bl_label = "Restore Lighting"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        if context.scene is None or not settings.is_matched(context.scene):
            cls.poll_message_set("Match Cycles Lighting has not changed this scene's lighting")
            return False
        return True

    def execute(self, context):
        try:
            rows = settings.restore(context.scene)
        except world.LightingError as error:
            self.report({"ERROR"}, iface_("Nothing changed: {}").format(error))
            return {"CANCELLED"}
        for label, matched, restored in rows:
            self.report({"INFO"}, f"{label}: {matched} -> {restored}")
        self.report({"INFO"}, iface_("Restored lighting: {} setting(s) put back").format(len(rows)))
        return {"FINISHED"}


CLASSES = (COMPENSATED_PBR_OT_match_cycles_lighting, COMPENSATED_PBR_OT_restore_lighting)
