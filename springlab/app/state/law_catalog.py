"""Named force laws a user can pick, each filling in its formula."""

from __future__ import annotations

__all__ = ["NAMED_LAWS", "name_of"]

#: law -> ((label, formula, tooltip), ...); the first entry is the lesson's.
NAMED_LAWS: dict[str, tuple[tuple[str, str, str], ...]] = {
    "spring": (
        ("Linear", "k*x", "Hooke's law: force proportional to the stretch."),
        ("Hardening Duffing", "k*x + 0.5*x**3", "Stiffer when stretched far: the resonance peak bends right."),
        ("Softening Duffing", "k*x - 0.1*x**3", "Softer when stretched far: the peak bends left."),
        ("Pendulum", "k*sin(x)", "A pendulum: x is the angle, k = g/L·m."),
        ("Pure cubic", "k*x**3", "No linear part (Ueda's oscillator)."),
    ),
    "damping": (
        ("Linear", "b*v", "Viscous damping, proportional to the velocity."),
        ("Quadratic drag", "b*v*abs(v)", "Air drag at higher speeds, proportional to v²."),
        ("Coulomb friction", "b*sign(v)", "Dry friction of constant size against the motion."),
        ("None", "0", "No damping at all."),
    ),
    "forcing": (
        ("Sine", "A*sin(omega*t)", "The lesson's driving A·sin(ω·t)."),
        ("Cosine", "A*cos(omega*t)", "A·cos(ω·t), as in Ueda's and Duffing's papers."),
        ("Square wave", "A*sign(sin(omega*t))", "Pushes of constant size, switching every half period."),
        ("No driving", "0", "The free oscillator."),
    ),
}


def name_of(law: str, formula_canonical: str, canonical) -> str | None:
    """The label of the named law whose formula reads the same, else ``None``."""
    for label, formula, _ in NAMED_LAWS[law]:
        if canonical(law, formula) == formula_canonical:
            return label
    return None
