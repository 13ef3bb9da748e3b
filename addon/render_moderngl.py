"""Standalone reference renderer: the generated GLSL run by moderngl on headless EGL."""

import time

import numpy as np

from .core import colour
from .shadergen import generator, uniforms


class ModernglRenderer:
    def __init__(self):
        import moderngl

        self.moderngl = moderngl
        self.ctx = moderngl.create_standalone_context(backend="egl")
        self.cache = generator.ProgramCache(self._compile, self._release)
        self.vertex_source = generator.read_shader("vertex_moderngl.glsl")
        quad = np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4")
        self.quad = self.ctx.buffer(quad.tobytes())
        self._ubo = None
        self._textures = {}  # texture unit -> (its texture, the texels last written) (_bind_texels)
        self._frustum = None  # (form, degree, texels): a form the view cache returns again is not repacked
        self._targets = {}

    def _compile(self, key):
        source = generator.fragment_source(key)
        program = self.ctx.program(vertex_shader=self.vertex_source, fragment_shader=source)
        vao = self.ctx.vertex_array(program, [(self.quad, "2f", "position")])
        # Drivers (llvmpipe too) finish compiling at the first draw: make that part of compiling.
        self._draw(self._framebuffer(1, 1), vao)
        self.ctx.finish()
        return program, vao

    @staticmethod
    def _release(entry):
        program, vao = entry
        vao.release()
        program.release()

    def _check(self):
        error = self.ctx.error
        if error != "GL_NO_ERROR":
            raise RuntimeError(f"OpenGL error {error} while drawing")

    def _framebuffer(self, width, height):
        fb = self._targets.get((width, height))
        if fb is None:
            color = self.ctx.texture((width, height), 4, dtype="f4")  # linear, encoded on read
            dist = self.ctx.texture((width, height), 1, dtype="f4")
            depth = self.ctx.depth_texture((width, height))
            fb = self.ctx.framebuffer(color_attachments=[color, dist], depth_attachment=depth)
            self._targets[(width, height)] = fb
        return fb

    def render(self, surface, camera, key, frames=1, front=None, back=None, matcap=None, **block_options):
        """Colour (H, W, 4) uint8 (sRGB, as Blender displays it), distance (H, W) float32 with NaN
        on a miss, and timings.
        matcap: the image (H, W, 3 or 4) the `matcap` effect looks up, else default_matcap()."""
        if key.degree != surface.degree:
            raise ValueError(f"shader for degree {key.degree}, surface of degree {surface.degree}")
        key = generator.lit_key(key, **block_options)  # the lighting the lights given call for
        program, vao = self.cache.get(key)
        near, far = camera.clip_range(surface.radius, surface.clip)
        world_from_q = np.diag([surface.radius] * 3 + [1.0])
        view, projection = camera.view_matrix(), camera.projection_matrix(near, far)
        form = uniforms.view_frustum_form(
            surface, world_from_q, view, projection, generator.frustum_mode(key), camera.width
        )
        data = uniforms.pack(
            surface,
            generator.domain_of(key),
            world_from_q,
            view,
            projection,
            front or uniforms.DEFAULT_FRONT,
            back or uniforms.DEFAULT_BACK,
            weighted=generator.weighted_coefficients(key),
            frustum_form=form,
            exact=True,
            **block_options,
        )
        exact, data = data, data.astype(np.float32)
        if self._ubo is None or self._ubo.size < data.nbytes:
            self._ubo = self.ctx.buffer(reserve=data.nbytes)
        self._ubo.write(data.tobytes())
        self._ubo.bind_to_uniform_block(0)
        program["SurfaceBlock"].binding = 0
        if "matcap" in key.effects:
            self._bind_matcap(program, default_matcap() if matcap is None else matcap)
        if generator.uses_frustum(key):
            self._bind_texels(program, "frustum_coef", 1, self._frustum_texels(form, key.degree))
        if generator.double_precision(key):
            self._bind_texels(program, "coef_low", 2, uniforms.low_texels(exact, key))
        fb = self._framebuffer(camera.width, camera.height)
        times = []
        for frame in range(frames + 1):
            start = time.perf_counter()
            self._draw(fb, vao)
            self.ctx.finish()
            if frame:  # the first frame is the warm-up
                times.append((time.perf_counter() - start) * 1000)
        self._check()
        color = np.frombuffer(fb.color_attachments[0].read(), np.float32)
        color = colour.display_rgba8(color.reshape(camera.height, camera.width, 4)[::-1])
        dist = np.frombuffer(fb.color_attachments[1].read(), np.float32)
        dist = dist.reshape(camera.height, camera.width)[::-1].copy()
        dist[color[..., 3] == 0] = np.nan  # cleared alpha 0: no fragment was written
        return color, dist, times

    def _bind_matcap(self, program, image):
        image = np.asarray(image)
        if image.dtype != np.uint8:
            image = (np.clip(image, 0.0, 1.0) * 255 + 0.5).astype(np.uint8)
        image = np.ascontiguousarray(image[::-1, :, :3])  # rows bottom-up, as GL samples them
        texture = self.ctx.texture((image.shape[1], image.shape[0]), 3, image.tobytes())
        texture.filter = (self.moderngl.LINEAR, self.moderngl.LINEAR)
        texture.repeat_x = texture.repeat_y = False
        texture.use(location=0)
        program["matcap_image"].value = 0
        if getattr(self, "_matcap", None) is not None:
            self._matcap.release()
        self._matcap = texture

    def _frustum_texels(self, form, degree):
        held = self._frustum
        if held is None or held[0] is not form or held[1] != degree:
            held = self._frustum = (form, degree, uniforms.frustum_texels(form, degree))
        return held[2]

    def _bind_texels(self, program, name, unit, texels):
        """Float RGBA texels (rows, columns, 4) as the sampler `name` on texture unit `unit`: the
        frustum form (uniforms.frustum_texels, unit 1) or the double path's residuals
        (uniforms.low_texels, unit 2). One texture per unit, written again when the texels are
        another array."""
        size = (texels.shape[1], texels.shape[0])
        texture, written = self._textures.get(unit, (None, None))
        if texture is None or texture.size != size:
            if texture is not None:
                texture.release()
            texture, written = self.ctx.texture(size, 4, dtype="f4"), None
            texture.filter = (self.moderngl.NEAREST, self.moderngl.NEAREST)
        if written is not texels:
            texture.write(texels.tobytes())
        self._textures[unit] = (texture, texels)
        texture.use(location=unit)
        if name in program:  # a compiler may drop an unread sampler
            program[name].value = unit

    def _draw(self, fb, vao):
        fb.use()
        self.ctx.enable(self.moderngl.DEPTH_TEST)
        fb.clear(1.0, 1.0, 1.0, 0.0, depth=1.0)
        vao.render(self.moderngl.TRIANGLE_STRIP)


def default_matcap(size=128):
    """A plain white-clay MatCap (a lit sphere seen head on) for renders outside Blender."""
    v, u = np.mgrid[1 : -1 : size * 1j, -1 : 1 : size * 1j]
    nz = np.sqrt(np.clip(1 - u * u - v * v, 0, 1))
    light = np.array([-0.4, 0.5, 0.77]) / np.linalg.norm([-0.4, 0.5, 0.77])
    diffuse = np.clip(u * light[0] + v * light[1] + nz * light[2], 0, 1)
    shade = 0.25 + 0.75 * diffuse
    return np.repeat(shade[..., None], 3, axis=2)
