"""The register file that laws, their native code and the kernels share: fixed slots and operation codes.

Fixed registers ``X V T S C`` hold the state, the time and sin(ω·t),
cos(ω·t); ``M K B A OMEGA INV_M PI E`` the parameters and constants; a law's
numbers, named constants and intermediate results follow from
``FIRST_FREE`` on. Kept apart so the program builder, the code emitter and
the kernels read one definition.
"""

from __future__ import annotations

__all__ = ["X", "V", "T", "S", "C", "M", "K", "B", "A", "OMEGA", "INV_M", "PI", "E", "FIRST_FREE", "REGISTERS",
           "OPCODES", "OPCODE_NAMES", "LINEAR_RESTORING", "SINE_DRIVING"]

X, V, T, S, C, M, K, B, A, OMEGA, INV_M, PI, E = range(13)
REGISTERS = {"x": X, "v": V, "t": T, "m": M, "k": K, "b": B, "A": A, "omega": OMEGA, "pi": PI, "e": E}
FIRST_FREE = 13

#: Operation codes of a program's rows (op, a, b, out).
OPCODES = {
    "mul": 0, "add": 1, "sub": 2, "div": 3, "neg": 4, "pow": 5, "square": 6, "cube": 7, "fourth": 8,
    "sqrt": 9, "sin": 10, "cos": 11, "tan": 12, "exp": 13, "log": 14, "abs": 15, "sign": 16,
    "tanh": 17, "sinh": 18, "cosh": 19, "min": 20, "max": 21,
}
OPCODE_NAMES = {code: name for name, code in OPCODES.items()}

#: Mode bits: the lesson's linear spring and damper, and its A·sin(ω·t) driving, need no native code.
LINEAR_RESTORING = 1
SINE_DRIVING = 2
