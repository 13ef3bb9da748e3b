"""Operators: add a surface, apply a preset, reset coefficients, bake to a mesh (all with undo)."""

import bpy
from bpy.props import BoolProperty, IntProperty, StringProperty

from ..core import mesh as core_mesh
from ..core import presets
from ..core.multiplicity import check_square_free
from ..core.parser import EquationError
from ..core.polygonize import run as core_run
from ..core.polynomial import expand
from . import mesh_bake, properties


def apply_preset(obj, preset):
    props = obj.algebraic_surface
    props.radius = preset.radius
    props.clip = preset.clip.upper()
    if preset.front_color:
        props.front_color = preset.front_color
    if preset.back_color:
        props.back_color = preset.back_color
    params = [(name, spec.value, spec.min, spec.max) for name, spec in preset.params.items()]
    properties.load_surface(props, preset.equation, params)


def new_surface_object(context, name):
    obj = bpy.data.objects.new(name, None)
    obj.empty_display_type = "SPHERE"
    context.collection.objects.link(obj)
    obj.location = context.scene.cursor.location
    obj.algebraic_surface.is_surface = True
    for other in context.view_layer.objects.selected:
        other.select_set(False)
    obj.select_set(True)
    context.view_layer.objects.active = obj
    return obj


def _preset_search(_self, _context, edit_text):
    """The redo panel's preset field suggests the presets' names as the user types."""
    text = edit_text.lower()
    return [name for name, p in presets.all_presets().items() if text in name or text in p.title.lower()]


class OBJECT_OT_algebraic_surface_add(bpy.types.Operator):
    """Add an algebraic surface from a preset or an equation"""

    bl_idname = "object.algebraic_surface_add"
    bl_label = "Add Algebraic Surface"
    bl_options = {"REGISTER", "UNDO"}

    # SKIP_SAVE: each call starts from what it is given (Blender remembers operator properties
    # between calls otherwise: "From Equation" after a preset would add the preset again).
    preset: StringProperty(
        name="Preset", default="", options={"SKIP_SAVE"}, search=_preset_search,
        description="The preset to add (empty: the equation below)",
    )  # fmt: skip
    equation: StringProperty(
        name="Equation", default="", options={"SKIP_SAVE"},
        description="f(x, y, z) of the surface f = 0, used when no preset is given",
    )  # fmt: skip

    @classmethod
    def description(cls, _context, properties):
        """Each preset's own tooltip in the menus."""
        if properties.preset:
            try:
                p = presets.get(properties.preset)
            except KeyError:
                return cls.__doc__
            return f"{p.title} (degree {p.degree}): {p.description}"
        return cls.__doc__

    def execute(self, context):
        if self.preset:
            try:
                preset = presets.get(self.preset)
            except KeyError as exc:
                self.report({"ERROR"}, exc.args[0])
                return {"CANCELLED"}
            obj = new_surface_object(context, preset.title)
            apply_preset(obj, preset)
            return {"FINISHED"}
        equation = self.equation or "x^2+y^2+z^2-1"
        try:
            check_square_free(expand(equation, {name: 1.0 for name in _names(equation)}).to_array())
        except EquationError as exc:
            self.report({"ERROR"}, f"equation: {exc}")
            return {"CANCELLED"}
        obj = new_surface_object(context, "Algebraic Surface")
        obj.algebraic_surface.equation = equation
        return {"FINISHED"}


def _names(equation):
    from ..core.polynomial import parameters

    return parameters(equation)


def _active_surface(context):
    obj = context.active_object
    if obj is not None and obj.algebraic_surface.is_surface:
        return obj
    return None


class OBJECT_OT_algebraic_surface_apply_preset(bpy.types.Operator):
    """Replace the active surface's equation, parameters and volume by a preset's"""

    bl_idname = "object.algebraic_surface_apply_preset"
    bl_label = "Apply Surface Preset"
    bl_options = {"REGISTER", "UNDO"}

    preset: StringProperty(name="Preset", search=_preset_search,
                           description="The preset whose equation, parameters and volume to use")  # fmt: skip

    @classmethod
    def poll(cls, context):
        return _active_surface(context) is not None

    def execute(self, context):
        try:
            preset = presets.get(self.preset)
        except KeyError as exc:
            self.report({"ERROR"}, exc.args[0])
            return {"CANCELLED"}
        apply_preset(_active_surface(context), preset)
        return {"FINISHED"}


class OBJECT_OT_algebraic_surface_reset_coefficients(bpy.types.Operator):
    """Expand the equation again, dropping edits of the coefficients"""

    bl_idname = "object.algebraic_surface_reset_coefficients"
    bl_label = "Reset Coefficients"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return _active_surface(context) is not None

    def execute(self, context):
        props = _active_surface(context).algebraic_surface
        if not properties.apply_equation(props, props.valid_equation or props.equation):
            self.report({"ERROR"}, props.error)
            return {"CANCELLED"}
        return {"FINISHED"}


def _bake_source(context):
    """The surface to bake: the active surface, or the surface the active baked mesh came from."""
    obj = context.active_object
    if obj is None:
        return None, None
    if obj.algebraic_surface.is_surface:
        existing = mesh_bake.baked_objects(obj)
        return obj, existing[0] if existing else None
    if obj.type == "MESH" and obj.algebraic_bake.source:
        return obj.algebraic_bake.source, obj
    return None, None


class OBJECT_OT_algebraic_surface_to_mesh(bpy.types.Operator):
    """Bake the exact surface into a mesh object (every vertex on f = 0, every node a vertex):
    for F12, exporters and 3D printing. Baking again updates the mesh baked before"""

    bl_idname = "object.algebraic_surface_to_mesh"
    bl_label = "Algebraic Surface to Mesh"
    bl_options = {"REGISTER", "UNDO"}

    resolution: IntProperty(
        name="Resolution", default=128, soft_max=512,
        min=core_mesh.MIN_RESOLUTION, max=core_mesh.MAX_RESOLUTION,
        description="Lattice cells along the view volume's diameter (time and memory grow with its square)",
    )  # fmt: skip
    solid: BoolProperty(
        name="Solid", description="The closed solid f <= 0 inside the volume, capped on the volume's "
        "boundary: watertight, for 3D printing",
    )  # fmt: skip
    live: BoolProperty(
        name="Live", description="Rebuild the mesh for every rendered frame, so F12 and animation "
        "renders show the surface as it is then; hidden in the viewport, where it is ray-cast",
    )  # fmt: skip

    @classmethod
    def poll(cls, context):
        return _bake_source(context)[0] is not None

    def _start(self, context):
        source, self._target = _bake_source(context)
        self._source_name = source.name
        self._surface = source.algebraic_surface.surface()
        if self._surface is None:
            self.report({"ERROR"}, source.algebraic_surface.error or "the surface has no valid equation")
            return False
        self._steps = core_mesh.bake_steps(self._surface, self.resolution, self.solid)
        return True

    def _finish(self, context, mesh):
        source = bpy.data.objects.get(self._source_name)
        if source is None:
            self.report({"ERROR"}, f"{self._source_name} was deleted while it was being baked")
            return {"CANCELLED"}
        obj = mesh_bake.store(
            context, source, self._surface, mesh, self.resolution, self.solid, self.live, self._target
        )
        s = mesh.stats
        self.report(
            {"INFO"},
            f"{obj.name}: {s['vertices']} vertices, {s['faces']} faces, "
            f"{core_mesh.nodes_made_vertices(s)}, in {s['seconds']:.1f} s",
        )
        return {"FINISHED"}

    def execute(self, context):
        if not self._start(context):
            return {"CANCELLED"}
        try:
            mesh = core_run(self._steps)
        except EquationError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        return self._finish(context, mesh)

    def invoke(self, context, event):
        if not self._start(context):
            return {"CANCELLED"}
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.01, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        context.workspace.status_text_set("Baking the surface… Esc cancels")
        return {"RUNNING_MODAL"}

    def _end(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        context.workspace.status_text_set(None)

    def modal(self, context, event):
        """One step of the bake per timer tick; Esc cancels; other events pass through, so the
        viewport stays usable while it runs."""
        if event.type == "ESC":
            self._end(context)
            self._steps.close()  # nothing was written: the scene is as it was
            self.report({"WARNING"}, "baking cancelled")
            return {"CANCELLED"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        try:
            progress = next(self._steps)
        except StopIteration as done:
            self._end(context)
            mesh = done.value
        except Exception as exc:  # a failed bake must not leave a modal handler behind
            self._end(context)
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        else:
            context.window_manager.progress_update(int(100 * progress))
            return {"RUNNING_MODAL"}
        try:
            return self._finish(context, mesh)
        except Exception as exc:
            self.report({"ERROR"}, f"the mesh could not be stored: {exc}")
            return {"CANCELLED"}


def menu_convert(self, context):
    self.layout.operator(OBJECT_OT_algebraic_surface_to_mesh.bl_idname)


CLASSES = (
    OBJECT_OT_algebraic_surface_add,
    OBJECT_OT_algebraic_surface_apply_preset,
    OBJECT_OT_algebraic_surface_reset_coefficients,
    OBJECT_OT_algebraic_surface_to_mesh,
)
