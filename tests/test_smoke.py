def test_addon_enabled():
    import bpy
    assert "bl_ext.user_default.compensated_pbr" in bpy.context.preferences.addons
