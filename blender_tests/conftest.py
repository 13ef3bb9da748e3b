import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _has_bpy():
    try:
        import bpy  # noqa: F401
    except ImportError:
        return False
    return True


def bpy_crashes_at_exit():
    """bpy 4.2 (the PyPI module) segfaults at interpreter exit once any property with a Python
    callback (get/update) has been registered, even after unregistering: seen with a one-line
    PropertyGroup. bpy 5.x does not."""
    bpy = sys.modules.get("bpy")
    return bpy is not None and bpy.app.version < (5, 0, 0)


def pytest_unconfigure(config):
    if bpy_crashes_at_exit():
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(int(config._exit_status))


def pytest_sessionfinish(session, exitstatus):
    session.config._exit_status = exitstatus


def pytest_collection_modifyitems(config, items):
    if _has_bpy():
        return
    skip_bpy = pytest.mark.skip(reason="bpy is not importable in this interpreter")
    for item in items:
        if "blender" in item.keywords:
            item.add_marker(skip_bpy)


@pytest.fixture(scope="session")
def gl_renderer():
    from addon.render_moderngl import ModernglRenderer

    return ModernglRenderer()


@pytest.fixture(scope="session")
def blender():
    """bpy with a GPU context and the add-on registered from the checkout."""
    import bpy

    from addon.blender import headless

    headless.ensure_gpu()
    headless.ensure_registered()
    return bpy


@pytest.fixture
def clean_scene(blender):
    """An empty scene for each Blender test (Molecular Nodes style)."""
    bpy = blender
    bpy.ops.wm.read_homefile(use_empty=True)
    from addon.blender import headless

    headless.ensure_registered()
    yield bpy
