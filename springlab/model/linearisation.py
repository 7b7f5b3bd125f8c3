"""The linearisation of the phase plane at a point: the Jacobian, its eigenvalues and the kind of equilibrium.

Read only through ``osc.rhs([x, v], t)`` (evaluated on arrays), so a
nonlinear spring or damper law needs no change here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .oscillator import check_finite

__all__ = ["Equilibrium", "jacobian", "jacobians", "classify", "check_rhs", "oriented_equilibrium", "KINDS",
           "JACOBIAN_REL_STEP", "JACOBIAN_ABS_STEP"]

#: Every ``Equilibrium.kind`` that ``classify`` returns.
KINDS = ("stable node", "unstable node", "stable spiral", "unstable spiral", "centre", "saddle", "degenerate")

#: Finite-difference step of ``jacobian``: relative to |x| or |v|, with an absolute floor.
JACOBIAN_REL_STEP = 1e-6
JACOBIAN_ABS_STEP = 1e-7


# -- formatting for tooltips ----------------------------------------------
def _number(value: float, scale: float = 1.0) -> str:
    """Three significant digits with a real minus sign; noise below 1e-9·scale shows as 0."""
    if abs(value) <= 1e-9 * scale:
        return "0"
    return f"{value:.3g}".replace("-", "−")


@dataclass(frozen=True)
class Equilibrium:
    """A fixed point (x, v) of the field, with the linearisation that says how nearby motion behaves.

    ``eigenvalues`` are those of the Jacobian there, the one with the larger
    real part first (for a complex pair: positive imaginary part first);
    ``eigenvectors`` holds the matching unit eigenvectors as columns (real when
    the eigenvalues are). ``kind`` is one of :data:`KINDS`. Equality and hashing
    ignore the eigenvectors (an array), so equilibria can live in sets.
    """

    x: float
    v: float
    eigenvalues: tuple[complex, complex]
    eigenvectors: np.ndarray = field(compare=False)
    kind: str

    def __post_init__(self) -> None:
        vectors = np.array(self.eigenvectors)  # a private copy, then frozen like the rest
        if vectors.shape != (2, 2):
            raise ValueError(f"eigenvectors must be a 2×2 array (columns); got shape {vectors.shape}")
        vectors.flags.writeable = False
        object.__setattr__(self, "eigenvectors", vectors)
        object.__setattr__(self, "eigenvalues", tuple(complex(value) for value in self.eigenvalues))
        if self.kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}; got {self.kind!r}")

    @property
    def description(self) -> str:
        """One line for a tooltip, e.g. "stable spiral at (0, 0): λ = −0.15 ± 0.989i"."""
        first, second = self.eigenvalues
        scale = max(abs(first), abs(second), 1e-300)
        where = f"({_number(self.x)}, {_number(self.v)})"
        if self.kind in ("stable spiral", "unstable spiral", "centre"):
            real, imag = _number(first.real, scale), _number(abs(first.imag), scale)
            values = f"±{imag}i" if real == "0" else f"{real} ± {imag}i"
        else:
            a, b = _number(first.real, scale), _number(second.real, scale)
            values = f"{a} (repeated)" if a == b else f"{a}, {b}"
        return f"{self.kind} at {where}: λ = {values}"


# -- the linearisation ----------------------------------------------------
def check_rhs(osc: object) -> Any:
    if not callable(getattr(osc, "rhs", None)):
        raise ValueError(f"osc must have an rhs(state, t) method; got {type(osc).__name__}")
    return osc


def jacobians(osc: Any, xs: np.ndarray, vs: np.ndarray, t: float) -> np.ndarray:
    """Central-difference Jacobians at every (xs[i], vs[i]) from one vectorised rhs call: shape (n, 2, 2)."""
    hx = np.maximum(JACOBIAN_REL_STEP * np.abs(xs), JACOBIAN_ABS_STEP)
    hv = np.maximum(JACOBIAN_REL_STEP * np.abs(vs), JACOBIAN_ABS_STEP)
    x_plus, x_minus, v_plus, v_minus = xs + hx, xs - hx, vs + hv, vs - hv
    # Divide by the step the floats actually took, so a linear field comes out exact.
    state_x = np.concatenate([x_plus, x_minus, xs, xs])
    state_v = np.concatenate([vs, vs, v_plus, v_minus])
    with np.errstate(over="ignore", invalid="ignore"):
        f = np.asarray(osc.rhs(np.stack([state_x, state_v]), t), dtype=float).reshape(2, 4, len(xs))
        d_dx = (f[:, 0] - f[:, 1]) / (x_plus - x_minus)
        d_dv = (f[:, 2] - f[:, 3]) / (v_plus - v_minus)
    return np.stack([d_dx, d_dv], axis=-1).transpose(1, 0, 2)


def jacobian(osc: Any, x: float, v: float, t: float = 0.0) -> np.ndarray:
    """The 2×2 matrix ∂(x', v')/∂(x, v) at (x, v), by central differences of ``osc.rhs``.

    Numerical rather than from the parameters, so it stays right when the
    force laws become nonlinear. The step is 1e-6 of |x| (or |v|), at least
    1e-7: small enough for the curvature of a smooth law, large enough that
    rounding stays near 1e-10 of the result.
    """
    check_rhs(osc)
    x = check_finite("x", x)
    v = check_finite("v", v)
    t = check_finite("t", t)
    return jacobians(osc, np.array([x]), np.array([v]), t)[0]


# -- classification -------------------------------------------------------
def classify(eigenvalues: Sequence[complex], tol: float = 1e-9, rel_tol: float = 1e-6) -> str:
    """Name the equilibrium whose Jacobian has these two eigenvalues (one of :data:`KINDS`).

    A part counts as zero when it is within ``max(tol, rel_tol·|λ|max)``: relative,
    so finite-difference noise (about 1e-10 of |λ|) neither turns a centre into
    a spiral nor a zero eigenvalue into a node, whatever the units. A complex
    pair whose discriminant (Im λ)² is within ``rel_tol·|λ|²`` of zero is a
    repeated real eigenvalue (noise in a critically damped Jacobian shows up
    as Im λ ≈ √noise). Choices:

    * "degenerate" means a zero eigenvalue (a line of equilibria, or a
      bifurcation), and only that;
    * repeated real eigenvalues of one sign (critical damping) are a node,
      "stable node" or "unstable node" (a degenerate node, still a node);
    * real eigenvalues of opposite sign are a "saddle".
    """
    try:
        first, second = (complex(value) for value in eigenvalues)
    except (TypeError, ValueError):
        raise ValueError(f"eigenvalues must be a pair of numbers; got {eigenvalues!r}") from None
    if not all(math.isfinite(part) for z in (first, second) for part in (z.real, z.imag)):
        raise ValueError(f"eigenvalues must be finite; got {eigenvalues!r}")
    tol = check_finite("tol", tol)
    rel_tol = check_finite("rel_tol", rel_tol)
    scale = max(abs(first), abs(second))
    zero = max(tol, rel_tol * scale)
    if scale <= zero:
        return "degenerate"
    oscillates = abs(first.imag) > math.sqrt(rel_tol) * scale and abs(second.imag) > math.sqrt(rel_tol) * scale
    if oscillates:
        real = 0.5 * (first.real + second.real)
        if abs(real) <= zero:
            return "centre"
        return "stable spiral" if real < 0 else "unstable spiral"
    low, high = sorted((first.real, second.real))
    if abs(low) <= zero or abs(high) <= zero:
        return "degenerate"
    if low < 0 < high:
        return "saddle"
    return "stable node" if high < 0 else "unstable node"


def oriented_equilibrium(x: float, v: float, values: np.ndarray, vectors: np.ndarray,
                         kind: str | None = None) -> Equilibrium:
    """Order the eigenpairs (larger real part, then positive imaginary part first) and orient real eigenvectors."""
    order = sorted(range(2), key=lambda i: (-values[i].real, -values[i].imag))
    values = values[order]
    vectors = vectors[:, order]
    if not np.iscomplexobj(values) or not values.imag.any():
        values = values.real
        vectors = vectors.real.copy()
        for column in range(2):  # point each eigenvector toward +x (or +v when it is vertical)
            vector = vectors[:, column]
            if vector[0] < 0 or (vector[0] == 0 and vector[1] < 0):
                vectors[:, column] = -vector
    pair = (complex(values[0]), complex(values[1]))
    return Equilibrium(float(x), float(v), pair, vectors, kind if kind is not None else classify(pair))

