"""Formula laws: the grammar, refused injections, compiled kernels equal to the built-in ones."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from springlab.model import Oscillator, energy, find_equilibria, parse_formula, pretty, simulate
from springlab.model.formula import FUNCTIONS, MAX_FORMULA_LENGTH

T = 12 * math.pi
DT = T / 5000


@pytest.mark.parametrize(
    "law, text, values, expected",
    [
        ("spring", "k*x + 0.2*x**3", {"x": 2.0, "k": 1.5}, 1.5 * 2 + 0.2 * 8),
        ("spring", "-(x) + +x - x/2", {"x": 4.0}, -2.0),
        ("spring", "k*sin(x) + cos(x) - tan(x)", {"x": 0.3, "k": 2.0},
         2 * math.sin(0.3) + math.cos(0.3) - math.tan(0.3)),
        ("spring", "exp(x) + log(x) + sqrt(x)", {"x": 2.0}, math.exp(2) + math.log(2) + math.sqrt(2)),
        ("spring", "tanh(x) + sinh(x) + cosh(x)", {"x": 0.5}, math.tanh(0.5) + math.sinh(0.5) + math.cosh(0.5)),
        ("damping", "b*v*abs(v) + sign(v)", {"v": -2.0, "x": 0.0, "b": 0.5}, 0.5 * -2 * 2 - 1),
        ("damping", "min(v, x, 1) + max(v, 2*x)", {"v": 3.0, "x": -1.0}, -1.0 + 3.0),
        ("forcing", "A*sin(omega*t) + pi - e", {"t": 1.0, "A": 2.0, "omega": 3.0}, 2 * math.sin(3) + math.pi - math.e),
        ("forcing", "m*k*b*A*omega*t**2", {"t": 2.0, "m": 1.0, "k": 2.0, "b": 3.0, "A": 4.0, "omega": 5.0}, 480.0),
    ],
)
def test_grammar_evaluates_as_documented(law, text, values, expected):
    names = {"m": 1.0, "k": 1.0, "b": 1.0, "A": 1.0, "omega": 1.0, **values}
    assert parse_formula(law, text).evaluate(names) == pytest.approx(expected, rel=1e-12)


def test_supported_functions_are_the_documented_list():
    assert set(FUNCTIONS) == {"sin", "cos", "tan", "exp", "log", "sqrt", "abs", "sign", "tanh", "sinh", "cosh",
                              "min", "max"}


_AST_CLASS_NAMES = ("BinOp", "UnaryOp", "Attribute", "Subscript", "Lambda", "ListComp", "IfExp", "Compare",
                    "BoolOp", "JoinedStr", "Dict", "Tuple", "Call", "Name", "Constant", "Expression", "ast.")


@pytest.mark.parametrize(
    "text, mentions",
    [
        ("x.__class__", "attribute access (x.__class__)"),
        ("().__class__.__bases__[0]", "indexing with [ ]"),
        ("x[0]", "indexing with [ ] (x[0])"),
        ("__import__('os').system('echo hacked')", "no function"),
        ("open('/etc/passwd')", "no function 'open'"),
        ("eval('1')", "no function 'eval'"),
        ("lambda: 1", "lambda"),
        ("[x for x in range(3)]", "list comprehension"),
        ("sum(x for x in [1])", "no function 'sum'"),
        ("x if x > 0 else 0", "if-else"),
        ("x > 0", "comparison"),
        ("x and 1", "and/or"),
        ("'abc'", "text in quotes"),
        ("1j*x", "imaginary"),
        ("True", "True is not a number"),
        ("t*x", "not a variable of the spring law, which may use x"),
        ("__builtins__", "cannot be used"),
        ("sin", "sin is a function"),
        ("x = 1", "without ="),
        ("import os", "not a statement"),
        ("x; 1", "not a statement"),
        ("x % 2", "operator %"),
        ("x // 2", "operator //"),
        ("~x", "operator ~"),
        ("not x", "operator not"),
        ("x^3", "use ** for powers"),
        ("x/0", "division by zero in x/0"),
        ("x/(-0.0)", "division by zero"),
        ("2x", "write * between a number"),
        ("(x+1", "parentheses do not match"),
        ("sin(x=1)", "positional"),
        ("sin(*[x])", "positional"),
        ("sin(x, x)", "takes 1 argument, got 2"),
        ("min(x)", "takes 2 to 8 arguments"),
        ("", "empty"),
        ("f'{x}'", "f-string"),
        ("{x: 1}", "dict"),
        ("(x, x)", "comma-separated"),
        ("x @ x", "operator @"),
        ("1e400*x", "too large"),
        ("x" + " + x" * 100, "characters"),
        ("k*\uff58", "FULLWIDTH LATIN SMALL LETTER X"),
        ("\u212f*x", "not plain ASCII"),
    ],
)
def test_injections_are_refused_naming_the_part(text, mentions):
    with pytest.raises(ValueError) as info:
        parse_formula("spring", text)
    message = str(info.value)
    assert message.startswith("spring")
    assert mentions in message
    assert not any(name in message for name in _AST_CLASS_NAMES), message
    assert "set_int_max_str_digits" not in message


def test_lookalike_letters_are_refused_by_name_not_read_as_ascii():
    with pytest.raises(ValueError, match=r"'ｘ' \(FULLWIDTH LATIN SMALL LETTER X\) at column 3 .*looks like 'x'"):
        parse_formula("spring", "k*ｘ")
    with pytest.raises(ValueError, match="SCRIPT SMALL E"):
        Oscillator(spring="ℯ*x")


def test_a_name_that_is_not_a_known_one_is_a_constant_to_declare():
    assert parse_formula("spring", "k*x + eps*x**3").constant_names() == ("eps",)
    with pytest.raises(ValueError, match=r"spring: the name 'y' is not defined; declare it .*constants=\{'y': 1.0\}"):
        Oscillator(spring="y*x")


def test_unknown_function_lists_the_allowed_ones():
    with pytest.raises(ValueError, match=r"there is no function 'foo'; the functions are sin, cos, tan"):
        parse_formula("spring", "foo(x)")


def test_nothing_is_evaluated_while_parsing_or_evaluating(monkeypatch):
    calls = []
    for name in ("eval", "exec"):
        monkeypatch.setattr(f"builtins.{name}", lambda *a, _n=name, **k: calls.append(_n))
    with pytest.raises(ValueError):
        parse_formula("spring", "__import__('os').system('echo hacked')")
    assert parse_formula("spring", "k*x + 0.25*x**3").evaluate({"x": 2.0, "k": 1.0}) == 4.0
    monkeypatch.undo()
    assert calls == []


def test_length_cap():
    parse_formula("spring", "x" + " " * (MAX_FORMULA_LENGTH - 2) + "")
    with pytest.raises(ValueError, match="at most 200"):
        parse_formula("spring", "x" * (MAX_FORMULA_LENGTH + 1))


def test_tower_of_powers_does_not_hang_or_crash():
    osc = Oscillator(spring="x**9**9**9")
    solution = simulate(osc, 2.0, 0.0, 10.0, 0.01, "rk4")
    assert solution.status == "diverged"
    assert np.isfinite(solution.x).all() and np.isfinite(solution.v).all()


def test_oscillator_validates_each_law_by_name():
    for law in ("spring", "damping", "forcing"):
        with pytest.raises(ValueError, match=f"^{law}"):
            Oscillator(**{law: "x.real"})
    with pytest.raises(ValueError, match="damping: the name 't'"):
        Oscillator(damping="b*v*t")
    with pytest.raises(ValueError, match="forcing: the name 'x'"):
        Oscillator(forcing="x")
    with pytest.raises(ValueError, match="spring must be a formula string"):
        Oscillator(spring=3)


def test_defaults_are_the_lesson_laws():
    osc = Oscillator()
    assert (osc.spring, osc.damping, osc.forcing) == ("k*x", "b*v", "A*sin(omega*t)")
    assert osc.is_linear and osc.has_default_laws
    assert not Oscillator(spring="k*x + x**3").is_linear
    assert Oscillator(forcing="A*cos(omega*t)").is_linear
    assert not Oscillator(forcing="A*cos(omega*t)").has_default_laws


@pytest.mark.parametrize("scheme", ["euler", "euler-cromer", "rk2", "rk4"])
@pytest.mark.parametrize("laws", [
    {"spring": "x*k"},
    {"damping": "v*b"},
    {"forcing": "A*sin(t*omega)"},
    {"spring": "x*k", "damping": "v*b", "forcing": "sin(omega*t)*A"},
])
def test_formula_kernels_reproduce_the_linear_results(scheme, laws):
    builtin = Oscillator(m=1.3, k=2.0, b=0.3, A=0.5, omega=3.0)
    formula = dataclasses.replace(builtin, **laws)
    assert formula.program.native is not None and builtin.program.native is None  # really the native path
    expected = simulate(builtin, 3.0, 3.0, T, DT, scheme)
    got = simulate(formula, 3.0, 3.0, T, DT, scheme)
    np.testing.assert_allclose(got.x, expected.x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got.v, expected.v, rtol=0, atol=1e-12)


def test_lesson_number_through_a_formula_spring():
    osc = Oscillator(m=1, k=1, b=0.3, spring="x*k")
    solution = simulate(osc, 3, 3, T, DT, "euler-cromer")
    assert abs(solution.x.max() - 4.0948277569088525) <= 1e-12
    assert abs(solution.v.max() - 3.0) <= 1e-12


def test_pendulum_matches_solve_ivp():
    import scipy.integrate as scipy_integrate
    osc = Oscillator(m=1.0, k=4.0, b=0.25, A=0.4, omega=1.7, spring="k*sin(x)")

    def rhs(t, y):
        x, v = y
        return [v, (0.4 * math.sin(1.7 * t) - 4.0 * math.sin(x) - 0.25 * v) / 1.0]

    t_end, dt = 20.0, 0.001
    reference = scipy_integrate.solve_ivp(rhs, (0, t_end), [2.5, 0.0], method="DOP853", rtol=1e-12, atol=1e-13,
                                          t_eval=np.arange(0, 20001) * dt)
    solution = simulate(osc, 2.5, 0.0, t_end, dt, "rk4")
    np.testing.assert_allclose(solution.x, reference.y[0], atol=1e-9)
    np.testing.assert_allclose(solution.v, reference.y[1], atol=1e-9)


def test_array_laws_and_rhs_follow_the_formulas():
    osc = Oscillator(k=2.0, b=0.5, A=1.0, omega=2.0, spring="k*x + x**3", damping="b*v*abs(v)",
                     forcing="A*sign(sin(omega*t))")
    x = np.linspace(-2, 2, 7)
    np.testing.assert_allclose(osc.spring_force(x), 2 * x + x**3)
    np.testing.assert_allclose(osc.damping_force(x), 0.5 * x * np.abs(x))
    t = np.array([0.1, 2.0])
    np.testing.assert_allclose(osc.driving_force(t), np.sign(np.sin(2 * t)))
    X, V = np.meshgrid(x, x)
    dx, dv = osc.rhs([X, V], 0.1)
    np.testing.assert_allclose(dx, V)
    np.testing.assert_allclose(dv, (1.0 - (2 * X + X**3) - 0.5 * V * np.abs(V)) / osc.m)


def test_energy_uses_the_potential_of_the_spring_law():
    osc = Oscillator(m=2.0, k=1.0, spring="k*x + 0.5*x**3")
    x = np.array([0.0, 0.5, -1.5, 2.0])
    np.testing.assert_allclose(osc.potential_energy(x), 0.5 * x**2 + 0.125 * x**4, rtol=1e-12)
    assert energy(osc, 2.0, 1.0) == pytest.approx(1.0 + 2.0 + 2.0)
    # Energy is conserved by an undamped nonlinear spring under rk4.
    solution = simulate(osc, 1.5, 0.0, 30.0, 0.001, "rk4")
    e = energy(osc, solution.x, solution.v)
    assert np.ptp(e) < 1e-9 * e[0]


def test_equilibria_of_a_nonlinear_spring_are_found_numerically():
    osc = Oscillator(k=1.0, b=0.2, spring="k*sin(x)")
    kinds = {round(eq.x, 6): eq.kind for eq in find_equilibria(osc, (-4.0, 4.0))}
    assert kinds == {round(-math.pi, 6): "saddle", 0.0: "stable spiral", round(math.pi, 6): "saddle"}


def test_pretty_math():
    assert pretty(parse_formula("spring", "k*x + 0.2*x**3")) == "k·x + 0.2·x³"
    assert pretty(parse_formula("forcing", "A*sin(omega*t)")) == "A·sin(ω·t)"
    assert pretty(parse_formula("damping", "b*v*abs(v)")) == "b·v·|v|"
    assert pretty(parse_formula("spring", "k*(x - 1)**2")) == "k·(x − 1)²"


@pytest.mark.parametrize("text, shown", [("x#__import__('os')", "'#' at column 2"), ("k*x \\\n+ 1", "'\\' at column 5"),
                                         ("(x\n+1)", "'\\n' at column 3")])
def test_text_python_reads_past_is_refused_by_name(text, shown):
    """A comment or a line break leaves no node in the tree, so "x#__import__" parsed as plain x."""
    with pytest.raises(ValueError, match="not part of a formula") as refused:
        parse_formula("spring", text)
    assert shown in str(refused.value)


def test_a_tab_is_still_just_space():
    assert parse_formula("spring", "k*x\t+ 1").text == "k*x\t+ 1"
