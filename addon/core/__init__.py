"""The math: no bpy, no GL."""

# numpy 2 imports numpy.ma on the first np.unique (9 ms, in a bake: the first of its 99 calls);
# numpy 1.26 (Blender 4.2's) imports it with numpy itself. Imported with the package instead.
import numpy.ma  # noqa: F401
