"""The add-on's preferences (Edit > Preferences > Add-ons > Compensated PBR): the variant Convert
uses, the samples the furnace test and the lookdev comparison render with, and where they write
when no folder is given. An operator takes a preference for each of its options that the call
did not set."""

import os

import bpy
from bpy.props import EnumProperty, IntProperty, StringProperty

from .nodes import group

VARIANT_ITEMS = tuple((key, group.VARIANT_LABELS[key], text) for key, text in group.VARIANTS.items())  # also the operators'


class CompensatedPBRPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    variant: EnumProperty(name="Variant", items=VARIANT_ITEMS, default="KULLA_CONTY",
                          description="The compensation Convert uses")
    furnace_eevee_samples: IntProperty(name="EEVEE Samples", default=4, min=1, max=64,
                                       description="The furnace test's EEVEE render samples")
    furnace_cycles_samples: IntProperty(name="Cycles Samples", default=64, min=1, max=4096,
                                        description="The furnace test's Cycles render samples")
    lookdev_eevee_samples: IntProperty(name="EEVEE Samples", default=16, min=1, max=4096,
                                       description="The lookdev comparison's EEVEE render samples")
    lookdev_cycles_samples: IntProperty(name="Cycles Samples", default=128, min=1, max=65536,
                                        description="The lookdev comparison's Cycles render samples")
    directory: StringProperty(name="Output Folder", subtype="DIR_PATH", default="",
                              description="Where the furnace test and the lookdev comparison write when no "
                                          "folder is given, each into a folder of its own (empty: next to "
                                          "the .blend, or for an unsaved file the add-on's user folder)")

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "variant")
        layout.prop(self, "directory")
        for title, kind in (("Furnace Test", "furnace"), ("Lookdev Comparison", "lookdev")):
            column = layout.column(heading=title)
            column.prop(self, f"{kind}_eevee_samples")
            column.prop(self, f"{kind}_cycles_samples")


def get():
    return bpy.context.preferences.addons[__package__].preferences


def fill(operator, options):
    """Give ``operator`` the preference named ``options[name]`` for each option ``name`` its call
    did not set."""
    preferences = get()
    for name, preference in options.items():
        if not operator.properties.is_property_set(name):
            setattr(operator, name, getattr(preferences, preference))


def directory(kind, given):
    """Where a ``kind`` writes: the folder ``given`` (made absolute; Blender's // is the .blend's
    folder) where there is one, else ``default_directory``."""
    return os.path.abspath(bpy.path.abspath(given)) if given else default_directory(kind)


def default_directory(kind):
    """Where a ``kind`` ("furnace" or "lookdev") writes when no folder is given: a folder of that
    name in the preferences' folder, else next to the .blend when it is saved, else in the
    add-on's user folder (which outlives the session, as Blender's temporary folder does not)."""
    chosen = get().directory
    if chosen:
        return os.path.join(bpy.path.abspath(chosen), kind)
    if bpy.data.filepath:
        return os.path.join(os.path.dirname(bpy.data.filepath), kind)
    return bpy.utils.extension_path_user(__package__, path=kind, create=True)


CLASSES = (CompensatedPBRPreferences,)
