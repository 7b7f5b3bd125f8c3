"""Force laws as data: validated formulas turned into a small register program.

The compiled kernels (:mod:`springlab.model.kernels`) are built once and run
any law. A law's program is straight-line code over one register file, and
:mod:`springlab.model.native` turns it into a few machine instructions the
kernels call through a pointer:

* registers ``X V T S C`` hold the state, the time and sin(ω·t), cos(ω·t);
* registers ``M K B A OMEGA INV_M PI E`` hold the parameters and constants;
* then one register per number and named constant the laws use;
* then one register per instruction result.

Each instruction is a row ``(op, a, b, out)``: ``reg[out] = op(reg[a], reg[b])``.
Identical sub-expressions are computed once (value numbering), and a
formula's sin(omega*t) and cos(omega*t) read the loop's running phasor
registers. Named constants are operands like the law's own numbers, so
``eps*x**3`` with eps = 0.3 runs exactly the arithmetic of ``0.3*x**3``.
Changing a parameter or a constant changes only the register values, never
the code, so a slider never recompiles anything.
"""

from __future__ import annotations

import ast
import functools
import math
import weakref
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from . import kernels
from .formula import CONSTANTS, Formula
from .native import CACHED_LAWS, NativeLaw, compile_native
from .registers import (
    FIRST_FREE,
    INV_M,
    LINEAR_RESTORING,
    OMEGA,
    OPCODES,
    PI,
    REGISTERS,
    SINE_DRIVING,
    C,
    E,
    S,
)

__all__ = ["LawLayout", "LawProgram", "compile_laws", "lay_out_laws"]

_BINARY = {ast.Add: "add", ast.Sub: "sub", ast.Mult: "mul", ast.Div: "div", ast.Pow: "pow"}
_POWERS = {2.0: "square", 3.0: "cube", 4.0: "fourth", 0.5: "sqrt"}
_PHASOR = {"sin(omega * t)": S, "cos(omega * t)": C, "sin(t * omega)": S, "cos(t * omega)": C}



@dataclass(frozen=True, eq=False)
class LawProgram:
    """The three laws of an oscillator as a program, its registers set, and its native code.

    ``kernel_data`` is what the kernels take: ``(registers, restoring
    address, driving address)``, with ``None`` for the lesson's linear
    restoring force and sine driving, which the kernels evaluate directly.
    The addresses are valid while this object lives: hold it during the
    kernel call. ``slots`` maps every parameter and named constant to its
    register, so a sweep over one of them writes that register.
    """

    registers: np.ndarray
    restoring: np.ndarray
    driving: np.ndarray
    outputs: np.ndarray
    mode: int
    slots: Mapping[str, int]
    native: NativeLaw | None

    @property
    def kernel_data(self) -> tuple:
        native = self.native
        return (self.registers, None if self.mode & LINEAR_RESTORING else native.restoring,
                None if self.mode & SINE_DRIVING else native.driving)

    def values(self, law: str, x: np.ndarray, v: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Formula law ``law`` ("spring", "damping" or "forcing") at each point of 1-D float arrays of one
        length, by its native code (the code the kernels step with); the lesson's laws need no program."""
        x, v, t = _writable(x), _writable(v), _writable(t)
        out = np.empty(len(x))
        native = self.native
        if law == "forcing":
            phase = self.registers[OMEGA] * t
            kernels.evaluate(native.driving, self.registers, t, np.sin(phase), np.cos(phase), out)
        else:
            address = native.spring if law == "spring" else native.damping
            kernels.evaluate(address, self.registers, x, v, np.zeros_like(x), out)
        return out


def _writable(column: np.ndarray) -> np.ndarray:
    """``column``, copied if read-only (a broadcast view): ``kernels.evaluate`` then always gets the argument types
    ``springlab --prepare`` compiled it for, and never compiles another specialisation on first use."""
    return column if column.flags.writeable else column.copy()


def _gone() -> None:
    """What a weak reference to code let go answers: the reference a layout starts with."""


@dataclass(frozen=True, eq=False)
class LawLayout:
    """What an oscillator's laws give the kernels apart from native code: built once per oscillator.

    ``program()`` attaches the native code, from the cache of recent laws
    (compiling it again only if it was let go), so an oscillator kept in an
    undo history holds no native code of its own; ``kernel_law()`` keeps a
    weak reference to it, so the calls of a loop find it without a look-up.
    """

    registers: np.ndarray
    restoring: np.ndarray
    driving: np.ndarray
    outputs: np.ndarray
    mode: int
    slots: Mapping[str, int]
    key: str
    numbers: Mapping[int, float]
    #: The kernels' law tuple of the lesson's laws, which need no native code; None for a formula law.
    lesson_law: tuple | None = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        lesson = (self.registers, None, None) if self.mode == LINEAR_RESTORING | SINE_DRIVING else None
        object.__setattr__(self, "lesson_law", lesson)
        object.__setattr__(self, "_native", (_gone, None))

    def program(self) -> LawProgram:
        """The program, with native code for a formula law; hold it while the kernels run."""
        if self.lesson_law is not None:
            return self._lesson_program
        native = compile_native(self.key, self.restoring, self.driving, self.outputs, self.numbers)
        return LawProgram(self.registers, self.restoring, self.driving, self.outputs, self.mode, self.slots, native)

    def kernel_law(self) -> tuple[NativeLaw | None, tuple]:
        """(the native code to hold while the kernels run, the kernels' law tuple): ``program()`` without
        the program, for the calls that need nothing else (a short ``simulate``)."""
        lesson = self.lesson_law
        if lesson is not None:
            return None, lesson
        reference, law = self._native  # one read: the reference and the addresses belong together
        native = reference()
        if native is None:  # first use, or let go by the cache of recent laws: from that cache, or compiled
            native = compile_native(self.key, self.restoring, self.driving, self.outputs, self.numbers)
            mode = self.mode
            law = (self.registers, None if mode & LINEAR_RESTORING else native.restoring,
                   None if mode & SINE_DRIVING else native.driving)
            object.__setattr__(self, "_native", (weakref.ref(native), law))
        return native, law

    @functools.cached_property
    def _lesson_program(self) -> LawProgram:
        """The lesson's laws need no native code: their one program is kept."""
        return LawProgram(self.registers, self.restoring, self.driving, self.outputs, self.mode, self.slots, None)


class _Builder:
    """Value numbering over one register file: each distinct leaf or instruction gets one register."""

    def __init__(self, constants: tuple[str, ...]) -> None:
        self.slots: dict[object, int] = {name: slot for name, slot in REGISTERS.items()}
        self.values: list[float] = []
        self.numbers: dict[int, float] = {}
        self.names = dict(self.slots)
        for name in constants:
            self.names[name] = self._new(("name", name), 0.0)
        self.code: list[tuple[int, int, int, int]] = []
        self.pending: list[tuple[tuple, int]] = []

    def _new(self, key: object, value: float) -> int:
        slot = FIRST_FREE + len(self.values)
        self.values.append(value)
        self.slots[key] = slot
        return slot

    def number(self, value: float) -> int:
        key = ("number", value.hex() if math.isfinite(value) else repr(value))
        if key not in self.slots:
            self.numbers[self._new(key, value)] = value
        return self.slots[key]

    def emit(self, op: str, a: int, b: int = 0) -> int:
        key = (op, a, b)
        if key in self.slots:
            return self.slots[key]
        slot = FIRST_FREE + len(self.values)
        self.values.append(0.0)
        self.slots[key] = slot
        self.pending.append((key, slot))
        return slot

    def take_code(self) -> np.ndarray:
        rows = [(OPCODES[op], a, b, out) for (op, a, b), out in self.pending]
        self.pending = []
        return np.array(rows, dtype=np.int64).reshape(-1, 4)

    def build(self, node: ast.AST, phasor: bool) -> int:
        if phasor and isinstance(node, ast.Call) and ast.unparse(node) in _PHASOR:
            return _PHASOR[ast.unparse(node)]
        if isinstance(node, ast.BinOp):
            left = self.build(node.left, phasor)
            if isinstance(node.op, ast.Pow) and isinstance(node.right, ast.Constant):
                special = _POWERS.get(float(node.right.value))
                if special:  # a multiplication is ~10x cheaper than pow()
                    return self.emit(special, left)
            return self.emit(_BINARY[type(node.op)], left, self.build(node.right, phasor))
        if isinstance(node, ast.UnaryOp):
            operand = self.build(node.operand, phasor)
            return self.emit("neg", operand) if isinstance(node.op, ast.USub) else operand
        if isinstance(node, ast.Constant):
            return self.number(float(node.value))
        if isinstance(node, ast.Name):
            return self.names[node.id]
        if isinstance(node, ast.Call):
            name = node.func.id
            args = [self.build(arg, phasor) for arg in node.args]
            if name in ("min", "max"):
                slot = args[0]
                for arg in args[1:]:
                    slot = self.emit(name, slot, arg)
                return slot
            return self.emit(name, args[0])
        raise AssertionError(f"unvalidated node {type(node).__name__}")  # parse_formula rules this out


@functools.lru_cache(maxsize=2 * CACHED_LAWS)
def _code(spring: Formula, damping: Formula, forcing: Formula, constants: tuple[str, ...]) -> tuple:
    """The laws' code and register layout, which depend on the formulas and constant names only."""
    builder = _Builder(constants)
    spring_out = builder.build(spring.tree.body, phasor=False)
    damping_out = builder.build(damping.tree.body, phasor=False)
    restoring = builder.take_code()
    forcing_out = builder.build(forcing.tree.body, phasor=True)
    driving = builder.take_code()
    template = np.zeros(FIRST_FREE + len(builder.values))
    template[FIRST_FREE:] = builder.values
    template[PI], template[E] = CONSTANTS["pi"], CONSTANTS["e"]
    outputs = np.array([spring_out, damping_out, forcing_out], dtype=np.int64)
    for array in (template, restoring, driving, outputs):
        array.setflags(write=False)
    slots = {name: slot for name, slot in builder.names.items() if name not in ("x", "v", "t", "pi", "e")}
    return template, restoring, driving, outputs, slots, builder.numbers


def compile_laws(spring: Formula, damping: Formula, forcing: Formula, parameters: Mapping[str, float],
                 constants: Mapping[str, float], *, linear_restoring: bool = False,
                 sine_driving: bool = False) -> LawProgram:
    """The program of three validated laws, with the registers set to ``parameters`` and ``constants``.

    ``linear_restoring`` and ``sine_driving`` say that the laws are the
    lesson's k·x + b·v and A·sin(ω·t), which the kernels evaluate directly;
    otherwise the program gets its native code (compiled once per law, in
    milliseconds, and kept while in use and among the recent laws).
    """
    return lay_out_laws(spring, damping, forcing, parameters, constants, linear_restoring=linear_restoring,
                        sine_driving=sine_driving).program()


def lay_out_laws(spring: Formula, damping: Formula, forcing: Formula, parameters: Mapping[str, float],
                 constants: Mapping[str, float], *, linear_restoring: bool = False,
                 sine_driving: bool = False) -> LawLayout:
    """The laws' code and registers without native code (see ``compile_laws`` for the arguments)."""
    names = tuple(sorted(constants))
    template, restoring, driving, outputs, slots, numbers = _code(spring, damping, forcing, names)
    # One string (a formula cannot hold a NUL): it keeps its hash, so the look-up of every call costs little.
    key = "\0".join((spring.text, damping.text, forcing.text, *names))
    registers = template.copy()
    for name, value in (*parameters.items(), *constants.items()):
        registers[slots[name]] = value
    registers[INV_M] = 1.0 / parameters["m"]
    mode = (LINEAR_RESTORING if linear_restoring else 0) | (SINE_DRIVING if sine_driving else 0)
    return LawLayout(registers, restoring, driving, outputs, mode, slots, key, numbers)
