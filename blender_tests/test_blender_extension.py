"""The extension as users get it: registration, and the zip installed by Blender itself."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.blender

ROOT = Path(__file__).resolve().parent.parent


def _leftovers(bpy):
    from addon.blender import registration, ui

    return {
        "property": hasattr(bpy.types.Object, "algebraic_surface"),
        "panel": hasattr(bpy.types, "VIEW3D_PT_algebraic_surface"),
        "operator": hasattr(bpy.ops.object, "algebraic_surface_add")
        and "algebraic_surface_add" in dir(bpy.ops.object),
        "load_handler": registration._on_load in bpy.app.handlers.load_post,
        "draw_handler": registration._draw_handle is not None,
        "menu": ui.add_menu in getattr(bpy.types.VIEW3D_MT_add.draw, "_draw_funcs", []),
    }


def test_register_unregister_twice_leaves_nothing_behind(blender):
    import addon

    bpy = blender
    try:
        for _ in range(2):
            addon.unregister()
            left = _leftovers(bpy)
            assert not any(v for k, v in left.items() if k != "operator"), left
            addon.register()
            assert all(v for k, v in _leftovers(bpy).items() if k != "operator")
    finally:
        if not hasattr(bpy.types.Object, "algebraic_surface"):
            addon.register()
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.object.algebraic_surface_add(preset="sphere")
    assert bpy.context.active_object.algebraic_surface.degree == 2


def test_manifest_declares_the_contract_id_and_minimum_version():
    import tomllib

    manifest = tomllib.loads((ROOT / "addon" / "blender_manifest.toml").read_text())
    assert manifest["id"] == "algebraic_surfaces"
    assert manifest["blender_version_min"] == "4.2.0"
    assert manifest["license"][0].startswith("SPDX:GPL")
    assert ".jsurf" in manifest["permissions"]["files"]  # it reads and writes files (Blender's rule)
    assert "example" not in manifest.get("website", "")  # no placeholder


def test_zip_holds_shaders_and_presets_and_no_tests_or_caches(tmp_path):
    import zipfile

    from addon import build_zip

    path = build_zip.build(tmp_path / "algebraic_surfaces.zip")
    names = zipfile.ZipFile(path).namelist()
    assert "blender_manifest.toml" in names and "__init__.py" in names
    assert any(n.startswith("shaders/") and n.endswith(".glsl") for n in names)
    assert "shaders/effects/lighting.glsl" in names
    assert any(n.startswith("presets/") and n.endswith(".toml") for n in names)
    assert not any("__pycache__" in n or n.endswith(".pyc") or "test" in n for n in names)
    assert not {"cli.py", "__main__.py", "render_moderngl.py", "build_zip.py"} & set(names)  # dev tools


INSTALL_SCRIPT = r"""
import importlib, importlib.util, json, sys
assert importlib.util.find_spec("addon") is None, "the checkout must not be importable here"
import bpy
bpy.ops.extensions.package_install_files(filepath=sys.argv[-1], repo="user_default",
                                          enable_on_install=True)
pkg = "bl_ext.user_default.algebraic_surfaces"
assert pkg in sys.modules, sorted(m for m in sys.modules if m.startswith("bl_ext"))
bpy.ops.wm.read_homefile(use_empty=True)
bpy.ops.object.algebraic_surface_add(preset="dervish")
obj = bpy.context.active_object
headless = importlib.import_module(pkg + ".blender.headless")
camera = importlib.import_module(pkg + ".core.camera")
headless.ensure_gpu()
cam = camera.Camera((11.4, -7.6, 7.6), width=48, height=48)
rgba, depth, times = headless.render_scene(cam, 1, 3.8)
result = {"degree": obj.algebraic_surface.degree, "file": importlib.import_module(pkg).__file__,
          "hits": int((depth == depth).sum())}
print(json.dumps(result), flush=True)
import os
os._exit(0)  # bpy 4.2 segfaults at exit after registering properties with callbacks
"""


def test_zip_installs_with_blenders_extension_installer_and_draws(tmp_path):
    from addon import build_zip

    path = build_zip.build(tmp_path / "dist" / "algebraic_surfaces.zip")
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["BLENDER_USER_RESOURCES"] = str(tmp_path / "user")
    run = subprocess.run(
        [sys.executable, "-I", "-c", INSTALL_SCRIPT, str(path)],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    result = json.loads(run.stdout.strip().splitlines()[-1])
    assert result["degree"] == 5
    assert str(tmp_path / "user") in result["file"]
    assert result["hits"] > 200
