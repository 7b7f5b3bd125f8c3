"""Between the window and the session document: capture a ``Session``, apply one atomically.

``capture`` reads the window's state, seeds, view ranges and panel choices into
a plain ``springlab.session.Session``; ``apply`` writes a validated one back.
Validation happens entirely before ``apply`` (``read_session`` with
``APP_LIMITS``), and ``apply`` changes the simulation state first, in one
all-or-nothing ``update``, so a refused file leaves the window exactly as it was.
"""

from __future__ import annotations

import dataclasses
import os

from springlab.app.drawing.theme import THEMES
from springlab.app.state.limits import FIELD_DENSITY_RANGE, TIME_STEPS, ZOOM_LIMITS
from springlab.app.state.presets import PRESETS
from springlab.app.state.seeds import DIRECTIONS, MAX_SEEDS
from springlab.app.state.simulation import MAX_INTERACTIVE_STEPS
from springlab.model import Oscillator
from springlab.session import (
    Display,
    PhaseOptions,
    RunRecord,
    SeedRecord,
    Session,
    SessionError,
    SessionLimits,
    ViewRecord,
    read_session,
)

__all__ = ["APP_LIMITS", "capture", "apply", "load", "content_of"]

#: The window's own limits, which a session file must respect.
APP_LIMITS = SessionLimits(
    max_seeds=MAX_SEEDS,
    directions=tuple(DIRECTIONS),
    themes=tuple(THEMES),
    density=tuple(FIELD_DENSITY_RANGE),
    zoom=tuple(ZOOM_LIMITS),
    max_steps=MAX_INTERACTIVE_STEPS,
)


def _view_of(plot) -> ViewRecord:
    (x0, x1), (y0, y1) = plot.getPlotItem().getViewBox().viewRange()
    return ViewRecord((float(x0), float(x1)), (float(y0), float(y1)), bool(plot.ranges.automatic))


def capture(window) -> Session:
    """The window's current session as a plain value (no Qt objects inside)."""
    state, plot, controls = window.state, window.phase_plot, window.phase_controls
    run = state.run
    return Session(
        oscillator=state.oscillator,
        run=RunRecord(run.x0, run.v0, run.t_end, run.dt, run.scheme),
        seeds=tuple(SeedRecord(s.x0, s.v0, s.direction, s.style, s.visible) for s in window.seeds.seeds),
        time_view=_view_of(window.time_plot),
        phase_view=_view_of(plot),
        phase=PhaseOptions(
            field=bool(plot.field_visible), density=int(plot.density), scaled=bool(plot.field_scaled),
            nullclines=bool(plot.show_nullclines), equilibria=bool(plot.show_equilibria),
            manifolds=bool(plot.show_manifolds), field_time=float(controls.field_time),
        ),
        display=Display(theme=window.theme.name, zoom=float(window.zoom)),
        preset=state.preset_name,
    )


def content_of(session: Session) -> Session:
    """The part of a session whose change is unsaved work: not the view, the look or the preset label."""
    return dataclasses.replace(session, time_view=None, phase_view=None, display=Display(), preset=None)


def load(path: str | os.PathLike) -> Session:
    """Read and fully validate a session file against the window's limits (``SessionError``/``OSError``)."""
    return read_session(path, APP_LIMITS)


def _apply_state(window, session: Session) -> None:
    osc, run = session.oscillator, session.run
    for preset in PRESETS:
        if preset.name == session.preset and preset.oscillator == osc and \
                (preset.run.x0, preset.run.v0, preset.run.t_end, preset.run.dt, preset.run.scheme) == \
                (run.x0, run.v0, run.t_end, run.dt, run.scheme):
            window.state.apply_preset(preset)
            return
    current = window.state.oscillator
    # Every field that differs, so a law the state learns to edit is restored with no edit here.
    fields = {f.name: getattr(osc, f.name) for f in dataclasses.fields(Oscillator)
              if getattr(osc, f.name) != getattr(current, f.name)}
    fields.update(dataclasses.asdict(run))
    refused: list[str] = []
    window.state.rejected.connect(refused.append)
    try:
        accepted = window.state.update(**fields)
    except KeyError as error:  # a field this window cannot edit yet
        raise SessionError("oscillator", f"this window cannot set {error.args[0]}") from None
    finally:
        window.state.rejected.disconnect(refused.append)
    if not accepted:
        raise SessionError("", f"the window refused the parameters: {'; '.join(refused) or 'invalid values'}")
    window.state.replaced.emit()


def _apply_seeds(window, seeds: tuple[SeedRecord, ...]) -> None:
    """Replace the seeds with their saved styles and visibility; the loaded file starts a fresh history."""
    seed_list = window.seeds
    seed_list.select(None)
    seed_list.replace_all([(s.x0, s.v0, s.direction, s.style, s.visible) for s in seeds])
    seed_list.undo_stack.clear()


def _apply_view(plot, view: ViewRecord | None) -> None:
    if view is None or view.automatic:
        plot.ranges.reset()
        return
    plot.ranges.automatic = False
    plot.getPlotItem().getViewBox().setRange(xRange=view.x, yRange=view.y, padding=0)


def _apply_phase(window, phase: PhaseOptions, driven: bool, t_end: float) -> None:
    controls = window.phase_controls
    controls.field_box.setChecked(phase.field)
    controls.density_box.setValue(phase.density)
    controls.style_box.setCurrentIndex(controls.style_box.findData(phase.scaled))
    controls.nullcline_box.setChecked(phase.nullclines)
    controls.equilibria_box.setChecked(phase.equilibria)
    controls.manifold_box.setChecked(phase.manifolds)
    position = round(phase.field_time / t_end * TIME_STEPS) if driven else 0
    controls.time_slider.setValue(min(max(position, 0), TIME_STEPS))


def apply(window, session: Session) -> None:
    """Make the window show ``session`` (already validated). The state goes first: if the
    window refuses it, ``SessionError`` is raised before anything else has changed."""
    _apply_state(window, session)
    window.set_theme(session.display.theme)
    window.apply_zoom(session.display.zoom)
    _apply_view(window.time_plot, session.time_view)
    _apply_view(window.phase_plot, session.phase_view)
    _apply_seeds(window, session.seeds)
    _apply_phase(window, session.phase, window.state.oscillator.is_driven, session.run.t_end)
    window.redraw()
