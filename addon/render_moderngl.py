"""Standalone reference renderer: the generated GLSL run by moderngl on headless EGL."""

import time

import numpy as np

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
            color = self.ctx.texture((width, height), 4, dtype="f1")
            dist = self.ctx.texture((width, height), 1, dtype="f4")
            depth = self.ctx.depth_texture((width, height))
            fb = self.ctx.framebuffer(color_attachments=[color, dist], depth_attachment=depth)
            self._targets[(width, height)] = fb
        return fb

    def render(self, surface, camera, key, frames=1, front=None, back=None, **block_options):
        """Colour (H, W, 4) uint8, distance (H, W) float32 with NaN on a miss, and timings."""
        if key.degree != surface.degree:
            raise ValueError(f"shader for degree {key.degree}, surface of degree {surface.degree}")
        program, vao = self.cache.get(key)
        near, far = camera.clip_range(surface.radius, surface.clip)
        data = uniforms.pack(
            surface,
            generator.domain_of(key),
            np.diag([surface.radius] * 3 + [1.0]),
            camera.view_matrix(),
            camera.projection_matrix(near, far),
            front or uniforms.DEFAULT_FRONT,
            back or uniforms.DEFAULT_BACK,
            **block_options,
        )
        if self._ubo is None or self._ubo.size < data.nbytes:
            self._ubo = self.ctx.buffer(reserve=data.nbytes)
        self._ubo.write(data.tobytes())
        self._ubo.bind_to_uniform_block(0)
        program["SurfaceBlock"].binding = 0
        fb = self._framebuffer(camera.width, camera.height)
        times = []
        for frame in range(frames + 1):
            start = time.perf_counter()
            self._draw(fb, vao)
            self.ctx.finish()
            if frame:  # the first frame is the warm-up
                times.append((time.perf_counter() - start) * 1000)
        self._check()
        color = np.frombuffer(fb.color_attachments[0].read(), np.uint8)
        color = color.reshape(camera.height, camera.width, 4)[::-1]
        dist = np.frombuffer(fb.color_attachments[1].read(), np.float32)
        dist = dist.reshape(camera.height, camera.width)[::-1].copy()
        dist[color[..., 3] == 0] = np.nan  # cleared alpha 0: no fragment was written
        return color.copy(), dist, times

    def _draw(self, fb, vao):
        fb.use()
        self.ctx.enable(self.moderngl.DEPTH_TEST)
        fb.clear(1.0, 1.0, 1.0, 0.0, depth=1.0)
        vao.render(self.moderngl.TRIANGLE_STRIP)
