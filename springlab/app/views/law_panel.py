"""Editors for the three force laws: a picker of named laws and a formula field for each.

A formula is committed, never applied half-typed: the field applies its text
on Enter, when the field loses the focus, or when a law is picked from the
list, as one undo step. While the text is being typed, the line under the
field says whether it reads as a formula, shows its math form or what is
wrong, and the law in use, its constants and the plots stay as they are;
Escape brings the law in use back. A name the committed formula introduces
(``eps`` in ``k*x + eps*x**3``) becomes a constant with its own slider in the
parameter panel. Text refused on commit stays in the field, marked, with the
reason for that refusal.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QSignalBlocker
from PySide6.QtGui import QColor, QPalette
from PySide6.QtWidgets import QComboBox, QGridLayout, QGroupBox, QLabel, QScrollArea, QWidget

from springlab.app.drawing.theme import DARK, LIGHT
from springlab.app.state.law_catalog import NAMED_LAWS, name_of
from springlab.app.state.simulation import SimulationState
from springlab.app.views.law_field import LawField, LawPreview
from springlab.model.formula import LAW_VARIABLES, parse_formula, pretty

__all__ = ["LawPanel", "reason", "sentence"]

CUSTOM = "Custom formula"
#: Characters a law picker shows at its narrowest.
PICKER_CHARS = 10
EQUATION = "m·x″ = F(t) − b(v) − k(x)"
TITLES = {"spring": "Spring k(x)", "damping": "Damping b(v)", "forcing": "Driving F(t)"}


def _canonical(law: str, text: str) -> str:
    return parse_formula(law, text).canonical()


def reason(law: str, message: str) -> str:
    """A parser's or the model's message as the line under ``law``'s field says it: without the law's name
    (the line is under the field) and without the list of what is allowed (the field's tooltip has it)."""
    prefix = f"{law}: "
    text = message[len(prefix):] if message.startswith(prefix) else message
    text = text.removeprefix("not a formula: ")
    return text.split("; allowed: ")[0].rstrip(". ")


def sentence(text: str) -> str:
    return text[:1].upper() + text[1:]


class LawPanel(QGroupBox):
    """Pick or type the spring, damping and driving laws; a law changes only when its text is committed."""

    def __init__(self, state: SimulationState, apply, parent: QWidget | None = None) -> None:
        """``apply(**laws)`` sets laws on the window and returns False if they were refused."""
        super().__init__("Force laws", parent)
        self.setObjectName("law_panel")
        self._state = state
        self._apply = apply
        self.pickers: dict[str, QComboBox] = {}
        self.fields: dict[str, LawField] = {}
        #: The line under each field: the law in use, the typed text's form, or what is wrong with it.
        self.previews: dict[str, LawPreview] = {}
        self._tips: dict[str, str] = {}
        #: The reason the state gave for refusing the law being committed from here.
        self._refusal = ""
        state.rejected.connect(self._note_refusal)
        grid = QGridLayout(self)
        grid.setColumnStretch(1, 1)
        # The equation in the group rather than in its title: a title never wraps, and its width would
        # be the whole side column's least width at a large presentation zoom.
        equation = QLabel(EQUATION, self)
        equation.setObjectName("law_equation")
        equation.setWordWrap(True)
        equation.setToolTip("Newton's second law with the three force laws below")
        grid.addWidget(equation, 0, 0, 1, 2)
        for row, law in enumerate(LAW_VARIABLES):
            picker = QComboBox(self)
            picker.setObjectName(f"law_{law}_picker")
            for label, formula, tip in NAMED_LAWS[law]:
                picker.addItem(label, formula)
                picker.setItemData(picker.count() - 1, f"{tip}\n{formula}", 3)  # 3: ToolTipRole
            picker.addItem(CUSTOM, None)
            picker.setToolTip(f"Choose a named {law} law; it is applied at once")
            # As narrow as ten characters (a longer name is elided): the side column fits at a large zoom.
            picker.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
            picker.setMinimumContentsLength(PICKER_CHARS)
            picker.activated.connect(lambda index, law=law: self._picked(law, index))
            field = LawField(self)
            field.setObjectName(f"law_{law}")
            field.setClearButtonEnabled(True)
            variables = ", ".join(LAW_VARIABLES[law])
            field.setToolTip(f"The {law} force as a formula in {variables} and m, k, b, A, omega, pi, e; "
                             "functions sin cos tan exp log sqrt abs sign tanh sinh cosh min max. "
                             "A new name (eps, c2, …) becomes a constant with a slider of its own. "
                             "Enter or leaving the field applies it; Esc restores the law in use.")
            self._tips[law] = field.toolTip()
            field.textEdited.connect(lambda text, law=law: self._edited(law, text))
            field.returnPressed.connect(lambda law=law: self.commit(law))
            field.left.connect(lambda law=law: self.commit(law))
            field.entered.connect(lambda law=law: self._bring_into_view(law))
            field.escaped.connect(lambda law=law: self.revert(law))
            preview = LawPreview(self)
            preview.setObjectName(f"law_{law}_math")
            top = 1 + 3 * row
            grid.addWidget(QLabel(TITLES[law], self), top, 0)
            grid.addWidget(picker, top, 1)
            grid.addWidget(field, top + 1, 0, 1, 2)
            grid.addWidget(preview, top + 2, 0, 1, 2)
            self.pickers[law], self.fields[law], self.previews[law] = picker, field, preview
        self._shown_laws: tuple[str, str, str] | None = None
        state.changed.connect(self.sync_from_state)
        state.replaced.connect(self.reset_from_state)
        self.sync_from_state()

    # -- user input --------------------------------------------------------
    def _bring_into_view(self, law: str) -> None:
        """Scroll the side column, once as the field gets the focus, so the line under it shows too:
        a message while typing then never needs a scroll that would move the field."""
        widget = self.parentWidget()
        while widget is not None and not isinstance(widget, QScrollArea):
            widget = widget.parentWidget()
        if widget is not None:
            widget.ensureWidgetVisible(self.previews[law], 0, 0)
            widget.ensureWidgetVisible(self.fields[law], 0, 0)

    def _picked(self, law: str, index: int) -> None:
        formula = self.pickers[law].itemData(index)
        if formula is None:  # "Custom": let the user type
            self.fields[law].setFocus()
            return
        self.fields[law].setText(formula)
        self.commit(law)

    def _running(self, law: str) -> str:
        return getattr(self._state.oscillator, law)

    def _edited(self, law: str, text: str) -> None:
        """Say what the typed text would be; nothing is applied until it is committed."""
        in_use = pretty(self._state.oscillator.law(law))
        if text.strip() == self._running(law):
            self._show(law, f"= {in_use}")
            return
        try:
            formula = parse_formula(law, text)
        except ValueError as error:
            self._show(law, f"✗ {sentence(reason(law, str(error)))}.", warn=True, tip=str(error))
            return
        new = [name for name in formula.constant_names() if name not in self._state.oscillator.constants]
        extra = f" (new constant {', '.join(new)})" if new else ""
        self._show(law, f"✓ = {pretty(formula)}{extra}. Enter applies it, Esc keeps {in_use}.")

    def commit(self, law: str) -> bool:
        """Apply the field's text as ``law`` (one undo step); False, with the reason under the field, if refused."""
        text = self.fields[law].text().strip()
        if text == self._running(law):
            self._show(law, f"= {pretty(self._state.oscillator.law(law))}")
            return True
        try:
            parse_formula(law, text)
        except ValueError as error:
            self._refuse(law, str(error))
            return False
        self._refusal = ""
        if self._apply(**{law: text}):
            return True
        # The formula reads, but the model refused it (1/(x-x) is finite nowhere): the line says why,
        # in place of what it said about the text before.
        self._refuse(law, self._refusal or "the force law was refused")
        return False

    def revert(self, law: str) -> None:
        """Put the law in use back in the field, with no mark."""
        field = self.fields[law]
        with QSignalBlocker(field):
            field.setText(self._running(law))
        self._show(law, f"= {pretty(self._state.oscillator.law(law))}")

    def _note_refusal(self, message: str) -> None:
        self._refusal = message

    def _refuse(self, law: str, message: str) -> None:
        in_use = pretty(self._state.oscillator.law(law))
        self._show(law, f"Not applied: {reason(law, message)}. The law in use stays {in_use}.",
                   warn=True, tip=message, mark=True)

    def _show(self, law: str, text: str, warn: bool = False, tip: str = "", mark: bool = False) -> None:
        """The line under ``law``'s field; ``mark`` outlines the field as holding refused text."""
        field, preview = self.fields[law], self.previews[law]
        field.setProperty("invalid", mark)
        self._colour_field(field)
        field.setToolTip(f"{tip}\n\n{self._tips[law]}" if tip else self._tips[law])
        preview.setProperty("warn", warn)
        self._colour_preview(preview)
        preview.setToolTip(tip)
        preview.setText(text)

    def _colour_preview(self, preview: LawPreview) -> None:
        """A warning in the theme's warning colour, set in the palette: a style sheet would reset the
        label's font to the application's and lose the presentation zoom."""
        palette = QPalette()
        if preview.property("warn"):
            palette.setColor(QPalette.ColorRole.WindowText, QColor(self._error_colour()))
        preview.setPalette(palette)

    def _colour_field(self, field: LawField) -> None:
        """A field holding refused text tinted with the warning colour (in the palette, as for the preview)."""
        palette = QPalette()
        if field.property("invalid"):
            base, warning = self.palette().color(QPalette.ColorRole.Base), QColor(self._error_colour())
            palette.setColor(QPalette.ColorRole.Base, QColor.fromRgbF(
                *(0.78 * a + 0.22 * b for a, b in zip(base.getRgbF()[:3], warning.getRgbF()[:3], strict=True))))
        field.setPalette(palette)

    def _error_colour(self) -> str:
        """The theme's warning colour: a dark red on a light window, a light one on a dark window."""
        dark = self.palette().color(QPalette.ColorRole.Window).lightnessF() < 0.5
        return (DARK if dark else LIGHT).banner

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.PaletteChange:  # a theme switch: warnings take its warning colour
            for law, preview in self.previews.items():
                self._colour_preview(preview)
                self._colour_field(self.fields[law])

    @property
    def invalid(self) -> dict[str, bool]:
        """Which fields hold text that was refused when committed."""
        return {law: bool(field.property("invalid")) for law, field in self.fields.items()}

    # -- state to widgets ----------------------------------------------------
    def reset_from_state(self) -> None:
        """Every field shows the law in use, with no mark: a preset or a session replaces drafts too."""
        self._shown_laws = None
        for law, field in self.fields.items():
            with QSignalBlocker(field):
                field.setText(self._running(law))
        self.sync_from_state()

    def sync_from_state(self) -> None:
        osc = self._state.oscillator
        laws = (osc.spring, osc.damping, osc.forcing)
        if laws == self._shown_laws:
            return  # a parameter moved, not a law: nothing to redo on every slider tick
        changed = {law for law, text, before in zip(LAW_VARIABLES, laws, self._shown_laws or ("",) * 3, strict=True)
                   if text != before}
        self._shown_laws = laws
        for law, field in self.fields.items():
            formula = osc.law(law)
            field.running = formula.text
            if law not in changed:
                continue  # an edit in progress in another field is left alone
            # A law set from elsewhere (a preset, a session, undo) replaces whatever the field holds,
            # refused text included.
            if field.text().strip() != formula.text:
                with QSignalBlocker(field):
                    field.setText(formula.text)
            self._show(law, f"= {pretty(formula)}")
            label = name_of(law, formula.canonical(), _canonical) or CUSTOM
            picker = self.pickers[law]
            with QSignalBlocker(picker):
                picker.setCurrentIndex(picker.findText(label))
