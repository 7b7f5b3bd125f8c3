"""Model calls an adversary or a careless user made, each with what the model must say instead of failing.

Every entry is (call, the start of the ValueError's message): a call that
once raised OverflowError, ZeroDivisionError, a numpy error about negative
dimensions, or returned NaN silently. ``tests/test_attack_model.py`` runs
them all; add a case here when a new one is found.
"""

from __future__ import annotations

from springlab.model import Oscillator, frequency_response
from springlab.model.chaos import basins, lyapunov_exponent

UEDA = Oscillator(k=1, b=0.05, A=7.5, omega=1, spring="k*x**3", forcing="A*cos(omega*t)")
DUFFING = Oscillator(k=1, b=0.1, A=0.3, omega=1.2, spring="k*x + 0.5*x**3")

#: Oscillator fields whose value overflowed somewhere downstream (ω², a slider's step count, an energy).
OVERFLOWING_FIELDS: list[tuple[dict, str]] = [
    ({"omega": 1e155, "A": 1.0}, "omega must be 0 or between 1e-12 and 1e6 in size (either sign); got 1e+155"),
    ({"omega": 1.34e154, "A": 1.0}, "omega must be 0 or between 1e-12 and 1e6"),
    ({"omega": 5e-324, "A": 1.0}, "omega must be 0 or between 1e-12 and 1e6"),
    ({"k": 2e306}, "k must be 0 or between 1e-12 and 1e6 in size (either sign); got 2e+306"),
    ({"k": -1e300}, "k must be 0 or between 1e-12 and 1e6"),
    ({"k": 1e-320}, "k must be 0 or between 1e-12 and 1e6"),
    ({"b": 1e306}, "b must be between -1e6 and 1e6; got 1e+306"),
    ({"A": 1e308}, "A must be between -1e6 and 1e6; got 1e+308"),
    ({"A": -1e308}, "A must be between -1e6 and 1e6; got -1e+308"),
    ({"m": 1e300}, "m must be between 1e-6 and 1e6 kg; got 1e+300"),
    ({"m": 5e-324}, "m must be between 1e-6 and 1e6 kg; got 5e-324"),
    ({"spring": "k*x + eps*x**3", "constants": {"eps": 1e308}},
     "constants['eps'] must be between -1e6 and 1e6; got 1e+308"),
    ({"damping": "c*v", "constants": {"c": -2e7}}, "constants['c'] must be between -1e6 and 1e6; got -20000000.0"),
]

#: Calls outside a function's range, and the refusal in words that names what is allowed.
REFUSED_CALLS: list[tuple[str, object, str]] = [
    ("a simulated sweep at 1e-20 rad/s", lambda: frequency_response(DUFFING, [1e-20], "up"),
     "omegas of a simulated sweep must be from 0.00064 to 1,000,000 rad/s"),
    ("a simulated sweep of a free spring at 1e-20 rad/s",
     lambda: frequency_response(Oscillator(k=0, b=0.1, A=0.3, omega=1, spring="k*x + x**3"), [1e-20]),
     "omegas of a simulated sweep must be from 1e-12 to 1,000,000 rad/s"),
    ("a simulated sweep at 1e300 rad/s", lambda: frequency_response(DUFFING, [1.0, 1e300], "down"),
     "omegas of a simulated sweep must be from"),
    ("basins over an x range wider than a float", lambda: basins(DUFFING, (-1e308, 1e308), (-2, 2), n=10),
     "xlim must span a finite range"),
    ("basins over a v range wider than a float", lambda: basins(DUFFING, (-2, 2), (-1.7e308, 1.7e308), n=10),
     "ylim must span a finite range"),
    ("a Lyapunov separation below the float range", lambda: lyapunov_exponent(UEDA, 2.5, 0, d0=5e-324),
     "d0 must be from 1e-12 to 1e-3"),
    ("a Lyapunov separation below rounding", lambda: lyapunov_exponent(UEDA, 2.5, 0, d0=1e-15),
     "d0 must be from 1e-12 to 1e-3"),
    ("a Lyapunov separation that is not small", lambda: lyapunov_exponent(UEDA, 2.5, 0, d0=0.1),
     "d0 must be from 1e-12 to 1e-3"),
]
