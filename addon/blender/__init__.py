"""The Blender layer: properties, operators, panel, drawing (imports bpy)."""
