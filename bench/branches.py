"""`make bench` → bench/branches.md: what a branch not taken costs on this machine's rasterizer.

A GPU skips the body of an `if` that no lane of a group takes. Mesa's llvmpipe (a CPU
rasterizer, eight lanes a vector) runs it under a mask of no lanes, whatever the condition, and
runs a loop's body once more than its longest lane needs: only a loop's further iterations are
saved. So on llvmpipe every line of a shader costs on every pixel, and a path no ray takes is not
free: the default program leaves the volume's path out unless some ray reads it
(generator.volume_rays). One fragment shader a row, 512x512, a body of 200 sin/cos lines, as a
ratio to the same body run on every pixel (median of paired rounds in one run).

    python -m bench.branches
"""

import json
import os
import statistics
import time
from pathlib import Path

os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")

import numpy as np  # noqa: E402

OUT = Path(__file__).resolve().parent
SIZE = 512
ROUNDS = 5
BODY = "".join("  acc = sin(acc) * 1.0001 + cos(acc * 1.3);\n" for _ in range(200))
CASES = {
    "the body on every pixel": "{body}",
    "inside an if no pixel takes (condition from the pixel)": "if (p.x > 5.0) {{\n{body}}}",
    "inside an if no pixel takes (condition from a uniform)": "if (u > 5.0) {{\n{body}}}",
    "inside a loop no pixel enters": "for (int i = 0; i < (p.x > 5.0 ? 1 : 0); i++) {{\n{body}}}",
    "after a discard of every pixel": "if (p.x < 5.0) {{ discard; }}\n{body}",
    "inside an if half the pixels take (left half)": "if (p.x > 0.0) {{\n{body}}}",
    "no body": "",
}
VERTEX = """#version 330
in vec2 position;
out vec2 p;
void main() { p = position; gl_Position = vec4(position, 0, 1); }"""


def fragment(case):
    return (
        "#version 330\nin vec2 p;\nout vec4 o;\nuniform float u;\nvoid main() {\n  float acc = p.x;\n"
        + case.format(body=BODY)
        + "\n  o = vec4(acc);\n}\n"
    )


def frame_ms(ctx, vao):
    start = time.perf_counter()
    vao.render(vao.mode)
    ctx.finish()
    return (time.perf_counter() - start) * 1000


def measure():
    import moderngl

    ctx = moderngl.create_standalone_context(backend="egl")
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4").tobytes())
    ctx.framebuffer(color_attachments=[ctx.texture((SIZE, SIZE), 4, dtype="f4")]).use()
    vaos = {}
    for name, case in CASES.items():
        program = ctx.program(vertex_shader=VERTEX, fragment_shader=fragment(case))
        if "u" in program:
            program["u"].value = 1.0
        vaos[name] = ctx.vertex_array(program, [(quad, "2f", "position")], mode=moderngl.TRIANGLE_STRIP)
        frame_ms(ctx, vaos[name])  # compile at the first draw
    base = list(CASES)[0]
    rounds = [
        {name: min(frame_ms(ctx, vao) for _ in range(3)) for name, vao in vaos.items()} for _ in range(ROUNDS)
    ]
    rows = [
        {"case": name, "ms": statistics.median(r[name] for r in rounds),
         "share": statistics.median(r[name] / r[base] for r in rounds)}
        for name in CASES
    ]  # fmt: skip
    return ctx.info["GL_RENDERER"], rows


def write(renderer, rows):
    lines = [
        "# What a branch not taken costs (llvmpipe)",
        "",
        f"`make bench` (`python -m bench.branches`) writes this file. {renderer}, {SIZE}x{SIZE}: a "
        "fragment shader whose body is 200 lines of sin/cos, placed as each row says; its frame "
        "time and its share of the body run on every pixel (median of paired rounds in one run). "
        "A GPU skips a branch no lane takes; here only a loop's further iterations are saved, so "
        "every line of a shader costs on every pixel.",
        "",
        "| the body | ms | share |",
        "|---|---|---|",
    ]
    lines += [f"| {r['case']} | {r['ms']:.1f} | {r['share']:.0%} |" for r in rows]
    (OUT / "branches.md").write_text("\n".join(lines) + "\n")
    (OUT / "branches.json").write_text(json.dumps({"renderer": renderer, "rows": rows}, indent=1) + "\n")


def main():
    renderer, rows = measure()
    write(renderer, rows)
    for r in rows:
        print(f"{r['share']:5.0%} {r['ms']:7.1f} ms  {r['case']}")


if __name__ == "__main__":
    main()
