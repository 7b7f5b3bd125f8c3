"""Force laws typed as formulas, parsed with a whitelist over Python's ``ast``.

A formula is checked node by node against a small grammar: numbers, the
parameter names, the law's own variables, ``pi`` and ``e``, constants of the
law's own (``eps`` in ``k*x + eps*x**3``), ``+ - * / **``, unary minus,
parentheses and a list of functions. Nothing the user typed is ever
evaluated: a validated tree is walked with numpy (for arrays) or turned into
a register program for the compiled kernels (:mod:`springlab.model.program`).
Refusals are worded for the person who typed the formula.
"""

from __future__ import annotations

import ast
import functools
import keyword
import re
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
    "check_constant_name",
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

#: name -> (minimum args, maximum args, numpy implementation)
FUNCTIONS: dict[str, tuple[int, int, Callable | None]] = {
    "sin": (1, 1, np.sin),
    "cos": (1, 1, np.cos),
    "tan": (1, 1, np.tan),
    "exp": (1, 1, np.exp),
    "log": (1, 1, np.log),
    "sqrt": (1, 1, np.sqrt),
    "abs": (1, 1, np.abs),
    "sign": (1, 1, np.sign),
    "tanh": (1, 1, np.tanh),
    "sinh": (1, 1, np.sinh),
    "cosh": (1, 1, np.cosh),
    "min": (2, 8, None),
    "max": (2, 8, None),
}

_BINARY = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_NUMPY_BINARY = {ast.Add: np.add, ast.Sub: np.subtract, ast.Mult: np.multiply, ast.Div: np.divide,
                 ast.Pow: np.power}
_OTHER_OPERATORS = {ast.Mod: "%", ast.FloorDiv: "//", ast.MatMult: "@", ast.LShift: "<<", ast.RShift: ">>",
                    ast.BitOr: "|", ast.BitAnd: "&"}
#: The run's own names (initial state, duration, step), which a constant may not take either.
RUN_NAMES = frozenset({"x0", "v0", "t0", "t_end", "dt", "T"})
#: Longest name a law's own constant may have.
MAX_CONSTANT_NAME = 24
_CONSTANT_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")


def _allowed(law: str) -> str:
    names = ", ".join((*LAW_VARIABLES[law], *PARAMETERS, *CONSTANTS))
    functions = ", ".join(FUNCTIONS)
    return (f"allowed: numbers, the names {names}, constants of your own (e.g. eps), "
            f"the operators + - * / ** and unary minus, parentheses, and the functions {functions}")


#: What a refused piece of Python is called in a message, in the words of the person who typed it.
_KINDS = {
    ast.Attribute: "attribute access", ast.Subscript: "indexing with [ ]", ast.Lambda: "lambda",
    ast.ListComp: "a list comprehension", ast.SetComp: "a set comprehension", ast.DictComp: "a dict comprehension",
    ast.GeneratorExp: "a generator expression", ast.IfExp: "an if-else expression", ast.Compare: "a comparison",
    ast.BoolOp: "and/or", ast.JoinedStr: "an f-string", ast.Dict: "a dict { }", ast.Set: "a set { }",
    ast.List: "a list [ ]", ast.Tuple: "a comma-separated list", ast.Starred: "a starred argument",
    ast.NamedExpr: "an assignment :=", ast.Await: "await", ast.Yield: "yield", ast.YieldFrom: "yield",
    ast.Slice: "a slice",
}


def _describe(node: ast.AST, text: str) -> str:
    segment = ast.get_source_segment(text, node)
    kind = _KINDS.get(type(node), "this")
    return f"{kind} ({segment})" if segment else kind


def check_constant_name(name: object) -> str:
    """Return ``name`` if it may name a law's own constant, else raise ``ValueError`` saying why.

    A constant is a plain ASCII name (a letter, then letters, digits or _)
    that shadows nothing a formula already means: not x, v, t, a parameter,
    pi, e or a function, nor the run's x0, v0, t0, t_end, dt or T.
    """
    if not isinstance(name, str):
        raise ValueError(f"constants: a constant's name must be text; got {type(name).__name__}")
    shown = name if len(name) <= 30 else name[:27] + "..."
    if not _CONSTANT_NAME.match(name) or not name.isascii():
        raise ValueError(f"constants: {shown!r} is not a constant name: use plain letters, digits and _, "
                         f"starting with a letter (e.g. eps, c2)")
    if len(name) > MAX_CONSTANT_NAME:
        raise ValueError(f"constants: the name {shown!r} is too long (at most {MAX_CONSTANT_NAME} characters)")
    reserved = {variable for variables in LAW_VARIABLES.values() for variable in variables} | RUN_NAMES
    if name in reserved or name in PARAMETERS or name in CONSTANTS or name in FUNCTIONS or keyword.iskeyword(name):
        raise ValueError(f"constants: {name!r} already has a meaning in formulas (a variable, a parameter, "
                         f"pi, e or a function); choose another name")
    return name


@functools.lru_cache(maxsize=128)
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

    def constant_names(self) -> tuple[str, ...]:
        """The names the formula uses that are constants of its own (to be declared), sorted."""
        known = {*self.variables, *PARAMETERS, *CONSTANTS, *FUNCTIONS}
        return tuple(sorted(self.names() - known))

    def canonical(self) -> str:
        """The formula re-rendered from its tree: equal for equal laws whatever the spacing."""
        return _canonical_text(self.tree)


def _is_zero(node: ast.AST) -> bool:
    while isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        node = node.operand
    return isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and node.value == 0


def _check(node: ast.AST, law: str, text: str, depth: int) -> None:
    if depth > MAX_DEPTH:
        raise ValueError(f"{law}: formula nests too deeply (at most {MAX_DEPTH} levels)")
    if isinstance(node, ast.BinOp):
        if isinstance(node.op, ast.BitXor):
            raise ValueError(f"{law}: ^ is not a power here: use ** for powers, e.g. x**3")
        if type(node.op) not in _BINARY:
            symbol = _OTHER_OPERATORS.get(type(node.op), "this operator")
            raise ValueError(f"{law}: the operator {symbol} is not allowed; the operators are + - * / and **")
        if isinstance(node.op, ast.Div) and _is_zero(node.right):
            segment = ast.get_source_segment(text, node) or "/ 0"
            raise ValueError(f"{law}: division by zero in {segment}")
        _check(node.left, law, text, depth + 1)
        _check(node.right, law, text, depth + 1)
    elif isinstance(node, ast.UnaryOp):
        if not isinstance(node.op, (ast.USub, ast.UAdd)):
            symbol = "not" if isinstance(node.op, ast.Not) else "~"
            raise ValueError(f"{law}: the operator {symbol} is not allowed; only - and + go before a number or name")
        _check(node.operand, law, text, depth + 1)
    elif isinstance(node, ast.Constant):
        value = node.value
        if isinstance(value, str):
            raise ValueError(f"{law}: text in quotes ({value[:20]!r}) is not a number; {_allowed(law)}")
        if isinstance(value, complex):
            raise ValueError(f"{law}: {ast.get_source_segment(text, node) or value} is an imaginary number; "
                             f"formulas use real numbers only")
        if isinstance(value, bool) or value is None or not isinstance(value, (int, float)):
            raise ValueError(f"{law}: {value!r} is not a number; {_allowed(law)}")
        try:
            finite = np.isfinite(float(value))
        except OverflowError:
            finite = False
        if not finite:
            segment = ast.get_source_segment(text, node) or "a number"
            shown = segment if len(segment) <= 20 else f"a number of {len(segment)} digits"
            raise ValueError(f"{law}: the number {shown} is too large (at most about 1.8e308)")
    elif isinstance(node, ast.Name):
        _check_name(node.id, law)
    elif isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            called = node.func.id if isinstance(node.func, ast.Name) else ast.get_source_segment(text, node.func)
            raise ValueError(f"{law}: there is no function {called!r}; the functions are {', '.join(FUNCTIONS)}")
        if node.keywords or any(isinstance(arg, ast.Starred) for arg in node.args):
            raise ValueError(f"{law}: {node.func.id}() takes plain positional arguments only, e.g. "
                             f"{node.func.id}(x)")
        low, high, _ = FUNCTIONS[node.func.id]
        if not low <= len(node.args) <= high:
            expected = f"{low} argument" + ("s" if low > 1 else "") if low == high else f"{low} to {high} arguments"
            raise ValueError(f"{law}: {node.func.id}() takes {expected}, got {len(node.args)}")
        for arg in node.args:
            _check(arg, law, text, depth + 1)
    else:
        raise ValueError(f"{law}: {_describe(node, text)} is not allowed in a formula; {_allowed(law)}")


def _check_name(name: str, law: str) -> None:
    if name in LAW_VARIABLES[law] or name in PARAMETERS or name in CONSTANTS:
        return
    if name in FUNCTIONS:
        raise ValueError(f"{law}: {name} is a function: write it with its argument, e.g. {name}(x)")
    others = {variable for variables in LAW_VARIABLES.values() for variable in variables}
    if name in others:
        own = " and ".join(LAW_VARIABLES[law])
        raise ValueError(f"{law}: the name {name!r} is not a variable of the {law} law, which may use {own}")
    try:
        check_constant_name(name)
    except ValueError as error:
        reason = str(error).removeprefix("constants: ")
        raise ValueError(f"{law}: the name {name!r} cannot be used: {reason}") from None


def _refuse_non_ascii(law: str, text: str) -> None:
    """Only plain ASCII: Python would read a fullwidth ｘ or a script ℯ as x and e (NFKC), the user would not."""
    for column, char in enumerate(text, start=1):
        if char.isascii():
            continue
        name = unicodedata.name(char, f"U+{ord(char):04X}")
        plain = unicodedata.normalize("NFKC", char)
        hint = f"; it looks like {plain!r}: type that instead" if plain.isascii() and plain.strip() else ""
        raise ValueError(f"{law}: {char!r} ({name}) at column {column} is not plain ASCII{hint}")


@functools.lru_cache(maxsize=128)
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
    _refuse_non_ascii(law, text.strip())
    # Python reads past these without a node in the tree ("x # anything" parses as "x"), so the tree
    # check alone would accept text that is not in the grammar.
    for column, char in enumerate(text.strip(), start=1):
        if char in "#\\" or (unicodedata.category(char) == "Cc" and char != "\t"):
            shown = repr(char) if unicodedata.category(char) == "Cc" else f"'{char}'"
            raise ValueError(f"{law}: {shown} at column {column} is not part of a formula")
    try:
        with warnings.catch_warnings():  # e.g. "1if x" would print a SyntaxWarning on the terminal
            warnings.simplefilter("ignore")
            tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as error:
        raise ValueError(f"{law}: not a formula: {_syntax_words(text.strip(), error)}") from None
    except (ValueError, MemoryError, RecursionError):
        raise ValueError(f"{law}: cannot read the formula: it nests too deeply or is too long") from None
    count = sum(1 for _ in ast.walk(tree))
    if count > MAX_NODES:
        raise ValueError(f"{law}: formula has {count} parts; at most {MAX_NODES} are allowed")
    _check(tree.body, law, text.strip(), 0)
    return Formula(law, text.strip(), tree)


def _syntax_words(text: str, error: SyntaxError) -> str:
    """Python's syntax error, said for a formula: where, and the likely slip."""
    where = f" at column {error.offset}" if error.offset else ""
    if "=" in text.replace("==", "").replace("<=", "").replace(">=", "").replace("!=", ""):
        return f"write the right-hand side only, without ={where}"
    if text.count("(") != text.count(")"):
        return f"the parentheses do not match ({text.count('(')} open, {text.count(')')} close)"
    if re.search(r"\d[A-Za-z(]", text):
        return f"write * between a number and what it multiplies (2*x, not 2x){where}"
    if re.match(r"\s*(import|from|def|class|for|while|if|return|with)\b", text) or ";" in text:
        return "a formula is one expression, not a statement"
    return f"it cannot be read{where}: check for a missing operator, number or parenthesis"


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
