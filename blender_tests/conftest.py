import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


# `make test` sets this: there a test may be skipped only for a reason in ALLOWED_SKIPS (the
# files of other projects, which stay out of the repository, absent beside the checkout; the
# moderngl comparison on OpenGL Blender, test_blender_drawing.ONE_GL_PROCESS); any other skip
# fails, and a bpy that cannot be imported stops the run.
STRICT = os.environ.get("ALGEBRAIC_SURFACES_STRICT") == "1"
ALLOWED_SKIPS = ("../shared", "moderngl beside OpenGL Blender")


def _bpy_import_error():
    """Why bpy cannot be imported (a missing system library names itself), or None."""
    try:
        import bpy  # noqa: F401
    except ImportError as exc:
        return f"{type(exc).__name__}: {exc}"
    return None


def _has_bpy():
    return _bpy_import_error() is None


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
    error = _bpy_import_error()
    if error is None or not any("blender" in item.keywords for item in items):
        return
    if STRICT:
        raise pytest.UsageError(f"bpy cannot be imported ({error}): `make test` runs every Blender test")
    skip_bpy = pytest.mark.skip(reason=f"bpy is not importable in this interpreter ({error})")
    for item in items:
        if "blender" in item.keywords:
            item.add_marker(skip_bpy)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Under STRICT, a skip for any reason but ALLOWED_SKIPS is a failure."""
    outcome = yield
    report = outcome.get_result()
    if STRICT and report.skipped and not hasattr(report, "wasxfail"):
        reason = str(report.longrepr[-1] if isinstance(report.longrepr, tuple) else report.longrepr)
        if not any(allowed in reason for allowed in ALLOWED_SKIPS):
            report.outcome = "failed"
            report.longrepr = f"skipped under `make test`, where skips are not allowed: {reason}"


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
