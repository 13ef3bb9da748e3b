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
