"""The furnace-scene and lookdev operators."""

import json
import os

import bpy
from bpy.app.translations import pgettext_iface as iface_
from bpy.props import EnumProperty, IntProperty, StringProperty

from .. import jobs, preferences
from ..lighting.world import LightingError
from ..nodes import identity
from . import furnace_job, picture


class COMPENSATED_PBR_OT_furnace_scene(jobs.Steps, bpy.types.Operator):
    """Build a white-furnace scene: spheres lit only by a uniform world, one row per material
    (plain GGX, built-in Multiscatter GGX, Compensated PBR), roughness 0 to 1 across"""

    bl_idname = "compensated_pbr.furnace_scene"
    bl_label = "Furnace Test"
    bl_options = {"REGISTER", "UNDO"}

    source: EnumProperty(name="Materials", items=(
        ("PRESETS", "Presets", "White metal, gold, copper, white, grey and red dielectric, a coated red"),
        ("SELECTED", "Selected Objects", "The materials of the selected objects (copies; yours stay as they are)"),
    ), default="PRESETS")
    steps: IntProperty(name="Roughness Steps", default=6, min=2, max=11)
    world: EnumProperty(name="World", items=(
        ("WHITE", "White", "Energy loss shows as darker than the background"),
        ("GREY", "Grey 0.5", "Energy gain shows as brighter than the background"),
        ("SCENE", "Scene's World", "The active scene's own world (an HDRI, a sky), used as it is: "
                                   "how the materials look in it, EEVEE against Cycles"),
    ), default="WHITE")
    render: EnumProperty(name="Render", items=(
        ("NONE", "Don't Render", ""), ("EEVEE", "EEVEE", ""), ("CYCLES", "Cycles", ""),
        ("BOTH", "EEVEE and Cycles", ""),
    ), default="NONE")
    eevee_samples: IntProperty(name="EEVEE Samples", default=4, min=1, max=64)
    cycles_samples: IntProperty(name="Cycles Samples", default=64, min=1, max=4096)
    directory: StringProperty(name="Output Folder", subtype="DIR_PATH", default="",
                              description="Where the render, CSV and JSON go (default: the preferences' "
                                          "folder, or next to the .blend)")
    PREFERENCES = {"eevee_samples": "furnace_eevee_samples", "cycles_samples": "furnace_cycles_samples"}

    def invoke(self, context, event):
        preferences.fill(self, self.PREFERENCES)
        return super().invoke(context, event)

    def execute(self, context):
        preferences.fill(self, self.PREFERENCES)
        materials, self._skipped = None, []
        if self.source == "SELECTED":
            materials, self._skipped = furnace_job.measurable(dict.fromkeys(
                slot.material for obj in context.selected_objects
                for slot in getattr(obj, "material_slots", ()) if slot.material is not None))
            if not materials:
                self.report({"ERROR"}, iface_("No selected object has a material the furnace can show") +
                            "".join(f"; {name}: {why}" for name, why in self._skipped))
                return {"CANCELLED"}
        if self.world == "SCENE" and context.scene.world is None:
            self.report({"ERROR"}, iface_("The scene has no world to light the furnace with"))
            return {"CANCELLED"}
        self._engines = [] if self.render == "NONE" else ["EEVEE", "CYCLES"] if self.render == "BOTH" else [self.render]
        directory = preferences.directory("furnace", self.directory)
        return self.start(context, furnace_job.job(materials, self.steps, self.world, context.scene.world,
                                                   self._engines, self.eevee_samples, self.cycles_samples, directory))

    def finish(self, context, result):
        scene, _, keys, rows, paths = result
        if context.window is not None:
            context.window.scene = scene
        message = iface_("Built '{}' with {} spheres").format(scene.name, len(keys) * self.steps)
        message += "".join(iface_("; left out {} ({})").format(name, why) for name, why in self._skipped)
        if rows is not None:
            flagged = sum(1 for row in rows if row["flagged"])
            message += iface_("; rendered {}, {} readings beyond tolerance; wrote {}").format(
                " and ".join(self._engines), flagged, paths["csv"])
        self.report({"INFO"}, message)
        return {"FINISHED"}


class COMPENSATED_PBR_OT_lookdev_compare(jobs.Steps, bpy.types.Operator):
    """Render the active camera's view in EEVEE and in Cycles (the scene and its settings stay
    as they are) and write both images, a difference heatmap, a contact sheet and statistics"""

    bl_idname = "compensated_pbr.lookdev_compare"
    bl_label = "Lookdev Comparison with Cycles"
    bl_options = {"REGISTER", "UNDO"}

    eevee_samples: IntProperty(name="EEVEE Samples", default=16, min=1, max=4096)
    cycles_samples: IntProperty(name="Cycles Samples", default=128, min=1, max=65536)
    with_uncompensated: bpy.props.BoolProperty(
        name="Also Uncompensated", default=False,
        description="Render EEVEE a second time with Compensation 0, so the gain is a number")
    match_lighting: bpy.props.BoolProperty(
        name="Match Cycles Lighting", default=False,
        description="Compare with EEVEE's lighting set up from the scene (Match Cycles Lighting), "
                    "on the comparison's own copy: your scene and world stay as they are")
    split: bpy.props.BoolProperty(
        name="Split Light Between Objects", default=False,
        description="Render both engines again with every object lit only by the lamps and the world: "
                    "that difference is the lamps' and world's light on each surface alone, the rest is "
                    "the light between objects (bounce, shadows, reflections of objects)")
    ladder: bpy.props.BoolProperty(
        name="Accuracy Against Time", default=False,
        description="Also render EEVEE as set, with matched lighting, and matched at 4 times the samples, "
                    "each timed, and compare each with the same Cycles render")
    directory: StringProperty(name="Output Folder", subtype="DIR_PATH", default="",
                              description="Where the images and lookdev.json go (default: the preferences' "
                                          "folder, or next to the .blend)")
    PREFERENCES = {"eevee_samples": "lookdev_eevee_samples", "cycles_samples": "lookdev_cycles_samples"}

    @classmethod
    def poll(cls, context):
        if context.scene is None or context.scene.camera is None:
            cls.poll_message_set("The scene has no camera to compare from")
            return False
        return True

    def invoke(self, context, event):
        preferences.fill(self, self.PREFERENCES)
        return super().invoke(context, event)

    failures = (LightingError,)
    failure_message = "Lighting not matched, nothing rendered: {}"

    def execute(self, context):
        preferences.fill(self, self.PREFERENCES)
        from . import lookdev
        scene = context.scene
        if scene.camera is None:
            self.report({"ERROR"}, iface_("The scene has no camera to compare from"))
            return {"CANCELLED"}
        self._scene = scene
        self._directory = preferences.directory("lookdev", self.directory)
        return self.start(context, lookdev.comparison(scene, self._directory, self.eevee_samples, self.cycles_samples,
                                                      self.with_uncompensated, self.match_lighting, self.split,
                                                      self.ladder))

    def finish(self, context, stats):
        from . import lookdev
        shown = lookdev.summary(stats)
        self._scene[identity.LOOKDEV] = json.dumps(shown)  # with the scene it measured
        self.report({"INFO"}, "; ".join(f"{label}: mean {mean:.1%}" + ("" if noise is None else f" (Cycles' noise {noise:.1%})")
                                        for (label, mean), (_, noise) in zip(shown["overall"], shown["noise"]))
                    + "".join(f" | {name}: {words}" for name, words in shown["paths"][:1])
                    + "".join(f" | {line}" for line in shown["ladder"])
                    + iface_("; wrote {}").format(self._directory))
        if not bpy.app.background and context.window is not None:
            picture.show(context, os.path.join(self._directory, "contact_sheet.png"))
        return {"FINISHED"}


CLASSES = (COMPENSATED_PBR_OT_furnace_scene, COMPENSATED_PBR_OT_lookdev_compare)
