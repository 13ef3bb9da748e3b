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


def pytest_collection_modifyitems(config, items):
    only_blender = os.environ.get("ALGEBRAIC_SURFACES_ONLY_BLENDER") == "1"
    skip_bpy = pytest.mark.skip(reason="bpy is not importable in this interpreter")
    keep = []
    for item in items:
        is_blender = "blender" in item.keywords
        if only_blender and not is_blender:
            continue
        if is_blender and not _has_bpy():
            item.add_marker(skip_bpy)
        keep.append(item)
    items[:] = keep


@pytest.fixture(scope="session")
def gl_renderer():
    from addon.render_moderngl import ModernglRenderer

    return ModernglRenderer()
