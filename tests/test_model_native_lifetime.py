"""A formula law's native code outlives every kernel call that uses it, whatever other threads compile meanwhile.

The cache of compiled laws keeps only the most recent ones, so a run in a
worker (the resonance explorer's sweeps) while the window compiles newly
typed laws once jumped into freed machine code and killed the process with
a segmentation fault. Each case runs in a fresh interpreter: a crash fails
the test instead of ending the test run.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

#: A long call in a worker thread, with the same call's result computed before as the reference.
CALLS = {
    "simulate": "simulate(osc, 1.0, 0.0, 3000.0, 0.001, 'rk4').x",
    "frequency_response": "frequency_response(osc, np.linspace(0.5, 2.0, 40), 'up', method='simulate',"
                          " steps_per_period=400, transient_periods=150).amplitude",
    "poincare_section": "np.concatenate(poincare_section(osc, [0.1, 0.5], [0.0, 0.0], periods=6000, transient=10,"
                        " steps_per_period=300)[0])",
}

SCRIPT = """
import threading
import numpy as np
from springlab.model import Oscillator, frequency_response, poincare_section, simulate

osc = Oscillator(m=1.0, k=1.0, b=0.1, A=0.3, omega=1.2, spring="k*x + 0.5*x**3")
reference = {call}
done = threading.Event()
result = []

def run():
    result.append({call})
    done.set()

worker = threading.Thread(target=run)
worker.start()
compiled = 0
while not done.is_set():  # new laws: each one's native code pushes an older one out of the cache
    compiled += 1
    Oscillator(m=1.0, k=1.0, b=0.1, spring=f"k*x + {{compiled}}.25*x**3").program
worker.join()
np.testing.assert_array_equal(result[0], reference)
print("compiled", compiled)
"""


@pytest.mark.parametrize("call", sorted(CALLS))
def test_a_long_run_in_a_worker_survives_new_laws_compiled_beside_it(call):
    script = textwrap.dedent(SCRIPT).format(call=CALLS[call])
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, (done.returncode, done.stderr[-2000:])
    compiled = int(done.stdout.split()[-1])
    assert compiled >= 3, "the worker finished before the cache let go of its law: the case proves nothing"


def test_laws_share_a_jit_session_which_closes_with_its_last_law(monkeypatch):
    """One JIT session (about 0.8 MB) holds up to LAWS_PER_SESSION laws; a full one goes with its last law,
    and a kept law of a full session is linked again into the current one, so it does not hold the old open."""
    import gc
    import weakref

    from springlab.model import Oscillator, native

    def law(number: int) -> native.NativeLaw:
        return Oscillator(spring=f"k*x + {number}.125*x**3").program.native

    monkeypatch.setattr(native, "_current", [])  # the next law opens a fresh session
    first = law(0)
    session = weakref.ref(first.session)
    same = [law(n) for n in range(1, 8)]
    assert all(other.session is first.session for other in same)
    for number in range(native.LAWS_PER_SESSION - len(same) - 1):  # fills the session, law 0 in use all along
        assert law(0) is first, "a law kept in the current session is compiled once"
        law(1000 + number)
    assert session().linked == native.LAWS_PER_SESSION
    law(2000)
    again = law(0)
    assert again is not first and again.session is not session(), "law 0 is linked again into the fresh session"
    del first, same
    gc.collect()
    assert session() is None, "the full session outlived its last law"
    assert law(0) is again
