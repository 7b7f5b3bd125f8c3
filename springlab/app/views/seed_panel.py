"""The seeds dock: a table of seeded trajectories, and a way to type one in.

Each row shows the seed's colour, its (x0, v0) (editable), its direction
and why its trajectory stopped. The table mirrors the ``SeedList``; every edit
goes back through it, so undo and redo see everything.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QSignalBlocker, Qt
from PySide6.QtGui import QBrush, QColor, QIcon, QKeySequence, QPixmap, QShortcut
from PySide6.QtWidgets import (
    QAbstractItemView,
    QComboBox,
    QDoubleSpinBox,
    QGridLayout,
    QHBoxLayout,
    QHeaderView,
    QPushButton,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from springlab.app.compute.seed_runs import SeedRun
from springlab.app.drawing.theme import Theme
from springlab.app.state.seeds import DIRECTIONS, SeedList
from springlab.app.views.seed_layer import seed_colour

__all__ = ["SeedPanel"]

COLUMNS = ("", "x₀ [m]", "v₀ [m/s]", "direction", "stopped")
#: The column that says why each trajectory stopped.
STOPPED_COLUMN = COLUMNS.index("stopped")
#: Rows of the table always in view, at every zoom (a class's three seeds): past them the table scrolls.
LEAST_ROWS = 3


def _swatch(colour: QColor) -> QIcon:
    pixmap = QPixmap(18, 18)
    pixmap.fill(colour)
    return QIcon(pixmap)


class SeedPanel(QWidget):
    """Lists the seeds; select, edit, hide, delete, clear, or add one by value."""

    def __init__(self, seeds: SeedList, theme: Theme, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("seed_panel")
        self._seeds = seeds
        self._theme = theme
        self._runs: dict[int, SeedRun] = {}
        self._row_height: int | None = None

        self.table = QTableWidget(0, len(COLUMNS), self)
        self.table.setObjectName("seed_table")
        self.table.setHorizontalHeaderLabels(COLUMNS)
        self.table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.table.verticalHeader().setVisible(False)
        header = self.table.horizontalHeader()
        # Every column as wide as its text, "stopped" included: a long reason scrolls sideways rather
        # than being cut to "ran the full dur…".
        header.setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        header.setStretchLastSection(False)
        self.table.setHorizontalScrollMode(QAbstractItemView.ScrollMode.ScrollPerPixel)
        self.table.setTextElideMode(Qt.TextElideMode.ElideNone)
        self.table.setToolTip("Seeded trajectories. Tick to show, double-click a value to edit, Delete to remove.")
        self.table.itemChanged.connect(self._item_changed)
        self.table.itemSelectionChanged.connect(self._selection_changed)
        QShortcut(QKeySequence.StandardKey.Delete, self.table, self.delete_selected,
                  context=Qt.ShortcutContext.WidgetShortcut)

        self.x0_box = QDoubleSpinBox(self)
        self.x0_box.setObjectName("seed_x0")
        self.v0_box = QDoubleSpinBox(self)
        self.v0_box.setObjectName("seed_v0")
        for box, what in ((self.x0_box, "x₀ [m]"), (self.v0_box, "v₀ [m/s]")):
            box.setRange(-1e4, 1e4)
            box.setDecimals(3)
            box.setToolTip(f"Initial {what} of a seed to add by value")
        self.direction_box = QComboBox(self)
        self.direction_box.setObjectName("seed_direction")
        self.direction_box.addItems(DIRECTIONS)
        self.direction_box.setToolTip("Direction for new seeds, typed or clicked (Shift+click always seeds both).")
        add = QPushButton("Add", self)
        add.setObjectName("seed_add")
        add.setToolTip("Add a seed at the typed (x₀, v₀)")
        add.clicked.connect(self.add_typed)
        delete = QPushButton("Delete", self)
        delete.setObjectName("seed_delete")
        delete.setToolTip("Delete the selected seed (Delete)")
        delete.clicked.connect(self.delete_selected)
        clear = QPushButton("Clear seeds", self)
        clear.setObjectName("seed_clear")
        clear.setToolTip("Remove every seed (undo brings them back)")
        clear.clicked.connect(seeds.clear)

        # Two rows, (x₀, v₀) over (direction, Add): one row would be the side column's least width.
        entry = QGridLayout()
        entry.addWidget(self.x0_box, 0, 0)
        entry.addWidget(self.v0_box, 0, 1)
        entry.addWidget(self.direction_box, 1, 0)
        entry.addWidget(add, 1, 1)
        buttons = QHBoxLayout()
        buttons.addWidget(delete)
        buttons.addWidget(clear)
        buttons.addStretch(1)
        layout = QVBoxLayout(self)
        layout.addWidget(self.table, 1)
        layout.addLayout(entry)
        layout.addLayout(buttons)

        seeds.changed.connect(self.refresh)
        seeds.selected.connect(self._select_row)
        self._size_table()

    def changeEvent(self, event) -> None:
        super().changeEvent(event)
        if event.type() == QEvent.Type.FontChange:  # the presentation zoom
            self._size_table()

    def _size_table(self) -> None:
        """Rows as tall as the font needs; the table at least its header, ``LEAST_ROWS`` rows and the
        sideways scroll bar tall.

        Left to its own minimum, a large presentation zoom squeezed it to its header alone,
        so seeds clicked into the plane could not be seen or edited in it.
        """
        table = self.table
        rows = table.verticalHeader()
        if self._row_height is None:
            self._row_height = rows.defaultSectionSize()  # the style's, at zoom 1
        row = max(self._row_height, table.fontMetrics().height() + 6)
        rows.setDefaultSectionSize(row)
        table.setMinimumHeight(table.horizontalHeader().sizeHint().height() + LEAST_ROWS * row
                               + table.horizontalScrollBar().sizeHint().height() + 2 * table.frameWidth())

    @property
    def default_direction(self) -> str:
        return self.direction_box.currentText()

    def set_theme(self, theme: Theme) -> None:
        self._theme = theme
        self.refresh()

    def show_frame(self, frame) -> None:
        """Why each seed of a computed frame stopped."""
        self.set_runs(frame.seed_runs)

    def set_runs(self, runs: dict[int, SeedRun]) -> None:
        """Show why each trajectory stopped."""
        self._runs = runs
        model = self.table.model()
        changed = []
        with QSignalBlocker(model):  # the columns fit their contents: one change per row would size them per row
            for row in range(self.table.rowCount()):
                item = self.table.item(row, STOPPED_COLUMN)
                if item is None:
                    continue
                run = runs.get(item.data(Qt.ItemDataRole.UserRole))
                text = run.stop_reason if run is not None else "hidden"
                if item.text() != text:
                    item.setText(text)
                    item.setToolTip(text)
                    changed.append(row)
        if changed:
            with QSignalBlocker(self.table):
                first, last = model.index(changed[0], STOPPED_COLUMN), model.index(changed[-1], STOPPED_COLUMN)
                model.dataChanged.emit(first, last)

    def refresh(self) -> None:
        with QSignalBlocker(self.table):
            self.table.setRowCount(len(self._seeds))
            for row, seed in enumerate(self._seeds):
                swatch = QTableWidgetItem(_swatch(seed_colour(self._theme, seed.style)), "")
                swatch.setFlags(Qt.ItemFlag.ItemIsUserCheckable | Qt.ItemFlag.ItemIsEnabled
                                | Qt.ItemFlag.ItemIsSelectable)
                swatch.setCheckState(Qt.CheckState.Checked if seed.visible else Qt.CheckState.Unchecked)
                swatch.setToolTip("Show or hide this trajectory")
                cells = [swatch, QTableWidgetItem(f"{seed.x0:.4g}"), QTableWidgetItem(f"{seed.v0:.4g}"),
                         QTableWidgetItem(seed.direction), QTableWidgetItem("")]
                for column, item in enumerate(cells):
                    item.setData(Qt.ItemDataRole.UserRole, seed.id)
                    if column in (COLUMNS.index("direction"), STOPPED_COLUMN):
                        item.setFlags(item.flags() & ~Qt.ItemFlag.ItemIsEditable)
                    if not seed.visible:
                        item.setForeground(QBrush(QColor("#808080")))
                    self.table.setItem(row, column, item)
        self.set_runs(self._runs)
        self._select_row(self._seeds.selected_id)

    # -- user edits ---------------------------------------------------------
    def _item_changed(self, item: QTableWidgetItem) -> None:
        seed_id = item.data(Qt.ItemDataRole.UserRole)
        column = item.column()
        if column == 0:
            self._seeds.edit(seed_id, visible=item.checkState() == Qt.CheckState.Checked)
        elif column in (1, 2):
            name = "x0" if column == 1 else "v0"
            try:
                value = float(item.text().replace(",", "."))
            except ValueError:
                value = item.text()
            if not self._seeds.edit(seed_id, **{name: value}):
                self.refresh()  # put the last good value back

    def _selection_changed(self) -> None:
        rows = {index.row() for index in self.table.selectedIndexes()}
        seed_id = None
        if rows:
            item = self.table.item(min(rows), 1)
            seed_id = item.data(Qt.ItemDataRole.UserRole) if item is not None else None
        self._seeds.select(seed_id)

    def _select_row(self, seed_id) -> None:
        with QSignalBlocker(self.table):
            self.table.clearSelection()
            for row in range(self.table.rowCount()):
                item = self.table.item(row, 1)
                if item is not None and item.data(Qt.ItemDataRole.UserRole) == seed_id:
                    self.table.selectRow(row)

    def add_typed(self) -> None:
        self._seeds.add(self.x0_box.value(), self.v0_box.value(), self.default_direction)

    def delete_selected(self) -> None:
        if self._seeds.selected_id is not None:
            self._seeds.remove(self._seeds.selected_id)
