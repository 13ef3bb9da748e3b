"""algebraic_surfaces: ray-cast real algebraic surfaces in Blender's viewport.

The package is both the Blender extension (register/unregister below) and the command line
(``python -m addon``). Nothing here imports bpy or touches the GPU at import time.
"""


def register():
    from .blender import registration

    registration.register()


def unregister():
    from .blender import registration

    registration.unregister()
