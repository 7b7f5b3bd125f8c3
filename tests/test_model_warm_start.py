"""The first small run in plain Python: bit for bit the compiled kernels' result, and the kernels load after."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from springlab.model import Oscillator, kernels
from springlab.model.jit import compiled
from springlab.model.warm_start import compiled_or_python, python_integrate

T = 12 * math.pi
DT = T / 5000


def _integrate(integrate, osc, scheme, x0s, v0s, n, dt, box):
    count = len(x0s)
    xs, vs, ts = np.full((count, n + 1), np.nan), np.full((count, n + 1), np.nan), np.full(n + 1, np.nan)
    counts, status = np.zeros(count, dtype=np.int64), np.full(count, kernels.STATUS_RUNNING, dtype=np.int64)
    integrate(scheme, osc.kernel_parameters, np.array(x0s), np.array(v0s), 0.0, dt, n, np.array(box, dtype=float), 0,
              n, ts, xs, vs, counts, status)
    return xs, vs, counts, status


@pytest.mark.parametrize("scheme", range(4))
@pytest.mark.parametrize("osc, dt, box", [
    (Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0), DT, (-math.inf, math.inf, -math.inf, math.inf)),
    (Oscillator(m=2.0, k=3.0, b=0.0, A=1.5, omega=0.7), -DT, (-math.inf, math.inf, -math.inf, math.inf)),
    (Oscillator(m=1.0, k=-1.0, b=0.1), DT, (-5.0, 5.0, -5.0, 5.0)),  # an inverted spring leaves the box
])
def test_the_plain_python_kernels_give_the_compiled_result_bit_for_bit(scheme, osc, dt, box):
    args = (osc, scheme, [3.0, -1.0], [3.0, 0.5], 3000, dt, box)
    compiled_kernels = compiled(kernels)
    for got, expected in zip(_integrate(python_integrate(), *args), _integrate(compiled_kernels.integrate, *args),
                             strict=True):
        np.testing.assert_array_equal(got, expected)


@pytest.mark.parametrize("scheme", range(4))
def test_the_plain_python_kernels_overflow_silently_as_the_compiled_ones_do(scheme, recwarn):
    """b/m = -1e12 at dt = 1e250 overflows in the first step: inf, then the divergence check, and no RuntimeWarning."""
    osc = Oscillator(m=1e-6, k=0.0, b=-1e6, A=-1e6, omega=0.0)
    args = (osc, scheme, [1773.04], [-1773.04], 44, 1e250, (-math.inf, math.inf, -math.inf, math.inf))
    got = _integrate(python_integrate(), *args)
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]
    expected = _integrate(compiled(kernels).integrate, *args)
    assert got[3][0] == expected[3][0] == kernels.STATUS_DIVERGED
    np.testing.assert_array_equal(got[2], expected[2])


def test_a_fresh_process_draws_its_first_run_without_waiting_and_loads_the_kernels_after():
    script = textwrap.dedent("""
        import time
        import sys
        from springlab.model import Oscillator, simulate, kernels, warm_start
        osc = Oscillator(m=1.0, k=1.0, b=0.3, A=0.5, omega=3.0)
        first = simulate(osc, 3.0, 3.0, 37.7, 0.00754, "euler-cromer")
        print("numba" in sys.modules)
        deadline = time.monotonic() + 60
        while not warm_start.kernels_loaded() and time.monotonic() < deadline:
            time.sleep(0.05)
        again = simulate(osc, 3.0, 3.0, 37.7, 0.00754, "euler-cromer")
        print(bool(kernels.integrate.overloads), (first.x == again.x).all(), (first.v == again.v).all())
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["False", "True", "True", "True"]


def test_large_runs_and_formula_laws_use_the_compiled_kernels():
    duffing = Oscillator(spring="k*x + 0.5*x**3")
    assert duffing.kernel_parameters[1] is not None  # never the plain-Python path
    assert compiled_or_python(kernels, "integrate", 10**6) is compiled(kernels).integrate


def test_wait_for_kernels_returns_once_the_compiled_kernels_are_loaded():
    from springlab.model.warm_start import kernels_loaded, wait_for_kernels

    assert wait_for_kernels(300)
    assert kernels_loaded()


def test_a_module_imported_after_the_load_is_compiled_too():
    """A script that simulates first and draws later: the drawing's compiled functions are loaded for it."""
    script = textwrap.dedent("""
        import sys, time
        import numpy as np
        from springlab.model.warm_start import wait_for_kernels
        assert wait_for_kernels(300)
        from springlab.app.drawing import field_segments, polyline  # after the load: warmed on their own
        from springlab.model.jit import is_compiled
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if all(is_compiled(m) and f.overloads for m, f in ((field_segments, field_segments._segments),
                                                               (polyline, polyline._greedy))):
                break
            time.sleep(0.05)
        else:
            sys.exit("still plain Python")
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr + result.stdout
