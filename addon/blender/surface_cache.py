"""From an object's properties to a core Surface, cached by everything that defines it.

Animated parameters and coefficients change without update callbacks, so the draw code asks
for the surface every frame; the key makes that cheap when nothing changed.
"""

from collections import OrderedDict

import numpy as np

from ..core.parser import EquationError
from ..core.surface import Surface

_MAX_ENTRIES = 64
_surfaces = OrderedDict()
_last_valid = {}


def surface_key(props):
    if props.use_coefficients:
        source = ("coefficients", tuple((c.i, c.j, c.k, c.value) for c in props.coefficients))
    else:
        source = ("equation", props.valid_equation, tuple((p.name, p.value) for p in props.params))
    return source + (props.radius, props.clip)


def build(props):
    """The core Surface the properties describe (an original object's, or an evaluated copy's,
    which carries the values of a render's frame: live.py)."""
    clip, radius = props.clip.lower(), props.radius
    if props.use_coefficients:
        d = max((c.i + c.j + c.k for c in props.coefficients), default=0)
        mono = np.zeros((d + 1,) * 3)
        for c in props.coefficients:
            mono[c.i, c.j, c.k] += c.value
        return Surface("", {}, radius, clip, monomials=mono)
    return Surface(props.valid_equation, {p.name: p.value for p in props.params}, radius, clip)


def object_key(id_data):
    """A key for an object that no other object shares and a rename does not change: its
    session id (Blender 3.5+), else its library-qualified name ("Name [lib.blend]")."""
    original = getattr(id_data, "original", None) or id_data
    return getattr(original, "session_uid", None) or original.name_full


def surface_for(props):
    """The surface now, or the last valid one of this object; None if there never was one."""
    ident = object_key(props.id_data)
    if not props.valid_equation and not props.use_coefficients:
        return None
    key = surface_key(props)
    surface = _surfaces.get(key)
    if surface is None:
        try:
            surface = build(props)
        except EquationError:
            return _last_valid.get(ident)
        _surfaces[key] = surface
        if len(_surfaces) > _MAX_ENTRIES:
            _surfaces.popitem(last=False)
    _last_valid[ident] = surface
    if len(_last_valid) > _MAX_ENTRIES:
        prune()
    return surface


def prune():
    """Forget the last valid surfaces of objects that are gone (deleted, or a file closed)."""
    import bpy

    alive = {object_key(o) for o in bpy.data.objects if o.type == "EMPTY"}
    for ident in [i for i in _last_valid if i not in alive]:
        del _last_valid[ident]


def clear():
    _surfaces.clear()
    _last_valid.clear()
