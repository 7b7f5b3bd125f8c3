"""The route to chaos: orbit (bifurcation) diagrams, basins of attraction and the largest Lyapunov exponent.

All three sample the motion stroboscopically, at whole driving periods
T = 2π/ω (the driving must repeat with that period). The orbit diagram and
the basins step through the strobe kernel of :mod:`springlab.model.period_kernels`,
so at the same step they take the very samples of
:func:`~springlab.model.response.poincare_section`; the Lyapunov exponent
has a kernel of its own that steps a companion with the same driving. A system
that is not driven has no such period: its samples are T = 2π·√(m/|k|)
apart (2π when k = 0), a time scale only.

Long work runs in slices and calls :func:`~springlab.model.work.checkpoint`
between them, so Ctrl-C and a Cancel button stop it within a slice. Work
that splits into independent starts runs on up to ``WORKERS`` threads (the
kernels release the GIL); the calling thread waits for them, checking for
Ctrl-C and Cancel and reporting progress, and stops them on either.

The tools live in :mod:`~springlab.model.bifurcation`,
:mod:`~springlab.model.attraction` and :mod:`~springlab.model.lyapunov`;
this module gathers them under one name.
"""

from __future__ import annotations

from .attraction import MAX_BASIN_SIDE, Basins, basins
from .bifurcation import MAX_ORBIT_VALUES, OrbitDiagram, orbit_diagram
from .lyapunov import MAX_SEPARATION, MIN_SEPARATION, LyapunovExponent, lyapunov_exponent
from .worker_threads import WORKERS

__all__ = ["OrbitDiagram", "orbit_diagram", "Basins", "basins", "LyapunovExponent", "lyapunov_exponent",
           "MAX_ORBIT_VALUES", "MAX_BASIN_SIDE", "WORKERS", "MIN_SEPARATION", "MAX_SEPARATION"]
