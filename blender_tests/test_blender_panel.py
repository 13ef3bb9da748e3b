"""The sidebar panel at Blender's default sidebar width: no text is cut short.

Blender cuts a label that does not fit its space and shows "…" instead. The panels' draw code
runs here against a recording layout that hands out space the way Blender's layout does at the
default sidebar width (229 px at UI scale 1, as the real-window test measured in Debian's
Blender 3.4: 180 px of content, 40% of it for a split property's label), and every text is
measured with Blender's own font (blf). The real-window test keeps screenshots of the same
panels (out/window/panel_*_sidebar.png) for the eye.
"""

from types import SimpleNamespace

import pytest
from blender_helpers import add_surface

pytestmark = pytest.mark.blender

SIDEBAR = 229  # px: the sidebar region at its default width, UI scale 1 (tabs included)
CONTENT = 180  # px of it a panel's rows span
SPLIT = 0.4  # use_property_split: the label's share of the row
PAD = 6  # px a label or button keeps around its text
BOX = 11  # px a box takes on each side (3.4's window: a 150 px label fits in a box, 158 px does not)
CHECKBOX = 20  # px a checkbox takes before its text
DROPDOWN = 18  # px an enum menu's arrow takes


class Layout:
    """Records (text, width available) for everything drawn with text."""

    def __init__(self, width, texts, split=False):
        self.width, self.texts = width, texts
        self.use_property_split = split
        self.use_property_decorate = False
        self.active = self.alert = self.enabled = True
        self.alignment = "EXPAND"
        self._heading = ""
        self._children = 0

    def _child(self, width=None, heading=""):
        child = Layout(self.width if width is None else width, self.texts, self.use_property_split)
        child._heading = heading
        if heading and self.use_property_split:
            self._text(heading, self.width * SPLIT)
        return child

    def _text(self, text, width):
        if text:
            self.texts.append((text, width))

    def column(self, align=False, heading=""):
        return self._child(heading=heading)

    def row(self, align=False, heading=""):
        return self._child(heading=heading)

    def box(self):
        return self._child(self.width - 2 * BOX)

    def split(self, factor=0.5, align=False):
        return Split(self, factor)

    def separator(self, **_):
        pass

    def label(self, text="", icon="NONE", **_):
        self._text(text, self.width - (CHECKBOX if icon != "NONE" else 0) - PAD)

    def menu(self, menu, text=None, icon="NONE", **_):
        import bpy

        label = getattr(bpy.types, menu).bl_label if text is None else text
        self._text(label, self.width - DROPDOWN - (CHECKBOX if icon != "NONE" else 0) - PAD)

    def operator(self, operator, text=None, icon="NONE", **_):
        import bpy

        module, name = operator.split(".")
        label = getattr(getattr(bpy.ops, module), name).get_rna_type().name if text is None else text
        self._text(label, self.width - PAD)
        return SimpleNamespace()

    def template_list(self, *args, **kw):
        pass

    def prop(self, data, name, text=None, expand=False, **_):
        rna = data.bl_rna.properties[name]
        label = rna.name if text is None else text
        value_width = self.width * (1 - SPLIT) if self.use_property_split else self.width
        if rna.type == "BOOLEAN":
            self._text(label, value_width - CHECKBOX - PAD)
            return
        if self.use_property_split:
            self._text(label, self.width * SPLIT - PAD)
        elif rna.type != "ENUM" or not expand:
            value_width = self.width / 2  # a label and its value share an unsplit row
            self._text(label, value_width - PAD)
        if rna.type == "ENUM":
            items = [item.name for item in rna.enum_items]
            if expand:
                for item in items:
                    self._text(item, value_width / len(items) - PAD)
            else:
                self._text(rna.enum_items[getattr(data, name)].name, value_width - DROPDOWN - PAD)


class Split:
    """A split row: the first child gets `factor` of the width, the next the rest."""

    def __init__(self, parent, factor):
        self.parent, self.factor, self.count = parent, factor, 0

    def _next(self):
        share = self.factor if self.count == 0 else 1 - self.factor
        self.count += 1
        return Layout(self.parent.width * share, self.parent.texts, self.parent.use_property_split)

    def row(self, align=False):
        return self._next()

    def column(self, align=False):
        return self._next()

    def label(self, text="", **kw):
        self._next().label(text=text, **kw)


def _draw_every_panel(bpy, obj):
    from addon.blender import ui

    texts = []
    region = SimpleNamespace(width=SIDEBAR)
    context = SimpleNamespace(active_object=obj, region=region, preferences=bpy.context.preferences)
    for panel in (c for c in ui.CLASSES if issubclass(c, bpy.types.Panel)):
        layout = Layout(CONTENT, texts)
        panel.draw(SimpleNamespace(layout=layout), context)
    return texts


def _cut_short(texts):
    from addon.blender.ui import text_width

    return [(text, round(text_width(text)), round(room)) for text, room in texts if text_width(text) > room]


@pytest.mark.parametrize("preset", ["kummer", "dervish"])
def test_no_panel_text_is_cut_short_at_the_default_sidebar_width(clean_scene, preset):
    bpy = clean_scene
    obj = add_surface(bpy, preset=preset)
    texts = _draw_every_panel(bpy, obj)
    assert len(texts) > 20, "the recorder saw the panels' texts"
    assert _cut_short(texts) == []


def test_an_error_message_wraps_to_the_sidebar_instead_of_being_cut(clean_scene):
    bpy = clean_scene
    obj = add_surface(bpy, preset="kummer")
    obj.algebraic_surface.equation = "(x^2+y^2+z^2-mu^2)^2-lambda*(x+"
    assert obj.algebraic_surface.error
    texts = _draw_every_panel(bpy, obj)
    words = obj.algebraic_surface.error.split()
    shown = " ".join(t for t, _ in texts if t.split() and t.split()[0] in words)
    assert all(w in shown for w in words)
    assert _cut_short(texts) == []


def test_the_recorder_sees_a_long_label_as_cut_short():
    """The check itself: a label wider than the sidebar is reported."""
    texts = []
    Layout(CONTENT, texts).label(text="Degree 5, 56 Bernstein coefficients, compile 10 ms")
    pytest.importorskip("bpy")
    assert _cut_short(texts)
