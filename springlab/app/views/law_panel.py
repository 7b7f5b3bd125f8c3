"""Editors for the three force laws: a picker of named laws and a formula field.

The field validates as you type: an invalid formula is marked with the reason
and never applied; a valid one is applied after a short pause (or at once on
Enter). A name the formula introduces (``eps`` in ``k*x + eps*x**3``) becomes
a constant with its own slider in the parameter panel. The law in use is
shown in math form.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QSignalBlocker, QTimer, Signal
from PySide6.QtGui import QPalette
from PySide6.QtWidgets import QComboBox, QGridLayout, QGroupBox, QLabel, QLineEdit, QWidget

from springlab.app.drawing.theme import DARK, LIGHT
from springlab.app.state.law_catalog import NAMED_LAWS, name_of
from springlab.app.state.simulation import SimulationState
from springlab.model.formula import LAW_VARIABLES, parse_formula, pretty

__all__ = ["LawPanel", "APPLY_DELAY_MS"]

#: Pause in typing after which a valid formula is applied.
APPLY_DELAY_MS = 500
CUSTOM = "Custom formula"
#: Characters a law picker shows at its narrowest.
PICKER_CHARS = 10
EQUATION = "m·x″ = F(t) − b(v) − k(x)"
TITLES = {"spring": "Spring k(x)", "damping": "Damping b(v)", "forcing": "Driving F(t)"}


def _canonical(law: str, text: str) -> str:
    return parse_formula(law, text).canonical()


class LawPanel(QGroupBox):
    """Pick or type the spring, damping and driving laws; ``typing`` says a formula is being typed."""

    typing = Signal()

    def __init__(self, state: SimulationState, apply, parent: QWidget | None = None) -> None:
        """``apply(**laws)`` sets laws on the window."""
        super().__init__("Force laws", parent)
        self.setObjectName("law_panel")
        self._state = state
        self._apply = apply
        self.pickers: dict[str, QComboBox] = {}
        self.fields: dict[str, QLineEdit] = {}
        self.shown: dict[str, QLabel] = {}
        self.errors: dict[str, QLabel] = {}
        self._timers: dict[str, QTimer] = {}
        self._tips: dict[str, str] = {}
        #: The reason the state gave for refusing the last law applied from here.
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
            picker.setToolTip(f"Choose a named {law} law; it fills in the formula")
            # As narrow as ten characters (a longer name is elided): the side column fits at a large zoom.
            picker.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
            picker.setMinimumContentsLength(PICKER_CHARS)
            picker.activated.connect(lambda index, law=law: self._picked(law, index))
            field = QLineEdit(self)
            field.setObjectName(f"law_{law}")
            field.setClearButtonEnabled(True)
            variables = ", ".join(LAW_VARIABLES[law])
            field.setToolTip(f"The {law} force as a formula in {variables} and m, k, b, A, omega, pi, e; "
                             "functions sin cos tan exp log sqrt abs sign tanh sinh cosh min max. "
                             "A new name (eps, c2, …) becomes a constant with a slider of its own.")
            self._tips[law] = field.toolTip()
            field.textEdited.connect(lambda text, law=law: self._edited(law, text))
            field.returnPressed.connect(lambda law=law: self._commit(law))
            shown = QLabel(self)
            shown.setObjectName(f"law_{law}_math")
            error = QLabel(self)
            error.setObjectName(f"law_{law}_error")
            error.setWordWrap(True)
            error.setStyleSheet(f"QLabel {{ color: {self._error_colour()}; }}")
            error.setVisible(False)
            timer = QTimer(self)
            timer.setSingleShot(True)
            timer.setInterval(APPLY_DELAY_MS)
            timer.timeout.connect(lambda law=law: self._commit(law))
            top = 1 + 3 * row
            grid.addWidget(QLabel(TITLES[law], self), top, 0)
            grid.addWidget(picker, top, 1)
            grid.addWidget(field, top + 1, 0, 1, 2)
            grid.addWidget(shown, top + 2, 0, 1, 2)
            grid.addWidget(error, top + 2, 0, 1, 2)
            self.pickers[law], self.fields[law], self.shown[law], self.errors[law] = picker, field, shown, error
            self._timers[law] = timer
        self._shown_laws: tuple[str, str, str] | None = None
        state.changed.connect(self.sync_from_state)
        state.replaced.connect(self.reset_from_state)
        self.sync_from_state()

    # -- user input --------------------------------------------------------
    def _picked(self, law: str, index: int) -> None:
        formula = self.pickers[law].itemData(index)
        if formula is None:  # "Custom": let the user type
            self.fields[law].setFocus()
            return
        self.fields[law].setText(formula)
        self._edited(law, formula)
        self._commit(law)

    def _edited(self, law: str, text: str) -> None:
        """Validate as the user types; apply only after a pause."""
        self.typing.emit()
        try:
            formula = parse_formula(law, text)
        except ValueError as error:
            self._show_error(law, str(error))
            self._timers[law].stop()
            return
        self._show_error(law, "")
        self.shown[law].setText(f"= {pretty(formula)}")
        self._timers[law].start()

    def _commit(self, law: str) -> None:
        self._timers[law].stop()
        text = self.fields[law].text()
        try:
            parse_formula(law, text)
        except ValueError as error:
            self._show_error(law, str(error))
            return
        if text.strip() != getattr(self._state.oscillator, law):
            self._refusal = ""
            if not self._apply(**{law: text.strip()}):
                # The formula parses, but the model refused it (1/(x-x) is finite nowhere): the field
                # says why, in place of what it said about the formula typed before.
                self._show_error(law, self._refusal or "the force law was refused")

    def _note_refusal(self, message: str) -> None:
        self._refusal = message

    def _show_error(self, law: str, message: str) -> None:
        field = self.fields[law]
        field.setProperty("invalid", bool(message))
        field.setStyleSheet(f"QLineEdit {{ border: 2px solid {self._error_colour()}; }}" if message else "")
        field.setToolTip(message or self._tips[law])
        self.errors[law].setText(f"Not applied: {message}. The last valid law stays in use." if message else "")
        self.errors[law].setVisible(bool(message))
        self.shown[law].setVisible(not message)

    def _error_colour(self) -> str:
        """The theme's warning colour: a dark red on a light window, a light one on a dark window."""
        dark = self.palette().color(QPalette.ColorRole.Window).lightnessF() < 0.5
        return (DARK if dark else LIGHT).banner

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.PaletteChange:  # a theme switch: errors take its warning colour
            colour = self._error_colour()
            for law, label in self.errors.items():
                label.setStyleSheet(f"QLabel {{ color: {colour}; }}")
                if self.fields[law].property("invalid"):
                    self.fields[law].setStyleSheet(f"QLineEdit {{ border: 2px solid {colour}; }}")

    @property
    def invalid(self) -> dict[str, bool]:
        return {law: bool(field.property("invalid")) for law, field in self.fields.items()}

    # -- state to widgets ----------------------------------------------------
    def reset_from_state(self) -> None:
        """Every field shows the law in use, with no error: a preset or a session replaces drafts too."""
        self._shown_laws = None
        for law, field in self.fields.items():
            self._timers[law].stop()
            with QSignalBlocker(field):
                field.setText(getattr(self._state.oscillator, law))
        self.sync_from_state()
        for law in self.fields:
            self._show_error(law, "")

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
            # A law set from elsewhere (a preset, a session, undo) replaces whatever the field holds,
            # a rejected formula included; an edit in progress in another field is left alone.
            if law in changed and field.text().strip() != formula.text:
                self._timers[law].stop()
                with QSignalBlocker(field):
                    field.setText(formula.text)
            if law in changed:
                self._show_error(law, "")
            self.shown[law].setText(f"= {pretty(formula)}")
            label = name_of(law, formula.canonical(), _canonical) or CUSTOM
            picker = self.pickers[law]
            with QSignalBlocker(picker):
                picker.setCurrentIndex(picker.findText(label))
