"""Keyframes and drivers on a surface's parameters follow the parameter's name.

The parameters are a collection, and Blender keys an item by its index
(``algebraic_surface.params[0].value``); an equation edit that adds, removes or reorders
parameters would then hand a curve to another parameter. Before the collection is rebuilt, every
such path is rewritten to the item's name (``algebraic_surface.params["r"].value``, which
Blender resolves by name): the curve keeps driving "r" wherever it now sits, and a parameter that
disappears keeps its curve, unresolved and harmless, until it comes back.
"""

import re

INDEX_PATH = re.compile(r"^algebraic_surface\.params\[(\d+)\]\.(\w+)$")


def fcurves(obj):
    """{(data_path, index): F-curve} of the object's action (legacy and slotted actions)."""
    anim = obj.animation_data
    if anim is None or anim.action is None:
        return {}
    action = anim.action
    if hasattr(action, "fcurves"):
        curves = action.fcurves
    else:
        from bpy_extras import anim_utils

        bag = anim_utils.action_get_channelbag_for_slot(action, anim.action_slot)
        curves = bag.fcurves if bag else ()
    return {(c.data_path, c.array_index): c for c in curves}


def name_path(name, attr="value"):
    return f'algebraic_surface.params["{name}"].{attr}'


def follow_names(obj, names):
    """Rewrite the index paths of obj's curves and drivers to names; names: the parameters in
    their order before the edit."""
    anim = getattr(obj, "animation_data", None)
    if anim is None:
        return
    curves = list(fcurves(obj).values()) + list(anim.drivers)
    for curve in curves:
        match = INDEX_PATH.match(curve.data_path)
        if match and int(match[1]) < len(names):
            curve.data_path = name_path(names[int(match[1])], match[2])
