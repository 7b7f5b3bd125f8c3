"""The whole window in a theme's colours: Qt's Fusion style (``ThemedStyle``) with a QPalette per theme.

Fusion draws every widget from the palette alone (the platform styles use
their own colours for some), so one palette set on the application colours
the docks, editors, menus, dialogs and tooltips alike.
"""

from __future__ import annotations

from PySide6.QtCore import QCoreApplication, QEvent
from PySide6.QtGui import QColor, QPalette
from PySide6.QtWidgets import QApplication, QToolTip

from springlab.app.drawing.indicator_style import BASE_STYLE, ThemedStyle
from springlab.app.drawing.theme import Theme

__all__ = ["window_palette", "apply_window_theme"]

STYLE = BASE_STYLE

Role = QPalette.ColorRole
Group = QPalette.ColorGroup


def window_palette(theme: Theme) -> QPalette:
    """The QPalette of ``theme``: window, base, text, button, highlight, tooltip and disabled colours."""
    colours = theme.window
    # Built from the button and window colours, so Qt derives the bevel shades (light, mid, dark, shadow).
    palette = QPalette(QColor(colours.button), QColor(colours.window))
    roles = {
        Role.Window: colours.window, Role.WindowText: colours.window_text, Role.Base: colours.base,
        Role.AlternateBase: colours.alternate_base, Role.Text: colours.text, Role.Button: colours.button,
        Role.ButtonText: colours.button_text, Role.BrightText: colours.highlighted_text,
        Role.Highlight: colours.highlight, Role.HighlightedText: colours.highlighted_text,
        Role.ToolTipBase: colours.tooltip_base, Role.ToolTipText: colours.tooltip_text,
        Role.Link: colours.link, Role.LinkVisited: colours.link, Role.PlaceholderText: colours.placeholder,
    }
    for role, colour in roles.items():
        palette.setColor(role, QColor(colour))
    for role in (Role.WindowText, Role.Text, Role.ButtonText, Role.HighlightedText, Role.ToolTipText):
        palette.setColor(Group.Disabled, role, QColor(colours.disabled_text))
    # A disabled selection keeps a visible but quieter highlight.
    palette.setColor(Group.Disabled, Role.Highlight, QColor(colours.button))
    return palette


def apply_window_theme(theme: Theme, app: QApplication | None = None) -> None:
    """Give the application the Fusion style (once) and ``theme``'s palette, tooltips included."""
    app = app if app is not None else QApplication.instance()
    if app is None:
        return
    style = app.style()
    if not isinstance(style, ThemedStyle):
        style = ThemedStyle()
        app.setStyle(style)  # before the palette: setting a style resets the palette to its own
    style.outline = QColor(theme.indicator_outline)
    palette = window_palette(theme)
    app.setPalette(palette)
    QToolTip.setPalette(palette)
    # Qt posts the change to every widget; delivered now, a grab or export right after shows the new colours.
    QCoreApplication.sendPostedEvents(None, QEvent.Type.ApplicationPaletteChange)
