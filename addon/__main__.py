import os
import sys

from .cli import main

try:
    code = main()
    sys.stdout.flush()
except BrokenPipeError:  # `presets | head`: the reader left; stop quietly, as SIGPIPE would
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    code = 0
bpy = sys.modules.get("bpy")
if bpy is not None and bpy.app.version < (5, 0, 0):
    # bpy 4.2 (PyPI) segfaults at exit once properties with Python callbacks were registered.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)
sys.exit(code)
