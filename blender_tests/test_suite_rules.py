"""The suite's own rules under `make test` (ALGEBRAIC_SURFACES_STRICT=1, blender_tests/conftest.py):
a bpy that cannot be imported stops the run instead of skipping every Blender test, and a skip
for a reason not allowed fails. Each is checked by running pytest on a small file in a child
process."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _pytest(tmp_path, test_source, strict, fake_bpy=False):
    (tmp_path / "test_probe.py").write_text(test_source)
    env = dict(os.environ, ALGEBRAIC_SURFACES_STRICT="1" if strict else "0")
    path = [str(ROOT)]
    if fake_bpy:  # what a machine without libXi sees
        (tmp_path / "fake").mkdir()
        (tmp_path / "fake" / "bpy.py").write_text(
            'raise ImportError("libXi.so.6: cannot open shared object file")\n'
        )
        path.insert(0, str(tmp_path / "fake"))
    env["PYTHONPATH"] = os.pathsep.join(path)
    conftest = ROOT / "blender_tests" / "conftest.py"
    (tmp_path / "conftest.py").write_text(conftest.read_text())
    args = ["-q", "-p", "no:cacheprovider", "-p", "no:xdist", "-rfEs", str(tmp_path)]
    command = [sys.executable, "-m", "pytest", *args]
    return subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)


BLENDER_TEST = "import pytest\npytestmark = pytest.mark.blender\n\ndef test_needs_bpy():\n    import bpy\n"


def test_make_test_stops_when_bpy_cannot_be_imported(tmp_path):
    run = _pytest(tmp_path, BLENDER_TEST, strict=True, fake_bpy=True)
    assert run.returncode == 4 and "bpy cannot be imported" in run.stderr + run.stdout
    assert "libXi" in run.stderr + run.stdout


def test_a_plain_pytest_skips_blender_tests_saying_why(tmp_path):
    run = _pytest(tmp_path, BLENDER_TEST, strict=False, fake_bpy=True)
    assert run.returncode == 0 and "1 skipped" in run.stdout and "libXi" in run.stdout


def test_make_test_fails_a_skip_it_does_not_allow_and_lets_jsurfs_absent_files_pass(tmp_path):
    source = (
        "import pytest\n\n"
        "def test_skipped_for_no_reason():\n    pytest.skip('not today')\n\n"
        "def test_skipped_for_jsurfs_files():\n"
        "    pytest.skip('jsurf files (../shared/reference) are absent')\n"
    )
    run = _pytest(tmp_path, source, strict=True)
    assert run.returncode == 1, run.stdout
    assert "1 failed" in run.stdout and "1 skipped" in run.stdout and "not today" in run.stdout
