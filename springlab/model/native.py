"""Law programs as machine code: a few lines of LLVM IR per law, compiled by llvmlite in milliseconds.

The kernels (:mod:`springlab.model.kernels`) are compiled by numba once and
cached on disk; a law reaches them as the address of a small native
function, called through a pointer. That function is emitted here from a
law program's rows (:mod:`springlab.model.program`), never from the text the
user typed, so only the whitelisted operations can appear in it. Four
functions per oscillator's laws, all ``double f(double, double, double, double* reg)``:

* ``restoring(x, v, f, reg)`` returns the acceleration (1/m)·(f − k(x) − b(v)),
  the lesson's arithmetic;
* ``driving(t, s, c, reg)`` returns F(t), with s and c the loop's sin(ω·t)
  and cos(ω·t);
* ``spring(x, v, 0, reg)`` and ``damping(x, v, 0, reg)`` return k(x) and
  b(v, x) alone, for ``kernels.evaluate`` (the field, energy, equilibria).

Parameters and named constants are loaded from ``reg``, so moving a slider
never recompiles. A compiled law is a library of an ORC JIT session, its
code unloaded when the last program using it is gone; a cache keyed by the
laws' text keeps the recent ones, so laws used in turn compile once. A
session costs about 0.8 MB (its target machine and linker), and keeps some
10 KB of bookkeeping per library linked into it until it closes, so laws
share a session up to ``LAWS_PER_SESSION`` and then a fresh one starts; the
old one closes with its last law. Memory stays bounded (about 2.5 MB)
however many laws are tried; an execution engine per law would hold 0.75 MB
for each law kept.
"""

from __future__ import annotations

import collections
import functools
import math
import threading

import llvmlite.binding as llvm
import numpy as np
from numba.core.compiler_lock import global_compiler_lock

from .registers import INV_M, OPCODE_NAMES, C, S, T, V, X

__all__ = ["NativeLaw", "compile_native", "compiled_count", "describe", "CACHED_LAWS"]

#: Compiled laws kept after their last user is gone, by their text: a sweep over a dozen laws, with undo and
#: redo among them, never recompiles. Each holds some 10 KB of code and linker state; a law compiles in a few ms.
CACHED_LAWS = 16
#: Laws linked into one JIT session before a fresh session takes the next ones.
LAWS_PER_SESSION = 64
_FUNCTIONS = ("restoring", "driving", "spring", "damping")

_LOCK = threading.Lock()
_INTRINSIC = {"sqrt": "llvm.sqrt.f64", "sin": "llvm.sin.f64", "cos": "llvm.cos.f64", "exp": "llvm.exp.f64",
              "log": "llvm.log.f64", "abs": "llvm.fabs.f64"}
_LIBM = ("tan", "tanh", "sinh", "cosh")


@functools.cache
def _target():
    llvm.initialize_native_target()
    llvm.initialize_native_asmprinter()
    return llvm.Target.from_default_triple()


class _Session:
    """One ORC JIT and the number of laws linked into it; it closes when the last law holding it is gone."""

    def __init__(self) -> None:
        # The JIT owns its target machine, so each session gets its own.
        self.jit = llvm.create_lljit_compiler(_target().create_target_machine(opt=2, jit=True))
        self.linked = 0


_current: list[_Session] = []  # the session new laws are linked into (empty before the first law)


def _open_session() -> _Session:
    """The session for the next law (call with the compiler lock held): a fresh one once the current is full.

    The laws kept from the full one leave the cache then (one used again is linked into the fresh
    session), so the full session closes once the programs still running its laws are gone.
    """
    if not _current or _current[0].linked >= LAWS_PER_SESSION:
        _RECENT.clear()
        _current[:] = [_Session()]
    return _current[0]


class NativeLaw:
    """The machine code of one law program: its four function addresses, valid while this object lives."""

    def __init__(self, ir_text: str) -> None:
        with _compiler_lock():
            session = _open_session()
            session.linked += 1
            builder = llvm.JITLibraryBuilder().add_ir(ir_text).add_current_process()  # libm's tan, sinh, ...
            for name in _FUNCTIONS:
                builder.export_symbol(name)
            self._tracker = builder.link(session.jit, f"law{session.linked}")
        self.session = session  # the JIT stays open while its code may run
        self.restoring = self._tracker["restoring"]
        self.driving = self._tracker["driving"]
        self.spring = self._tracker["spring"]
        self.damping = self._tracker["damping"]

    def __del__(self) -> None:
        # The library is unloaded before this law lets go of its session, which may close the JIT.
        tracker = self.__dict__.pop("_tracker", None)
        if tracker is not None:
            tracker.close()


def _compiler_lock():
    """numba's compiler lock: LLVM is not to be used from two threads at once."""
    return global_compiler_lock


_RECENT: collections.OrderedDict[str, NativeLaw] = collections.OrderedDict()
_COMPILED = [0]


def compiled_count() -> int:
    """How many laws this process has compiled to native code (a law evicted and used again counts twice)."""
    return _COMPILED[0]


def compile_native(key: str, restoring: np.ndarray, driving: np.ndarray, outputs: np.ndarray,
                   numbers: dict[int, float]) -> NativeLaw:
    """The native code of a law program (cached by ``key``, the laws' text and constant names)."""
    law = _RECENT.get(key)  # each dict operation is atomic: a law in use is found without the lock
    if law is not None and _current and law.session is _current[0]:
        _RECENT[key] = _RECENT.pop(key, law)  # the most recent now (back in, if another thread just evicted it)
        return law
    law = NativeLaw(emit_ir(restoring, driving, outputs, numbers))
    with _LOCK:
        _COMPILED[0] += 1
        _RECENT[key] = law
        while len(_RECENT) > CACHED_LAWS:
            _RECENT.popitem(last=False)
    return law


def describe() -> str:
    """Where laws are compiled, for Help ▸ Diagnostics."""
    import llvmlite

    return (f"to machine code in this process by llvmlite {llvmlite.__version__} "
            f"({len(_RECENT)} of the last {CACHED_LAWS} laws kept, up to {LAWS_PER_SESSION} per JIT session)")


# -- IR emission -----------------------------------------------------------------------
def _number(value: float) -> str:
    if math.isnan(value):
        return "0x7FF8000000000000"
    return f"0x{np.float64(value).view(np.uint64):016X}"


def emit_ir(restoring: np.ndarray, driving: np.ndarray, outputs: np.ndarray, numbers: dict[int, float]) -> str:
    """LLVM IR of the two functions, from the program rows ``(op, a, b, out)``.

    ``numbers`` maps the registers of the law's literal numbers to their
    values, which become constants in the code; every other register below
    the first instruction's is loaded from ``reg``.
    """
    declarations = [f"declare double @{name}(double)" for name in _INTRINSIC.values()]
    declarations.append("declare double @llvm.pow.f64(double, double)")
    declarations += [f"declare double @{name}(double)" for name in _LIBM]

    def body(rows: np.ndarray, inputs: dict[int, str]) -> tuple[list[str], dict[int, str]]:
        lines: list[str] = []
        values: dict[int, str] = dict(inputs)
        counter = iter(range(1_000_000))

        def value(slot: int) -> str:
            if slot not in values:
                if slot in numbers:
                    values[slot] = _number(numbers[slot])
                else:
                    name = f"%r{slot}"
                    lines.append(f"  %p{slot} = getelementptr double, double* %reg, i64 {slot}")
                    lines.append(f"  {name} = load double, double* %p{slot}")
                    values[slot] = name
            return values[slot]

        def fresh() -> str:
            return f"%t{next(counter)}"

        for op, a, b, out in rows.tolist():
            name = OPCODE_NAMES[op]
            x = value(a)
            result = f"%s{out}"
            if name in ("mul", "add", "sub", "div"):
                lines.append(f"  {result} = f{name} double {x}, {value(b)}")
            elif name == "neg":
                lines.append(f"  {result} = fneg double {x}")
            elif name == "square":
                lines.append(f"  {result} = fmul double {x}, {x}")
            elif name == "cube":
                square = fresh()
                lines += [f"  {square} = fmul double {x}, {x}", f"  {result} = fmul double {square}, {x}"]
            elif name == "fourth":
                square = fresh()
                lines += [f"  {square} = fmul double {x}, {x}", f"  {result} = fmul double {square}, {square}"]
            elif name == "pow":
                lines += _pow_lines(result, x, value(b), fresh)
            elif name in _INTRINSIC:
                lines.append(f"  {result} = call double @{_INTRINSIC[name]}(double {x})")
            elif name in _LIBM:
                lines.append(f"  {result} = call double @{name}(double {x})")
            elif name == "sign":
                positive, negative, one = fresh(), fresh(), fresh()
                lines += [f"  {positive} = fcmp ogt double {x}, 0.0", f"  {negative} = fcmp olt double {x}, 0.0",
                          f"  {one} = select i1 {negative}, double -1.0, double {x}",
                          f"  {result} = select i1 {positive}, double 1.0, double {one}"]
            elif name in ("min", "max"):
                y = value(b)
                test = fresh()
                relation = "olt" if name == "min" else "ogt"
                lines += [f"  {test} = fcmp {relation} double {y}, {x}",
                          f"  {result} = select i1 {test}, double {y}, double {x}"]
            else:  # program.py emits only the opcodes above
                raise AssertionError(f"unknown opcode {op}")
            values[out] = result
        return lines, values

    restoring_lines, values = body(restoring, {X: "%x", V: "%v"})

    def output(slot: int, known: dict[int, str], extra: list[str]) -> str:
        if slot in known:
            return known[slot]
        if slot in numbers:
            return _number(numbers[slot])
        extra.append(f"  %p{slot} = getelementptr double, double* %reg, i64 {slot}")
        extra.append(f"  %o{slot} = load double, double* %p{slot}")
        known[slot] = f"%o{slot}"  # loaded once: two laws may be the same register (spring k, damping k)
        return known[slot]

    spring = output(int(outputs[0]), values, restoring_lines)
    damping = output(int(outputs[1]), values, restoring_lines)
    inverse_mass = output(INV_M, values, restoring_lines)
    restoring_lines += [f"  %a1 = fsub double %f, {spring}", f"  %a2 = fsub double %a1, {damping}",
                        f"  %a3 = fmul double {inverse_mass}, %a2", "  ret double %a3"]

    def one_force(slot: int) -> list[str]:  # the restoring rows again; LLVM drops those the force does not use
        lines, known = body(restoring, {X: "%x", V: "%v"})
        result = output(slot, known, lines)
        return [*lines, f"  ret double {result}"]

    driving_lines, driving_values = body(driving, {T: "%t", S: "%s", C: "%c"})
    force = output(int(outputs[2]), driving_values, driving_lines)
    driving_lines.append(f"  ret double {force}")

    return "\n".join([
        *declarations,
        "define double @restoring(double %x, double %v, double %f, double* %reg) {",
        *restoring_lines,
        "}",
        "define double @driving(double %t, double %s, double %c, double* %reg) {",
        *driving_lines,
        "}",
        "define double @spring(double %x, double %v, double %f, double* %reg) {",
        *one_force(int(outputs[0])),
        "}",
        "define double @damping(double %x, double %v, double %f, double* %reg) {",
        *one_force(int(outputs[1])),
        "}",
        "",
    ])


def _pow_lines(result: str, x: str, y: str, fresh) -> list[str]:
    """x**y with the literal exponents' arithmetic when y is 2, 3, 4 or 0.5, whatever register holds y."""
    x2, x3, x4, root, general = fresh(), fresh(), fresh(), fresh(), fresh()
    is2, is3, is4, is_half = fresh(), fresh(), fresh(), fresh()
    pick_half, pick4, pick3 = fresh(), fresh(), fresh()
    return [
        f"  {x2} = fmul double {x}, {x}",
        f"  {x3} = fmul double {x2}, {x}",
        f"  {x4} = fmul double {x2}, {x2}",
        f"  {root} = call double @llvm.sqrt.f64(double {x})",
        f"  {general} = call double @llvm.pow.f64(double {x}, double {y})",
        f"  {is2} = fcmp oeq double {y}, 2.0",
        f"  {is3} = fcmp oeq double {y}, 3.0",
        f"  {is4} = fcmp oeq double {y}, 4.0",
        f"  {is_half} = fcmp oeq double {y}, 0.5",
        f"  {pick_half} = select i1 {is_half}, double {root}, double {general}",
        f"  {pick4} = select i1 {is4}, double {x4}, double {pick_half}",
        f"  {pick3} = select i1 {is3}, double {x3}, double {pick4}",
        f"  {result} = select i1 {is2}, double {x2}, double {pick3}",
    ]
