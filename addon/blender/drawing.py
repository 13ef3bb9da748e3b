"""Drawing surface objects with the generated shader: the viewport handler and headless use.

GPU objects are created lazily, at the first draw, never at import or register time; even
the ``gpu`` module is imported only when drawing (background Blender refuses it before a GPU
context exists).
"""

import numpy as np

from ..core import jsurf
from ..shadergen import effects, generator, uniforms
from .surface_cache import object_key

UNSEEN_CALLS = 200  # draw calls an instance may go undrawn before its uniform buffer is freed

# The screen rectangle's corners (vertex_blender.glsl places them), two counter-clockwise
# triangles.
_RECT_VERTS = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 0.0)]
_RECT_TRIS = [(0, 1, 2), (0, 2, 3)]


class _State:
    def __init__(self):
        self.cache = generator.ProgramCache(compile_shader)
        self.ubos = {}
        self.reported = set()
        self.errors = {}
        self.effect_reasons = {}  # object key -> {effect: why}, for the panel
        self.matcaps = {}  # image path -> GPU texture
        self.frustum_textures = {}  # instance -> (its view's frustum form, GPU texture)
        self.low_textures = {}  # instance -> (the residuals' bytes, GPU texture): the double path
        self.single_only = False  # the double path failed to compile here (drawing.SINGLE_ONLY)
        self.draws, self.seen = 0, {}  # draw calls so far; instance -> the last call that drew it

    def forget_unseen(self, calls=UNSEEN_CALLS):
        """Free the uniform buffers of instances not drawn in the last `calls` draw calls
        (deleted, renamed before keys were stable, hidden for long): one sweep per `calls`."""
        self.draws += 1
        if self.draws % calls:
            return
        for ident in [i for i, last in self.seen.items() if self.draws - last > calls]:
            self.seen.pop(ident)
            self.ubos.pop(ident, None)
            self.frustum_textures.pop(ident, None)
            self.low_textures.pop(ident, None)


_state = None


def state():
    global _state
    if _state is None:
        _state = _State()
    return _state


def reset():
    """Forget every GPU object (unregister, file load)."""
    global _state
    _state = None


def compile_shader(key):
    import gpu
    from gpu_extras.batch import batch_for_shader

    info = gpu.types.GPUShaderCreateInfo()
    info.typedef_source(generator.surface_data_typedef(key.degree, generator.domain_of(key)))
    info.uniform_buf(0, "SurfaceData", "surf")
    info.vertex_in(0, "VEC3", "position")
    iface = gpu.types.GPUStageInterfaceInfo("algebraic_surface_iface")
    iface.smooth("VEC4", "v_clip")
    info.vertex_out(iface)
    info.fragment_out(0, "VEC4", "frag_color")
    if "matcap" in key.effects:
        info.sampler(0, "FLOAT_2D", "matcap_image")
    if generator.uses_frustum(key):
        info.sampler(1, "FLOAT_2D", "frustum_coef")
    if generator.double_precision(key):
        info.sampler(2, "FLOAT_2D", "coef_low")
    if hasattr(info, "depth_write"):
        info.depth_write("ANY")
    info.vertex_source(generator.read_shader("vertex_blender.glsl"))
    info.fragment_source(generator.fragment_source(key))
    shader = gpu.shader.create_from_info(info)
    batch = batch_for_shader(shader, "TRIS", {"position": _RECT_VERTS}, indices=_RECT_TRIS)
    return shader, batch


SINGLE_ONLY = (
    "this GPU's shaders have no double precision (Metal has none): degree 19 and up are drawn in "
    "single precision, where close sheets may show a farther root"
)


def shader_key(props, degree, effect_set):
    name, scale = generator.QUALITY_SETTING[props.root_finder]
    settings = {name: props.quality * scale}
    if state().single_only and props.root_finder == "isolate":
        settings["ISOLATE_DOUBLE"] = 0
    return generator.make_key(degree, props.root_finder, effect_set, "blender", **settings)


def _program(props, degree, effect_set):
    """The compiled program and key for a surface. Where the double path does not compile (a
    GPU without double in shaders) the session falls back to single precision once
    (shader_key then asks for it), and says so."""
    st = state()
    key = shader_key(props, degree, effect_set)
    try:
        return st.cache.get(key), key
    except Exception:
        if not generator.double_precision(key):
            raise
        st.single_only = True
        print(f"algebraic_surfaces: {SINGLE_ONLY}")
        key = shader_key(props, degree, effect_set)
        return st.cache.get(key), key


def view_state(context):
    """What the viewport's shading asks of every surface it draws."""
    shading = getattr(context.space_data, "shading", None)
    if shading is None:
        return {}
    lights = sum(1 for obj in context.scene.objects if obj.type == "LIGHT" and obj.visible_get())
    return {
        "shading": shading.type,
        "light": shading.light,
        "show_shadows": shading.show_shadows,
        "scene_lights": lights,
        "xray": _xray_on(shading),
        "matcap": matcap_path(shading.studio_light) if shading.light == "MATCAP" else None,
    }


def matcap_path(name):
    """The file of the MatCap studio light `name`, or None where Blender has none it can read
    (the PyPI bpy reads no EXR, the format of the bundled MatCaps; user PNGs work)."""
    import os

    import bpy

    light = bpy.context.preferences.studio_lights.get(name)
    if light is None or light.type != "MATCAP" or not os.path.isfile(light.path):
        return None
    return light.path if matcap_texture(light.path) is not None else None


def any_matcap_path():
    """A readable MatCap among the studio lights, for `matcap` asked for explicitly."""
    import bpy

    for light in bpy.context.preferences.studio_lights:
        path = matcap_path(light.name)
        if path:
            return path
    raise RuntimeError("no MatCap image Blender can read among the studio lights")


def matcap_texture(path):
    """The MatCap image as a GPU texture (None if unreadable), read once per file. The image
    datablock is removed again: nothing is added to the user's file."""
    st = state()
    if path not in st.matcaps:
        st.matcaps[path] = _read_matcap(path)
    return st.matcaps[path]


def _read_matcap(path):
    import bpy
    import gpu

    try:
        image = bpy.data.images.load(path, check_existing=False)
    except RuntimeError:
        return None
    try:
        width, height = image.size
        if not width or not height:
            return None
        pixels = np.empty(width * height * 4, np.float32)
        image.pixels.foreach_get(pixels)
    finally:
        bpy.data.images.remove(image)
    data = gpu.types.Buffer("FLOAT", len(pixels), pixels)
    return gpu.types.GPUTexture((width, height), format="RGBA16F", data=data)


WIREFRAME_MIN_ALPHA = 0.25  # Wireframe's X-ray alpha is 0 by default (faces unseen): a surface has no edges


def _xray_on(shading):
    """Whether the view draws X-ray: Wireframe shading has its own toggle (on by default)."""
    return shading.show_xray_wireframe if shading.type == "WIREFRAME" else shading.show_xray


def xray_alpha(context):
    """The viewport's X-ray opacity when X-ray is on: each transparent layer's opacity. In
    Wireframe, Blender draws a mesh's edges and its faces at the wireframe X-ray alpha; a surface
    has only faces, so they are drawn at that alpha but at least WIREFRAME_MIN_ALPHA."""
    shading = getattr(context.space_data, "shading", None)
    if shading is None or not _xray_on(shading):
        return None
    if shading.type == "WIREFRAME":
        return max(shading.xray_alpha_wireframe, WIREFRAME_MIN_ALPHA)
    return shading.xray_alpha


def scene_lighting(depsgraph, scene):
    """The scene's lights (world space) and world colour, for Material Preview and Rendered."""
    lights = []
    for inst in depsgraph.object_instances:
        obj = inst.object
        if obj.type != "LIGHT":
            continue
        data, m = obj.data, inst.matrix_world
        kind = data.type if data.type in ("SUN", "POINT", "SPOT") else "POINT"
        z = m.col[2].xyz.normalized()
        lights.append(
            {
                "type": kind,
                "position": tuple(m.translation),
                "direction": tuple(z),  # a sun shines along its -Z: towards it is +Z
                "color": tuple(data.color),
                "energy": data.energy,
                "spot_direction": tuple(-z),
                "spot_size": getattr(data, "spot_size", 3.14159),
            }
        )
    world = scene.world.color if scene.world else (0.05, 0.05, 0.05)
    return {"scene_lights": lights, "ambient": tuple(world)}


def object_effects(props, state):
    return effects.select(
        **state,
        two_sided=props.two_sided,
        contours=props.show_contours,
        singular_glow=props.show_singular_glow,
        clip_cap=props.show_clip_cap,
        curvature=props.show_curvature,
        alpha=props.front_color[3],
        antialias=props.antialias,
        surfer=props.lighting_style == "SURFER",
    )


def surfer_lighting(props, view, object_matrix):
    """The object's SURFER lights and materials for uniforms.pack: its lights sit in camera
    space in units of the view radius (jsurf's camera space scaled by 10^scale_factor), so they
    follow the view."""
    view_inverse = np.linalg.inv(_matrix(view))
    scale = props.radius * float(np.cbrt(abs(np.linalg.det(_matrix(object_matrix)[:3, :3]))))
    lights = [
        ((view_inverse @ [*(np.array(light.position) * scale), 1.0])[:3], light.color, light.intensity)
        for light in props.surfer_lights
    ]
    return jsurf.surfer_block(lights[: generator.MAX_SCENE_LIGHTS], props.surfer_front, props.surfer_back)


def _matrix(m):
    return np.array([list(row) for row in m], float)


def frustum_texture(ident, form, degree):
    """The frustum form's texture (uniforms.frustum_texels), made again only when the form
    changes (a still view reuses it)."""
    import gpu

    st = state()
    held = st.frustum_textures.get(ident)
    if held is None or held[0] is not form:
        texels = uniforms.frustum_texels(form, degree)
        data = gpu.types.Buffer("FLOAT", texels.size, texels.reshape(-1))
        held = (form, gpu.types.GPUTexture((texels.shape[1], texels.shape[0]), format="RGBA32F", data=data))
        st.frustum_textures[ident] = held
    return held[1]


def low_texture(ident, texels):
    """The double path's coefficient residuals (uniforms.low_texels) as a texture, made again
    only when they change (with the surface, or the fan's wedges with the view)."""
    import gpu

    st = state()
    held = st.low_textures.get(ident)
    raw = texels.tobytes()
    if held is None or held[0] != raw:
        data = gpu.types.Buffer("FLOAT", texels.size, texels.reshape(-1))
        held = (raw, gpu.types.GPUTexture((texels.shape[1], texels.shape[0]), format="RGBA32F", data=data))
        st.low_textures[ident] = held
    return held[1]


def block_data(surface, key, props, object_matrix, view, projection, width, output_distance=False,
               lighting=None, layer_alpha=None, selection=None):  # fmt: skip
    """The uniform block (float64: the double path's residuals come from it) and this view's
    frustum form (None where the shader reads none), for a viewport width pixels wide."""
    world_from_q = _matrix(object_matrix) @ np.diag([surface.radius] * 3 + [1.0])
    view, projection = _matrix(view), _matrix(projection)
    mode = generator.frustum_mode(key)
    form = uniforms.view_frustum_form(surface, world_from_q, view, projection, mode, width)
    data = uniforms.pack(
        surface,
        generator.domain_of(key),
        world_from_q,
        view,
        projection,
        tuple(props.front_color),
        tuple(props.back_color),
        output_distance,
        contour_spacing=props.contour_spacing,
        glow_scale=props.glow_scale,
        cap_color=tuple(props.cap_color),
        curvature_scale=props.curvature_scale,
        curvature_kind=props.curvature_kind,
        layer_alpha=layer_alpha,
        xray=layer_alpha is not None,
        contour_axis=props.contour_axis,
        weighted=generator.weighted_coefficients(key),
        frustum_form=form,
        selection=selection,
        exact=True,
        **(lighting or {}),
    )
    return data, form


def draw_surface(ident, surface, props, object_matrix, view, projection, effect_set, output_distance=False,
                 lighting=None, layer_alpha=None, matcap=None, selection=None):  # fmt: skip
    """Draw one surface instance; GPU state is set here and restored after. matcap: the
    MatCap image's path, for the `matcap` effect; selection: (theme colour, NDC pixel) of a
    selected object (shaders/selection.glsl)."""
    import gpu

    st = state()
    (shader, batch), key = _program(props, surface.degree, effect_set)
    width = gpu.state.viewport_get()[2]  # the frustum form's pixel columns
    exact, form = block_data(
        surface, key, props, object_matrix, view, projection, width, output_distance, lighting,
        layer_alpha, selection,
    )  # fmt: skip
    data = exact.astype(np.float32)
    st.seen[ident] = st.draws
    ubo = st.ubos.get(ident)
    if ubo is None or ubo[0] != data.nbytes:
        ubo = (data.nbytes, gpu.types.GPUUniformBuf(data))
        st.ubos[ident] = ubo
    else:
        ubo[1].update(data)
    shader.bind()
    shader.uniform_block("surf", ubo[1])
    if "matcap" in effect_set:
        shader.uniform_sampler("matcap_image", matcap_texture(matcap or any_matcap_path()))
    if generator.uses_frustum(key):
        shader.uniform_sampler("frustum_coef", frustum_texture(ident, form, surface.degree))
    if generator.double_precision(key):
        shader.uniform_sampler("coef_low", low_texture(ident, uniforms.low_texels(exact, key)))
    previous = (gpu.state.depth_test_get(), gpu.state.depth_mask_get(), gpu.state.blend_get())
    gpu.state.depth_test_set("LESS_EQUAL")
    gpu.state.depth_mask_set(True)
    if "transparency" in effect_set or "aa" in effect_set:
        gpu.state.blend_set("ALPHA")
    try:
        batch.draw(shader)
    finally:
        gpu.state.depth_test_set(previous[0])
        gpu.state.depth_mask_set(previous[1])
        gpu.state.blend_set(previous[2])


def surface_instances(depsgraph, viewport=None):
    """(ident, object, props, matrix) for every visible surface, instances included: from the
    registry's surface objects where nothing instances objects, else from every depsgraph
    instance."""
    from . import registry

    direct = registry.surface_objects()
    if direct is not None:
        yield from _direct_surfaces(depsgraph, direct, viewport)
    else:
        yield from walk_instances(depsgraph, viewport)


def walk_instances(depsgraph, viewport=None):
    """Every depsgraph instance visited in Python: what finds surfaces that are instanced."""
    for inst in depsgraph.object_instances:
        obj = inst.object
        props = getattr(obj, "algebraic_surface", None)
        if obj.type != "EMPTY" or props is None or not props.is_surface:
            continue
        owner = inst.parent if inst.is_instance else obj
        original = owner.original
        if viewport is not None and not original.visible_get(viewport=viewport):
            continue
        ident = (object_key(obj), inst.persistent_id[:] if inst.is_instance else ())
        yield ident, obj, props, inst.matrix_world.copy()


def _direct_surfaces(depsgraph, objects, viewport):
    """The surface objects visible in the depsgraph's view layer (and in the viewport: local
    view, hidden collections), evaluated."""
    view_layer = depsgraph.view_layer
    for original in objects:
        if not original.visible_get(view_layer=view_layer, viewport=viewport):
            continue
        obj = original.evaluated_get(depsgraph)
        yield (object_key(original), ()), obj, obj.algebraic_surface, obj.matrix_world.copy()


def draw_scene(depsgraph, view, projection, viewport=None, output_distance=False, state_of_view=None,
               effect_set=None, lighting=None, layer_alpha=None, matcap=None, selection=None):  # fmt: skip
    """Draw every visible surface of the depsgraph for the given view; returns the count.
    The effects come from the view's state and each object's settings, unless given;
    `lighting` (scene lights and world colour) replaces the camera rig when given;
    `layer_alpha` (X-ray's) is the opacity of transparent layers; `matcap` the MatCap image
    (else the view state's); `selection` (selection_look) marks the selected objects."""
    st = state()
    matcap = matcap or (state_of_view or {}).get("matcap")
    count = 0
    for ident, obj, props, matrix in surface_instances(depsgraph, viewport):
        surface = props.surface()
        if surface is None:
            continue
        if effect_set is None:
            chosen, reasons = object_effects(props, state_of_view or {})
        else:
            chosen, reasons = effect_set, {name: "asked for explicitly" for name in effect_set}
        name = object_key(obj)
        lit = surfer_lighting(props, view, matrix) if props.lighting_style == "SURFER" else lighting
        chosen, lights_reason = effects.lit_by(chosen, **(lit or {}))
        st.effect_reasons[name] = {e: why for e, why in {**reasons, **lights_reason}.items() if e in chosen}
        selected = selection_of(selection, ident)
        try:
            draw_surface(
                ident,
                surface,
                props,
                matrix,
                view,
                projection,
                chosen,
                output_distance,
                lit,
                layer_alpha,
                matcap,
                selected,
            )
            st.errors.pop(name, None)
            count += 1
        except Exception as exc:  # a broken driver or shader must not break every redraw
            message = f"{type(exc).__name__}: {exc}"
            st.errors[name] = message
            if (name, message) not in st.reported:
                st.reported.add((name, message))
                print(f"algebraic_surfaces: drawing {obj.original.name_full!r} failed: {message}")
    st.forget_unseen()
    return count


def selection_look(context, width):
    """How the selected objects look in a view `width` pixels wide: {object key: theme colour}
    (the theme's Active Object colour for the active one, Object Selected for the others, as
    Blender outlines meshes) and a pixel's width in NDC. Theme colours are display values: they
    are made scene-linear, as the shader's output passes the view's display transform."""
    from ..core.colour import srgb_decode
    from . import registry

    theme = context.preferences.themes[0].view_3d
    layer = context.view_layer
    active = layer.objects.active
    colors = {}
    for obj in registry.every_surface():
        if obj.select_get(view_layer=layer):
            color = theme.object_active if obj == active else theme.object_selected
            colors[object_key(obj)] = tuple(srgb_decode(tuple(color)[:3]))
    return {"colors": colors, "pixel": 2.0 / max(width, 1)}


def selection_of(selection, ident):
    """(colour, NDC pixel) of a selected object's own instance (not of its instances, which
    Blender does not outline either), else None."""
    if not selection or ident[1]:
        return None
    color = selection["colors"].get(ident[0])
    return None if color is None else (color, selection["pixel"])


def draw_handler():
    """SpaceView3D POST_VIEW callback."""
    import bpy

    draw_view(bpy.context)


def draw_view(context):
    """Everything a 3D viewport shows of the surfaces: the drawing viewport's own matrices,
    shading, lights and visibility (hidden collections, local view: visible_get(viewport));
    returns the count drawn."""
    import bpy

    from . import registry

    region_data = context.region_data
    if region_data is None or not registry.any_surfaces():
        return 0  # a file without surfaces: nothing walked
    depsgraph = context.evaluated_depsgraph_get()
    view, projection = region_data.view_matrix, region_data.window_matrix
    state_of_view = view_state(context)
    lighting = None
    if state_of_view.get("shading") in ("MATERIAL", "RENDERED"):
        lighting = scene_lighting(depsgraph, context.scene)
        if not lighting["scene_lights"]:
            lighting = None  # no lights: the camera rig, as in Solid mode
    viewport = context.space_data if isinstance(context.space_data, bpy.types.SpaceView3D) else None
    return draw_scene(
        depsgraph, view, projection, viewport, state_of_view=state_of_view, lighting=lighting,
        layer_alpha=xray_alpha(context), selection=_outlines(context),
    )  # fmt: skip


def _outlines(context):
    """The selection's look where the view outlines selected objects (Overlays on, their
    Outline Selected option on), as Blender does for meshes; else None."""
    overlay = getattr(context.space_data, "overlay", None)
    region = getattr(context, "region", None)
    if region is None or overlay is None or not (overlay.show_overlays and overlay.show_outline_selected):
        return None
    return selection_look(context, region.width)
