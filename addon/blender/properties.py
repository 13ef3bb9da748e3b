"""The polynomial stored on objects: ``obj.algebraic_surface`` (docs/interface.md)."""

import bpy
from bpy.props import (
    BoolProperty,
    CollectionProperty,
    EnumProperty,
    FloatProperty,
    FloatVectorProperty,
    IntProperty,
    PointerProperty,
    StringProperty,
)

from ..core.multiplicity import check_square_free
from ..core.parser import EquationError
from ..core.polynomial import expand, parameters
from ..shadergen import generator
from . import animation, surface_cache

_syncing = set()  # objects whose coefficients are being rewritten (no "user edit" then)


def _tag_redraw():
    wm = getattr(bpy.context, "window_manager", None)
    for window in getattr(wm, "windows", []):
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()


def _owner(props):
    return props.id_data


def apply_equation(props, equation=None):
    """Validate the equation with the current parameters; keep the last valid one on error."""
    equation = props.equation if equation is None else equation
    try:
        names = parameters(equation)
        values = {p.name: p.value for p in props.params}
        for name in names:
            values.setdefault(name, 1.0)
        poly = expand(equation, {n: values[n] for n in names})
        check_square_free(poly.to_array(), props.radius)
        _check_override_params(props, names)
    except EquationError as exc:
        props.error_message = str(exc)
        _tag_redraw()
        return False
    _sync_params(props, names, values)
    props.valid_equation = equation
    props.error_message = ""
    props.use_coefficients = False
    write_coefficients(props, poly.to_array())
    props.degree_value = poly.degree
    _update_display(props)
    _tag_redraw()
    return True


def load_surface(props, equation, params):
    """Set the equation and its parameters [(name, value, min, max)] with one validation,
    without a callback per parameter; returns whether the equation is valid."""
    key = _owner(props).name
    animation.follow_names(_owner(props), [p.name for p in props.params])
    _syncing.add(key)
    try:
        props.params.clear()
        for name, value, lo, hi in params:
            item = props.params.add()
            item.name, item.min, item.max, item.value = name, lo, hi, value
    finally:
        _syncing.discard(key)
    props["equation"] = equation  # set without the callback, then validate once
    return apply_equation(props)


def _check_override_params(props, names):
    """A library override can change parameter values, not which parameters there are (Blender
    cannot remove the library's items from an overridden collection)."""
    owner = _owner(props)
    if getattr(owner, "override_library", None) and [p.name for p in props.params] != list(names):
        raise EquationError(
            "this surface is a library override: its equation may change only with the same "
            "parameters; edit the equation in the library file"
        )


def _sync_params(props, names, values):
    if [p.name for p in props.params] == list(names):
        return  # the same parameters: values, ranges and their animation stay as they are
    existing = {p.name: (p.value, p.min, p.max) for p in props.params}
    animation.follow_names(_owner(props), [p.name for p in props.params])
    key = _owner(props).name
    _syncing.add(key)
    try:
        props.params.clear()
        for name in names:
            item = props.params.add()
            item.name = name
            value, lo, hi = existing.get(name, (values[name], -10.0, 10.0))
            item.min, item.max, item.value = lo, hi, value
    finally:
        _syncing.discard(key)


def write_coefficients(props, monomials):
    key = _owner(props).name
    _syncing.add(key)
    try:
        props.coefficients.clear()
        d = monomials.shape[0] - 1
        for i in range(d, -1, -1):
            for j in range(d - i, -1, -1):
                for k in range(d - i - j, -1, -1):
                    if monomials[i, j, k] != 0:
                        item = props.coefficients.add()
                        item.i, item.j, item.k = i, j, k
                        item.value = float(monomials[i, j, k])
    finally:
        _syncing.discard(key)


def _update_display(props):
    obj = _owner(props)
    if isinstance(obj, bpy.types.Object) and obj.type == "EMPTY":
        obj.empty_display_type = "SPHERE" if props.clip == "SPHERE" else "CUBE"
        obj.empty_display_size = props.radius


def _on_is_surface(self, context):
    from . import registry

    registry.note(_owner(self))


def _on_equation(self, context):
    apply_equation(self)


def _on_param(self, context):
    props = self.id_data.algebraic_surface
    if self.id_data.name in _syncing or not props.valid_equation:
        return
    try:
        poly = expand(props.valid_equation, {p.name: p.value for p in props.params})
        check_square_free(poly.to_array(), props.radius)
    except EquationError as exc:
        props.error_message = str(exc)
        _tag_redraw()
        return
    if props.equation == props.valid_equation:
        props.error_message = ""
    props.use_coefficients = False
    write_coefficients(props, poly.to_array())
    props.degree_value = poly.degree
    _tag_redraw()


def _on_coefficient(self, context):
    props = self.id_data.algebraic_surface
    if self.id_data.name in _syncing:
        return
    props.use_coefficients = True
    _tag_redraw()


def _on_volume(self, context):
    _update_display(self)
    _tag_redraw()


def _on_look(self, context):
    _tag_redraw()


class AlgebraicSurfaceParam(bpy.types.PropertyGroup):
    name: StringProperty(name="Name", description="The parameter's name in the equation")
    value: FloatProperty(
        name="Value",
        default=1.0,
        soft_min=-10.0,
        soft_max=10.0,
        update=_on_param,
        description="The parameter's value (animatable; the surface follows it)",
    )
    min: FloatProperty(name="Min", default=-10.0, description="The low end of the parameter's usual range")
    max: FloatProperty(name="Max", default=10.0, description="The high end of the parameter's usual range")


class AlgebraicSurfaceCoefficient(bpy.types.PropertyGroup):
    i: IntProperty(name="x exponent", min=0, description="The power of x in this monomial")
    j: IntProperty(name="y exponent", min=0, description="The power of y in this monomial")
    k: IntProperty(name="z exponent", min=0, description="The power of z in this monomial")
    value: FloatProperty(
        name="Coefficient",
        update=_on_coefficient,
        description="The coefficient of x^i y^j z^k (an edit draws the edited polynomial)",
    )


class AlgebraicSurfaceLight(bpy.types.PropertyGroup):
    """A SURFER light: a point light fixed to the view (camera space, in view radii)."""

    position: FloatVectorProperty(
        name="Position", size=3, description="Where the light is, in camera space (x right, y up, z "
        "towards the viewer), in units of the view volume's radius", update=_on_look
    )  # fmt: skip
    color: FloatVectorProperty(
        name="Colour", subtype="COLOR", size=3, min=0.0, max=1.0, default=(1.0, 1.0, 1.0),
        description="The light's colour (as SURFER shows it)", update=_on_look,
    )  # fmt: skip
    intensity: FloatProperty(name="Intensity", default=1.0, min=0.0, soft_max=2.0,
                             description="The light's intensity", update=_on_look)  # fmt: skip


_MATERIAL = "SURFER's ambient, diffuse and specular intensities and shininess"
_ROOT_FINDER_ITEMS = [(name, name, f.summary) for name, f in generator.ROOT_FINDERS.items()]


def _colour(name, description, default):
    """An RGBA colour the look follows."""
    return FloatVectorProperty(
        name=name, description=description, subtype="COLOR", size=4, min=0.0, max=1.0, default=default,
        update=_on_look,
    )  # fmt: skip


class AlgebraicSurfaceProps(bpy.types.PropertyGroup):
    is_surface: BoolProperty(
        name="Is Algebraic Surface", default=False, options={"HIDDEN"}, update=_on_is_surface
    )
    equation: StringProperty(
        name="Equation", description="f(x, y, z) = 0", default="x^2+y^2+z^2-1", update=_on_equation
    )
    valid_equation: StringProperty(options={"HIDDEN"})
    error_message: StringProperty(options={"HIDDEN"})
    degree_value: IntProperty(options={"HIDDEN"})
    error: StringProperty(name="Error", get=lambda self: self.error_message,
                          description="Why the equation was refused (empty when it is valid); the last "
                          "valid surface stays drawn")  # fmt: skip
    degree: IntProperty(name="Degree", get=lambda self: self.degree_value,
                        description="The polynomial's total degree")  # fmt: skip
    radius: FloatProperty(
        name="Radius",
        description="View volume radius",
        default=1.0,
        min=1e-6,
        soft_max=100.0,
        update=_on_volume,
        unit="LENGTH",
    )
    clip: EnumProperty(
        name="Volume",
        items=[("SPHERE", "Sphere", "|p| <= R"), ("BOX", "Box", "max |p_i| <= R")],
        default="SPHERE",
        description="The view volume the surface is cut to: a ball or a box of radius R",
        update=_on_volume,
    )
    params: CollectionProperty(type=AlgebraicSurfaceParam, description="The equation's named parameters")
    coefficients: CollectionProperty(
        type=AlgebraicSurfaceCoefficient, description="The expanded polynomial's monomial coefficients"
    )
    coefficient_index: IntProperty(options={"HIDDEN"})
    use_coefficients: BoolProperty(
        name="Use Edited Coefficients",
        description="Draw the edited monomial coefficients instead of the equation",
        default=False,
        update=_on_look,
    )
    front_color: _colour("Front", "Colour of the side where f > 0 faces the viewer", (0.95, 0.62, 0.18, 1.0))
    back_color: _colour(
        "Back", "Colour of the side where f < 0 faces the viewer (with Two-Sided)", (0.25, 0.45, 0.85, 1.0)
    )
    two_sided: BoolProperty(name="Two-Sided", description="Front and back colours", default=True,
                            update=_on_look)  # fmt: skip
    show_contours: BoolProperty(name="Contours", description="Iso-lines of height", update=_on_look)
    contour_axis: EnumProperty(
        name="Contours Of",
        items=[("X", "X", "world x"), ("Y", "Y", "world y"), ("Z", "Z", "world z (height)"),
               ("DISTANCE", "Distance", "distance from the object's origin")],
        default="Z",
        update=_on_look,
        description="What the contour lines are level lines of",
    )  # fmt: skip
    contour_spacing: FloatProperty(name="Spacing", default=0.25, min=1e-4, soft_max=10.0, update=_on_look,
                                   description="Distance between neighbouring contour lines")  # fmt: skip
    show_singular_glow: BoolProperty(
        name="Singular Glow", description="Highlight where the gradient vanishes (nodes)", update=_on_look
    )
    glow_scale: FloatProperty(
        name="Glow Width",
        description="Glow where |grad f| is below this share of its median",
        default=0.1,
        min=1e-5,
        soft_max=1.0,
        update=_on_look,
    )
    show_curvature: BoolProperty(
        name="Curvature", description="Gaussian or mean curvature as colour", update=_on_look
    )
    curvature_kind: EnumProperty(
        name="Curvature",
        description="Which curvature the Curvature effect shows",
        items=[
            ("GAUSSIAN", "Gaussian", "Gaussian curvature K (1/r^2 on a sphere of radius r)"),
            ("MEAN", "Mean", "Mean curvature H (1/r on a sphere of radius r)"),
        ],
        default="GAUSSIAN",
        update=_on_look,
    )
    curvature_scale: FloatProperty(
        name="Full Colour",
        description="Curvature shown at full red or blue",
        default=4.0,
        min=1e-6,
        soft_max=100.0,
        update=_on_look,
    )
    antialias: BoolProperty(
        name="Anti-Aliasing", description="Supersample the silhouettes (only there)", update=_on_look
    )
    show_clip_cap: BoolProperty(
        name="Clip Cap", description="Draw the cut of the volume boundary", update=_on_look
    )
    cap_color: _colour(
        "Cap",
        "Colour of the cut where the volume's boundary passes through the solid f < 0",
        (0.85, 0.85, 0.8, 1.0),
    )
    lighting_style: EnumProperty(
        name="Lighting",
        description="How the surface is lit",
        items=[
            ("VIEWPORT", "Viewport", "Blender's viewport lighting: the studio rig in Solid, the scene's "
             "lights in Material Preview and Rendered"),
            ("SURFER", "SURFER", "The lights and materials of the .jsurf file it came from, fixed to the "
             "view as in SURFER"),
        ],
        default="VIEWPORT",
        update=_on_look,
    )  # fmt: skip
    surfer_lights: CollectionProperty(
        type=AlgebraicSurfaceLight, description="SURFER's lights, fixed to the view (from a .jsurf file)"
    )
    surfer_front: FloatVectorProperty(name="Front Material", size=4, default=(0.4, 0.8, 0.5, 30.0),
                                      description=_MATERIAL + ", front side", update=_on_look)  # fmt: skip
    surfer_back: FloatVectorProperty(name="Back Material", size=4, default=(0.4, 0.8, 0.5, 30.0),
                                     description=_MATERIAL + ", back side", update=_on_look)  # fmt: skip
    root_finder: EnumProperty(
        name="Root Finder",
        items=_ROOT_FINDER_ITEMS,
        default=generator.DEFAULT_ROOT_FINDER,
        update=_on_look,
        description="How each pixel's ray finds its first root (seed: the 2007 paper's baseline)",
    )
    quality: IntProperty(
        name="Subdivision",
        description="Deepest subdivision of the root finder",
        default=20,
        min=4,
        max=30,
        update=_on_look,
    )

    def surface(self):
        """The last valid surface (core.Surface), cached; None before any valid equation."""
        return surface_cache.surface_for(self)


def _is_surface(_self, obj):
    return obj.algebraic_surface.is_surface


class AlgebraicBakeProps(bpy.types.PropertyGroup):
    """On a mesh baked from a surface: where it came from and how, so it can be baked again."""

    source: PointerProperty(
        name="Surface", type=bpy.types.Object, poll=_is_surface,
        description="The algebraic surface this mesh was baked from",
    )  # fmt: skip
    resolution: IntProperty(name="Resolution", default=128, min=4, max=1024,
                            description="Lattice cells along the view volume's diameter")  # fmt: skip
    solid: BoolProperty(name="Solid", description="The closed solid f <= 0 inside the volume, capped "
                        "on the volume's boundary (watertight, for 3D printing)")  # fmt: skip
    live: BoolProperty(
        name="Live",
        description="Rebuilt for every rendered frame (animated parameters render frame by frame); "
        "hidden in the viewport, where the surface is ray-cast",
    )
    baked: StringProperty(options={"HIDDEN"}, description="What the mesh shows now")


CLASSES = (
    AlgebraicSurfaceParam,
    AlgebraicSurfaceCoefficient,
    AlgebraicSurfaceLight,
    AlgebraicSurfaceProps,
    AlgebraicBakeProps,
)


def overridable(cls):
    """Every property of a group editable on a library override (a linked, overridden surface):
    Blender refuses edits of properties without LIBRARY_OVERRIDABLE there and drops them on
    reload; collections also accept inserted items (parameters an equation edit adds)."""
    for deferred in cls.__annotations__.values():
        flags = {"LIBRARY_OVERRIDABLE"}
        if deferred.function is CollectionProperty:
            flags.add("USE_INSERTION")
        deferred.keywords["override"] = flags
    return cls


for _cls in CLASSES:
    overridable(_cls)


def register_properties():
    pointer, override = bpy.props.PointerProperty, {"LIBRARY_OVERRIDABLE"}
    bpy.types.Object.algebraic_surface = pointer(type=AlgebraicSurfaceProps, override=override)
    bpy.types.Object.algebraic_bake = pointer(type=AlgebraicBakeProps, override=override)


def unregister_properties():
    del bpy.types.Object.algebraic_bake
    del bpy.types.Object.algebraic_surface
