"""Menu entries: a Principled EEVEE draws compensated in the Shader Editor's Add menu, convert
and restore in its Node menu and in the Material Properties' specials menu."""

import bpy

from .operators import COMPENSATED_PBR_OT_add_node, COMPENSATED_PBR_OT_convert_materials, \
    COMPENSATED_PBR_OT_restore_materials


def draw_add_shader(self, context):
    space = context.space_data
    if space.tree_type == "ShaderNodeTree" and isinstance(space.id, bpy.types.Material):
        self.layout.separator()
        self.layout.operator(COMPENSATED_PBR_OT_add_node.bl_idname, icon="NODE_MATERIAL")


def draw_node_menu(self, context):
    space = context.space_data
    if space.tree_type == "ShaderNodeTree" and isinstance(space.id, bpy.types.Material):
        self.layout.separator()
        self.layout.operator(COMPENSATED_PBR_OT_convert_materials.bl_idname).scope = "ACTIVE"
        self.layout.operator(COMPENSATED_PBR_OT_restore_materials.bl_idname).scope = "ACTIVE"


def draw_material_specials(self, context):
    self.layout.separator()
    op = self.layout.operator(COMPENSATED_PBR_OT_convert_materials.bl_idname)
    op.scope = "SELECTED"
    op = self.layout.operator(COMPENSATED_PBR_OT_restore_materials.bl_idname)
    op.scope = "SELECTED"


MENUS = (
    (bpy.types.NODE_MT_category_shader_shader, draw_add_shader),
    (bpy.types.NODE_MT_node, draw_node_menu),
    (bpy.types.MATERIAL_MT_context_menu, draw_material_specials),
)


def register():
    for menu, draw in MENUS:
        menu.append(draw)


def unregister():
    for menu, draw in MENUS:
        menu.remove(draw)
