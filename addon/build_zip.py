"""Builds the installable extension zip: the add-on package with shaders/ and presets/ inside.

Usage: python -m addon.build_zip dist/algebraic_surfaces-VERSION.zip
"""

import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXCLUDED_PARTS = {"__pycache__", ".pytest_cache"}
# Development tools that run from the checkout, not inside Blender: the command line, the
# standalone moderngl renderer and this builder.
DEVELOPMENT_ONLY = {"__main__.py", "cli.py", "render_moderngl.py", "build_zip.py"}


def files():
    addon = ROOT / "addon"
    for path in sorted(addon.rglob("*")):
        relative = path.relative_to(addon)
        if path.is_file() and not EXCLUDED_PARTS & set(path.parts) and path.suffix != ".pyc":
            if str(relative) not in DEVELOPMENT_ONLY:
                yield path, relative
    for folder in ("shaders", "presets"):
        for path in sorted((ROOT / folder).rglob("*")):
            if path.is_file() and not EXCLUDED_PARTS & set(path.parts):
                yield path, path.relative_to(ROOT)


def build(target):
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as zf:
        for path, arcname in files():
            zf.write(path, str(arcname))
    return target


if __name__ == "__main__":
    print(f"wrote {build(sys.argv[1])}")
