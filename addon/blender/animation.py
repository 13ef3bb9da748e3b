"""Keyframes (in the active action or in NLA strips) and drivers on a surface's parameters follow
the parameter's name.

The parameters are a collection, and Blender keys an item by its index
(``algebraic_surface.params[0].value``); an equation edit that adds, removes or reorders
parameters would then hand a curve to another parameter. Before the collection is rebuilt, every
such path is rewritten to the item's name (``algebraic_surface.params["r"].value``, which
Blender resolves by name): the curve keeps driving "r" wherever it now sits, and a parameter that
disappears keeps its curve, unresolved and harmless, until it comes back.
"""

import re

INDEX_PATH = re.compile(r"^algebraic_surface\.params\[(\d+)\]\.(\w+)$")


def _action_curves(action, slot):
    """The F-curves of an action (legacy, or the channel bag of a slotted action's slot)."""
    if action is None:
        return []
    if hasattr(action, "fcurves"):
        return list(action.fcurves)
    from bpy_extras import anim_utils

    bag = anim_utils.action_get_channelbag_for_slot(action, slot)
    return list(bag.fcurves) if bag else []


def curves(anim):
    """Every curve that animates the object: its active action's, its NLA strips' actions' and
    its drivers."""
    found = _action_curves(anim.action, getattr(anim, "action_slot", None))
    for track in anim.nla_tracks:
        for strip in track.strips:
            found += _action_curves(strip.action, getattr(strip, "action_slot", None))
    return found + list(anim.drivers)


def name_path(name, attr="value"):
    return f'algebraic_surface.params["{name}"].{attr}'


def follow_names(obj, names):
    """Rewrite the index paths of obj's curves and drivers to names; names: the parameters in
    their order before the edit."""
    anim = getattr(obj, "animation_data", None)
    if anim is None:
        return
    for curve in curves(anim):
        match = INDEX_PATH.match(curve.data_path)
        if match and int(match[1]) < len(names):
            curve.data_path = name_path(names[int(match[1])], match[2])
