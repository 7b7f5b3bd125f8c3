"""The readout tells the truth about nonlinear laws, and its resonance badge moves nothing when it appears."""

from __future__ import annotations

import pytest

from springlab.app.compute.figures import NOTE_TIP, describe, figures_of, linearised
from springlab.app.state.presets import find_preset
from springlab.app.views.readout import Readout
from springlab.model import Oscillator

DOUBLE_WELL = Oscillator(m=1.0, k=-1.0, b=0.1, spring="k*x + x**3")  # wells at x = ±1, a saddle at 0


def numbers(text: dict[str, str]) -> str:
    return " ".join(text[key] for key in ("omega0", "period", "zeta", "quality", "resonance"))


def test_a_pure_cubic_spring_has_no_linear_restoring_force_and_no_absurd_figures():
    ueda = find_preset("Ueda, chaotic")
    text = describe(ueda.oscillator, (ueda.run.x0, ueda.run.v0))
    assert "no linear restoring force at x = 0 m" in text["note"]
    assert text["omega0"] == "ω₀ = —" and text["period"] == "T₀ = —" and text["quality"] == "Q = —"
    assert text["zeta"] == "ζ = —  (no linear restoring force)"
    assert "62831853" not in numbers(text) and "250000" not in numbers(text)


@pytest.mark.parametrize("spring", ["k*x**3", "k*x*abs(x)"])
def test_zero_stiffness_is_recognised_whatever_the_damping(spring):
    for b in (0.0, 0.05, 2.0):
        found = linearised(Oscillator(m=1.0, k=1.0, b=b, spring=spring), (1.0, 0.0))
        assert found.oscillator is None and found.stable and found.x == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("damping", ["b*sign(v)", "b*v + 3*sign(v)"])
def test_dry_friction_is_read_as_a_force_that_jumps_not_a_huge_damping(damping):
    """Its slope at v = 0 is about b/1e-7, past the model's bounds: no linearisation, and no error."""
    osc = Oscillator(m=1.0, k=1.0, b=0.3, damping=damping)
    found = linearised(osc, (1.0, 0.0))
    assert found.oscillator is None and found.x == pytest.approx(0.0, abs=1e-9)
    assert "no linear part at x = 0 m: the force jumps there" in found.note
    text = describe(osc, (1.0, 0.0))
    assert text["omega0"] == "ω₀ = —" and "the force jumps there" in text["note"]


def test_a_small_but_real_linear_term_is_kept():
    found = linearised(Oscillator(m=1.0, k=1e-4, b=0.0, spring="k*x + x**3"), (0.5, 0.0))
    assert found.oscillator is not None
    assert found.oscillator.natural_frequency == pytest.approx(0.01, rel=1e-4)


@pytest.mark.parametrize(("x0", "well"), [(1.3, 1.0), (0.2, 1.0), (-0.6, -1.0)])
def test_linearised_at_the_stable_equilibrium_nearest_the_start(x0, well):
    found = linearised(DOUBLE_WELL, (x0, 0.0))
    assert found.stable and found.x == pytest.approx(well)
    assert found.oscillator.k == pytest.approx(2.0, rel=1e-6)  # k(x) = −x + x³: slope 2 in each well
    text = describe(DOUBLE_WELL, (x0, 0.0))
    assert text["omega0"] == f"ω₀ = {2 ** 0.5:.3f} rad/s"
    assert f"linearised at x = {well:.3g} m" in text["note"]


def test_the_origin_of_a_double_well_is_not_what_is_described():
    text = describe(DOUBLE_WELL, (0.0, 0.0))  # the start is on the saddle: the readout describes a well
    assert "inverted" not in text["zeta"] and "rad/s" in text["omega0"]


def test_the_nearest_stable_equilibrium_of_the_pendulum_is_a_well_not_the_top():
    pendulum = Oscillator(m=1.0, k=1.0, b=0.1, spring="k*sin(x)")
    found = linearised(pendulum, (3.5, 0.0))  # past the top at π: it settles in the well at 2π
    assert found.x == pytest.approx(2 * 3.141592653589793)
    assert describe(pendulum, (3.5, 0.0))["omega0"] == "ω₀ = 1.000 rad/s"


def test_no_stable_equilibrium_is_said_in_words():
    text = describe(Oscillator(m=1.0, k=1.0, b=0.1, spring="-k*x - x**3"), (1.0, 0.0))
    assert text["note"] == "no stable equilibrium; linearised at the saddle at x = 0 m"
    assert text["zeta"] == "ζ = —  (inverted spring)"
    van_der_pol = Oscillator(m=1.0, k=1.0, b=0.1, damping="b*(x**2 - 1)*v")
    text = describe(van_der_pol, (0.5, 0.0))
    assert "no stable equilibrium" in text["note"] and "unstable spiral" in text["note"]
    assert "negatively damped" in text["zeta"] and text["quality"] == "Q = —"


def test_no_equilibrium_nearby_gives_dashes():
    text = describe(Oscillator(m=1.0, k=1.0, b=0.1, spring="k*(x - 100) + (x - 100)**3"), (0.0, 0.0))
    assert text["note"] == "no equilibrium within 10 m of x₀"
    assert text["omega0"] == "ω₀ = —" and text["zeta"] == "ζ = —  (no equilibrium)"


def test_a_driven_system_is_described_without_its_driving_and_a_load_moves_the_rest_state():
    duffing = find_preset("Duffing, hardening").oscillator
    text = describe(duffing, (0.0, 0.0))
    assert text["note"] == "nonlinear laws: linearised at x = 0 m"  # of the spring without its driving
    assert text["omega0"] == "ω₀ = 1.000 rad/s"
    loaded = Oscillator(m=1.0, k=1.0, b=0.1, A=2.0, spring="k*x + x**3", forcing="A")  # constant: a load
    found = linearised(loaded, (0.0, 0.0))
    assert found.x == pytest.approx(1.0) and found.oscillator.k == pytest.approx(4.0, rel=1e-6)
    assert "frozen at the field time t" in NOTE_TIP  # the note's tooltip says what driven equilibria are


def test_linear_laws_are_read_as_before():
    text = describe(Oscillator(m=1.0, k=4.0, b=0.4), (3.0, 1.0))
    assert text["omega0"] == "ω₀ = 2.000 rad/s" and text["quality"] == "Q = 5.00" and text["note"] == ""


def test_the_widget_linearises_at_the_state_it_is_given(qtbot):
    readout = Readout()
    qtbot.addWidget(readout)
    readout.show_figures(figures_of(DOUBLE_WELL, (-1.2, 0.0)))
    assert "x = -1 m" in readout.labels["note"].text()
    assert readout.labels["note"].toolTip() == NOTE_TIP
    readout.show_figures(figures_of(Oscillator(m=1.0, k=1.0, b=0.05, A=7.5, spring="k*x**3", forcing="A*cos(omega*t)")))
    assert readout.labels["omega0"].text() == "ω₀ = —"


def test_the_resonance_badge_has_its_room_before_it_appears(qtbot):
    readout = Readout()
    qtbot.addWidget(readout)
    readout.show()
    qtbot.waitExposed(readout)
    quiet = Oscillator(m=1.0, k=1.0, b=0.1, A=0.5, omega=3.0)
    resonant = Oscillator(m=1.0, k=1.0, b=0.1, A=0.5, omega=1.0)
    readout.show_figures(figures_of(resonant))  # the labels take the widths of both texts first
    readout.show_figures(figures_of(quiet))
    assert readout.badge.isHidden()
    before = (readout.sizeHint(), readout.minimumSizeHint(), readout.labels["quality"].geometry())
    readout.show_figures(figures_of(resonant))
    assert not readout.badge.isHidden()
    assert (readout.sizeHint(), readout.minimumSizeHint(), readout.labels["quality"].geometry()) == before


def test_the_figures_are_selectable_while_the_pointer_is_over_them(qtbot):
    """A selectable label lays its text out as a document on every change: only while the mouse may select."""
    from PySide6.QtCore import QEvent, QPointF, Qt
    from PySide6.QtGui import QEnterEvent
    from PySide6.QtWidgets import QApplication

    readout = Readout()
    qtbot.addWidget(readout)
    readout.show_figures(figures_of(Oscillator(m=1.0, k=4.0, b=0.5)))
    readout.show()
    qtbot.waitExposed(readout)
    selectable = Qt.TextInteractionFlag.TextSelectableByMouse
    labels = readout.labels.values()
    assert not any(label.textInteractionFlags() & selectable for label in labels)
    QApplication.sendEvent(readout, QEnterEvent(QPointF(5, 5), QPointF(5, 5), QPointF(5, 5)))
    assert all(label.textInteractionFlags() & selectable for label in labels)
    period = readout.labels["period"]
    period.setSelection(0, 3)  # the user selected part of T₀ to copy it
    QApplication.sendEvent(readout, QEvent(QEvent.Type.Leave))
    assert period.textInteractionFlags() & selectable and period.selectedText() == period.text()[:3]
    assert not any(label.textInteractionFlags() & selectable for label in labels if label is not period)
