"""`make mutants`: realistic breakages of the renderer, each applied to a scratch copy of the
checkout, and the tests that must catch it run there; every mutant must make them fail.

    python -m blender_tests.mutants [--only NAME ...] [--report out/mutants.md]

A mutant is a named list of exact text edits (each `old` must occur once in its file, so an edit
that no longer applies is an error, not a silent survivor) and the test files to run, stopping
at the first failure. The report names the test that killed each mutant. Exit status 1 when one
survives, 2 when one cannot be applied.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Mutant:
    name: str
    summary: str
    edits: tuple  # (path, old, new)
    tests: tuple  # pytest arguments: files, -k expressions


MUTANTS = (
    Mutant(
        "top_degree_dropped",
        "the Bernstein conversion drops every monomial of the top degree",
        (
            (
                "addon/core/bernstein.py",
                "    c = np.asarray(c, float)\n    d = c.shape[0] - 1 if degree is None else degree",
                "    c = np.asarray(c, float)\n    c = c * (np.indices(c.shape).sum(0) < c.shape[0] - 1)\n"
                "    d = c.shape[0] - 1 if degree is None else degree",
            ),
        ),
        ("blender_tests/test_shader_generation.py", "blender_tests/test_presets.py", "-k", "draws or degree"),
    ),
    Mutant(
        "farther_root",
        "isolate follows the right half first where both halves change sign: a farther root",
        (
            (
                "shaders/root_isolate.glsl",
                "    if (changes_left > 0) {",
                "    if (changes_left > 0 && changes_right == 0) {",
            ),
        ),
        ("blender_tests/test_presets.py", "-k", "draws"),
    ),
    Mutant(
        "farther_root_on_a_tenth",
        "the farther root on one pixel in ten (by screen position) where a ray meets two",
        (
            (
                "shaders/root_isolate.glsl",
                "    if (changes_left > 0) {",
                "    if (changes_left > 0 && (changes_right == 0\n"
                "        || int(gl_FragCoord.x + 3.0 * gl_FragCoord.y) % 10 != 0)) {",
            ),
        ),
        ("blender_tests/test_presets.py", "-k", "draws"),
    ),
    Mutant(
        "jsurf_rotation_transposed",
        "the .jsurf rotation read and written transposed (export and import still agree)",
        (
            (
                "addon/core/jsurf.py",
                "    m = np.array(_floats(props, key, 16)).reshape(4, 4)\n",
                "    m = np.array(_floats(props, key, 16)).reshape(4, 4)\n"
                "    m[:3, :3] = m[:3, :3].T.copy()\n",
            ),
            (
                "addon/core/jsurf.py",
                '"rotation_matrix=" + _vector(surface.transform.reshape(-1))',
                '"rotation_matrix=" + _vector(_transposed3(surface.transform).reshape(-1))',
            ),
            (
                "addon/core/jsurf.py",
                "def dump(surface):",
                "def _transposed3(m):\n    m = m.copy()\n    m[:3, :3] = m[:3, :3].T.copy()\n"
                "    return m\n\n\ndef dump(surface):",
            ),
        ),
        ("blender_tests/test_core_jsurf.py", "blender_tests/test_jsurf_gallery.py"),
    ),
    Mutant(
        "ortho_rays_at_centre",
        "orthographic rays all start at the view centre",
        (
            (
                "shaders/ray.glsl",
                "origin_view = vec3((ndc.x - p[3][0]) / p[0][0], (ndc.y - p[3][1]) / p[1][1], 0.0);",
                "origin_view = vec3((0.0 - p[3][0]) / p[0][0], (0.0 - p[3][1]) / p[1][1], 0.0);",
            ),
        ),
        ("blender_tests/test_shader_accuracy.py", "-k", "every_view"),
    ),
    Mutant(
        "front_back_swapped",
        "two_sided paints the front colour on the back and the back colour on the front",
        (
            (
                "shaders/effects/two_sided.glsl",
                "hit.front ? surf.front_color.rgb : surf.back_color.rgb",
                "hit.front ? surf.back_color.rgb : surf.front_color.rgb",
            ),
        ),
        ("blender_tests/test_effects.py", "blender_tests/test_jsurf_gallery.py"),
    ),
    Mutant(
        "blossom_off_by_one",
        "the Horner blossom (degrees above 6) stops one power of L_3 short",
        (
            (
                "shaders/blossom_horner.glsl",
                "for (int a3 = n2 - 1; a3 >= 0; a3--)",
                "for (int a3 = n2 - 1; a3 > 0; a3--)",
            ),
        ),
        ("blender_tests/test_presets.py", "-k", "draws"),
    ),
    Mutant(
        "inner_ball_not_cut",
        "pieces are not cut where the ray crosses the inner ball's sphere",
        (
            (
                "shaders/domain_adaptive.glsl",
                "if (inner_radius() > 0.0 && sphere_crossings(ray, inner_radius(), enter, leave)) {",
                "if (false && sphere_crossings(ray, inner_radius(), enter, leave)) {",
            ),
        ),
        ("blender_tests/test_hard_cases.py", "blender_tests/test_presets.py", "-k", "node or draws"),
    ),
    Mutant(
        "double_without_residuals",
        "the double path computes in double from the float32 coefficients alone (coef_low zero)",
        (
            (
                "addon/shadergen/uniforms.py",
                "    low = (tail - tail.astype(np.float32).astype(float)).astype(np.float32)",
                "    low = np.zeros_like(tail, np.float32)",
            ),
        ),
        ("blender_tests/test_high_degree.py", "-k", "first_root"),
    ),
)


def scratch_copy(parent):
    """The checkout's tracked and untracked-but-not-ignored files in parent/main, with ../shared
    beside it where the checkout has one."""
    files = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout.split("\0")  # fmt: skip
    dest = Path(parent) / "main"
    for name in filter(None, files):
        source = ROOT / name
        if source.is_file():
            target = dest / name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target)
    shared = ROOT.parent / "shared"
    if shared.is_dir():
        os.symlink(shared, Path(parent) / "shared")
    return dest


def apply(mutant, dest):
    for path, old, new in mutant.edits:
        target = dest / path
        text = target.read_text()
        if text.count(old) != 1:
            raise ValueError(f"{mutant.name}: {path} holds {text.count(old)} copies of {old!r}")
        target.write_text(text.replace(old, new))


def run(mutant):
    """(killed, the first failing test or why not, seconds)."""
    with tempfile.TemporaryDirectory(prefix=f"mutant-{mutant.name}-") as parent:
        dest = scratch_copy(parent)
        apply(mutant, dest)
        start = time.perf_counter()
        env = dict(os.environ, PYTHONPATH=str(dest))
        done = subprocess.run(
            [sys.executable, "-m", "pytest", "-x", "-q", "-rfE", "-p", "no:cacheprovider", *mutant.tests],
            cwd=dest, env=env, capture_output=True, text=True,
        )  # fmt: skip
        seconds = time.perf_counter() - start
    failed = re.findall(r"^(?:FAILED|ERROR) (\S+)", done.stdout, re.M)
    if done.returncode == 1 and failed:
        return True, failed[0], seconds
    if done.returncode == 5:
        return False, "no test ran", seconds
    if done.returncode != 0:
        return False, f"pytest exit {done.returncode}: {done.stdout[-300:]}", seconds
    return False, "survived", seconds


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", nargs="*", help="mutant names (default: all)")
    parser.add_argument("--report", default="out/mutants.md")
    args = parser.parse_args(argv)
    chosen = [m for m in MUTANTS if not args.only or m.name in args.only]
    unknown = set(args.only or ()) - {m.name for m in MUTANTS}
    if unknown:
        parser.error(f"unknown mutants: {', '.join(sorted(unknown))}")
    rows, survivors = [], 0
    for mutant in chosen:
        try:
            killed, why, seconds = run(mutant)
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        survivors += not killed
        verdict = "killed" if killed else "SURVIVED"
        print(f"{mutant.name}: {verdict} by {why} ({seconds:.0f} s)", flush=True)
        rows.append(f"| `{mutant.name}` | {mutant.summary} | {verdict} | `{why}` | {seconds:.0f} |")
    report = Path(args.report)
    report.parent.mkdir(parents=True, exist_ok=True)
    head = ["| mutant | breakage | result | first failing test | s |", "|---|---|---|---|---|"]
    report.write_text("# Mutants (`make mutants`)\n\n" + "\n".join(head + rows) + "\n")
    return 1 if survivors else 0


if __name__ == "__main__":
    sys.exit(main())
