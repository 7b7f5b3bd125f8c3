"""The compiled kernels: the force laws, the scheme steps and the integration loops.

Plain ``numba.njit(cache=True)`` functions: compiled once per machine
(``springlab --prepare`` does it ahead of need), then loaded from numba's
disk cache by the first call in a process. They run every force law: a
law arrives as ``law = (registers, restoring, driving)`` (see
:mod:`springlab.model.program`), where the lesson's linear spring and
damper and its A·sin(ω·t) driving are ``None`` and evaluated here, and any
other formula is the address of its own native code
(:mod:`springlab.model.native`), called through a pointer.

The driving F(t) depends on t alone, so the loops table it once per block
of steps for every trajectory of a batch (``driving_table``). The table
carries sin(ω·t) and cos(ω·t) as a rotating phasor, re-anchored with exact
sin/cos whenever the step index is a multiple of ``ANCHOR``, so no
trigonometry runs per step: the driving law receives them as registers.

Every loop is resumable: it does a bounded slice of the work and records
where it stopped, so the Python side can run long work in slices, checking
for Ctrl-C and Cancel in between (see :mod:`springlab.model.work`). Slices
start on multiples of ``ANCHOR``, so a sliced run does the very same
arithmetic as one in a single call.
"""

from math import cos, sin

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic, overload

from springlab.jit_cache import NUMBA_CAN_CACHE

from .registers import INV_M as _INV_M
from .registers import OMEGA as _OMEGA
from .registers import A as _A
from .registers import B as _B
from .registers import K as _K

#: |x| or |v| beyond this, or a non-finite value, ends a run as diverged.
DIVERGENCE_BOUND = 1e100
#: Steps between exact re-evaluations of the driving phasor.
ANCHOR = 64

STATUS_COMPLETE = 0
STATUS_DIVERGED = 1
STATUS_ESCAPED = 2
STATUS_RUNNING = 3


def acceleration(x, v, f, law):
    """a = (1/m)·(F − k(x) − b(v)), the lesson's arithmetic: compiled code only (see ``_acceleration``)."""
    raise TypeError("acceleration is called from compiled kernels only")


def forcing(t, s, c, law):
    """F(t); ``s`` and ``c`` are sin(ω·t) and cos(ω·t), supplied by the loop: compiled code only."""
    raise TypeError("forcing is called from compiled kernels only")


# A law tuple is (registers, restoring law, driving law). A law given as None is the lesson's k·x + b·v or
# A·sin(ω·t), evaluated inline; otherwise it is the address of its native code, called through a pointer.
# The kernels are compiled once for each of these kinds, so the lesson's laws never make a call.
@intrinsic
def _data_pointer(typingctx, array):
    """The address of an array's first element, for the native law functions."""
    def codegen(context, builder, signature, args):
        return context.make_array(signature.args[0])(context, builder, args[0]).data

    return types.CPointer(array.dtype)(array), codegen


@intrinsic
def _call_law(typingctx, address, a, b, c, registers):
    """Call the native law at ``address``: double law(double, double, double, double* registers)."""
    def codegen(context, builder, signature, args):
        double = ir.DoubleType()
        function = ir.FunctionType(double, [double, double, double, double.as_pointer()])
        pointer = builder.inttoptr(args[0], function.as_pointer())
        return builder.call(pointer, list(args[1:]))

    return types.float64(address, a, b, c, registers), codegen


@overload(acceleration, inline="always", jit_options={"error_model": "numpy"})
def _acceleration(x, v, f, law):
    if isinstance(law.types[1], types.NoneType):
        def linear(x, v, f, law):
            reg = law[0]
            return reg[_INV_M] * (f - reg[_K] * x - reg[_B] * v)

        return linear

    def native(x, v, f, law):
        return _call_law(law[1], x, v, f, _data_pointer(law[0]))

    return native


@overload(forcing, inline="always", jit_options={"error_model": "numpy"})
def _forcing(t, s, c, law):
    if isinstance(law.types[2], types.NoneType):
        def sine(t, s, c, law):
            return law[0][_A] * s

        return sine

    def native(t, s, c, law):
        return _call_law(law[2], t, s, c, _data_pointer(law[0]))

    return native


@njit(cache=NUMBA_CAN_CACHE, nogil=True, error_model="numpy")
def evaluate(address, registers, a, b, c, out):
    """``out[p] = law(a[p], b[p], c[p], registers)`` for the native law function at ``address``.

    The field, energy, equilibria and nullclines read a formula law through
    this: the very code the loops step with, at many points in one call.
    """
    pointer = _data_pointer(registers)
    for p in range(out.shape[0]):
        out[p] = _call_law(address, a[p], b[p], c[p], pointer)


@njit(cache=NUMBA_CAN_CACHE, inline="always", error_model="numpy")
def table_row(index, law, table, row, t, t1, dt, s, c, s1, c1, sin_half, cos_half):
    """F at the start (t), middle and end (t1) of one step into ``table[row]``, as scheme ``index`` uses them.

    (s, c) and (s1, c1) are sin and cos of ω·t at the start and the end; the
    samples a scheme does not use repeat F at the start.
    """
    f0 = forcing(t, s, c, law)
    table[row, 0] = f0
    if index < 2:
        table[row, 1] = f0
        table[row, 2] = f0
    else:
        table[row, 1] = forcing(t + 0.5 * dt, s * cos_half + c * sin_half, c * cos_half - s * sin_half, law)
        table[row, 2] = forcing(t1, s1, c1, law) if index == 3 else f0


@njit(cache=NUMBA_CAN_CACHE, error_model="numpy")
def driving_table(index, law, t0, dt, i_from, i_to, table):
    """F at the start, middle and end of steps ``i_from`` to ``i_to``, into rows of ``table``.

    F depends on t alone, so one table serves every trajectory of a batch and
    the interpreter runs once per time sample, not once per trajectory. The
    phasor (sin, cos of ω·t) is advanced step by step from an exact anchor
    at ``i_from`` and at every multiple of ``ANCHOR``; only the samples that
    scheme ``index`` uses are evaluated (the others repeat F at the start).
    """
    omega = law[0][_OMEGA]
    sin_half, cos_half = sin(0.5 * omega * dt), cos(0.5 * omega * dt)
    sin_full, cos_full = sin(omega * dt), cos(omega * dt)
    s = 0.0
    c = 1.0
    for i in range(i_from, i_to):
        if i == i_from or i % ANCHOR == 0:
            phase = omega * (t0 + i * dt)
            s = sin(phase)
            c = cos(phase)
        s_next = s * cos_full + c * sin_full
        c_next = c * cos_full - s * sin_full
        t = t0 + i * dt
        table_row(index, law, table, i - i_from, t, t + dt, dt, s, c, s_next, c_next, sin_half, cos_half)
        s = s_next
        c = c_next


@njit(cache=NUMBA_CAN_CACHE, inline="always", error_model="numpy")
def euler_step(x, v, dt, f0, fh, f1, law):
    """Explicit Euler: both updates use the derivatives at the start."""
    a = acceleration(x, v, f0, law)
    return x + v * dt, v + a * dt


@njit(cache=NUMBA_CAN_CACHE, inline="always", error_model="numpy")
def euler_cromer_step(x, v, dt, f0, fh, f1, law):
    """The lesson's ``euler_cromer``: an Euler step to a mid state, then the
    velocity is updated with the acceleration of that mid state at t_n."""
    a = acceleration(x, v, f0, law)
    x_mid = x + v * dt
    v_mid = v + a * dt
    a_mid = acceleration(x_mid, v_mid, f0, law)
    return x_mid, v + a_mid * dt


@njit(cache=NUMBA_CAN_CACHE, inline="always", error_model="numpy")
def rk2_step(x, v, dt, f0, fh, f1, law):
    """Explicit midpoint rule (second-order Runge-Kutta)."""
    a1 = acceleration(x, v, f0, law)
    x_mid = x + 0.5 * dt * v
    v_mid = v + 0.5 * dt * a1
    a2 = acceleration(x_mid, v_mid, fh, law)
    return x + dt * v_mid, v + dt * a2


@njit(cache=NUMBA_CAN_CACHE, inline="always", error_model="numpy")
def rk4_step(x, v, dt, f0, fh, f1, law):
    """Classical fourth-order Runge-Kutta."""
    h = 0.5 * dt
    k1x = v
    k1v = acceleration(x, v, f0, law)
    k2x = v + h * k1v
    k2v = acceleration(x + h * k1x, k2x, fh, law)
    k3x = v + h * k2v
    k3v = acceleration(x + h * k2x, k3x, fh, law)
    k4x = v + dt * k3v
    k4v = acceleration(x + dt * k3x, k4x, f1, law)
    sixth = dt / 6.0
    return (
        x + sixth * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
        v + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
    )


@njit(cache=NUMBA_CAN_CACHE, inline="always", error_model="numpy")
def step(index, x, v, dt, f0, fh, f1, law):
    """Dispatch to the step of scheme number ``index`` (see ``schemes.SCHEMES``)."""
    if index == 0:
        return euler_step(x, v, dt, f0, fh, f1, law)
    if index == 1:
        return euler_cromer_step(x, v, dt, f0, fh, f1, law)
    if index == 2:
        return rk2_step(x, v, dt, f0, fh, f1, law)
    return rk4_step(x, v, dt, f0, fh, f1, law)


@njit(cache=NUMBA_CAN_CACHE, inline="always", error_model="numpy")
def own_law(law):
    """A private copy of the law's registers, which a sweep writes: one per running loop."""
    return (law[0].copy(), law[1], law[2])


#: Steps whose driving samples are tabled at once inside a loop (a multiple of ANCHOR).
BLOCK = 4096


@njit(cache=NUMBA_CAN_CACHE, nogil=True, error_model="numpy")
def integrate(index, law, x0s, v0s, t0, dt, n, box, i_from, i_to, ts, xs, vs, counts, status):
    """Steps ``i_from`` to ``i_to`` (of ``n``) of every running (x0s[j], v0s[j]) into rows of ``xs``/``vs``.

    A first call has ``i_from = 0`` and ``status`` all ``STATUS_RUNNING``;
    later calls continue from the last sample. ``ts`` receives the sample
    times t0 + i·dt. ``box`` is (x_min, x_max, v_min, v_max): the first
    sample outside it is kept and the run stops as escaped. ``counts[j]``
    receives the number of valid samples and ``status[j]`` a ``STATUS_*``
    code once trajectory j ends. A negative ``dt`` integrates backward.
    """
    own = own_law(law)
    last = min(i_to, n)
    for i in range(i_from, last + 1):
        ts[i] = t0 + i * dt
    if i_from == 0:
        for j in range(x0s.shape[0]):
            xs[j, 0] = x0s[j]
            vs[j, 0] = v0s[j]
    table = np.empty((min(BLOCK, max(last - i_from, 1)), 3))
    for block in range(i_from, last, BLOCK):
        block_end = min(block + BLOCK, last)
        driving_table(index, own, t0, dt, block, block_end, table)
        for j in range(x0s.shape[0]):
            if status[j] != STATUS_RUNNING:
                continue
            x = xs[j, block]
            v = vs[j, block]
            for i in range(block, block_end):
                row = i - block
                x, v = step(index, x, v, dt, table[row, 0], table[row, 1], table[row, 2], own)
                if not (abs(x) <= DIVERGENCE_BOUND and abs(v) <= DIVERGENCE_BOUND):
                    counts[j] = i + 1
                    status[j] = STATUS_DIVERGED
                    break
                xs[j, i + 1] = x
                vs[j, i + 1] = v
                if x < box[0] or x > box[1] or v < box[2] or v > box[3]:
                    counts[j] = i + 2
                    status[j] = STATUS_ESCAPED
                    break
    if last == n:
        for j in range(x0s.shape[0]):
            if status[j] == STATUS_RUNNING:
                counts[j] = n + 1
                status[j] = STATUS_COMPLETE
