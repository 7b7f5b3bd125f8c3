"""Force laws typed as formulas, parsed with a whitelist over Python's ``ast``.

A formula is checked node by node against a small grammar: numbers, the
parameter names, the law's own variables, ``pi`` and ``e``, ``+ - * / **``,
unary minus, parentheses and a list of functions. Nothing the user typed is
ever evaluated: a validated tree is either walked with numpy (for arrays) or
rendered back to source from its own whitelisted pieces for the compiled
kernels.
"""

from __future__ import annotations

import ast
import functools
import unicodedata
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Formula",
    "parse_formula",
    "FUNCTIONS",
    "CONSTANTS",
    "PARAMETERS",
    "LAW_VARIABLES",
    "MAX_FORMULA_LENGTH",
    "pretty",
]

#: Longest formula accepted, in characters.
MAX_FORMULA_LENGTH = 200
#: Most nodes a formula's tree may have; deeper nesting is refused.
MAX_NODES = 120
MAX_DEPTH = 30

PARAMETERS = ("m", "k", "b", "A", "omega")
CONSTANTS = {"pi": np.pi, "e": np.e}
#: Which variables each law may use.
LAW_VARIABLES = {"spring": ("x",), "damping": ("v", "x"), "forcing": ("t",)}

#: name -> (minimum args, maximum args, numpy implementation, kernel source name)
FUNCTIONS: dict[str, tuple[int, int, Callable, str]] = {
    "sin": (1, 1, np.sin, "np.sin"),
    "cos": (1, 1, np.cos, "np.cos"),
    "tan": (1, 1, np.tan, "np.tan"),
    "exp": (1, 1, np.exp, "np.exp"),
    "log": (1, 1, np.log, "np.log"),
    "sqrt": (1, 1, np.sqrt, "np.sqrt"),
    "abs": (1, 1, np.abs, "abs"),
    "sign": (1, 1, np.sign, "np.sign"),
    "tanh": (1, 1, np.tanh, "np.tanh"),
    "sinh": (1, 1, np.sinh, "np.sinh"),
    "cosh": (1, 1, np.cosh, "np.cosh"),
    "min": (2, 8, None, "min"),
    "max": (2, 8, None, "max"),
}

_BINARY = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_NUMPY_BINARY = {ast.Add: np.add, ast.Sub: np.subtract, ast.Mult: np.multiply, ast.Div: np.divide,
                 ast.Pow: np.power}


def _allowed(law: str) -> str:
    names = ", ".join((*LAW_VARIABLES[law], *PARAMETERS, *CONSTANTS))
    functions = ", ".join(FUNCTIONS)
    return (f"allowed: numbers, the names {names}, the operators + - * / ** and unary minus, "
            f"parentheses, and the functions {functions}")


def _describe(node: ast.AST, text: str) -> str:
    segment = ast.get_source_segment(text, node)
    kind = type(node).__name__
    return f"{kind} {segment!r}" if segment else kind


@functools.lru_cache(maxsize=1024)
def _canonical_text(tree: ast.Expression) -> str:
    return ast.unparse(tree)


@dataclass(frozen=True)
class Formula:
    """A validated law: its text, the tree, and fast evaluators built from the tree."""

    law: str
    text: str
    tree: ast.Expression

    @property
    def variables(self) -> tuple[str, ...]:
        return LAW_VARIABLES[self.law]

    def names(self) -> set[str]:
        """Every name the formula uses."""
        return {node.id for node in ast.walk(self.tree) if isinstance(node, ast.Name)}

    def evaluate(self, values: dict[str, object]):
        """Evaluate on numbers or numpy arrays (elementwise), walking the tree.

        Overflow and domain errors give inf or NaN, never a warning: callers
        (the field, the divergence rule) deal with non-finite values.
        """
        with np.errstate(all="ignore"):
            return _evaluate(self.tree.body, values)

    def kernel_source(self, phasor: bool = False) -> str:
        """Python source for the compiled kernels, rendered from the validated tree only.

        With ``phasor``, sin(omega*t) and cos(omega*t) become the loop's
        running values ``s`` and ``c``: no trigonometry per step.
        """
        return _render(self.tree.body, phasor)

    def canonical(self) -> str:
        """The formula re-rendered from its tree: equal for equal laws whatever the spacing."""
        return _canonical_text(self.tree)


def _check(node: ast.AST, law: str, text: str, depth: int) -> None:
    if depth > MAX_DEPTH:
        raise ValueError(f"{law}: formula nests too deeply (at most {MAX_DEPTH} levels)")
    if isinstance(node, ast.BinOp):
        if type(node.op) not in _BINARY:
            raise ValueError(f"{law}: operator in {_describe(node, text)} is not allowed; {_allowed(law)}")
        _check(node.left, law, text, depth + 1)
        _check(node.right, law, text, depth + 1)
    elif isinstance(node, ast.UnaryOp):
        if not isinstance(node.op, (ast.USub, ast.UAdd)):
            raise ValueError(f"{law}: {_describe(node, text)} is not allowed; {_allowed(law)}")
        _check(node.operand, law, text, depth + 1)
    elif isinstance(node, ast.Constant):
        value = node.value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{law}: the constant {value!r} is not a real number; {_allowed(law)}")
        try:
            finite = np.isfinite(float(value))
        except OverflowError:
            finite = False
        if not finite:
            raise ValueError(f"{law}: the constant {_describe(node, text)} is too large (not a finite float)")
    elif isinstance(node, ast.Name):
        allowed = (*LAW_VARIABLES[law], *PARAMETERS, *CONSTANTS)
        if node.id not in allowed:
            raise ValueError(f"{law}: the name {node.id!r} is not allowed; {_allowed(law)}")
    elif isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            raise ValueError(f"{law}: the call {_describe(node, text)} is not allowed; {_allowed(law)}")
        if node.keywords or any(isinstance(arg, ast.Starred) for arg in node.args):
            raise ValueError(f"{law}: {node.func.id}() takes plain positional arguments only")
        low, high, _, _ = FUNCTIONS[node.func.id]
        if not low <= len(node.args) <= high:
            expected = str(low) if low == high else f"{low} to {high}"
            raise ValueError(f"{law}: {node.func.id}() takes {expected} argument(s), got {len(node.args)}")
        for arg in node.args:
            _check(arg, law, text, depth + 1)
    else:
        raise ValueError(f"{law}: {_describe(node, text)} is not allowed; {_allowed(law)}")


@functools.lru_cache(maxsize=256)
def parse_formula(law: str, text: str) -> Formula:
    """Parse and validate ``text`` as the ``law`` ("spring", "damping" or "forcing").

    Raises ``ValueError`` naming the offending part and listing what is allowed.
    """
    if law not in LAW_VARIABLES:
        raise ValueError(f"law must be one of {', '.join(LAW_VARIABLES)}; got {law!r}")
    if not isinstance(text, str):
        raise ValueError(f"{law} must be a formula string; got {type(text).__name__}")
    if len(text) > MAX_FORMULA_LENGTH:
        raise ValueError(f"{law}: formula is {len(text)} characters long; at most {MAX_FORMULA_LENGTH} are allowed")
    if not text.strip():
        raise ValueError(f"{law}: the formula is empty; write e.g. {'k*x' if law == 'spring' else '0'}")
    if "\x00" in text:
        raise ValueError(f"{law}: the formula contains a NUL character")
    # Python reads past these without a node in the tree ("x # anything" parses as "x"), so the tree
    # check alone would accept text that is not in the grammar.
    for column, char in enumerate(text.strip(), start=1):
        if char in "#\\" or (unicodedata.category(char) == "Cc" and char != "\t"):
            shown = repr(char) if unicodedata.category(char) == "Cc" else f"'{char}'"
            raise ValueError(f"{law}: {shown} at column {column} is not part of a formula; {_allowed(law)}")
    try:
        with warnings.catch_warnings():  # e.g. "1if x" would print a SyntaxWarning on the terminal
            warnings.simplefilter("ignore")
            tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as error:
        where = f" at column {error.offset}" if error.offset else ""
        raise ValueError(f"{law}: not a formula{where} ({error.msg}); {_allowed(law)}") from None
    except (ValueError, MemoryError, RecursionError) as error:
        raise ValueError(f"{law}: cannot read the formula ({type(error).__name__})") from None
    count = sum(1 for _ in ast.walk(tree))
    if count > MAX_NODES:
        raise ValueError(f"{law}: formula has {count} parts; at most {MAX_NODES} are allowed")
    _check(tree.body, law, text.strip(), 0)
    return Formula(law, text.strip(), tree)


# -- evaluation on numpy arrays, by walking the validated tree ---------------
def _evaluate(node: ast.AST, values: dict[str, object]):
    if isinstance(node, ast.BinOp):
        return _NUMPY_BINARY[type(node.op)](_as_float(_evaluate(node.left, values)),
                                            _as_float(_evaluate(node.right, values)))
    if isinstance(node, ast.UnaryOp):
        operand = _evaluate(node.operand, values)
        return np.negative(operand) if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.Constant):
        return float(node.value)
    if isinstance(node, ast.Name):
        return CONSTANTS[node.id] if node.id in CONSTANTS else values[node.id]
    if isinstance(node, ast.Call):
        name = node.func.id
        args = [_evaluate(arg, values) for arg in node.args]
        if name == "min":
            return functools.reduce(np.minimum, args)
        if name == "max":
            return functools.reduce(np.maximum, args)
        return FUNCTIONS[name][2](args[0])
    raise AssertionError(f"unvalidated node {type(node).__name__}")  # _check rules this out


def _as_float(value):
    return np.asarray(value, dtype=float) if not isinstance(value, float) else value


# -- rendering for the compiled kernels ------------------------------------------
_SMALL_POWERS = {2: "({0}*{0})", 3: "({0}*{0}*{0})", 4: "(({0}*{0})*({0}*{0}))"}


_PHASOR = {"sin(omega * t)": "s", "cos(omega * t)": "c", "sin(t * omega)": "s", "cos(t * omega)": "c"}


def _render(node: ast.AST, phasor: bool = False) -> str:
    if phasor and isinstance(node, ast.Call) and ast.unparse(node) in _PHASOR:
        return _PHASOR[ast.unparse(node)]
    if isinstance(node, ast.BinOp):
        left, right = _render(node.left, phasor), _render(node.right, phasor)
        if isinstance(node.op, ast.Pow) and isinstance(node.right, ast.Constant):
            exponent = float(node.right.value)
            if exponent in _SMALL_POWERS:  # a multiplication is ~10x cheaper than pow()
                return _SMALL_POWERS[int(exponent)].format(left)
            if exponent == 0.5:
                return f"np.sqrt({left})"
        return f"({left} {_BINARY[type(node.op)]} {right})"
    if isinstance(node, ast.UnaryOp):
        operand = _render(node.operand, phasor)
        return f"(-{operand})" if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.Constant):
        return repr(float(node.value))
    if isinstance(node, ast.Name):
        return repr(float(CONSTANTS[node.id])) if node.id in CONSTANTS else node.id
    if isinstance(node, ast.Call):
        args = ", ".join(_render(arg, phasor) for arg in node.args)
        return f"{FUNCTIONS[node.func.id][3]}({args})"
    raise AssertionError(f"unvalidated node {type(node).__name__}")


# -- readable math ------------------------------------------------------------------
_SUPERSCRIPTS = str.maketrans("0123456789-.", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻·")
_GREEK = {"omega": "ω", "pi": "π"}
_PRECEDENCE = {ast.Add: 1, ast.Sub: 1, ast.Mult: 2, ast.Div: 2, ast.Pow: 4}


def pretty(formula: Formula) -> str:
    """The law in readable math form, e.g. ``k·x + 0.2·x³`` or ``A·sin(ω·t)``."""
    return _pretty(formula.tree.body, 0)


def _pretty(node: ast.AST, parent: int) -> str:
    if isinstance(node, ast.BinOp):
        level = _PRECEDENCE[type(node.op)]
        if isinstance(node.op, ast.Pow) and isinstance(node.right, ast.Constant):
            value = float(node.right.value)
            exponent = f"{value:g}".translate(_SUPERSCRIPTS)
            text = f"{_pretty(node.left, 5)}{exponent}"
        else:
            symbol = {ast.Add: " + ", ast.Sub: " − ", ast.Mult: "·", ast.Div: "/", ast.Pow: "^"}[type(node.op)]
            right_level = level + (1 if isinstance(node.op, (ast.Sub, ast.Div)) else 0)
            text = f"{_pretty(node.left, level)}{symbol}{_pretty(node.right, right_level)}"
        return f"({text})" if level < parent else text
    if isinstance(node, ast.UnaryOp):
        text = _pretty(node.operand, 3)
        return f"−{text}" if isinstance(node.op, ast.USub) else text
    if isinstance(node, ast.Constant):
        return f"{float(node.value):g}"
    if isinstance(node, ast.Name):
        return _GREEK.get(node.id, node.id)
    if isinstance(node, ast.Call):
        args = ", ".join(_pretty(arg, 0) for arg in node.args)
        if node.func.id == "sqrt":
            return f"√({args})"
        if node.func.id == "abs":
            return f"|{args}|"
        return f"{node.func.id}({args})"
    return "?"
